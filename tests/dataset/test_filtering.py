"""Gap filling, zero-phase low-pass filtering and downsampling of tracked poses."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from numpy.typing import NDArray

from prosip.dataset.filtering import FilterConfig, filter_trajectory, split_at_gaps
from prosip.errors import InputFormatError, SettingError
from prosip.geometry.rotations import angle_between_quats, quat_multiply
from tests.dataset.shapes import random_quats, raw_table

FloatArray = NDArray[np.float64]
RATE = 240.0
CONFIG = FilterConfig()  # 0.1 s gaps, 12 Hz, order 3, 200 Hz, parts >= 0.5 s


def times(duration: float, rate: float = RATE, start: float = 0.0) -> FloatArray:
    return start + np.arange(round(duration * rate)) / rate


def uniform_motion(t: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Positions moving at constant velocity and a rotation at constant rate about one axis."""
    p = np.array([0.1, -0.2, 0.3]) + np.outer(t, [0.1, 0.05, -0.02])
    axis = np.array([2.0, -1.0, 2.0]) / 3.0
    half = 0.5 * 0.8 * t
    spin = np.column_stack([np.cos(half), np.sin(half)[:, None] * axis])
    return p, quat_multiply([0.5, 0.5, -0.5, 0.5], spin)


def with_gap(t: FloatArray, start: float, stop: float) -> NDArray[np.bool_]:
    """Valid everywhere but in [start, stop)."""
    return ~((t >= start - 1e-9) & (t < stop - 1e-9))


def quats(table: pd.DataFrame) -> FloatArray:
    return table[["qw", "qx", "qy", "qz"]].to_numpy()


def test_a_short_gap_in_uniform_motion_is_filled_exactly() -> None:
    t = times(2.0)
    p, q = uniform_motion(t)
    full = filter_trajectory(raw_table(t, p, q), RATE, CONFIG)
    gappy = filter_trajectory(raw_table(t, p, q, with_gap(t, 0.9, 0.95)), RATE, CONFIG)
    assert (gappy["part"] == 0).all()
    pd.testing.assert_frame_equal(gappy, full, check_exact=False, rtol=0, atol=1e-12)


def test_a_gap_spanning_max_gap_s_between_valid_frames_is_filled_and_one_more_frame_splits() -> (
    None
):
    t = times(3.0)
    p, q = uniform_motion(t)
    missing = round(CONFIG.max_gap_s * RATE) - 1  # the valid neighbours are max_gap_s apart
    for extra, parts in ((0, 1), (1, 2)):
        valid = np.ones(len(t), dtype=bool)
        valid[300 : 300 + missing + extra] = False
        out = filter_trajectory(raw_table(t, p, q, valid), RATE, CONFIG)
        assert out["part"].nunique() == parts


def test_a_long_gap_splits_the_recording_into_numbered_parts() -> None:
    t = times(3.0)
    p, q = uniform_motion(t)
    out = filter_trajectory(raw_table(t, p, q, with_gap(t, 1.0, 1.5)), RATE, CONFIG)
    first, second = out[out["part"] == 0], out[out["part"] == 1]
    assert set(out["part"]) == {0, 1}
    assert first["t"].max() < 1.0 and second["t"].min() >= 1.5
    assert len(first) + len(second) == len(out)


def test_parts_too_short_are_dropped_and_the_rest_numbered_densely() -> None:
    t = times(3.0)
    p, q = uniform_motion(t)
    valid = with_gap(t, 1.0, 1.3) & with_gap(t, 1.5, 1.8)  # leaves a 0.2 s part between
    out = filter_trajectory(raw_table(t, p, q, valid), RATE, CONFIG)
    assert sorted(set(out["part"])) == [0, 1]
    assert out.loc[out["part"] == 1, "t"].min() >= 1.8


def test_split_at_gaps_returns_slices_from_valid_frame_to_valid_frame() -> None:
    valid = np.array([0, 1, 1, 0, 1, 1, 0, 0, 0, 1, 0], dtype=bool)
    t = np.arange(len(valid)) / 10.0
    assert split_at_gaps(t, valid, rate_hz=10.0, max_gap_s=0.2) == [slice(1, 6), slice(9, 10)]
    assert split_at_gaps(t[:5], np.zeros(5, dtype=bool), 10.0, 0.2) == []


def test_a_jump_in_time_splits_the_recording_like_a_long_gap() -> None:
    t = np.arange(20) / 10.0
    t[10:] += 1000.0  # the recording paused for 1000 s between frames 9 and 10
    assert split_at_gaps(t, np.ones(20, dtype=bool), 10.0, 0.2) == [slice(0, 10), slice(10, 20)]


def fit_amplitude(t: FloatArray, x: FloatArray, hz: float) -> tuple[float, float]:
    """Amplitude and phase [rad] of the ``hz`` sine in x (least squares with an offset)."""
    w = 2 * np.pi * hz * t
    (s, c, _), *_ = np.linalg.lstsq(np.column_stack([np.sin(w), np.cos(w), np.ones_like(t)]), x)
    return float(np.hypot(s, c)), float(np.arctan2(c, s))


