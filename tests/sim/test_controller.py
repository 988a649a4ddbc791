"""The task-space impedance: compliance under a push, return after it, tracking in free space,
and the resampled reference it follows."""

from __future__ import annotations

from collections.abc import Callable

import mujoco
import numpy as np
import pinocchio as pin
import pytest
from numpy.typing import NDArray

from prosip.errors import InputFormatError
from prosip.robot.kinematics import pinocchio_model, tcp_pose
from prosip.robot.platform import build_platform
from prosip.sim.controller import (
    ControllerGains,
    TaskSpaceImpedance,
    _onto_row_space,
    reference_at_steps,
)
from prosip.sim.scene import Scene, build_scene

FloatArray = NDArray[np.float64]
Trajectory = tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]
"""t (m,), q, qd, qdd (m, 9), T_robot_tcp (m, 4, 4)."""
PLATFORM = build_platform()
MODEL = pinocchio_model(PLATFORM)
RATE = 500.0


@pytest.fixture(scope="module")
def scene() -> Scene:
    return build_scene(PLATFORM)


def _smooth(u: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Quintic rest-to-rest blend s(u), s'(u), s''(u) on u in [0, 1]."""
    u = np.clip(u, 0.0, 1.0)
    return (
        u**3 * (10 - 15 * u + 6 * u**2),
        30 * u**2 * (1 - u) ** 2,
        60 * u * (1 - u) * (1 - 2 * u),
    )


def _blend(
    q0: FloatArray, q1: FloatArray, duration: float, total: float, rate: float = RATE
) -> Trajectory:
    """Trajectory from q0 to q1 in ``duration`` s, then held until ``total`` s."""
    t = np.arange(round(total * rate) + 1) / rate
    s, ds, dds = _smooth(t / duration)
    q = q0 + s[:, None] * (q1 - q0)
    qd = ds[:, None] / duration * (q1 - q0)
    qdd = dds[:, None] / duration**2 * (q1 - q0)
    data = MODEL.createData()
    T = np.stack([tcp_pose(MODEL, data, row) for row in q])
    return t, q, qd, qdd, T


def _run(
    scene: Scene,
    trajectory: Trajectory,
    push: Callable[[float, FloatArray], FloatArray] | None = None,
) -> tuple[FloatArray, FloatArray]:
    """Simulate with the controller; ``push(t, R_c)`` is a force [N] on the flange's link.

    Returns the commanded reference poses (n, 4, 4) and the rigid TCP's offsets from them in
    the commanded tool frame (n, 3) [m].
    """
    reference = reference_at_steps(scene, *trajectory)
    model = scene.model
    data = mujoco.MjData(model)
    data.qpos[scene.qpos_q] = reference.q[0]
    controller = TaskSpaceImpedance(scene)
    link = model.body("iiwa_link_7").id
    offsets = np.empty((len(reference.t), 3))
    for k, t in enumerate(reference.t):
        mujoco.mj_step1(model, data)
        controller.apply(data, reference, k)
        R_c = reference.T_robot_tcp[k, :3, :3]
        if push is not None:
            data.xfrc_applied[link, :3] = push(t, R_c)
        position = data.site_xpos[scene.site_rigid_tcp]
        offsets[k] = R_c.T @ (position - reference.T_robot_tcp[k, :3, 3])
        mujoco.mj_step2(model, data)
    return reference.T_robot_tcp, offsets


def test_the_tcp_yields_to_a_push_by_the_stiffness_and_returns_after_it(scene: Scene) -> None:
    force = 10.0  # [N]
    # a posture whose tool axes are none of R's (tool z 50 degrees off R's -z): a stiffness
    # diagonal in R instead of the tool frame would give other displacements
    q = PLATFORM.neutral + np.array([0.0, 0.0, 0.4, 0.1, 0.3, -0.2, 0.5, 0.3, 0.6])
    hold = _blend(q, q, 1.0, 5.5)

    def push(t: float, R_c: FloatArray) -> FloatArray:
        along_z = 0.5 <= t < 1.5
        along_x = 3.0 <= t < 4.0
        return force * (along_z * R_c[:, 2] + along_x * R_c[:, 0])

    _, offsets = _run(scene, hold, push)
    t = hold[0]
    soft = offsets[np.searchsorted(t, 1.45)]
    stiff = offsets[np.searchsorted(t, 3.95)]
    gains = ControllerGains()
    assert soft[2] == pytest.approx(force / gains.translation_stiffness[2], rel=0.1)
    assert stiff[0] == pytest.approx(force / gains.translation_stiffness[0], rel=0.1)
    assert soft[2] > 5 * stiff[0]
    for after in (2.95, 5.5):
        assert np.linalg.norm(offsets[np.searchsorted(t, after)]) < 1e-3


def test_a_free_motion_of_axes_and_arm_is_tracked_to_a_millimetre(scene: Scene) -> None:
    q0 = PLATFORM.neutral
    q1 = q0 + np.array([0.2, -0.1, 0.3, 0.15, -0.2, 0.2, 0.1, -0.15, 0.3])
    trajectory = _blend(q0, q1, 1.5, 2.0)
    _, offsets = _run(scene, trajectory)
    error = np.linalg.norm(offsets, axis=1)
    assert error.max() < 1e-3
    assert error[-1] < 1e-4


def test_the_reference_is_resampled_at_the_timestep_with_the_tcp_velocity(scene: Scene) -> None:
    q0 = PLATFORM.neutral
    q1 = q0 + np.array([0.1, 0.05, 0.2, -0.1, 0.1, 0.2, -0.1, 0.1, 0.2])
    t, q, qd, qdd, T = _blend(q0, q1, 1.0, 1.0, rate=250.0)
    reference = reference_at_steps(scene, t, q, qd, qdd, T)
    assert len(reference.t) == 501
    np.testing.assert_allclose(reference.q[::2], q, atol=1e-12)
    np.testing.assert_allclose(reference.T_robot_tcp[::2], T, atol=1e-12)
    # between samples: linear in q, close to the blend
    middle = np.interp(reference.t[1::2], t, q[:, 4])
    np.testing.assert_allclose(reference.q[1::2, 4], middle, atol=1e-12)
    # the twist is J(q) qd of the tcp: compare with Pinocchio's
    data = MODEL.createData()
    frame = MODEL.getFrameId("tcp")
    for k in (100, 250, 400):
        pin.computeJointJacobians(MODEL, data, reference.q[k])
        pin.framesForwardKinematics(MODEL, data, reference.q[k])
        J = pin.getFrameJacobian(MODEL, data, frame, pin.LOCAL_WORLD_ALIGNED)
        np.testing.assert_allclose(reference.twist[k], J @ reference.qd[k], atol=1e-9)


def test_a_trajectory_whose_time_does_not_increase_is_refused_at_its_index(scene: Scene) -> None:
    t, q, qd, qdd, T = _blend(PLATFORM.neutral, PLATFORM.neutral, 1.0, 0.1)
    t = t.copy()
    t[7] = t[6]
    with pytest.raises(InputFormatError, match=r"t\[7\]"):
        reference_at_steps(scene, t, q, qd, qdd, T)
    with pytest.raises(InputFormatError, match=r"q must be"):
        reference_at_steps(scene, t, q[:, :7], qd, qdd, T)


def test_a_trajectory_with_a_non_finite_time_or_pose_is_refused_at_its_sample(
    scene: Scene,
) -> None:
    t, q, qd, qdd, T = _blend(PLATFORM.neutral, PLATFORM.neutral, 1.0, 0.1)
    t_nan, T_nan = t.copy(), T.copy()
    t_nan[5] = np.nan
    T_nan[9, 0, 3] = np.inf
    with pytest.raises(InputFormatError, match="t must be finite; sample 5"):
        reference_at_steps(scene, t_nan, q, qd, qdd, T)
    with pytest.raises(InputFormatError, match="T_robot_tcp must be finite; sample 9"):
        reference_at_steps(scene, t, q, qd, qdd, T_nan)


def test_a_pose_whose_rotation_is_mirrored_is_refused(scene: Scene) -> None:
    t, q, qd, qdd, T = _blend(PLATFORM.neutral, PLATFORM.neutral, 1.0, 0.1)
    mirrored = T.copy()
    mirrored[3, :3, 0] *= -1.0
    with pytest.raises(InputFormatError, match="no rotation"):
        reference_at_steps(scene, t, q, qd, qdd, mirrored)


def test_the_reference_s_normal_defaults_to_the_tool_s_minus_z_and_its_force_is_resampled(
    scene: Scene,
) -> None:
    t, q, qd, qdd, T = _blend(PLATFORM.neutral, PLATFORM.neutral, 1.0, 0.1, rate=250.0)
    plain = reference_at_steps(scene, t, q, qd, qdd, T)
    np.testing.assert_allclose(plain.normal, -plain.T_robot_tcp[:, :3, 2], atol=1e-12)
    assert plain.force is None
    force = np.linspace(0.0, 12.0, len(t))
    pressed = reference_at_steps(scene, t, q, qd, qdd, T, 2.0 * plain.normal[::2], force)
    assert pressed.force is not None
    np.testing.assert_allclose(pressed.force[::2], force, atol=1e-12)
    np.testing.assert_allclose(pressed.force[1::2], 0.5 * (force[1:] + force[:-1]), atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(pressed.normal, axis=1), 1.0, atol=1e-12)


def test_a_negative_or_missing_force_or_a_normal_of_no_direction_is_refused(
    scene: Scene,
) -> None:
    t, q, qd, qdd, T = _blend(PLATFORM.neutral, PLATFORM.neutral, 1.0, 0.1)
    normal = np.tile([0.0, 0.0, 1.0], (len(t), 1))
    force = np.full(len(t), 10.0)
    bad_force, bad_normal = force.copy(), normal.copy()
    bad_force[4] = -1.0
    bad_normal[6] = 0.0
    with pytest.raises(InputFormatError, match=r"finite and >= 0 \[N\]; sample 4 is -1"):
        reference_at_steps(scene, t, q, qd, qdd, T, normal, bad_force)
    bad_force[4] = np.nan
    with pytest.raises(InputFormatError, match="sample 4 is nan"):
        reference_at_steps(scene, t, q, qd, qdd, T, normal, bad_force)
    with pytest.raises(InputFormatError, match="normal at sample 6 has no direction"):
        reference_at_steps(scene, t, q, qd, qdd, T, bad_normal, force)
    with pytest.raises(InputFormatError, match=r"normal force must be \(\d+,\)"):
        reference_at_steps(scene, t, q, qd, qdd, T, normal, force[:-1])


def test_the_null_space_projection_is_the_pseudoinverse_s_also_where_j_loses_rank() -> None:
    rng = np.random.default_rng(3)
    for J in (rng.normal(size=(6, 7)), np.vstack([rng.normal(size=(5, 7)), np.zeros((1, 7))])):
        v = rng.normal(size=7)
        np.testing.assert_allclose(_onto_row_space(J, v), np.linalg.pinv(J) @ J @ v, atol=1e-12)
