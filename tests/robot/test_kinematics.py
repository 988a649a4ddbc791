"""The URDF (Pinocchio) and MJCF (MuJoCo) of the platform describe the same robot."""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np
import pinocchio as pin
import pytest
from numpy.typing import NDArray

from prosip.errors import ConfigError
from prosip.robot.kinematics import TCP_FRAME, frame_pose, pinocchio_model, tcp_pose
from prosip.robot.mjcf import mjcf_from_platform
from prosip.robot.platform import FLANGE_FRAME, Platform, PlatformConfig, build_platform
from prosip.robot.urdf import urdf_from_platform

N_CONFIGURATIONS = 200
CONFIGS = {
    "default": PlatformConfig(),
    "offset mount, other holder": PlatformConfig(
        arm_mount=(0.12, -0.05, 0.03), plate_thickness=0.02, sponge_size=(0.1, 0.07, 0.045)
    ),
}


MUJOCO_GEOM = {
    "Box": mujoco.mjtGeom.mjGEOM_BOX,
    "Cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER,
    "Sphere": mujoco.mjtGeom.mjGEOM_SPHERE,
}


def mujoco_size(shape: Any) -> list[float]:
    """The MuJoCo size of a Pinocchio (coal) primitive: box half sides, cylinder radius and half
    length, sphere radius [m]."""
    kind = type(shape).__name__
    if kind == "Box":
        return list(shape.halfSide)
    if kind == "Cylinder":
        return [shape.radius, shape.halfLength]
    return [shape.radius]


def random_configurations(platform: Platform, seed: int) -> NDArray[np.float64]:
    """(N_CONFIGURATIONS, 9) configurations uniform within the limits [m, rad]."""
    limits = platform.limits
    rng = np.random.default_rng(seed)
    return rng.uniform(limits.lower, limits.upper, (N_CONFIGURATIONS, limits.lower.size))


def mujoco_model(platform: Platform) -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_string(mjcf_from_platform(platform))


def mujoco_at(model: mujoco.MjModel, q: NDArray[np.float64]) -> mujoco.MjData:
    """MuJoCo data after a forward pass at qpos = q, qvel = 0."""
    data = mujoco.MjData(model)
    data.qpos[: q.size] = q
    mujoco.mj_forward(model, data)
    return data


def mujoco_pose(model: mujoco.MjModel, data: mujoco.MjData, name: str) -> NDArray[np.float64]:
    """T_robot_<name> of a MuJoCo body or, for the named frames, site."""
    T = np.eye(4)
    if name in (FLANGE_FRAME, TCP_FRAME):
        site = data.site(name)
        T[:3, :3], T[:3, 3] = site.xmat.reshape(3, 3), site.xpos
    else:
        body = data.body(name)
        T[:3, :3], T[:3, 3] = body.xmat.reshape(3, 3), body.xpos
    return T


@pytest.fixture(scope="module")
def platform() -> Platform:
    return build_platform()


@pytest.fixture(scope="module")
def pin_model(platform: Platform) -> pin.Model:
    return pinocchio_model(platform)


@pytest.fixture(scope="module")
def mj_model(platform: Platform) -> mujoco.MjModel:
    return mujoco_model(platform)


@pytest.mark.parametrize("config", CONFIGS.values(), ids=CONFIGS.keys())
def test_pinocchio_and_mujoco_place_every_link_and_the_tcp_alike_to_1e_9(
    config: PlatformConfig,
) -> None:
    platform = build_platform(config)
    model, mj = pinocchio_model(platform), mujoco_model(platform)
    data = model.createData()
    names = [link.name for link in platform.links] + [FLANGE_FRAME, TCP_FRAME]
    worst_position = worst_rotation = 0.0
    for q in random_configurations(platform, seed=11):
        mj_data = mujoco_at(mj, q)
        for name in names:
            expected, got = frame_pose(model, data, q, name), mujoco_pose(mj, mj_data, name)
            worst_position = max(worst_position, np.abs(got[:3, 3] - expected[:3, 3]).max())
            worst_rotation = max(worst_rotation, np.abs(got[:3, :3] - expected[:3, :3]).max())
    assert worst_position < 1e-9
    assert worst_rotation < 1e-9


