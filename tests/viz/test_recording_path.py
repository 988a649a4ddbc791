"""A path's recording, read back with the rerun-sdk: the motion along the path, the robot at
every trajectory sample, the simulation and the cleaned surface, the blueprint, and that two runs
give recordings ``rerun rrd compare`` finds identical."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from rerun.chunk import RrdReader

from prosip.io.recording import write_recording
from prosip.robot.platform import SPONGE_LINK
from prosip.viz.recording_motion import (
    MODEL_SPONGE,
    on_surface,
    path_times,
    rotation_vector_degrees,
    submodel_labels,
)
from prosip.viz.recording_path import (
    CLEANED_VIEW,
    MAIN_VIEW,
    OVERVIEW_VIEW,
    PathRecording,
    path_blueprint,
    path_camera,
    record_path,
    robot_base_position,
)
from prosip.viz.recording_robot import collision_entity
from prosip.viz.recording_simulation import SIMULATED_SPONGE
from tests.viz.examples import PLATFORM, Contents, compare, path_recording, read_recording, verify

POINTS, SAMPLES = 40, 300


def _write(path: Path, recording: PathRecording) -> Path:
    return write_recording(
        path,
        "lab/plate/stroke",
        "lab: plate / stroke",
        path_blueprint(recording),
        lambda stream: record_path(stream, recording),
    )


@pytest.fixture(scope="module")
def recording(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("path") / "stroke.rrd"
    return _write(out, path_recording(POINTS, SAMPLES))


@pytest.fixture(scope="module")
def contents(recording: Path) -> Contents:
    return read_recording(recording)


def test_the_recording_is_a_complete_file_with_its_id_and_blueprint(
    recording: Path, contents: Contents
) -> None:
    assert verify(recording).returncode == 0
    assert contents.recording_ids == ["lab/plate/stroke"]
    assert contents.blueprints == 1


def test_every_moving_joint_has_one_transform_per_trajectory_sample(contents: Contents) -> None:
    joints = {e: n for e, n in contents.rows.items() if "/joints/" in e}
    assert sorted(e.rsplit("/", 1)[1] for e in joints) == sorted(j.name for j in PLATFORM.moving)
    assert set(joints.values()) == {SAMPLES}
    assert all(contents.timelines[e] == {"t", "s"} for e in joints)


def test_the_robot_geometry_is_logged_once(contents: Contents) -> None:
    geometry = [e for e in contents.static if "/collision_geometries/" in e]
    assert any(e.endswith("/sponge/sponge") for e in geometry)
    assert "/tf_static" in contents.static and "/world/robot_base" in contents.static


def test_the_motion_has_one_row_per_path_point_on_both_timelines(contents: Contents) -> None:
    for entity in ("/world/object/tool", "/motion/position", "/motion/weights", "/motion/in_range"):
        assert contents.rows[entity] == POINTS
        assert contents.timelines[entity] == {"t", "s"}
    for entity in ("/world/object/mesh", "/world/object/path", "/world/object/uncertainty"):
        assert entity in contents.static


def test_out_of_range_flags_are_only_recorded_where_the_motion_has_them(tmp_path: Path) -> None:
    contents = read_recording(_write(tmp_path / "x.rrd", path_recording(POINTS, SAMPLES, False)))
    assert "/motion/in_range" not in contents.rows
    assert "/motion/extrapolated" not in contents.rows
    assert contents.rows["/motion/weights"] == POINTS


def test_the_joint_signals_are_fractions_of_their_limits(recording: Path) -> None:
    for chunk in RrdReader(recording).stream():
        if chunk.entity_path == "/robot/torque" and not chunk.is_static:
            values = np.array(chunk.to_record_batch().column("Scalars:scalars").to_pylist())
    # tau = 5 everywhere (N for the axes, N m for the arm), over each joint's limit
    np.testing.assert_allclose(values, np.tile(5.0 / PLATFORM.limits.effort, (SAMPLES, 1)))


def test_each_cleaned_point_is_logged_once_at_the_step_it_was_first_cleaned(
    recording: Path,
) -> None:
    rows: list[tuple[float, list[list[float]]]] = []
    for chunk in RrdReader(recording).stream():
        if chunk.entity_path == "/world/object/cleaned" and not chunk.is_static:
            batch = chunk.to_record_batch()
            rows += zip(
                batch.column("s").to_pylist(),
                batch.column("Points3D:positions").to_pylist(),
                strict=True,
            )
    assert [len(points) for _, points in rows] == [2, 1]  # two at step 50, one at 120
    assert rows[1][1] == [pytest.approx([0.01, 0.0, 0.0])]


def test_the_simulation_has_a_force_per_step_and_the_contact_where_it_changes(
    contents: Contents,
) -> None:
    assert contents.rows["/world/simulation/pad"] == SAMPLES
    assert contents.rows["/simulation/force"] == SAMPLES
    assert contents.rows["/simulation/contact/sponge"] == 4  # off, on, off, last
    assert contents.rows["/simulation/cleaned_area"] == 4  # 0, 2 cm^2, 3 cm^2, last


def test_path_points_take_the_time_the_trajectory_passes_them() -> None:
    trajectory = path_recording(POINTS, SAMPLES).trajectory
    t = path_times(trajectory, POINTS)
    on_path = trajectory[trajectory["segment"] == 1]
    assert t[0] == pytest.approx(on_path["t"].iloc[0])
    assert np.all(np.diff(t) > 0)
    assert t[-1] <= trajectory["t"].iloc[-1]


def test_sub_models_are_labelled_by_the_series_in_the_motions_order() -> None:
    motion = path_recording(POINTS, SAMPLES).motion
    assert submodel_labels(motion, ["a", "b"]) == ["k = 0 (all)", "k = 1 (a)", "k = 2 (b)"]


def test_two_runs_give_recordings_rerun_finds_identical(recording: Path, tmp_path: Path) -> None:
    again = _write(tmp_path / "again.rrd", path_recording(POINTS, SAMPLES))
    result = compare(recording, again)
    assert result.returncode == 0, result.stderr[-2000:]


def _along_y(n: int = 11) -> np.ndarray:
    """A 0.1 m path along y at x = 0.55 m, z = 0.1 m in R."""
    return np.stack([np.full(n, 0.55), np.linspace(-0.05, 0.05, n), np.full(n, 0.1)], 1)


def test_the_camera_frames_a_path_across_its_view_from_the_robots_side() -> None:
    # seen from the base at the origin (from -x), 30 degrees up: the path spans the view's
    # width; at fov 60 degrees, aspect 1 and fill 0.5 the distance is 0.1 / tan(30 deg)
    camera = path_camera(
        _along_y(), np.zeros(3), fill=0.5, fov_y=np.radians(60), aspect=1.0,
        elevation=np.radians(30), min_distance=0.01,
    )  # fmt: skip
    distance = 0.1 / np.tan(np.radians(30))
    np.testing.assert_allclose(camera.look_target, [0.55, 0.0, 0.1], atol=1e-12)
    np.testing.assert_allclose(camera.position, [0.40, 0.0, 0.1 + 0.5 * distance], atol=1e-12)


def test_a_wider_view_brings_the_camera_closer_down_to_its_least_distance() -> None:
    angles = {"fov_y": np.radians(60), "elevation": np.radians(30)}
    near = path_camera(_along_y(), np.zeros(3), aspect=2.0, min_distance=0.01, **angles)
    floor = path_camera(_along_y(), np.zeros(3), aspect=2.0, min_distance=0.2, **angles)
    centre = np.array([0.55, 0.0, 0.1])
    assert np.linalg.norm(near.position - centre) == pytest.approx(0.05 / np.tan(np.radians(30)))
    assert np.linalg.norm(floor.position - centre) == pytest.approx(0.2)


def test_a_path_towards_the_eye_ends_at_the_fill_of_the_views_height() -> None:
    # a path from the robot outwards looks larger at its near end: in perspective, that end
    # right at the framed part's edge, every other point within it
    points = np.stack([np.linspace(0.3, 0.7, 21), np.zeros(21), np.full(21, 0.1)], 1)
    fov = np.radians(55)
    camera = path_camera(points, np.zeros(3), fill=0.5, fov_y=fov, min_distance=0.01)
    axis = camera.look_target - camera.position
    axis /= np.linalg.norm(axis)
    rays = points - camera.position
    off = np.arccos(np.clip(rays @ axis / np.linalg.norm(rays, axis=1), -1.0, 1.0))
    assert off.max() == pytest.approx(np.arctan(0.5 * np.tan(0.5 * fov)), rel=1e-9)
    assert np.argmax(off) in (0, len(points) - 1)


def test_the_camera_looks_from_the_side_the_robot_stands_on() -> None:
    # the base on +y of the path: the eye on +y, above; a base right below: from -x
    side = path_camera(_along_y(), np.array([0.55, 1.0, 0.0]), elevation=np.radians(40))
    below = path_camera(_along_y(), np.array([0.55, 0.0, -1.0]), elevation=np.radians(40))
    for camera, horizontal in ((side, [0.0, 1.0]), (below, [-1.0, 0.0])):
        back = camera.position - camera.look_target
        np.testing.assert_allclose(back[:2] / np.linalg.norm(back[:2]), horizontal, atol=1e-12)
        assert np.degrees(np.arctan2(back[2], np.linalg.norm(back[:2]))) == pytest.approx(40)


def test_the_robot_stands_at_its_axes_mean_position_along_the_path() -> None:
    trajectory = path_recording(POINTS, SAMPLES).trajectory
    on_path = trajectory[trajectory["segment"] == 1]
    expected = [on_path["q_0"].mean(), on_path["q_1"].mean(), 0.0]
    np.testing.assert_allclose(robot_base_position(trajectory), expected)


def _eye(view: object) -> dict[str, list[float]]:
    controls = view.properties["EyeControls3D"]  # type: ignore[attr-defined]
    return {
        name: getattr(controls, name).as_arrow_array().to_pylist()[0]
        for name in ("position", "look_target", "eye_up")
    }


def _views(container: object) -> list[object]:
    found: list[object] = []
    for item in getattr(container, "contents", []):
        found += [item] if hasattr(item, "properties") else _views(item)
    return found


def test_the_blueprints_close_up_and_cleaned_views_carry_the_paths_camera() -> None:
    recording = path_recording(POINTS, SAMPLES)
    blueprint = path_blueprint(recording)
    views = {v.name: v for v in _views(blueprint.root_container)}  # type: ignore[attr-defined]
    eta = recording.motion[["eta_px", "eta_py", "eta_pz"]].to_numpy() + np.array([0.55, 0.0, 0.1])
    camera = path_camera(eta, robot_base_position(recording.trajectory))
    for name in (MAIN_VIEW, CLEANED_VIEW):
        eye = _eye(views[name])
        np.testing.assert_allclose(eye["position"], camera.position, atol=1e-6)
        np.testing.assert_allclose(eye["look_target"], [0.55, 0.0, 0.1], atol=1e-6)
        assert eye["eye_up"] == [0.0, 0.0, 1.0]
    assert "EyeControls3D" not in views[OVERVIEW_VIEW].properties  # type: ignore[attr-defined]


def test_the_three_sponges_have_names_the_about_text_explains(
    recording: Path, contents: Contents
) -> None:
    for entity in (MODEL_SPONGE, SIMULATED_SPONGE, collision_entity(PLATFORM, SPONGE_LINK)):
        assert any(e.startswith(entity) for e in contents.static), entity
    chunk = next(c for c in RrdReader(recording).stream() if c.entity_path == "/about")
    text = chunk.to_record_batch().column("TextDocument:text").to_pylist()[0][0]
    for words in (
        "**green** (`tool/model_sponge`)",
        "**orange** (`simulation/pad/simulated_sponge`)",
        "the robot's collision shape",
        "all 9 joints: `axis_x` blue",
    ):
        assert words in text


def test_the_tool_path_is_drawn_where_the_pressed_sponge_meets_the_surface() -> None:
    # contact frames upside down (z = -z_R into the plate); a TCP 6 mm into it and 2 mm along
    # x comes back to the surface, then 1 mm out
    motion = path_recording(POINTS, SAMPLES).motion.copy()
    motion["tool_px"] = motion["eta_px"] + 0.002
    motion["tool_pz"] = motion["eta_pz"] - 0.006
    drawn = on_surface(motion, "tool", 0.001)
    np.testing.assert_allclose(drawn[:, 0], motion["eta_px"] + 0.002, atol=1e-12)
    np.testing.assert_allclose(drawn[:, 2], 0.001, atol=1e-12)
    np.testing.assert_allclose(on_surface(motion, "eta", 0.001)[:, 2], 0.001, atol=1e-12)


def test_rotation_is_plotted_as_a_rotation_vector_in_degrees() -> None:
    # 90 degrees about x: q = (sin 45, 0, 0); a small rotation: twice the vector part
    half = np.sin(np.radians(45))
    degrees, sd = rotation_vector_degrees(
        np.array([[half, 0.0, 0.0], [0.0, 1e-4, 0.0]]), np.full((2, 3), 1e-3)
    )
    np.testing.assert_allclose(degrees, [[90.0, 0, 0], [0, np.degrees(2e-4), 0]], rtol=1e-6)
    np.testing.assert_allclose(sd[1], np.degrees(2e-3), rtol=1e-6)
