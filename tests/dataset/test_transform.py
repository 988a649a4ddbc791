"""The TCP pose in the object frame from tracked rigid-body poses and the calibration."""

from __future__ import annotations

import numpy as np
import pandas as pd

from prosip.dataset.transform import tool_in_object
from prosip.tables.columns import pose_columns
from prosip.tables.poses import poses_from_table, table_from_poses
from tests.dataset.shapes import random_transforms


def test_tool_in_object_composes_calibration_tracking_and_tool_geometry() -> None:
    gen = np.random.default_rng(21)
    T_tracking_body = random_transforms(gen, 40, scale=1.5)
    T_object_tracking, T_body_tool = random_transforms(gen, 2, scale=0.5)
    filtered = table_from_poses(T_tracking_body)
    filtered.insert(0, "t", np.arange(40) / 200.0)
    filtered.insert(0, "part", np.repeat([0, 1], 20))
    out = tool_in_object(filtered, T_object_tracking, T_body_tool)
    expected = np.stack([T_object_tracking @ T @ T_body_tool for T in T_tracking_body])
    assert list(out.columns) == ["part", "t", *pose_columns("tool")]
    np.testing.assert_allclose(poses_from_table(out, "tool"), expected, rtol=0, atol=1e-12)
    pd.testing.assert_series_equal(out["t"], filtered["t"])
    pd.testing.assert_series_equal(out["part"], filtered["part"])
