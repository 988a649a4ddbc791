"""The dataset recording, read back with the rerun-sdk: what it holds per trial, its blueprint,
and that two runs give recordings ``rerun rrd compare`` finds identical."""

from __future__ import annotations

from pathlib import Path

import pytest

from prosip.io.recording import write_recording
from prosip.viz.recording_dataset import dataset_blueprint, record_dataset
from tests.viz.examples import (
    Contents,
    compare,
    dataset_recording,
    demo_trial,
    read_recording,
    verify,
)

TRIALS = [demo_trial("ltr", "t0", 200, seed=0), demo_trial("rtl", "t1", 160, seed=1)]


def _write(path: Path) -> Path:
    dataset = dataset_recording(TRIALS)
    return write_recording(
        path,
        "lab/dataset",
        "lab: dataset",
        dataset_blueprint(sorted({t.series for t in TRIALS})),
        lambda s: record_dataset(s, dataset),
    )


@pytest.fixture(scope="module")
def recording(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return _write(tmp_path_factory.mktemp("dataset") / "dataset.rrd")


@pytest.fixture(scope="module")
def contents(recording: Path) -> Contents:
    return read_recording(recording)


def test_the_recording_is_a_complete_file_with_its_id_and_blueprint(
    recording: Path, contents: Contents
) -> None:
    assert verify(recording).returncode == 0
    assert contents.recording_ids == ["lab/dataset"]
    assert contents.blueprints == 1


def test_each_trial_has_one_contact_point_and_frame_per_interaction_sample(
    contents: Contents,
) -> None:
    for trial in TRIALS:
        root = f"/world/demos/{trial.series}/{trial.trial}"
        samples = len(trial.features)
        assert contents.rows[f"{root}/contact_points"] == samples
        assert contents.rows[f"{root}/contact_frame"] == samples
        assert contents.timelines[f"{root}/contact_points"] == {"t", "s"}


def test_each_trial_has_its_raw_frames_and_filtered_tcp_on_t_and_its_paths_once(
    contents: Contents,
) -> None:
    for trial in TRIALS:
        root = f"/world/demos/{trial.series}/{trial.trial}"
        assert contents.rows[f"{root}/tracking/rigid_body"] == trial.raw["valid"].sum()
        assert contents.rows[f"{root}/tcp"] == len(trial.segmented)
        assert contents.timelines[f"{root}/tcp"] == {"t"}
        statics = ("tracking", "tracking/raw_path", "tcp_path", "tcp/sponge", "contact_path")
        statics += ("contact_frames",)
        assert {f"{root}/{e}" for e in statics} <= contents.static


def test_the_segmentation_has_the_distance_per_sample_and_the_contact_where_it_changes(
    contents: Contents,
) -> None:
    trial = TRIALS[0]
    name = f"{trial.series}/{trial.trial}"
    assert contents.rows[f"/segmentation/distance/{name}"] == len(trial.segmented)
    # free, contact, free: the first sample, two changes and the last sample
    assert contents.rows[f"/segmentation/contact/{name}"] == 4


def test_the_distance_is_on_s_within_the_interaction_and_on_t_throughout(
    contents: Contents,
) -> None:
    for trial in TRIALS:
        entity = f"/segmentation/distance/{trial.series}/{trial.trial}"
        t = trial.segmented["t"].to_numpy()
        inside = (t >= trial.features["t"].min()) & (t <= trial.features["t"].max())
        assert 0 < inside.sum() < len(t)
        assert contents.rows_on[entity, "s"] == inside.sum()
        assert contents.rows_on[entity, "t"] == len(t)


def test_the_blueprint_shows_one_series_a_tab_the_first_in_front() -> None:
    blueprint = dataset_blueprint(["front edge", "rtl"])
    tabs = blueprint.root_container
    assert [tab.name for tab in tabs.contents] == ["front edge", "rtl", "about this recording"]
    assert tabs.active_tab == 0
    scene = tabs.contents[0].contents[0]
    assert scene.contents == ["+ /world/object/**", "+ /world/demos/front\\ edge/**"]


def test_the_object_is_logged_once_with_a_colour_per_vertex(recording: Path) -> None:
    from rerun.chunk import RrdReader

    chunks = [c for c in RrdReader(recording).stream() if c.entity_path == "/world/object"]
    assert len(chunks) == 1 and chunks[0].is_static
    batch = chunks[0].to_record_batch()
    vertices = batch.column("Mesh3D:vertex_positions").to_pylist()[0]
    colours = batch.column("Mesh3D:vertex_colors").to_pylist()[0]
    assert len(colours) == len(vertices) == 121


def test_two_runs_give_recordings_rerun_finds_identical(recording: Path, tmp_path: Path) -> None:
    again = _write(tmp_path / "again.rrd")
    result = compare(recording, again)
    assert result.returncode == 0, result.stderr[-2000:]


def test_a_recording_that_fails_while_logging_leaves_no_file(tmp_path: Path) -> None:
    def fail(stream: object) -> None:
        raise RuntimeError("boom")

    out = tmp_path / "broken.rrd"
    with pytest.raises(RuntimeError, match="boom"):
        write_recording(out, "lab/x", "x", dataset_blueprint(["ltr"]), fail)
    assert list(tmp_path.iterdir()) == []
