"""Face-to-surface distance, hysteresis and interaction phases."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from numpy.typing import NDArray

from prosip.dataset.contact import face_gaps, face_pattern
from prosip.dataset.segmentation import SegmentationConfig, hysteresis, label_phases, segment
from prosip.errors import InputFormatError
from prosip.geometry.mesh import Mesh
from tests.dataset.shapes import UP, face_pose, plane_grid, tool_table

FloatArray = NDArray[np.float64]
RATE = 200.0
CONFIG = SegmentationConfig()  # enter -0.1 mm, leave +0.1 mm, 0.2 s, 20 mm disc at 2 mm


@pytest.fixture(scope="module")
def plane() -> Mesh:
    return plane_grid(half_size=0.15, cells=30)


def over_plane(x: FloatArray, height: FloatArray, yaw: float = 0.0) -> FloatArray:
    """(n, 4, 4) a flat sponge at ``height`` [m] above z = 0 at (x, 0)."""
    points = np.column_stack([x, np.zeros_like(x), np.zeros_like(x)])
    return face_pose(points, UP, [1.0, 0.0, 0.0], -np.asarray(height), yaw)


def test_a_flat_sponge_is_at_its_height_above_a_plane(plane: Mesh) -> None:
    height = np.array([0.03, 0.01, 0.002, 0.0, -0.001, -0.004])
    poses = over_plane(np.linspace(-0.05, 0.05, 6), height, yaw=0.7)
    out = segment(tool_table(poses, RATE), plane, RATE, CONFIG)
    np.testing.assert_allclose(out["distance"], height, rtol=0, atol=1e-9)


def test_a_tilted_sponge_is_as_close_as_its_lowest_face_point(plane: Mesh) -> None:
    height, tilt = 0.01, np.deg2rad(6.0)
    normal = [np.sin(tilt), 0.0, np.cos(tilt)]  # the face leans down towards +x
    poses = face_pose([0.0, 0.0, height], normal, [1.0, 0.0, 0.0])
    pattern = face_pattern(CONFIG.radius, CONFIG.spacing)
    # A face point at x along the face sits at height - x sin(tilt) and its ray runs at tilt
    # from the vertical, so its gap is (height - x sin(tilt)) / cos(tilt).
    expected = (height - pattern.xy[:, 0].max() * np.sin(tilt)) / np.cos(tilt)
    gaps = face_gaps(plane, poses, pattern)
    assert gaps.distance[0] == pytest.approx(expected, abs=1e-9)
    assert gaps.distance[0] == pytest.approx(
        (height - CONFIG.radius * np.sin(tilt)) / np.cos(tilt), abs=CONFIG.spacing * np.sin(tilt)
    )
    np.testing.assert_allclose(gaps.points[0, :, 2], 0.0, atol=1e-12)


def test_a_sponge_off_the_object_sees_no_surface(plane: Mesh) -> None:
    out = segment(
        tool_table(over_plane(np.array([0.5, 0.5]), np.array([0.0, 0.01])), RATE),
        plane,
        RATE,
        CONFIG,
    )
    assert np.isinf(out["distance"]).all()
    assert not out["contact"].any()
    assert (out["phase"] == -1).all()


def test_hysteresis_enters_below_enter_and_leaves_above_leave() -> None:
    distance = np.array([5.0, 0.5, -0.5, -1.5, -0.5, 0.5, 0.9, 1.5, 0.5, -0.5, -2.0])
    contact = hysteresis(distance, enter=-1.0, leave=1.0)
    assert contact.tolist() == [False] * 3 + [True] * 4 + [False] * 3 + [True]


def test_hysteresis_does_not_flicker_for_noise_inside_the_band() -> None:
    gen = np.random.default_rng(2)
    noise = gen.uniform(-0.95, 0.95, size=200)  # always between the thresholds
    distance = np.concatenate([[3.0], noise, [-3.0], noise, [3.0], noise])
    contact = hysteresis(distance, enter=-1.0, leave=1.0)
    expected = np.concatenate([np.zeros(201, bool), np.ones(201, bool), np.zeros(201, bool)])
    np.testing.assert_array_equal(contact, expected)


def test_hysteresis_starts_out_of_contact_and_treats_infinity_as_far() -> None:
    contact = hysteresis(np.array([0.0, np.inf, -2.0, np.inf, 0.0]), enter=-1.0, leave=1.0)
    assert contact.tolist() == [False, False, True, False, False]


def test_hysteresis_needs_enter_below_leave() -> None:
    with pytest.raises(InputFormatError, match="enter < leave"):
        hysteresis(np.zeros(3), enter=0.001, leave=0.001)


def test_label_phases_numbers_long_phases_and_drops_brushes() -> None:
    runs = [(0, 5), (1, 10), (0, 3), (1, 3), (0, 4), (1, 12)]  # at 50 Hz: 0.2, 0.06, 0.24 s
    contact = np.concatenate([np.full(n, bool(c)) for c, n in runs])
    phase = label_phases(contact, rate_hz=50.0, min_phase_s=0.2)
    expected = np.concatenate(
        [np.full(n, p) for p, n in zip([-1, 0, -1, -1, -1, 1], [n for _, n in runs], strict=True)]
    )
    np.testing.assert_array_equal(phase, expected)


def press_heights(t: FloatArray, start: float) -> FloatArray:
    """Approach from 20 mm, press 2 mm in for 0.8 s, retreat; the descent starts at ``start``."""
    knots = start + np.array([0.0, 0.3, 1.1, 1.4])
    return np.interp(t, knots, [0.02, -0.002, -0.002, 0.02])


def test_segment_finds_the_one_press_of_an_approach_press_retreat(plane: Mesh) -> None:
    t = np.arange(500) / RATE
    height = press_heights(t, 0.5)
    out = segment(tool_table(over_plane(-0.05 + 0.04 * t, height), RATE), plane, RATE, CONFIG)
    first = np.flatnonzero(height < CONFIG.enter)[0]
    last = np.flatnonzero(height > CONFIG.leave)
    last = last[last > first][0] - 1
    rows = np.flatnonzero(out["phase"] == 0)
    assert set(out["phase"]) == {-1, 0}
    assert np.all(np.diff(rows) == 1)
    assert abs(rows[0] - first) <= 1 and abs(rows[-1] - last) <= 1
    np.testing.assert_array_equal(out["contact"], out["phase"] >= 0)


def test_segment_numbers_phases_across_parts(plane: Mesh) -> None:
    t = np.arange(500) / RATE
    poses = over_plane(-0.05 + 0.04 * t, press_heights(t, 0.5))
    table = pd.concat(
        [tool_table(poses, RATE, part=0), tool_table(poses, RATE, part=1)], ignore_index=True
    )
    out = segment(table, plane, RATE, CONFIG)
    assert out.groupby("part")["phase"].max().tolist() == [0, 1]
    assert (out.loc[out["part"] == 1, "phase"].isin([-1, 1])).all()
