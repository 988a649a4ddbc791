"""The plan's smoothing: the local-linear smoother, the tool's rotation, the axes' reference."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from prosip.robot.ik import IKConfig, IKProblem, solve_path
from prosip.robot.kinematics import pinocchio_model
from prosip.robot.platform import TCP_FRAME, build_platform
from prosip.robot.smoothing import following_axes, smoothed_rotations, smoothing_weights
from tests.robot.robots import stroke

PLATFORM = build_platform()


def test_the_smoother_keeps_a_linear_trend_up_to_the_ends() -> None:
    rng = np.random.default_rng(3)
    s = np.sort(rng.uniform(0.0, 0.3, 200))
    W = smoothing_weights(s, 0.1)
    np.testing.assert_allclose(W.sum(axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(W @ (2.0 + 3.0 * s), 2.0 + 3.0 * s, atol=1e-12)


def test_the_smoother_takes_out_a_ripple_shorter_than_sigma_and_keeps_a_long_wave() -> None:
    s = np.arange(0.0, 0.4, 0.001)
    W = smoothing_weights(s, 0.005)
    inner = (s > 0.05) & (s < 0.35)
    ripple = np.sin(2 * np.pi * s / 0.005)
    wave = np.sin(2 * np.pi * s / 0.4)
    # a Gaussian of sigma passes exp(-2 pi^2 sigma^2 / wavelength^2) of a wave: nothing of a
    # 5 mm one, 99.7 % of a 0.4 m one
    assert np.abs(W @ ripple)[inner].max() < 1e-6
    np.testing.assert_allclose(
        (W @ wave)[inner], wave[inner] * np.exp(-2 * np.pi**2 / 80**2), atol=1e-5
    )


def _yaw_kinked(n: int = 101, step_deg: float = 1.0) -> np.ndarray:
    """A stroke whose tool turns about its z by ``step_deg`` between two neighbouring poses."""
    T = stroke(n)
    yaw = Rotation.from_euler(
        "z", np.where(np.arange(n) > n // 2, step_deg, 0.0)[:, None], degrees=True
    )
    T[:, :3, :3] = T[:, :3, :3] @ yaw.as_matrix()
    return T


def test_smoothed_rotations_spread_a_kink_and_keep_the_positions() -> None:
    T = _yaw_kinked()
    smooth = smoothed_rotations(T, 0.005)
    np.testing.assert_array_equal(smooth[:, :3, 3], T[:, :3, 3])
    R = smooth[:, :3, :3]
    np.testing.assert_allclose(
        np.einsum("nji,njk->nik", R, R), np.tile(np.eye(3), (101, 1, 1)), atol=1e-12
    )
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-12)
    steps = Rotation.from_matrix(R[:-1]).inv() * Rotation.from_matrix(R[1:])
    # a 1 mm step of 1 degree spread over a Gaussian of 5 mm: at most 1 / (sqrt(2 pi) 5)
    assert np.degrees(steps.magnitude()).max() < 0.09
    ends = Rotation.from_matrix(R[[0, -1]]).inv() * Rotation.from_matrix(T[[0, -1], :3, :3])
    assert np.degrees(ends.magnitude()).max() < 1e-6


def test_a_constant_rotation_or_no_smoothing_keeps_the_poses() -> None:
    T = stroke(40)
    np.testing.assert_allclose(smoothed_rotations(T, 0.005), T, atol=1e-12)
    kinked = _yaw_kinked()
    np.testing.assert_array_equal(smoothed_rotations(kinked, 0.0), kinked)


def test_the_axes_follow_a_straight_stroke_at_the_joint_paths_mean_offset() -> None:
    model = pinocchio_model(PLATFORM)
    limits = PLATFORM.limits
    problem = IKProblem(model, TCP_FRAME, limits.lower, limits.upper, PLATFORM.neutral, IKConfig())
    poses = stroke(120)
    q = solve_path(problem, poses, PLATFORM.neutral)
    axes = np.array([0, 1])
    target = following_axes(model, problem.frame_id, poses, q, axes, 0.1)
    # the stroke runs along y at x = 0.55: axis y follows it (linear, so exactly), x stands
    offset = (poses[:, :2, 3] - q[:, :2]).mean(axis=0)
    np.testing.assert_allclose(target, poses[:, :2, 3] - offset, atol=1e-9)
