"""Column names of the trajectory tables (the data contract of DESIGN.md)."""

from __future__ import annotations

__all__ = ["FEATURE_COLUMNS", "POSE_SUFFIXES", "XI_COLUMNS", "pose_columns"]

POSE_SUFFIXES = ("px", "py", "pz", "qw", "qx", "qy", "qz")
XI_COLUMNS = ("d_x", "d_y", "d_z", "q_x", "q_y", "q_z")
FEATURE_COLUMNS = ("kappa1", "kappa2", "phi")


def pose_columns(prefix: str = "") -> list[str]:
    """The seven columns of a pose: ``<prefix>_px ... <prefix>_qz`` (no prefix: ``px ... qz``)."""
    return [f"{prefix}_{s}" if prefix else s for s in POSE_SUFFIXES]
