"""Poses as table columns: (n, 4, 4) transforms <-> the seven columns ``<prefix>_px .. _qz``."""

from __future__ import annotations

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.geometry.rotations import continuous_quats, pq_from_transform, transform_from_pq
from prosip.tables.columns import pose_columns

__all__ = ["poses_from_table", "table_from_poses"]


def poses_from_table(table: pd.DataFrame, prefix: str = "") -> NDArray[np.float64]:
    """(n, 4, 4) transforms from the seven pose columns ``<prefix>_px .. <prefix>_qz``."""
    x = table[pose_columns(prefix)].to_numpy(dtype=float)
    return transform_from_pq(x[:, :3], x[:, 3:])


def table_from_poses(T: NDArray[np.float64], prefix: str = "") -> pd.DataFrame:
    """The seven pose columns of transforms (n, 4, 4), quaternions sign-continuous."""
    p, q = pq_from_transform(T)
    return pd.DataFrame(np.hstack([p, continuous_quats(q)]), columns=pose_columns(prefix))