def test_the_collision_primitives_have_the_same_sizes_and_poses_in_both_files(
    platform: Platform, pin_model: pin.Model, mj_model: mujoco.MjModel
) -> None:
    urdf = urdf_from_platform(platform)
    geometry = pin.buildGeomFromUrdfString(pin_model, urdf, pin.GeometryType.COLLISION)
    data, geometry_data = pin_model.createData(), geometry.createData()
    assert geometry.ngeoms == mj_model.ngeom == len(platform.links)
    for q in random_configurations(platform, seed=18)[:20]:
        pin.updateGeometryPlacements(pin_model, data, geometry, geometry_data, q)
        mj_data = mujoco_at(mj_model, q)
        for obj, placement in zip(geometry.geometryObjects, geometry_data.oMg, strict=True):
            geom = mj_data.geom(obj.name.removesuffix("_0"))
            np.testing.assert_allclose(geom.xpos, placement.translation, atol=1e-12)
            np.testing.assert_allclose(geom.xmat.reshape(3, 3), placement.rotation, atol=1e-12)
    for obj in geometry.geometryObjects:
        geom = mj_model.geom(obj.name.removesuffix("_0"))
        assert geom.type[0] == MUJOCO_GEOM[type(obj.geometry).__name__]
        size = mujoco_size(obj.geometry)
        np.testing.assert_allclose(geom.size[: len(size)], size, rtol=1e-15)


def test_tcp_pose_is_the_pose_of_the_tcp_frame(platform: Platform, pin_model: pin.Model) -> None:
    data = pin_model.createData()
    q = random_configurations(platform, seed=12)[0]
    T_robot_tcp = tcp_pose(pin_model, data, q)
    np.testing.assert_array_equal(T_robot_tcp, frame_pose(pin_model, data, q, TCP_FRAME))
    np.testing.assert_allclose(T_robot_tcp[:3, :3] @ T_robot_tcp[:3, :3].T, np.eye(3), atol=1e-14)


def test_the_joint_space_mass_matrices_agree_to_1e_9_relative(
    platform: Platform, pin_model: pin.Model, mj_model: mujoco.MjModel
) -> None:
    data = pin_model.createData()
    worst = 0.0
    for q in random_configurations(platform, seed=13):
        expected = pin.crba(pin_model, data, q)
        got = np.zeros((mj_model.nv, mj_model.nv))
        mujoco.mj_fullM(mj_model, mujoco_at(mj_model, q), got)
        worst = max(worst, np.abs(got - expected).max() / np.abs(expected).max())
    assert worst < 1e-9


def test_the_gravity_torques_agree_and_gravity_is_minus_9_81_along_z(
    platform: Platform, pin_model: pin.Model, mj_model: mujoco.MjModel
) -> None:
    np.testing.assert_array_equal(pin_model.gravity.linear, [0.0, 0.0, -9.81])
    np.testing.assert_array_equal(mj_model.opt.gravity, [0.0, 0.0, -9.81])
    data = pin_model.createData()
    worst = 0.0
    for q in random_configurations(platform, seed=14):
        expected = pin.computeGeneralizedGravity(pin_model, data, q)
        got = mujoco_at(mj_model, q).qfrc_bias
        worst = max(worst, np.abs(got - expected).max() / np.abs(expected).max())
    assert worst < 1e-9


