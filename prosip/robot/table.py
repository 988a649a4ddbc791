"""The trajectory table (``results/<ds>/trajectories/<object>/<path>.parquet``): one row per
control period, the data contract between planning and simulation."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.errors import InputFormatError
from prosip.robot.trajectory import Trajectory
from prosip.tables.columns import joint_columns, pose_columns
from prosip.tables.poses import poses_from_table, table_from_poses

if TYPE_CHECKING:
    from prosip.robot.planning import Plan

__all__ = ["table_from_plan", "trajectory_from_table"]

_JOINT_SERIES = ("q", "qd", "qdd", "tau")
"""The (m, dof) arrays of a :class:`Trajectory` stored as ``<name>_0 .. <name>_8``."""


def table_from_plan(plan: Plan, contact_points: NDArray[np.float64]) -> pd.DataFrame:
    """The trajectory table of a plan.

    Args:
        plan: the planned trajectory.
        contact_points: (n, 3) the surface path's points in the object frame O [m], from which
            ``eta_px, eta_py, eta_pz`` (where on the surface each sample should be, linear
            between path points) are interpolated at ``plan.path_point``.

    Returns:
        :data:`~prosip.tables.columns.TRAJECTORY_COLUMNS` and ``eta_p*``: time [s], path
        parameter s [m], segment (0 approach, 1 path, 2 retreat), fractional path point,
        q [m, rad], qd, qdd, tau [N, N m], the commanded TCP pose in the robot base frame R.
    """
    trajectory = plan.trajectory
    index = np.arange(len(contact_points), dtype=float)
    eta = np.column_stack(
        [np.interp(plan.path_point, index, contact_points[:, k]) for k in range(3)]
    )
    parts = [
        pd.DataFrame(
            {
                "t": trajectory.t,
                "s": trajectory.s,
                "segment": plan.segment,
                "path_point": plan.path_point,
            }
        ),
        *(
            pd.DataFrame(getattr(trajectory, name), columns=joint_columns(name))
            for name in _JOINT_SERIES
        ),
        table_from_poses(trajectory.T_robot_tcp, "tcp"),
        pd.DataFrame(eta, columns=["eta_px", "eta_py", "eta_pz"]),
    ]
    return pd.concat(parts, axis=1)


def trajectory_from_table(table: pd.DataFrame) -> Trajectory:
    """The trajectory a trajectory table holds: the inverse of :func:`table_from_plan`'s
    ``t``, ``s``, joint and ``tcp_*`` columns.

    Returns:
        t, s, q, qd, qdd, tau as stored; T_robot_tcp (m, 4, 4) from the ``tcp_*`` position
        and quaternion.

    Raises:
        InputFormatError: a column is missing; the message names every missing one.
    """
    needed = ["t", "s", *(c for name in _JOINT_SERIES for c in joint_columns(name))]
    missing = [c for c in [*needed, *pose_columns("tcp")] if c not in table.columns]
    if missing:
        raise InputFormatError(
            f"the trajectory table has no column {', '.join(missing)}; a trajectory needs "
            "t, s, q_*, qd_*, qdd_*, tau_* and tcp_px .. tcp_qz"
        )

    def column(name: str) -> NDArray[np.float64]:
        return table[name].to_numpy(dtype=float)

    def joints(name: str) -> NDArray[np.float64]:
        return table[joint_columns(name)].to_numpy(dtype=float)

    return Trajectory(
        t=column("t"),
        s=column("s"),
        q=joints("q"),
        qd=joints("qd"),
        qdd=joints("qdd"),
        tau=joints("tau"),
        T_robot_tcp=poses_from_table(table, "tcp"),
    )
