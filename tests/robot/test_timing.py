"""Time-optimal timing with TOPP-RA: optimality, every limit at and between samples, errors."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pinocchio as pin
import pytest
import toppra
from numpy.typing import NDArray

from prosip.errors import ConfigError, ProsipError
from prosip.robot.timing import (
    LIMIT_NAMES,
    TcpSpeedConstraint,
    TimingConfig,
    Trajectory,
    limit_report,
    path_parameter,
    time_optimal,
)

FloatArray = NDArray[np.float64]

TCP = "effector_body"
VELOCITY = np.full(6, 2.0)
ACCELERATION = np.full(6, 5.0)

# KUKA LBR iiwa 14 (ROBOT.md): joint origin xyz, rpy, link mass, COM, inertia diagonal.
IIWA = (
    ((0, 0, 0.1575), (0, 0, 0), 5.76, (0, -0.03, 0.12), (0.033, 0.0333, 0.0123)),
    ((0, 0, 0.2025), (np.pi / 2, 0, np.pi), 6.35, (0.0003, 0.059, 0.042), (0.0305, 0.0304, 0.011)),
    ((0, 0.2045, 0), (np.pi / 2, 0, np.pi), 3.5, (0, 0.03, 0.13), (0.025, 0.0238, 0.0076)),
    ((0, 0, 0.2155), (np.pi / 2, 0, 0), 3.5, (0, 0.067, 0.034), (0.017, 0.0164, 0.006)),
    ((0, 0.1845, 0), (-np.pi / 2, np.pi, 0), 3.5, (0.0001, 0.021, 0.076), (0.01, 0.0087, 0.0045)),
    ((0, 0, 0.2155), (np.pi / 2, 0, 0), 1.8, (0, 0.0006, 0.0004), (0.0049, 0.0047, 0.0036)),
    ((0, 0.081, 0), (-np.pi / 2, np.pi, 0), 1.2, (0, 0, 0.02), (0.001, 0.001, 0.001)),
)
PLATFORM_VELOCITY = np.array([0.5, 0.5, 1.4835, 1.4835, 1.7453, 1.3090, 2.2689, 2.3562, 2.3562])
PLATFORM_ACCELERATION = np.array([1.0, 1.0, 8.57, 8.57, 8.74, 11.36, 12.23, 15.72, 15.72])
PLATFORM_EFFORT = np.array([200.0, 200.0, 320.0, 320.0, 176.0, 176.0, 110.0, 40.0, 40.0])


def manipulator() -> pin.Model:
    """Pinocchio's 6-dof sample arm."""
    return pin.buildSampleModelManipulator()


def platform() -> pin.Model:
    """A 9-dof stand-in for the platform: x and y carriages (20 kg each) under an iiwa 14."""
    model = pin.Model()
    parent = 0
    for name, joint in (("x", pin.JointModelPX()), ("y", pin.JointModelPY())):
        parent = model.addJoint(parent, joint, pin.SE3.Identity(), f"gantry_{name}")
        model.appendBodyToJoint(
            parent, pin.Inertia.FromBox(20.0, 0.3, 0.3, 0.1), pin.SE3.Identity()
        )
    for k, (xyz, rpy, mass, com, inertia) in enumerate(IIWA):
        placement = pin.SE3(pin.rpy.rpyToMatrix(*rpy), np.array(xyz, dtype=float))
        parent = model.addJoint(parent, pin.JointModelRZ(), placement, f"iiwa_{k + 1}")
        body = pin.Inertia(mass, np.array(com, dtype=float), np.diag(inertia))
        model.appendBodyToJoint(parent, body, pin.SE3.Identity())
    flange_to_tcp = pin.SE3(np.eye(3), np.array([0.0, 0.0, 0.145]))
    model.addFrame(pin.Frame("tcp", parent, 0, flange_to_tcp, pin.FrameType.OP_FRAME))
    return model


def smooth_path(seed: int, n: int, q0: FloatArray, scale: float = 0.6) -> FloatArray:
    """(n, dof) waypoints of a smooth, non-self-retracing joint path around q0."""
    rng = np.random.default_rng(seed)
    u = np.linspace(0.0, 1.0, n)[:, None]
    a, b, c = rng.normal(0.0, scale, (3, len(q0)))
    return q0 + a * u + b * np.sin(np.pi * u) + 0.5 * c * np.sin(2.0 * np.pi * u)


def gravity_load(model: pin.Model, q: FloatArray) -> FloatArray:
    """(n, dof) torques that hold each waypoint at rest."""
    data = model.createData()
    zero = np.zeros(model.nv)
    return np.array([pin.rnea(model, data, q_, zero, zero) for q_ in q])


def tcp_speeds(model: pin.Model, frame: str, q: FloatArray, qd: FloatArray) -> FloatArray:
    """(m,) TCP speed from Pinocchio's frame velocity, independently of the module's Jacobian."""
    data = model.createData()
    frame_id = model.getFrameId(frame)
    speeds = []
    for q_, qd_ in zip(q, qd, strict=True):
        pin.forwardKinematics(model, data, q_, qd_)
        velocity = pin.getFrameVelocity(model, data, frame_id, pin.LOCAL_WORLD_ALIGNED)
        speeds.append(np.linalg.norm(velocity.linear))
    return np.array(speeds)


