"""What a workflow run covers, found in a dataset folder through its layout."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from prosip.errors import ConfigError
from prosip.project.folders import DataFolder, ResultsFolder
from prosip.project.layout import discover_layout
from prosip.project.pathfile import format_path_spec

POSE = {"position": [0.0, 0.0, 0.0], "quaternion_wxyz": [1.0, 0.0, 0.0, 0.0]}


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    """A dataset ``lab`` with two objects, one series of two exports and a transferred path."""
    root = tmp_path / "lab"
    description = {
        "name": "lab",
        "rigid_body": "sponge",
        "training_object": "sink",
        "tool": {"sponge_size": [0.09, 0.06, 0.03], "T_body_tool": POSE},
        "sessions": {"s": {"T_object_tracking": POSE}},
        "objects": {"sink": "meshes/sink.stl", "copy": "meshes/copy.stl"},
        "series": {"ltr": {"object": "sink", "session": "s"}},
    }
    data = DataFolder(root)
    root.mkdir()
    data.description.write_text(yaml.safe_dump(description))
    for trial in ("b", "a"):
        data.tracking_export("ltr", trial).parent.mkdir(parents=True, exist_ok=True)
        data.tracking_export("ltr", trial).write_text("t,x,y,z,qx,qy,qz,qw\n")
    for obj, name, spec in (
        ("sink", "edge", {"vertices": [1, 2]}),
        ("copy", "edge", {"transfer": ("sink", "edge")}),
    ):
        data.path_file(obj, name).parent.mkdir(parents=True, exist_ok=True)
        data.path_file(obj, name).write_text(format_path_spec("ltr", **spec))  # type: ignore[arg-type]
    return root


def test_the_layout_lists_objects_trials_paths_and_transfers(folder: Path) -> None:
    layout = discover_layout(folder)
    assert layout.objects == ["copy", "sink"]  # as dataset.yaml lists them
    assert layout.object_files["copy"] == folder / "meshes/copy.stl"
    assert layout.trials == [("ltr", "a"), ("ltr", "b")]
    assert layout.paths == [("copy", "edge"), ("sink", "edge")]
    assert layout.transfers == {("copy", "edge"): ("sink", "edge")}
    assert layout.results == ResultsFolder(Path("results/lab"))


def test_results_are_named_by_the_folder_layout() -> None:
    results = ResultsFolder(Path("results/lab"))
    assert results.trial("demos", "ltr", "a", "raw") == Path("results/lab/demos/ltr/a/raw.parquet")
    assert results.motion("sink", "edge", "promp_time").name == "edge.promp_time.parquet"
    assert results.motion("sink", "edge") == Path("results/lab/motions/sink/edge.parquet")
    assert results.trial("{stream}", "{series}", "{trial}", "tool").parts[-3:] == (
        "{series}",
        "{trial}",
        "tool.parquet",
    )


def test_an_export_folder_that_is_not_a_series_is_named(folder: Path) -> None:
    stray = DataFolder(folder).tracking_export("rtl", "a")
    stray.parent.mkdir()
    stray.write_text("")
    with pytest.raises(ConfigError, match=r"demos/ has folder\(s\) rtl"):
        discover_layout(folder)


def test_a_folder_without_exports_is_a_dataset_of_objects_and_paths(folder: Path) -> None:
    for export in DataFolder(folder).tracking_exports():
        export.unlink()
    layout = discover_layout(folder)
    assert layout.trials == [] and layout.paths == [("copy", "edge"), ("sink", "edge")]