def test_the_butterworth_keeps_a_1_hz_motion_and_removes_50_hz_noise() -> None:
    t = times(6.0, rate=1000.0)
    p = np.zeros((len(t), 3))
    p[:, 0] = 0.01 * np.sin(2 * np.pi * t) + 0.001 * np.sin(2 * np.pi * 50 * t)
    out = filter_trajectory(raw_table(t, p, [1.0, 0.0, 0.0, 0.0]), 1000.0, CONFIG)
    t_out, x = out["t"].to_numpy(), out["px"].to_numpy()
    amplitude, phase = fit_amplitude(t_out, x, 1.0)
    noise, _ = fit_amplitude(t_out, x, 50.0)
    assert amplitude == pytest.approx(0.01, rel=0.01)
    assert abs(phase) < 1e-3  # zero phase: no lag
    assert noise < 0.001 / 500
    # Away from the ends the residual is the filter's |H(50 Hz)|^2 = 1.8e-4 of the noise.
    inner = (t_out > 0.5) & (t_out < 5.5)
    residual = x[inner] - 0.01 * np.sin(2 * np.pi * t_out[inner])
    assert np.abs(residual).max() < 0.001 * 2.5e-4


def test_the_output_lies_on_multiples_of_the_target_period() -> None:
    t = times(2.0, start=0.321_77)
    p, q = uniform_motion(t)
    out = filter_trajectory(raw_table(t, p, q), RATE, CONFIG)
    k = out["t"].to_numpy() * CONFIG.target_rate_hz
    np.testing.assert_allclose(k, np.round(k), rtol=0, atol=1e-9)
    np.testing.assert_allclose(np.diff(np.round(k)), 1.0, rtol=0, atol=0)
    assert t[0] <= out["t"].iloc[0] < t[0] + 1 / CONFIG.target_rate_hz
    assert t[-1] - 1 / CONFIG.target_rate_hz < out["t"].iloc[-1] <= t[-1]


def test_recordings_offset_by_a_fraction_of_a_frame_land_on_the_same_timestamps() -> None:
    def slow(t: FloatArray) -> FloatArray:
        return 0.05 * np.column_stack([np.sin(np.pi * t), np.cos(np.pi * t), t])

    quat = [1.0, 0.0, 0.0, 0.0]
    t_a, t_b = times(3.0), times(3.0, start=0.4 / RATE)
    a = filter_trajectory(raw_table(t_a, slow(t_a), quat), RATE, CONFIG)
    b = filter_trajectory(raw_table(t_b, slow(t_b), quat), RATE, CONFIG)
    common, in_a, in_b = np.intersect1d(a["t"], b["t"], return_indices=True)
    assert len(common) >= min(len(a), len(b)) - 1
    inner = (common > 0.5) & (common < 2.5)
    pa, pb = (x[["px", "py", "pz"]].to_numpy()[i][inner] for x, i in ((a, in_a), (b, in_b)))
    np.testing.assert_allclose(pa, pb, rtol=0, atol=1e-6)
    np.testing.assert_allclose(pa, slow(common[inner]), rtol=0, atol=1e-6)


def test_quaternions_come_out_unit_and_sign_continuous() -> None:
    gen = np.random.default_rng(8)
    t = times(3.0)
    p, q = uniform_motion(t)
    noisy = q + 0.002 * gen.normal(size=q.shape)
    noisy *= np.where(gen.random(len(t)) < 0.3, -1.0, 1.0)[:, None]  # tracker sign flips
    out = filter_trajectory(raw_table(t, p, noisy), RATE, CONFIG)
    q_out = quats(out)
    np.testing.assert_allclose(np.linalg.norm(q_out, axis=1), 1.0, rtol=0, atol=1e-12)
    assert np.all(np.einsum("ij,ij->i", q_out[1:], q_out[:-1]) > 0)
    inner = (out["t"] > 0.2) & (out["t"] < 2.8)
    _, truth = uniform_motion(out["t"].to_numpy())
    assert np.rad2deg(angle_between_quats(q_out[inner], truth[inner])).max() < 0.5


def test_uniform_motion_passes_the_filter_unchanged_up_to_the_part_ends() -> None:
    t = times(2.0)
    p, q = uniform_motion(t)
    out = filter_trajectory(raw_table(t, p, q), RATE, CONFIG)
    expected, _ = uniform_motion(out["t"].to_numpy())
    np.testing.assert_allclose(out[["px", "py", "pz"]], expected, rtol=0, atol=1e-6)


def test_a_cutoff_at_half_the_target_rate_is_refused_naming_the_setting() -> None:
    with pytest.raises(SettingError, match=r"FilterConfig.cutoff_hz .* below half the target"):
        FilterConfig(cutoff_hz=100.0)


def test_a_target_rate_above_the_recording_rate_is_refused() -> None:
    t = times(1.0)
    p, q = uniform_motion(t)
    config = FilterConfig(target_rate_hz=300.0, cutoff_hz=12.0)
    with pytest.raises(InputFormatError, match="exceeds the recording"):
        filter_trajectory(raw_table(t, p, q), RATE, config)


@pytest.mark.parametrize("valid_until", [0.0, 0.3])
def test_a_recording_without_a_long_enough_valid_stretch_is_rejected(valid_until: float) -> None:
    t = times(2.0)
    p, q = uniform_motion(t)
    with pytest.raises(InputFormatError, match="no stretch of valid frames"):
        filter_trajectory(raw_table(t, p, q, t < valid_until), RATE, CONFIG)


def test_random_orientations_survive_filtering_of_a_still_pose() -> None:
    for q in random_quats(np.random.default_rng(3), 5):
        t = times(1.0)
        out = filter_trajectory(raw_table(t, [0.1, 0.2, 0.3], q), RATE, CONFIG)
        np.testing.assert_allclose(angle_between_quats(quats(out), q), 0.0, atol=1e-7)
        np.testing.assert_allclose(out[["px", "py", "pz"]] - [0.1, 0.2, 0.3], 0.0, atol=1e-12)
