"""Archetypes from tables: frames as arrow triads, polylines split where a flag changes, points
spaced along a polyline."""

from __future__ import annotations

import numpy as np
import pandas as pd

from prosip.tables.poses import table_from_poses
from prosip.viz.archetypes import frame_arrows, positions, quaternions_xyzw, runs, spaced


def test_a_frame_s_arrows_are_the_columns_of_its_rotation() -> None:
    T = np.eye(4)
    T[:3, :3] = [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]  # 90 deg about z
    T[:3, 3] = [1.0, 2.0, 3.0]
    arrows = frame_arrows(table_from_poses(T[None], "eta"), "eta", 0.5)
    vectors = np.asarray(arrows.vectors.as_arrow_array().to_pylist())
    np.testing.assert_allclose(vectors, 0.5 * T[:3, :3].T, atol=1e-7)
    origins = np.asarray(arrows.origins.as_arrow_array().to_pylist())
    np.testing.assert_allclose(origins, np.tile([1.0, 2.0, 3.0], (3, 1)))


def test_poses_without_a_prefix_read_the_plain_columns_and_quaternions_go_x_y_z_w() -> None:
    table = pd.DataFrame({"px": [1.0], "py": [2.0], "pz": [3.0], "qw": [0.5], "qx": [0.1],
                          "qy": [0.2], "qz": [0.3]})  # fmt: skip
    np.testing.assert_array_equal(positions(table, ""), [[1.0, 2.0, 3.0]])
    np.testing.assert_array_equal(quaternions_xyzw(table, ""), [[0.1, 0.2, 0.3, 0.5]])


def test_runs_split_where_the_flag_changes_and_each_run_reaches_the_next() -> None:
    pieces = runs([False, False, True, True, True, False])
    assert [(p.start, p.stop) for p in pieces] == [(0, 3), (2, 6), (5, 6)]
    assert runs([]) == []


def test_spaced_points_are_about_the_spacing_apart_with_both_ends() -> None:
    points = np.c_[np.linspace(0.0, 0.1, 101), np.zeros(101), np.zeros(101)]  # 1 mm apart
    ids = spaced(points, 0.01)
    assert ids.tolist() == list(range(0, 101, 10))
    assert spaced(points[:1], 0.01).tolist() == [0]
