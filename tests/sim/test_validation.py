"""Validation runs on a flat plate: a pressed stroke, a stroke whose mounting plate runs into a
ridge beside the path, and a stroke whose arm holds a small box far from the path."""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import pytest
from numpy.typing import NDArray

from prosip.errors import ConfigError
from prosip.geometry.mesh import Mesh
from prosip.robot.kinematics import TCP_FRAME, frame_pose, pinocchio_model
from prosip.robot.platform import SPONGE_LINK, build_platform
from prosip.robot.timing import Trajectory
from prosip.sim.metrics import record_from_metrics
from prosip.sim.scene import SceneConfig, build_scene
from prosip.sim.validation import (
    Validation,
    ValidationConfig,
    cleaned_points,
    run_table,
    stray_contacts,
    validate_trajectory,
)

FloatArray = NDArray[np.float64]
PLATFORM = build_platform()
MODEL = pinocchio_model(PLATFORM)
DATA = MODEL.createData()
FRAME = MODEL.getFrameId(TCP_FRAME)
RATE = 500.0
DEPTH = 0.005  # commanded pressing depth [m]
LENGTH = 0.15  # stroke length along R's x [m]


def _tcp(q: FloatArray) -> FloatArray:
    pin.framesForwardKinematics(MODEL, DATA, q)
    return np.array(DATA.oMf[FRAME].homogeneous)


def _arm_ik(T_target: FloatArray, q: FloatArray) -> FloatArray:
    """Arm joints that put the tcp at T_target, the axes kept at q's (Newton on the exact
    pseudoinverse, warm-started at q)."""
    q = q.copy()
    for _ in range(20):
        pin.framesForwardKinematics(MODEL, DATA, q)
        error = pin.log6(DATA.oMf[FRAME].actInv(pin.SE3(T_target))).vector
        if np.linalg.norm(error) < 1e-12:
            break
        J = pin.computeFrameJacobian(MODEL, DATA, q, FRAME, pin.LOCAL)[:, 2:]
        q[2:] += np.linalg.pinv(J) @ error
    return q


def _smooth(u: FloatArray) -> FloatArray:
    u = np.clip(u, 0.0, 1.0)
    return u**3 * (10 - 15 * u + 6 * u**2)


def _stroke(depth: float) -> tuple[Trajectory, FloatArray]:
    """Tool pointing down from the neutral posture: down from 20 mm above the neutral TCP to
    ``depth`` below it, a stroke of LENGTH along R's x on the gantry, and up again.

    Returns the trajectory (s and tau, which the validation does not use, are zeros) and
    T_robot_object: O at the neutral TCP, its axes R's (the plate's normal +z, against the
    tool's z).
    """
    phases = np.cumsum([0.0, 0.6, 0.2, 2.0, 0.2, 0.6])  # down, hold, stroke, hold, up
    t = np.arange(round(phases[-1] * RATE) + 1) / RATE
    lift = 0.02
    height = np.where(
        t < phases[4],
        lift - (lift + depth) * _smooth(t / 0.6),
        -depth + (lift + depth) * _smooth((t - phases[4]) / 0.6),
    )
    along = LENGTH * _smooth((t - phases[2]) / 2.0)
    T_start = _tcp(PLATFORM.neutral)
    q = np.empty((len(t), 9))
    T = np.empty((len(t), 4, 4))
    current = PLATFORM.neutral.copy()
    for i in range(len(t)):
        current[0] = PLATFORM.neutral[0] + along[i]
        target = T_start.copy()
        target[:3, 3] += [along[i], 0.0, height[i]]
        current = _arm_ik(target, current)
        q[i], T[i] = current, _tcp(current)
    qd = _derivative(q, t)
    T_robot_object = np.eye(4)
    T_robot_object[:3, 3] = T_start[:3, 3]
    zeros = np.zeros_like(t)
    return Trajectory(t, zeros, q, qd, _derivative(qd, t), np.zeros_like(q), T), T_robot_object


def _derivative(values: FloatArray, t: FloatArray) -> FloatArray:
    """Central differences of (m, k) samples along t (m,)."""
    return np.asarray(np.gradient(values, t, axis=0), dtype=np.float64)


