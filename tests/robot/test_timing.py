"""Time-optimal timing with TOPP-RA: optimality, every limit at and between samples, errors."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pinocchio as pin
import pytest
from numpy.typing import NDArray

from prosip.errors import ConfigError, TimingError
from prosip.robot.limits import LIMIT_NAMES, limit_report
from prosip.robot.timing import TimingConfig, Trajectory, time_optimal
from tests.robot.robots import (
    ACCELERATION,
    PLATFORM_ACCELERATION,
    PLATFORM_EFFORT,
    PLATFORM_VELOCITY,
    TCP,
    VELOCITY,
    arm_path,
    gravity_load,
    manipulator,
    platform_standin,
    smooth_path,
    tcp_speeds,
)

FloatArray = NDArray[np.float64]


@pytest.fixture(scope="module", name="arm_path")
def arm_path_fixture() -> FloatArray:
    return arm_path()


@pytest.fixture(scope="module")
def arm_effort(arm_path: FloatArray) -> FloatArray:
    """Effort limits 25 % above the path's gravity load, so that torque is a binding limit."""
    return 1.25 * np.abs(gravity_load(manipulator(), arm_path)).max(axis=0) + 1.0


@pytest.fixture(scope="module")
def arm_trajectory(arm_path: FloatArray, arm_effort: FloatArray) -> Trajectory:
    config = TimingConfig(tcp_speed=1.5)
    return time_optimal(manipulator(), TCP, arm_path, VELOCITY, ACCELERATION, arm_effort, config)


def test_the_duration_is_within_5_percent_of_the_one_on_a_grid_twice_as_fine(
    arm_path: FloatArray, arm_effort: FloatArray, arm_trajectory: Trajectory
) -> None:
    fine = time_optimal(
        manipulator(),
        TCP,
        arm_path,
        VELOCITY,
        ACCELERATION,
        arm_effort,
        TimingConfig(tcp_speed=1.5, grid_subdivisions=4),
    )
    assert abs(arm_trajectory.duration / fine.duration - 1.0) < 0.05


def test_every_sample_is_within_the_velocity_acceleration_torque_and_tcp_speed_limits(
    arm_trajectory: Trajectory, arm_effort: FloatArray
) -> None:
    tr = arm_trajectory
    assert (np.abs(tr.qd) <= VELOCITY).all()
    assert (np.abs(tr.qdd) <= ACCELERATION).all()
    assert (np.abs(tr.tau) <= arm_effort).all()
    assert tcp_speeds(manipulator(), TCP, tr.q, tr.qd).max() <= 1.5
    # The limits are what makes it fast: at least one is reached to within 2 %.
    report = limit_report(tr, manipulator(), TCP, VELOCITY, ACCELERATION, arm_effort, 1.5)
    assert max(report.values()) > 0.98


def test_the_trajectory_stays_within_every_limit_between_samples_at_four_times_the_rate(
    arm_trajectory: Trajectory, arm_effort: FloatArray
) -> None:
    report = limit_report(
        arm_trajectory, manipulator(), TCP, VELOCITY, ACCELERATION, arm_effort, 1.5, oversampling=4
    )
    assert set(report) == set(LIMIT_NAMES)
    assert max(report.values()) <= 1.0
    assert report["torque"] > 0.9, "the torque limit was meant to bind on this path"


def test_a_single_solve_is_brought_within_the_limits_by_the_uniform_slow_down(
    arm_path: FloatArray, arm_effort: FloatArray, arm_trajectory: Trajectory
) -> None:
    config = TimingConfig(tcp_speed=1.5, max_rounds=1)
    once = time_optimal(manipulator(), TCP, arm_path, VELOCITY, ACCELERATION, arm_effort, config)
    report = limit_report(once, manipulator(), TCP, VELOCITY, ACCELERATION, arm_effort, 1.5)
    assert max(report.values()) <= 1.0
    assert once.duration > 0.9 * arm_trajectory.duration


def test_the_tcp_speed_limit_binds_where_it_is_the_tightest_and_a_higher_one_is_faster() -> None:
    q = smooth_path(seed=3, n=120, q0=np.full(6, 0.3), scale=0.2)
    effort = np.full(6, 200.0)
    slow, fast = (
        time_optimal(manipulator(), TCP, q, VELOCITY, ACCELERATION, effort, TimingConfig(v))
        for v in (0.2, 0.4)
    )
    peak = tcp_speeds(manipulator(), TCP, slow.q, slow.qd).max()
    assert 0.99 * 0.2 <= peak <= 0.2
    assert fast.duration < 0.55 * slow.duration


def test_an_effort_limit_below_the_gravity_load_is_an_error_naming_gravity_and_the_joint(
    arm_path: FloatArray,
) -> None:
    load = np.abs(gravity_load(manipulator(), arm_path)).max(axis=0)
    effort = np.full(6, 200.0)
    effort[1] = 0.5 * load[1]
    with pytest.raises(TimingError, match=r"gravity.*joint 1 \(shoulder2_joint\)"):
        time_optimal(
            manipulator(), TCP, arm_path, VELOCITY, ACCELERATION, effort, TimingConfig(1.0)
        )