@pytest.fixture(scope="module")
def arm_path() -> FloatArray:
    return smooth_path(seed=7, n=150, q0=np.full(6, 0.3))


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
    with pytest.raises(ProsipError, match=r"gravity.*joint 1 \(shoulder2_joint\)"):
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


def test_the_path_parameter_adds_translation_and_weighted_rotation_in_quadrature() -> None:
    poses = np.repeat(np.eye(4)[None], 3, axis=0)
    poses[1, :3, 3] = [0.3, 0.0, 0.0]
    poses[2, :3, 3] = [0.3, 0.4, 0.0]
    angle = 0.5
    poses[2, :2, :2] = [[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]]
    s = path_parameter(poses, rotation_length=0.2)
    np.testing.assert_allclose(s, [0.0, 0.3, 0.3 + np.hypot(0.4, 0.2 * angle)], rtol=1e-12)


def test_the_margin_keeps_every_peak_below_one_minus_the_margin(
    arm_path: FloatArray, arm_effort: FloatArray
) -> None:
    config = TimingConfig(tcp_speed=1.5, margin=0.1)
    tr = time_optimal(manipulator(), TCP, arm_path, VELOCITY, ACCELERATION, arm_effort, config)
    report = limit_report(tr, manipulator(), TCP, VELOCITY, ACCELERATION, arm_effort, 1.5)
    assert 0.88 < max(report.values()) <= 0.9


def test_a_thousand_waypoint_path_of_the_nine_dof_platform_is_timed_within_its_limits() -> None:
    model = platform()
    q0 = np.array([0.0, 0.0, 0.0, 0.6, 0.0, -1.2, 0.0, 0.8, 0.0])
    q = smooth_path(seed=11, n=1000, q0=q0, scale=0.3)
    limits = (PLATFORM_VELOCITY, PLATFORM_ACCELERATION, PLATFORM_EFFORT)
    tr = time_optimal(model, "tcp", q, *limits, TimingConfig(tcp_speed=0.25))
    assert tr.q.shape == (len(tr.t), 9)
    report = limit_report(tr, model, "tcp", *limits, 0.25)
    assert 0.97 < max(report.values()) <= 1.0


def test_the_tcp_speed_constraint_bounds_sdot_squared_by_the_squared_limit_over_the_tcp_gain(
    arm_path: FloatArray,
) -> None:
    model = manipulator()
    s = np.linspace(0.0, 1.0, len(arm_path))
    path = toppra.SplineInterpolator(s, arm_path)
    gridpoints = np.linspace(0.0, 1.0, 9)
    constraint = TcpSpeedConstraint(model, model.getFrameId(TCP), 0.3)
    xbound = constraint.compute_constraint_params(path, gridpoints)[-1]
    h = 1e-6
    ahead = np.array([pose.translation for pose in _tcp_frames(model, path(gridpoints + h))])
    behind = np.array([pose.translation for pose in _tcp_frames(model, path(gridpoints - h))])
    gain = np.linalg.norm((ahead - behind) / (2.0 * h), axis=1)
    np.testing.assert_allclose(xbound[:, 0], 0.0)
    np.testing.assert_allclose(xbound[:, 1], 0.3**2 / gain**2, rtol=1e-6)


def _tcp_frames(model: pin.Model, q: FloatArray) -> list[pin.SE3]:
    data = model.createData()
    frames = []
    for q_ in q:
        pin.framesForwardKinematics(model, data, q_)
        frames.append(data.oMf[model.getFrameId(TCP)].copy())
    return frames


def test_limit_report_finds_velocity_and_acceleration_peaks_that_fall_between_samples() -> None:
    model = manipulator()
    omega, amplitude, step = 2.0 * np.pi, 0.4, 0.05
    t = np.linspace(0.0, 20 * step, 21)
    # Speed and acceleration both peak half a step after a sample.
    phase = np.tile(omega * (t - 5.5 * step), (6, 1)).T
    q = amplitude * np.sin(phase)
    qd = amplitude * omega * np.cos(phase)
    qdd = -amplitude * omega**2 * np.sin(phase)
    tr = Trajectory(t, t, q, qd, qdd, np.zeros_like(q), np.zeros((len(t), 4, 4)))
    limits = (np.ones(6), np.ones(6), np.full(6, 1e3), 100.0)
    at_samples = limit_report(tr, model, TCP, *limits, oversampling=1)
    between = limit_report(tr, model, TCP, *limits, oversampling=8)
    assert at_samples["velocity"] < 0.995 * amplitude * omega
    assert at_samples["acceleration"] < 0.999 * amplitude * omega**2
    assert between["velocity"] == pytest.approx(amplitude * omega, rel=1e-5)
    assert between["acceleration"] == pytest.approx(amplitude * omega**2, rel=1e-5)


def test_repeated_waypoints_are_an_error_naming_their_index(arm_path: FloatArray) -> None:
    q = np.insert(arm_path, 5, arm_path[5], axis=0)
    with pytest.raises(ProsipError, match="waypoints 5 and 6"):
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