def _plate(spacing: float = 0.005) -> tuple[FloatArray, NDArray[np.int64]]:
    """A flat grid in O's z = 0 plane, normal +z, x in [-0.075, 0.225], y in [-0.075, 0.075]."""
    x = np.arange(round(0.3 / spacing) + 1) * spacing - 0.075
    y = np.arange(round(0.15 / spacing) + 1) * spacing - 0.075
    X, Y = np.meshgrid(x, y, indexing="ij")
    vertices = np.stack([X.ravel(), Y.ravel(), np.zeros(X.size)], axis=1)
    a = (np.arange(len(x) - 1)[:, None] * len(y) + np.arange(len(y) - 1)[None, :]).ravel()
    b = a + len(y)
    faces = np.concatenate([np.stack([a, b, b + 1], 1), np.stack([a, b + 1, a + 1], 1)])
    return vertices, faces


def _box(lo: FloatArray, hi: FloatArray) -> tuple[FloatArray, NDArray[np.int64]]:
    """A closed box, faces counter-clockwise seen from outside."""
    corners = np.array([[(hi if (k >> i) & 1 else lo)[i] for i in range(3)] for k in range(8)])
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    faces = np.array([f for a, b, c, d in quads for f in ((a, b, c), (a, c, d))])
    return corners, faces


def _meshes(*parts: tuple[FloatArray, NDArray[np.int64]]) -> Mesh:
    offsets = np.cumsum([0] + [len(v) for v, _ in parts])
    return Mesh(
        np.concatenate([v for v, _ in parts]),
        np.concatenate([f + o for (_, f), o in zip(parts, offsets, strict=False)]),
    )


PATH = np.stack([np.linspace(0.0, LENGTH, 151), np.zeros(151), np.zeros(151)], axis=1)


@dataclass(frozen=True)
class _PressedStroke:
    validation: Validation
    progress_calls: list[int]
    trajectory: Trajectory


FORCE = 12.0  # [N] the force-controlled stroke's


@pytest.fixture(scope="module")
def forced_stroke() -> Validation:
    """The pressed stroke with a normal force of FORCE to press with along the plate's normal,
    released on the way up."""
    trajectory, T_robot_object = _stroke(DEPTH)
    m = len(trajectory.t)
    force = np.where(trajectory.t < 3.0, FORCE, 0.0)
    normal = np.tile([0.0, 0.0, 1.0], (m, 1))
    return validate_trajectory(
        PLATFORM, _meshes(_plate()), T_robot_object, trajectory, PATH, press=(normal, force)
    )


@pytest.fixture(scope="module")
def pressed_stroke() -> _PressedStroke:
    trajectory, T_robot_object = _stroke(DEPTH)
    calls: list[int] = []
    validation = validate_trajectory(
        PLATFORM, _meshes(_plate()), T_robot_object, trajectory, PATH, progress=calls.append
    )
    return _PressedStroke(validation, calls, trajectory)


def test_a_pressed_stroke_over_a_plate_keeps_contact_and_cleans_the_band(
    pressed_stroke: _PressedStroke,
) -> None:
    metrics = pressed_stroke.validation.metrics
    assert metrics.contact_fraction > 0.95
    assert metrics.mount_collisions == 0
    assert metrics.mount_collision_first_s is None
    assert metrics.link_collisions == 0
    assert metrics.link_object_hits == 0
    assert metrics.stray_contact_steps == 0 and metrics.stray_contact_first_s is None
    assert metrics.tracking_err_max_mm < 1.0
    assert metrics.initial_pad_retraction_mm == 0.0
    assert metrics.joint_limit_steps == 0
    assert metrics.torque_saturated_steps == 0
    assert metrics.mujoco_warnings == {}
    json.dumps(record_from_metrics(metrics))  # JSON-ready