def test_tau_is_the_inverse_dynamics_and_the_pose_the_forward_kinematics_of_each_sample(
    arm_trajectory: Trajectory,
) -> None:
    model = manipulator()
    data = model.createData()
    tr = arm_trajectory
    for k in range(0, len(tr.t), 97):
        np.testing.assert_allclose(
            tr.tau[k], pin.rnea(model, data, tr.q[k], tr.qd[k], tr.qdd[k]), rtol=1e-12, atol=1e-12
        )
        pin.framesForwardKinematics(model, data, tr.q[k])
        np.testing.assert_allclose(
            tr.T_robot_tcp[k], data.oMf[model.getFrameId(TCP)].homogeneous, atol=1e-12
        )


def test_time_starts_at_zero_and_steps_uniformly_by_the_control_period(
    arm_trajectory: Trajectory,
) -> None:
    t = arm_trajectory.t
    assert t[0] == 0.0
    np.testing.assert_allclose(np.diff(t), 1.0 / 500.0, rtol=1e-9)
    assert len(t) == len(arm_trajectory.q) == len(arm_trajectory.s) == len(arm_trajectory.tau)


def test_the_motion_starts_and_ends_at_rest_at_the_first_and_last_waypoint(
    arm_path: FloatArray, arm_trajectory: Trajectory
) -> None:
    tr = arm_trajectory
    assert np.abs(tr.qd[[0, -1]]).max() < 1e-6
    np.testing.assert_allclose(tr.q[[0, -1]], arm_path[[0, -1]], atol=1e-9)


def test_s_rises_from_zero_to_the_tcp_arc_length_of_the_waypoints(arm_path: FloatArray) -> None:
    model = manipulator()
    config = TimingConfig(tcp_speed=1.0, rotation_length=0.0)
    tr = time_optimal(model, TCP, arm_path, VELOCITY, ACCELERATION, np.full(6, 200.0), config)
    data = model.createData()
    positions = []
    for q_ in arm_path:
        pin.framesForwardKinematics(model, data, q_)
        positions.append(data.oMf[model.getFrameId(TCP)].translation.copy())
    arc_length = np.linalg.norm(np.diff(positions, axis=0), axis=1).sum()
    assert tr.s[0] == pytest.approx(0.0, abs=1e-12)
    assert tr.s[-1] == pytest.approx(arc_length, rel=1e-9)
    assert (np.diff(tr.s) >= 0.0).all()


def test_the_margin_keeps_every_peak_below_one_minus_the_margin(
    arm_path: FloatArray, arm_effort: FloatArray
) -> None:
    config = TimingConfig(tcp_speed=1.5, margin=0.1)
    tr = time_optimal(manipulator(), TCP, arm_path, VELOCITY, ACCELERATION, arm_effort, config)
    report = limit_report(tr, manipulator(), TCP, VELOCITY, ACCELERATION, arm_effort, 1.5)
    assert 0.88 < max(report.values()) <= 0.9


def test_a_thousand_waypoint_path_of_the_nine_dof_platform_is_timed_within_its_limits() -> None:
    model = platform_standin()
    q0 = np.array([0.0, 0.0, 0.0, 0.6, 0.0, -1.2, 0.0, 0.8, 0.0])
    q = smooth_path(seed=11, n=1000, q0=q0, scale=0.3)
    limits = (PLATFORM_VELOCITY, PLATFORM_ACCELERATION, PLATFORM_EFFORT)
    tr = time_optimal(model, "tcp", q, *limits, TimingConfig(tcp_speed=0.25))
    assert tr.q.shape == (len(tr.t), 9)
    report = limit_report(tr, model, "tcp", *limits, 0.25)
    assert 0.97 < max(report.values()) <= 1.0


def test_repeated_waypoints_are_an_error_naming_their_index(arm_path: FloatArray) -> None:
    q = np.insert(arm_path, 5, arm_path[5], axis=0)
    with pytest.raises(TimingError, match="waypoints 5 and 6"):
        time_optimal(
            manipulator(), TCP, q, VELOCITY, ACCELERATION, np.full(6, 200.0), TimingConfig(1.0)
        )


@pytest.mark.parametrize(
    ("frame", "velocity", "match"),
    [
        ("no_such_frame", VELOCITY, "no frame 'no_such_frame'"),
        (TCP, np.full(5, 2.0), "velocity limits .* expected 6 finite values > 0"),
        (TCP, np.array([2.0, 2.0, 0.0, 2.0, 2.0, 2.0]), "velocity limits"),
    ],
)
def test_an_unknown_frame_or_a_malformed_limit_is_a_config_error(
    arm_path: FloatArray, frame: str, velocity: FloatArray, match: str
) -> None:
    with pytest.raises(ConfigError, match=match):
        time_optimal(
            manipulator(),
            frame,
            arm_path,
            velocity,
            ACCELERATION,
            np.full(6, 200.0),
            TimingConfig(1.0),
        )


def test_an_impossible_config_is_a_config_error() -> None:
    with pytest.raises(ConfigError, match="margin"):
        TimingConfig(tcp_speed=1.0, margin=1.0)
    with pytest.raises(ConfigError, match="tcp_speed"):
        replace(TimingConfig(tcp_speed=1.0), tcp_speed=0.0)
