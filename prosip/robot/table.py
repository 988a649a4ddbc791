"""The trajectory table (``results/<ds>/trajectories/<object>/<path>.parquet``): one row per
control period, the data contract between planning and simulation."""

from __future__ import annotations

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.dataset.transform import table_from_poses
from prosip.robot.planning import Plan

__all__ = ["N_JOINTS", "TRAJECTORY_COLUMNS", "joint_columns", "table_from_plan"]

N_JOINTS = 9
"""q_0, q_1: the x and y axes [m]; q_2 .. q_8: the iiwa joints 1..7 [rad]."""


def joint_columns(prefix: str) -> list[str]:
    """``<prefix>_0 .. <prefix>_8`` (prefix ``q``, ``qd``, ``qdd`` or ``tau``)."""
    return [f"{prefix}_{j}" for j in range(N_JOINTS)]


TRAJECTORY_COLUMNS = [
    "t",
    "segment",
    "path_point",
    *(c for p in ("q", "qd", "qdd", "tau") for c in joint_columns(p)),
    *(f"tcp_{s}" for s in ("px", "py", "pz", "qw", "qx", "qy", "qz")),
]
"""Columns every trajectory table has (``eta_p*`` follow: the path's contact point in O)."""


def table_from_plan(plan: Plan, contact_points: NDArray[np.float64]) -> pd.DataFrame:
    """The trajectory table of a plan.

    Args:
        plan: the planned trajectory.
        contact_points: (n, 3) the surface path's points in the object frame O [m], from which
            ``eta_px, eta_py, eta_pz`` (where on the surface each sample should be, linear
            between path points) are interpolated at ``plan.path_point``.

    Returns:
        :data:`TRAJECTORY_COLUMNS` and ``eta_p*``: time [s], segment (0 approach, 1 path,
        2 retreat), fractional path point, q [m, rad], qd, qdd, tau [N, N m], the commanded
        TCP pose in the robot base frame R.
    """
    trajectory = plan.trajectory
    index = np.arange(len(contact_points), dtype=float)
    eta = np.column_stack(
        [np.interp(plan.path_point, index, contact_points[:, k]) for k in range(3)]
    )
    parts = [
        pd.DataFrame({"t": trajectory.t, "segment": plan.segment, "path_point": plan.path_point}),
        *(
            pd.DataFrame(getattr(trajectory, name), columns=joint_columns(name))
            for name in ("q", "qd", "qdd", "tau")
        ),
        table_from_poses(trajectory.T_robot_tcp, "tcp"),
        pd.DataFrame(eta, columns=["eta_px", "eta_py", "eta_pz"]),
    ]
    return pd.concat(parts, axis=1)