def test_a_pressed_stroke_cleans_the_rectangle_its_face_swept(
    pressed_stroke: _PressedStroke,
) -> None:
    metrics = pressed_stroke.validation.metrics
    length, width = PLATFORM.link(SPONGE_LINK).collision.size[:2]
    # the face, its length along the stroke, swept from x = 0 to LENGTH; the bands run 5 mm
    # and half the sponge's width either side of the path, between its ends: the face covers both
    assert metrics.cleaned_area_m2 == pytest.approx((LENGTH + length) * width, rel=0.02)
    assert metrics.band_area_m2 == pytest.approx(LENGTH * 0.01, rel=0.01)
    assert metrics.sponge_band_area_m2 == pytest.approx(LENGTH * width, rel=0.01)
    assert metrics.band_cleaned_fraction == pytest.approx(1.0)
    assert metrics.sponge_band_cleaned_fraction is not None
    assert metrics.sponge_band_cleaned_fraction > 0.98


def test_the_cleaned_area_of_a_stroke_does_not_depend_on_the_plate_s_tessellation(
    pressed_stroke: _PressedStroke,
) -> None:
    trajectory, T_robot_object = _stroke(DEPTH)
    fine = pressed_stroke.validation.metrics
    per_face = dataclasses.replace(
        ValidationConfig(),
        scene=dataclasses.replace(ValidationConfig().scene, collision_tolerance=0.0),
    )
    for config in (ValidationConfig(), per_face):
        coarse = validate_trajectory(
            PLATFORM, _meshes(_plate(0.025)), T_robot_object, trajectory, PATH, config=config
        ).metrics
        assert coarse.cleaned_area_m2 == pytest.approx(fine.cleaned_area_m2, rel=0.01)
        assert coarse.sponge_band_cleaned_fraction == pytest.approx(
            fine.sponge_band_cleaned_fraction, abs=0.01
        )
    # whether the coarse plate's faces are prisms of their own (142) or merged (4)
    assert coarse.prism_count > 100


def test_the_coarsened_plate_presses_and_cleans_as_its_faces_do() -> None:
    trajectory, T_robot_object = _stroke(DEPTH)
    mesh = _meshes(_plate())
    per_face = dataclasses.replace(
        ValidationConfig(),
        scene=dataclasses.replace(ValidationConfig().scene, collision_tolerance=0.0),
    )
    faces, merged = (
        validate_trajectory(PLATFORM, mesh, T_robot_object, trajectory, PATH, config=c).metrics
        for c in (per_face, ValidationConfig())
    )
    assert merged.prism_count < faces.prism_count / 50
    assert merged.mean_force_n == pytest.approx(faces.mean_force_n, rel=0.02)
    assert merged.cleaned_area_m2 == pytest.approx(faces.cleaned_area_m2, rel=0.01)
    assert merged.contact_fraction == faces.contact_fraction


def test_a_contact_outside_the_commanded_face_is_a_stray_contact() -> None:
    T = np.stack([np.eye(4)] * 3)
    T[2, :3, :3] = [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]  # turned a quarter
    points = np.array([[0.049, 0.0, 0.0], [0.0, 0.036, -0.02], [0.049, 0.0, 0.0]])
    stray = stray_contacts(T, np.array([0, 1, 2]), points, (0.09, 0.06), 0.005)
    # inside the 45 mm + 5 mm half-length; 1 mm beyond the 30 mm + 5 mm half-width (depth is
    # not looked at); the turned face's half-width lies along x
    assert stray.tolist() == [False, True, True]


def test_the_normal_force_is_the_series_stiffness_times_the_commanded_depth(
    pressed_stroke: _PressedStroke,
) -> None:
    validation = pressed_stroke.validation
    k_task = ValidationConfig().gains.translation_stiffness[2]
    scene = validation.scene
    k_sponge = scene.pad_stiffness * scene.qpos_pad.size  # the foam pressed flat
    expected = DEPTH * k_task * k_sponge / (k_task + k_sponge)  # 1.44 N
    assert validation.metrics.mean_force_n == pytest.approx(expected, rel=0.15)
    # once settled on the plate the force is steady: no chatter
    run = validation.run
    stroke = (run.t > 1.0) & (run.t < 2.6)
    assert run.sponge_contact[stroke].all()
    assert np.std(run.normal_force[stroke]) < 0.05 * expected
    assert not run.pressing.any() and validation.metrics.force_err_median_n is None


