"""xi, the TCP pose in the contact frame C: ``[d, q_vec]``, position [m] and the vector part of
its unit quaternion (``w >= 0``), and the motion table that carries it along a path."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.geometry.rotations import invert_transform, pq_from_transform, transform_from_pq
from prosip.tables.columns import FORCE_COLUMNS, XI_COLUMNS
from prosip.tables.poses import poses_from_table, table_from_poses

__all__ = ["motion_table", "transform_from_xi", "xi_from_transforms"]

FloatArray = NDArray[np.float64]


def xi_from_transforms(T_object_contact: FloatArray, T_object_tool: FloatArray) -> FloatArray:
    """(n, 6) xi: TCP position [m] and quaternion vector part in C, from (n, 4, 4) poses in O."""
    d, q = pq_from_transform(invert_transform(T_object_contact) @ T_object_tool)
    return np.hstack([d, q[:, 1:]])


def transform_from_xi(xi: FloatArray) -> FloatArray:
    """(n, 4, 4) T_contact_tool from xi (n, 6); the quaternion's w is rebuilt as
    ``sqrt(1 - |q_vec|^2)`` (``|q_vec|`` clipped to 1)."""
    q_vec = np.asarray(xi, dtype=float)[:, 3:]
    w = np.sqrt(np.clip(1.0 - np.sum(q_vec**2, axis=1), 0.0, None))
    return transform_from_pq(np.asarray(xi, dtype=float)[:, :3], np.column_stack([w, q_vec]))


def motion_table(
    path: pd.DataFrame, xi: FloatArray, cov: FloatArray, extra: Sequence[pd.DataFrame] = ()
) -> pd.DataFrame:
    """A path table with a motion on it.

    Args:
        path: (n, ...) path table with the contact frames ``eta_*``; xi columns it already has
            are replaced.
        xi: (n, 6) the motion [m, -], or (n, 7) with the normal force [N] (``f_n``).
        cov: (n, D, D) its covariance; its diagonal becomes ``var_<column>``.
        extra: further (n, ...) column blocks, placed before the tool pose.

    Returns:
        The path's columns, xi, its variances, ``extra`` and the tool pose in the object frame
        ``tool_px..tool_qz`` (``H(eta) H(xi)``, paper V-D).
    """
    xi_columns = list(XI_COLUMNS) + [FORCE_COLUMNS[0]] * (xi.shape[1] - len(XI_COLUMNS))
    tool = poses_from_table(path, "eta") @ transform_from_xi(xi[:, : len(XI_COLUMNS)])
    parts = [
        path.drop(columns=[c for c in path.columns if c in xi_columns]).reset_index(drop=True),
        pd.DataFrame(xi, columns=xi_columns),
        pd.DataFrame(np.diagonal(cov, axis1=1, axis2=2), columns=[f"var_{c}" for c in xi_columns]),
        *extra,
        table_from_poses(tool, "tool"),
    ]
    return pd.concat(parts, axis=1)
