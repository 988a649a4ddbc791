"""Transformation of the tracked rigid body into the object frame and onto the TCP (paper IV-A.2).

``T_object_tool = T_object_tracking @ T_tracking_body @ T_body_tool``: the calibration places
the tracking frame in the object frame, the tool geometry places the TCP (centre of the
sponge's cleaning face, z out of the face) on the tracked rigid body.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.tables.poses import poses_from_table, table_from_poses

__all__ = ["tool_in_object"]


def tool_in_object(
    filtered: pd.DataFrame,
    T_object_tracking: NDArray[np.float64],
    T_body_tool: NDArray[np.float64],
) -> pd.DataFrame:
    """Poses of the TCP in the object frame.

    Args:
        filtered: table with ``part, t`` and the rigid-body pose ``px..qz`` in the tracking
            frame.
        T_object_tracking: (4, 4) pose of the tracking frame in the object frame.
        T_body_tool: (4, 4) pose of the TCP in the rigid-body frame.

    Returns:
        Table with ``part, t`` and ``tool_px..tool_qz`` (T_object_tool).
    """
    T = T_object_tracking @ poses_from_table(filtered) @ T_body_tool
    out = table_from_poses(T, "tool")
    out.insert(0, "t", filtered["t"].to_numpy())
    out.insert(0, "part", filtered["part"].to_numpy())
    return out