def test_the_sponge_drags_the_tcp_back_by_friction_over_the_lateral_stiffness(
    pressed_stroke: _PressedStroke,
) -> None:
    run, T = pressed_stroke.validation.run, pressed_stroke.trajectory.T_robot_tcp
    # the tool's x is R's -x, the stroke runs along R's +x: the drag is along the tool's +x
    lag = np.einsum("nji,nj->ni", T[:, :3, :3], run.T_robot_tcp[:, :3, 3] - T[:, :3, 3])[:, 0]
    stroke = (run.t > 1.2) & (run.t < 2.4)
    config = ValidationConfig()
    drag = config.scene.friction * run.normal_force[stroke]
    expected = drag / config.gains.translation_stiffness[0]  # about 0.3 mm
    np.testing.assert_allclose(lag[stroke], expected, rtol=0.2)


def test_the_run_table_has_every_step_and_the_cleaned_area_of_the_metrics(
    pressed_stroke: _PressedStroke,
) -> None:
    validation = pressed_stroke.validation
    table = run_table(validation.run, validation.cleaning)
    assert len(table) == validation.metrics.steps
    np.testing.assert_array_equal(table["t"], validation.run.t)
    np.testing.assert_allclose(
        table[["pad_px", "pad_py", "pad_pz"]], validation.run.T_robot_pad[:, :3, 3]
    )
    area = table["cleaned_area_m2"].to_numpy()
    assert area[-1] == pytest.approx(validation.metrics.cleaned_area_m2)
    assert np.all(np.diff(area) >= 0)
    # it grows only while the sponge touches
    assert table["sponge_contact"].to_numpy()[np.flatnonzero(np.diff(area) > 0) + 1].all()


def test_the_cleaned_points_shown_are_a_2_mm_thinning_in_the_order_they_were_cleaned(
    pressed_stroke: _PressedStroke,
) -> None:
    cleaning = pressed_stroke.validation.cleaning
    points, steps = cleaned_points(cleaning)
    cleaned = cleaning.samples.points[cleaning.cleaned]
    assert np.all(np.diff(steps) >= 0)
    assert len(np.unique(np.floor(points / 0.002), axis=0)) == len(points)
    # every cleaned sample has a shown point in its 2 mm cube, none is shown that was not
    cubes = {tuple(c) for c in np.floor(points / 0.002).astype(int)}
    assert cubes == {tuple(c) for c in np.floor(cleaned / 0.002).astype(int)}
    assert 0.01 / 0.002**2 < len(points) < 0.02 / 0.002**2


