"""The simulated markers of the demo world, as the Motive writer exports them."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from prosip.errors import ConfigError
from prosip.geometry.rotations import matrix_from_quat
from prosip.io.tracking import read_tracking
from prosip.io.tracking.motive import format_motive_csv
from prosip.synth.markers import MARKER_NOISE_M, motive_markers
from tests.io.tracking.takes import HEADER_LINES, make_poses, motive_rows, save


def test_writer_marker_columns_hold_the_expected_marker_positions(tmp_path: Path) -> None:
    poses = make_poses(4, seed=11)
    poses.loc[2, "valid"] = False
    offsets = np.array([[0.05, 0.0, 0.0], [0.0, 0.08, 0.0], [0.0, 0.0, 0.03]])
    text = format_motive_csv(
        poses, rigid_body="sponge", rate_hz=100.0, markers=motive_markers(poses, offsets)
    )
    rows = motive_rows(text)
    kinds = rows[2]
    assert kinds.count("Rigid Body Marker") == 12
    assert kinds.count("Marker") == 9
    assert rows[3][10] == "sponge:Marker1"
    frame = np.array(rows[HEADER_LINES + 1][2:], dtype=float)
    rotation = matrix_from_quat(poses.loc[1, ["qw", "qx", "qy", "qz"]].to_numpy(float))
    expected = poses.loc[1, ["px", "py", "pz"]].to_numpy(float) + offsets @ rotation.T
    solved = frame[8:20].reshape(3, 4)
    np.testing.assert_allclose(solved[:, :3], expected, atol=1e-6)
    np.testing.assert_allclose(solved[:, 3], 1.0)
    np.testing.assert_allclose(frame[20:].reshape(3, 3), expected, atol=1e-6)
    assert frame[7] == 0.0
    assert set(rows[HEADER_LINES + 2][2:]) == {""}
    df = read_tracking(save(tmp_path, text))
    assert np.flatnonzero(~df["valid"]).tolist() == [2]


def test_writer_marker_noise_is_seeded_and_sets_mean_marker_error() -> None:
    poses = make_poses(300, seed=12)
    offsets = np.array([[0.05, 0.0, 0.0], [0.0, 0.08, 0.0], [0.0, 0.0, 0.03]])

    def write(seed: int) -> str:
        return format_motive_csv(
            poses,
            rigid_body="sponge",
            rate_hz=100.0,
            markers=motive_markers(poses, offsets, np.random.default_rng(seed)),
        )

    assert write(0) == write(0)
    assert write(0) != write(1)
    frames = np.array(motive_rows(write(0))[HEADER_LINES:], dtype=float)
    solved = frames[:, 10:22].reshape(-1, 3, 4)[:, :, :3]
    measured = frames[:, 22:].reshape(-1, 3, 3)
    deviation = np.linalg.norm(measured - solved, axis=2)
    np.testing.assert_allclose(frames[:, 9], deviation.mean(axis=1), atol=2e-6)
    # The mean of a chi distribution with 3 degrees of freedom is 1.596 sigma.
    assert deviation.mean() == pytest.approx(1.596 * MARKER_NOISE_M, rel=0.05)
    assert np.all(frames[:, 10:22].reshape(-1, 3, 4)[:, :, 3] > 0.5)


def test_markers_refuse_offsets_not_of_shape_m_by_3() -> None:
    with pytest.raises(ConfigError, match=r"marker_offsets must have shape \(m, 3\), got \(3,\)"):
        motive_markers(make_poses(2, seed=15), [0.05, 0.0, 0.0])


def test_markers_of_an_occluded_frame_are_blank_and_noise_free_ones_have_quality_1() -> None:
    poses = make_poses(3, seed=16)
    poses.loc[1, "valid"] = False
    markers = motive_markers(poses, np.eye(3) * 0.05)
    assert np.isnan(markers.expected[1]).all() and np.isnan(markers.measured[1]).all()
    assert np.isnan(markers.quality[1]).all() and np.isnan(markers.mean_error[1])
    np.testing.assert_array_equal(markers.measured[[0, 2]], markers.expected[[0, 2]])
    np.testing.assert_array_equal(markers.quality[[0, 2]], 1.0)
    np.testing.assert_array_equal(markers.mean_error[[0, 2]], 0.0)
