"""Planning a surface motion: approach and retreat, IK along the poses, the timed plan."""

from __future__ import annotations

import numpy as np
import pytest

from prosip.errors import ConfigError, ReachError
from prosip.robot.kinematics import pinocchio_model, tcp_pose
from prosip.robot.limits import limit_report
from prosip.robot.planning import (
    PlanConfig,
    plan_limit_ratios,
    plan_motion,
    with_approach,
)
from prosip.robot.platform import TCP_FRAME, build_platform
from prosip.robot.trajectory import APPROACH, PATH, RETREAT
from tests.robot.robots import stroke

PLATFORM = build_platform()


def test_approach_comes_down_along_the_tool_axis_onto_the_first_pose() -> None:
    path = stroke(5)
    poses, segment = with_approach(path, clearance=0.02, spacing=0.005)
    assert list(segment) == [APPROACH] * 4 + [PATH] * 5 + [RETREAT] * 4
    # the tool z points down, so "back along z" is up
    np.testing.assert_allclose(poses[:4, 2, 3], 0.1 + np.array([0.02, 0.015, 0.01, 0.005]))
    np.testing.assert_allclose(poses[-4:, 2, 3], 0.1 + np.array([0.005, 0.01, 0.015, 0.02]))
    np.testing.assert_allclose(poses[:4, :2, 3], np.repeat(path[:1, :2, 3], 4, axis=0))
    np.testing.assert_array_equal(poses[4:9], path)


def test_plan_follows_the_path_within_every_limit() -> None:
    path = stroke()
    plan = plan_motion(PLATFORM, path, PlanConfig(tcp_speed=0.02))
    trajectory = plan.trajectory
    limits = PLATFORM.limits
    model = pinocchio_model(PLATFORM)
    ratios = limit_report(
        trajectory, model, TCP_FRAME, limits.velocity, limits.acceleration, limits.effort, 0.02
    )
    assert max(ratios.values()) <= 1.0 + 1e-9
    assert plan_limit_ratios(PLATFORM, trajectory, 0.02) == ratios
    assert ratios["tcp_speed"] > 0.95  # the process speed binds on a straight stroke
    on_path = plan.segment == PATH
    assert np.all(np.diff(plan.path_point) >= -1e-12)
    assert plan.path_point[on_path].min() < 0.5 and plan.path_point[on_path].max() > 58.5
    # every sample on the path is on the stroke (a straight line in y); the joint spline
    # rounds the corners from the approach and into the retreat by up to 0.1 mm
    data = model.createData()
    inner = on_path & (plan.path_point > 5.0) & (plan.path_point < 54.0)
    for q, tolerance in ((trajectory.q[inner], 1e-5), (trajectory.q[on_path], 1e-4)):
        T = np.array([tcp_pose(model, data, qi) for qi in q[::10]])
        np.testing.assert_allclose(
            T[:, [0, 2], 3], np.tile([0.55, 0.1], (len(T), 1)), atol=tolerance
        )
        np.testing.assert_allclose(T[:, :3, :3], np.repeat(path[:1, :3, :3], len(T), 0), atol=1e-3)
    # the 59 mm stroke at 20 mm/s takes about 3 s, the approach and retreat 2 x 1 s more
    assert 2.95 < float(np.ptp(trajectory.t[on_path])) < 3.6


def test_plan_names_the_index_of_a_pose_out_of_reach() -> None:
    path = stroke(10)
    path[7:, 0, 3] = 3.0  # three metres out: beyond the gantry and the arm
    with pytest.raises(ReachError, match="path index 27"):  # 20 approach poses come first
        plan_motion(PLATFORM, path, PlanConfig(tcp_speed=0.02))


def test_plan_needs_a_tcp_speed() -> None:
    with pytest.raises(ConfigError, match="tcp_speed"):
        plan_motion(PLATFORM, stroke(5), PlanConfig())


def test_an_empty_path_is_a_config_error_naming_its_shape() -> None:
    with pytest.raises(ConfigError, match=r"T_robot_tcp has shape \(0, 4, 4\)"):
        plan_motion(PLATFORM, np.zeros((0, 4, 4)), PlanConfig(tcp_speed=0.02))


def _wiggle(n: int = 150) -> np.ndarray:
    """A stroke along y with a lateral wiggle: 2 mm in x at a 20 mm wavelength."""
    T = stroke(n)
    T[:, 0, 3] += 0.002 * np.sin(2 * np.pi * T[:, 1, 3] / 0.02)
    return T


def test_the_axes_follow_the_smoothed_path_and_the_arm_takes_the_wiggle() -> None:
    followed = plan_motion(PLATFORM, _wiggle(), PlanConfig(tcp_speed=0.1))
    free = plan_motion(PLATFORM, _wiggle(), PlanConfig(tcp_speed=0.1, axes_smoothing=0.0))
    assert followed.axes_followed and followed.axes_note == ""
    assert not free.axes_followed and "axes_smoothing 0" in free.axes_note
    # the wiggle asks 2 m/s^2 sideways at 0.1 m/s: beyond the axes' 1 m/s^2, not the arm's.
    # Followed, axis x only drifts (measured 0.013 m/s^2 at most); free, it takes the wiggle
    # at its limit (0.95) and slows the stroke (measured 2.21 s against 2.52 s)
    sideways = [np.abs(p.trajectory.qdd[p.segment == PATH, 0]).max() for p in (followed, free)]
    assert sideways[0] < 0.05 and sideways[1] > 0.5
    assert followed.trajectory.duration < 0.95 * free.trajectory.duration
    ratios = plan_limit_ratios(PLATFORM, followed.trajectory, 0.1)
    assert max(ratios.values()) <= 1.0 + 1e-9


def test_where_the_arm_cannot_follow_the_held_axes_they_move_freely_and_the_plan_says_why(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    import prosip.robot.planning as planning

    def far_away(*args: object) -> np.ndarray:
        poses = args[2]
        assert isinstance(poses, np.ndarray)
        return np.tile([-0.9, 0.9], (len(poses), 1))

    monkeypatch.setattr(planning, "following_axes", far_away)
    plan = plan_motion(PLATFORM, stroke(20), PlanConfig(tcp_speed=0.02))
    assert not plan.axes_followed
    assert plan.axes_note.startswith("the axes move freely") and "not reached" in plan.axes_note
    assert np.abs(plan.waypoints[:, :2]).max() < 0.5


def test_the_plan_says_how_far_it_turned_the_tool_to_smooth_it() -> None:
    T = stroke(80)
    yaw = np.radians(1.0) * (np.arange(80) % 10 < 5)  # a 1 degree square wave of 10 mm
    c, s = np.cos(yaw), np.sin(yaw)
    Rz = np.zeros((80, 3, 3))
    Rz[:, 0, 0], Rz[:, 0, 1], Rz[:, 1, 0], Rz[:, 1, 1], Rz[:, 2, 2] = c, -s, s, c, 1.0
    T[:, :3, :3] = T[:, :3, :3] @ Rz
    smoothed = plan_motion(PLATFORM, T, PlanConfig(tcp_speed=0.05))
    kept = plan_motion(PLATFORM, T, PlanConfig(tcp_speed=0.05, rotation_smoothing=0.0))
    assert kept.rotation_change == 0.0
    # the square wave smoothed to its mean, half a degree off either level
    assert 0.4 < np.degrees(smoothed.rotation_change) < 0.6
    assert smoothed.trajectory.duration < kept.trajectory.duration