def test_the_progress_hook_counts_every_step(pressed_stroke: _PressedStroke) -> None:
    validation, calls = pressed_stroke.validation, pressed_stroke.progress_calls
    assert sum(calls) == validation.metrics.steps == len(validation.run.t)
    assert len(calls) == -(-len(validation.run.t) // ValidationConfig().progress_every)


def test_a_mounting_plate_driven_into_a_ridge_is_reported_with_its_first_time() -> None:
    trajectory, T_robot_object = _stroke(DEPTH)
    # beside the path, out of the sponge's reach (|y| <= 30 mm) but in the plate's (r 50 mm),
    # lower than the plate's top above the pressed face (about 41 mm)
    x_ridge, y_ridge = LENGTH + 0.0257, 0.035
    ridge = _box(np.array([x_ridge, y_ridge, 0.0]), np.array([x_ridge + 0.04, 0.07, 0.035]))
    metrics = validate_trajectory(
        PLATFORM, _meshes(_plate(), ridge), T_robot_object, trajectory, PATH
    ).metrics
    # the plate's rim (radius 50 mm about the tool axis) first reaches the ridge's corner
    t, T = trajectory.t, trajectory.T_robot_tcp
    x = T[:, 0, 3] - T_robot_object[0, 3]
    reach = np.sqrt(PLATFORM.link("mount_plate").collision.size[0] ** 2 - y_ridge**2)
    expected = t[np.argmax(x >= x_ridge - reach)]
    assert metrics.mount_collisions > 0
    assert metrics.mount_collision_first_s == pytest.approx(expected, abs=0.03)
    assert metrics.contact_fraction > 0.95


def test_an_arm_link_inside_the_object_far_from_the_path_is_counted_in_the_metrics() -> None:
    trajectory, T_robot_object = _stroke(DEPTH)
    # a 10 mm box about iiwa_link_4's origin at the start, 0.35 m above the plate and behind
    # the path's start: no prism is made of it, only the check of the whole object sees it
    elbow = frame_pose(MODEL, DATA, trajectory.q[0], "iiwa_link_4")[:3, 3] - T_robot_object[:3, 3]
    box = _box(elbow - 0.005, elbow + 0.005)
    metrics = validate_trajectory(
        PLATFORM, _meshes(_plate(), box), T_robot_object, trajectory, PATH
    ).metrics
    assert metrics.link_collisions == 0
    assert 0 < metrics.link_object_hits < metrics.link_object_checked_samples
    assert metrics.link_object_hit_first_s == 0.0
    assert "iiwa_link_4" in metrics.link_object_hit_links


def test_a_scene_with_more_prisms_than_allowed_is_refused_with_what_to_do() -> None:
    vertices, faces = _plate()
    with pytest.raises(ConfigError, match="shrink the prism radius"):
        build_scene(
            PLATFORM,
            Mesh(vertices, faces),
            config=SceneConfig(max_prisms=100, collision_tolerance=0.0),
        )


def test_a_force_controlled_stroke_presses_with_the_force_asked_for(
    forced_stroke: Validation,
) -> None:
    metrics, run = forced_stroke.metrics, forced_stroke.run
    stroke = (run.t > 1.0) & (run.t < 2.6)
    assert run.pressing[stroke].all()
    assert np.mean(run.normal_force[stroke]) == pytest.approx(FORCE, rel=0.02)
    assert metrics.force_reference_mean_n == pytest.approx(FORCE)
    # over the path's points the ramps weigh in only where the pad passed points during them
    # (measured 11.90 N, the mean over the steps in contact 10.21 N)
    assert metrics.path_force_mean_n == pytest.approx(FORCE, rel=0.02)
    assert metrics.mean_force_n is not None and metrics.mean_force_n < metrics.path_force_mean_n
    assert metrics.force_err_median_n is not None and metrics.force_err_median_n < 0.3
    assert metrics.force_err_p95_pct is not None and metrics.force_err_p95_pct < 10.0
    assert metrics.touchdown_overshoot_pct is not None and metrics.touchdown_overshoot_pct < 30.0
    assert metrics.above_60n_s == 0.0
    # the foam pressed flat: FORCE over every column's spring
    scene = forced_stroke.scene
    flat = FORCE / (scene.pad_stiffness * scene.qpos_pad.size)
    np.testing.assert_allclose(run.compression[stroke].mean(), flat, rtol=0.05)
    # the friction's feed-forward keeps the TCP on its path
    assert metrics.tracking_err_max_mm < 1.0
    assert metrics.contact_fraction > 0.95
    assert metrics.sponge_band_cleaned_fraction is not None
    assert metrics.sponge_band_cleaned_fraction > 0.98


def test_the_force_command_rises_and_falls_at_the_touchdown_rate(forced_stroke: Validation) -> None:
    run = forced_stroke.run
    rate = ValidationConfig().gains.force.touchdown_rate
    dt = run.t[1] - run.t[0]
    touch = int(np.argmax(run.pressing))
    # from the touch force on, at the touch
    touched = ValidationConfig().gains.force.touch_force
    assert touched < run.force_command[touch] <= touched + rate * dt + 1e-9
    assert np.abs(np.diff(run.force_command[touch:])).max() <= rate * dt + 1e-9
    # released after t = 3 s: the command falls to nothing, the sponge lifts off
    assert run.force_command[-1] == 0.0 and not run.pressing[-1]
    assert not run.sponge_contact[-1]
