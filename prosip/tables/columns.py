"""Column names of the tables between stages (the data contract of DESIGN.md)."""

from __future__ import annotations

__all__ = [
    "CURVATURE_COLUMNS",
    "FEATURE_COLUMNS",
    "FORCE_COLUMNS",
    "FT_COLUMNS",
    "N_JOINTS",
    "PATH_COLUMNS",
    "POSE_SUFFIXES",
    "TRAJECTORY_COLUMNS",
    "WRENCH_COLUMNS",
    "XI_COLUMNS",
    "joint_columns",
    "pose_columns",
]

POSE_SUFFIXES = ("px", "py", "pz", "qw", "qx", "qy", "qz")
XI_COLUMNS = ("d_x", "d_y", "d_z", "q_x", "q_y", "q_z")
FEATURE_COLUMNS = ("kappa1", "kappa2", "phi")
WRENCH_COLUMNS = ("fx", "fy", "fz", "tx", "ty", "tz")
"""A wrench: force [N] and torque [N m]."""
FT_COLUMNS = ("t", *WRENCH_COLUMNS)
"""A force/torque sensor's export: time on its clock [s], and its wrench in its own frame."""
FORCE_COLUMNS = ("f_n", "f_t")
"""The force of an interaction sample [N]: the normal force the sponge presses with, and the
friction force along the surface."""

CURVATURE_COLUMNS: dict[str, tuple[str, str]] = {
    "object": ("kappa1", "kappa2"),
    "tool": ("kappa1_tool", "kappa2_tool"),
}
"""The principal curvatures (maximum, minimum) at a contact point, in two scales: ``object``,
normalised by the object's own minimum and maximum to 0..1 (the paper's), and ``tool``, times
the sponge's half-width (dimensionless, the same for the same physical edge on any object)."""


def pose_columns(prefix: str = "") -> list[str]:
    """The seven columns of a pose: ``<prefix>_px ... <prefix>_qz`` (no prefix: ``px ... qz``)."""
    return [f"{prefix}_{s}" if prefix else s for s in POSE_SUFFIXES]


PATH_COLUMNS = ["phi", *pose_columns("eta")]
"""What every path table has for a model to be conditioned on it: the context angle and the
contact frame C in the object frame (``eta_*``); the curvature columns a model reads depend on
its feature map."""

N_JOINTS = 9
"""q_0, q_1: the x and y axes [m]; q_2 .. q_8: the iiwa joints 1..7 [rad]."""


def joint_columns(prefix: str) -> list[str]:
    """``<prefix>_0 .. <prefix>_8`` (prefix ``q``, ``qd``, ``qdd`` or ``tau``)."""
    return [f"{prefix}_{j}" for j in range(N_JOINTS)]


TRAJECTORY_COLUMNS = [
    "t",
    "s",
    "segment",
    "path_point",
    *(c for p in ("q", "qd", "qdd", "tau") for c in joint_columns(p)),
    *pose_columns("tcp"),
]
"""Columns every trajectory table has (``eta_p*`` follow: the path's contact point in O)."""
