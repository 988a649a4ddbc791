"""A path's recording, read back with the rerun-sdk: the motion along the path, the robot at
every trajectory sample, the simulation and the cleaned surface, the blueprint, and that two runs
give recordings ``rerun rrd compare`` finds identical."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from rerun.chunk import RrdReader

from prosip.io.recording import write_recording
from prosip.viz.recording_motion import path_times, submodel_labels
from prosip.viz.recording_path import PathRecording, path_blueprint, record_path
from tests.viz.examples import PLATFORM, Contents, compare, path_recording, read_recording, verify

POINTS, SAMPLES = 40, 300


def _write(path: Path, recording: PathRecording) -> Path:
    return write_recording(
        path,
        "lab/plate/stroke",
        "lab: plate / stroke",
        path_blueprint(),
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
    rows = []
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
