"""The platform description: ROBOT.md's limits, the holder, the neutral posture, bad settings."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from prosip.errors import ConfigError
from prosip.robot.kinematics import frame_pose, pinocchio_model, tcp_pose
from prosip.robot.platform import FLANGE_FRAME, PlatformConfig, build_platform


def test_q_is_the_two_axes_then_the_seven_iiwa_joints() -> None:
    names = [joint.name for joint in build_platform().moving]
    assert names == ["axis_x", "axis_y"] + [f"iiwa_joint_{k}" for k in range(1, 8)]
    assert [joint.kind for joint in build_platform().moving] == ["prismatic"] * 2 + ["revolute"] * 7


@pytest.mark.parametrize(
    ("joint", "range_deg", "velocity", "effort", "acceleration"),
    [(1, 170, 1.4835, 320, 8.57), (4, 120, 1.3090, 176, 11.36), (7, 175, 2.3562, 40, 15.72)],
)
def test_the_iiwa_limits_are_those_of_the_joint_table(
    joint: int, range_deg: float, velocity: float, effort: float, acceleration: float
) -> None:
    limits, i = build_platform().limits, joint + 1
    assert limits.lower[i] == pytest.approx(-math.radians(range_deg), abs=1e-15)
    assert limits.upper[i] == pytest.approx(math.radians(range_deg), abs=1e-15)
    assert (limits.velocity[i], limits.effort[i], limits.acceleration[i]) == (
        velocity,
        effort,
        acceleration,
    )


def test_the_gantry_limits_follow_the_config_and_default_to_robot_md() -> None:
    default = build_platform().limits
    np.testing.assert_array_equal(default.lower[:2], [-1.0, -1.0])
    np.testing.assert_array_equal(default.upper[:2], [1.0, 1.0])
    assert (default.velocity[0], default.acceleration[0], default.effort[0]) == (0.5, 1.0, 400.0)
    config = PlatformConfig(
        gantry_travel=0.8, gantry_velocity=0.3, gantry_acceleration=2.0, gantry_force=250.0
    )
    limits = build_platform(config).limits
    np.testing.assert_array_equal(limits.upper[:2], [0.8, 0.8])
    np.testing.assert_array_equal(limits.velocity[:2], [0.3, 0.3])
    np.testing.assert_array_equal(limits.acceleration[:2], [2.0, 2.0])
    np.testing.assert_array_equal(limits.effort[:2], [250.0, 250.0])


@pytest.mark.parametrize(
    ("config", "offset"),
    [
        (PlatformConfig(), 0.012 + 0.03),
        (PlatformConfig(plate_thickness=0.02, sponge_size=(0.1, 0.07, 0.045)), 0.065),
    ],
)
def test_the_holder_dimensions_set_T_flange_tcp(config: PlatformConfig, offset: float) -> None:
    platform = build_platform(config)
    model = pinocchio_model(platform)
    data = model.createData()
    limits = platform.limits
    expected = np.eye(4)
    expected[2, 3] = offset
    for q in np.random.default_rng(21).uniform(limits.lower, limits.upper, (20, 9)):
        T_robot_flange = frame_pose(model, data, q, FLANGE_FRAME)
        T_flange_tcp = np.linalg.solve(T_robot_flange, tcp_pose(model, data, q))
        np.testing.assert_allclose(T_flange_tcp, expected, atol=1e-12)


def test_the_holder_masses_and_sizes_come_from_the_config() -> None:
    config = PlatformConfig(plate_radius=0.06, plate_mass=0.5, sponge_mass=0.04)
    platform = build_platform(config)
    plate, sponge = platform.link("mount_plate"), platform.link("sponge")
    assert (plate.inertial.mass, sponge.inertial.mass) == (0.5, 0.04)
    assert plate.collision.size == (0.06, 0.012)
    assert sponge.collision.size == (0.09, 0.06, 0.03)
    # solid cylinder: Izz = m r^2 / 2
    assert plate.inertial.diagonal[2] == pytest.approx(0.5 * 0.06**2 / 2, rel=1e-15)


def test_the_neutral_configuration_is_well_inside_the_limits_and_points_the_tool_down() -> None:
    platform = build_platform()
    limits = platform.limits
    margin = np.minimum(platform.neutral - limits.lower, limits.upper - platform.neutral)
    assert np.all(margin >= 0.15 * (limits.upper - limits.lower))
    model = pinocchio_model(platform)
    T_robot_tcp = tcp_pose(model, model.createData(), platform.neutral)
    assert T_robot_tcp[2, 2] < -0.9
    # in front of the arm and above its base, as on a table
    assert T_robot_tcp[0, 3] > 0.4
    assert T_robot_tcp[2, 3] > 0.2


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("gantry_travel", 0.0),
        ("gantry_velocity", -0.5),
        ("gantry_acceleration", 0.0),
        ("carriage_mass", 0.0),
        ("gantry_force", -1.0),
        ("gantry_damping", -1.0),
        ("plate_radius", 0.0),
        ("plate_thickness", -0.012),
        ("plate_mass", 0.0),
        ("sponge_size", (0.09, 0.0, 0.03)),
        ("sponge_size", (0.09, 0.06)),
        ("sponge_mass", -0.02),
        ("iiwa_damping", float("nan")),
        ("arm_mount", (0.0, float("inf"), 0.0)),
    ],
)
def test_a_bad_config_value_is_a_config_error_naming_the_field(field: str, value: Any) -> None:
    with pytest.raises(ConfigError, match=f"^PlatformConfig\\.{field} is "):
        PlatformConfig(**{field: value})


def test_asking_for_a_missing_link_is_a_config_error_listing_the_links() -> None:
    with pytest.raises(ConfigError, match="no link 'gripper'; links: carriage_x, carriage_y"):
        build_platform().link("gripper")


def test_the_neutral_configuration_cannot_be_changed_in_place() -> None:
    with pytest.raises(ValueError, match="read-only"):
        build_platform().neutral[0] = 0.5