def test_with_all_joints_at_zero_the_flange_is_1_306_m_above_the_arm_base() -> None:
    platform = build_platform(PlatformConfig(arm_mount=(0.1, 0.2, 0.05)))
    model = pinocchio_model(platform)
    data = model.createData()
    q = np.zeros(9)
    T_robot_base = frame_pose(model, data, q, "iiwa_link_0")
    T_robot_flange = frame_pose(model, data, q, FLANGE_FRAME)
    np.testing.assert_allclose(T_robot_base[:3, 3], [0.1, 0.2, 0.05], atol=1e-15)
    np.testing.assert_allclose(
        T_robot_flange[:3, 3] - T_robot_base[:3, 3], [0, 0, 1.306], atol=1e-12
    )


def test_the_mujoco_joint_ranges_are_the_table_limits_in_radians(
    platform: Platform, mj_model: mujoco.MjModel
) -> None:
    limits = platform.limits
    np.testing.assert_array_equal(mj_model.jnt_range, np.column_stack([limits.lower, limits.upper]))
    # read as degrees, joint 1's +-170 deg would have become +-0.0518 rad
    assert mj_model.joint("iiwa_joint_1").range[1] == pytest.approx(math.radians(170.0), abs=1e-15)
    assert mj_model.jnt_limited.all()


def test_both_models_carry_the_limits_damping_and_masses_of_the_description(
    platform: Platform, pin_model: pin.Model, mj_model: mujoco.MjModel
) -> None:
    limits = platform.limits
    np.testing.assert_array_equal(pin_model.lowerPositionLimit, limits.lower)
    np.testing.assert_array_equal(pin_model.upperPositionLimit, limits.upper)
    np.testing.assert_array_equal(pin_model.velocityLimit, limits.velocity)
    np.testing.assert_array_equal(pin_model.effortLimit, limits.effort)
    damping = [0.5 if name.startswith("iiwa") else 10.0 for name in pin_model.names[1:]]
    np.testing.assert_array_equal(pin_model.damping, damping)
    np.testing.assert_array_equal(mj_model.dof_damping, damping)
    np.testing.assert_array_equal(mj_model.dof_armature, np.zeros(9))
    np.testing.assert_array_equal(mj_model.jnt_actfrcrange[:, 1], limits.effort)
    # two 20 kg carriages, the iiwa's 30.61 kg and the holder's 0.35 + 0.02 kg
    assert pin.computeTotalMass(pin_model) == pytest.approx(70.98, abs=1e-12)
    assert mj_model.body_mass.sum() == pytest.approx(70.98, abs=1e-12)


def test_the_mjcf_names_its_geoms_and_sites_and_has_no_actuators(
    mj_model: mujoco.MjModel,
) -> None:
    geoms = {mj_model.geom(i).name for i in range(mj_model.ngeom)}
    links = {f"iiwa_link_{k}" for k in range(8)}
    assert geoms == {"carriage_x", "carriage_y", "mount_plate", "sponge"} | links
    assert {mj_model.site(i).name for i in range(mj_model.nsite)} == {FLANGE_FRAME, TCP_FRAME}
    assert mj_model.nu == 0
    assert mj_model.nq == mj_model.nv == 9


def test_no_collision_pair_overlaps_in_every_configuration_and_the_neutral_is_free(
    platform: Platform, mj_model: mujoco.MjModel
) -> None:
    assert mujoco_at(mj_model, platform.neutral).ncon == 0
    assert mujoco_at(mj_model, np.zeros(9)).ncon == 0
    always: set[tuple[int, int]] | None = None
    for q in random_configurations(platform, seed=15):
        data = mujoco_at(mj_model, q)
        pairs = {(int(c.geom1), int(c.geom2)) for c in data.contact[: data.ncon]}
        always = pairs if always is None else always & pairs
    assert always == set()


def test_frame_pose_names_a_missing_frame_and_a_wrong_q(pin_model: pin.Model) -> None:
    data = pin_model.createData()
    with pytest.raises(ConfigError, match="frame 'sponge_face' is not in the model"):
        frame_pose(pin_model, data, np.zeros(9), "sponge_face")
    with pytest.raises(ConfigError, match=r"q has shape \(7,\); the model needs \(9,\)"):
        tcp_pose(pin_model, data, np.zeros(7))
