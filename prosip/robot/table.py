"""The trajectory table (``results/<ds>/trajectories/<object>/<path>.parquet``): one row per
control period, the data contract between planning and simulation."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.errors import InputFormatError
from prosip.robot.trajectory import RETREAT, Trajectory
from prosip.tables.columns import joint_columns, pose_columns
from prosip.tables.poses import poses_from_table, table_from_poses

if TYPE_CHECKING:
    from prosip.robot.planning import Plan

__all__ = ["check_motion", "press_from_table", "table_from_plan", "trajectory_from_table"]

_JOINT_SERIES = ("q", "qd", "qdd", "tau")
"""The (m, dof) arrays of a :class:`Trajectory` stored as ``<name>_0 .. <name>_8``."""


def table_from_plan(
    plan: Plan,
    contact_points: NDArray[np.float64],
    normals: NDArray[np.float64] | None = None,
    force: NDArray[np.float64] | None = None,
) -> pd.DataFrame:
    """The trajectory table of a plan.

    Args:
        plan: the planned trajectory.
        contact_points: (n, 3) the surface path's points in the object frame O [m], from which
            ``eta_px, eta_py, eta_pz`` (where on the surface each sample should be, linear
            between path points) are interpolated at ``plan.path_point``.
        normals: (n, 3) the contact normals there, out of the object, in O: ``eta_n*``
            (interpolated and made unit again); None: none.
        force: (n,) the normal force to press with there [N]: ``f_n``, 0 on the retreat (the
            lift-off); None: none.

    Returns:
        :data:`~prosip.tables.columns.TRAJECTORY_COLUMNS` and ``eta_p*``: time [s], path
        parameter s [m], segment (0 approach, 1 path, 2 retreat), fractional path point,
        q [m, rad], qd, qdd, tau [N, N m], the commanded TCP pose in the robot base frame R;
        and ``eta_n*``, ``f_n`` where given.
    """
    trajectory = plan.trajectory
    index = np.arange(len(contact_points), dtype=float)

    def along(values: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.column_stack([np.interp(plan.path_point, index, v) for v in values.T])

    eta = along(contact_points)
    extra = []
    if normals is not None:
        n = along(normals)
        n /= np.linalg.norm(n, axis=1, keepdims=True)
        extra.append(pd.DataFrame(n, columns=["eta_nx", "eta_ny", "eta_nz"]))
    if force is not None:
        pressed = np.where(plan.segment == RETREAT, 0.0, along(force[:, None])[:, 0])
        extra.append(pd.DataFrame({"f_n": pressed}))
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
        *extra,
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


def press_from_table(
    table: pd.DataFrame,
) -> tuple[NDArray[np.float64], NDArray[np.float64]] | None:
    """The contact normals (m, 3) in O and the normal force (m,) [N] a trajectory table's rows
    ask to press with (``eta_n*``, ``f_n``); None for a table without a force (the simulation
    then holds the impedance only)."""
    if "f_n" not in table:
        return None
    missing = [c for c in ("eta_nx", "eta_ny", "eta_nz") if c not in table.columns]
    if missing:
        raise InputFormatError(
            f"the trajectory table has a force (f_n) but no contact normal {', '.join(missing)} "
            "to press along; plan it again with prosip plan"
        )
    normals = table[["eta_nx", "eta_ny", "eta_nz"]].to_numpy(dtype=float)
    return normals, table["f_n"].to_numpy(dtype=float)


def check_motion(motion: pd.DataFrame, thickness: float, source: str | Path) -> None:
    """Refuse a motion table that cannot be a wipe, before it is planned: fewer than two rows,
    or a tool face farther inside the object than the sponge is thick (measured along the
    contact frame's z, into the object, from the contact point), where the holder would be
    inside the object.

    Args:
        motion: the motion table (``tool_*`` and ``eta_*`` poses, in O).
        thickness: the sponge's thickness [m].
        source: the motion's file, for the message.

    Raises:
        InputFormatError: naming the file, and the first row that is that deep.
    """
    if len(motion) < 2:
        raise InputFormatError(
            f"the motion has {len(motion)} row(s): a wipe along a path needs two or more",
            path=source,
        )
    tool, contact = poses_from_table(motion, "tool"), poses_from_table(motion, "eta")
    depth = np.einsum("ni,ni->n", tool[:, :3, 3] - contact[:, :3, 3], contact[:, :3, 2])
    deep = np.flatnonzero(depth > thickness)
    if len(deep):
        row = int(deep[0])
        raise InputFormatError(
            f"row {row + 1}: the tool's face lies {depth[row] * 1e3:.1f} mm inside the object "
            f"from its contact point, deeper than the sponge's {thickness * 1e3:.0f} mm: the "
            "holder would be inside the object (are the tool's poses in another frame?)",
            path=source,
        )
