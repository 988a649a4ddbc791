"""Poses as table columns: the seven columns of a pose, and back."""

from __future__ import annotations

import numpy as np

from prosip.tables.columns import pose_columns
from prosip.tables.poses import poses_from_table, table_from_poses
from tests.dataset.shapes import random_transforms


def test_pose_tables_round_trip_with_sign_continuous_quaternions() -> None:
    T = random_transforms(np.random.default_rng(4), 50)
    table = table_from_poses(T, "eta")
    assert list(table.columns) == pose_columns("eta")
    q = table[["eta_qw", "eta_qx", "eta_qy", "eta_qz"]].to_numpy()
    assert np.all(np.einsum("ij,ij->i", q[1:], q[:-1]) >= 0)
    np.testing.assert_allclose(poses_from_table(table, "eta"), T, rtol=0, atol=1e-12)
