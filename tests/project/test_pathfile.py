"""Path files ``paths/<object>/<path>.yaml``: reading, validation, discovery and writing."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from prosip.errors import ConfigError
from prosip.project.folders import DataFolder
from prosip.project.pathfile import PathSpec, find_path_specs, format_path_spec, read_path_spec


def write(root: Path, obj: str, name: str, text: str) -> Path:
    """``text`` written to ``root/paths/<obj>/<name>.yaml``."""
    file = root / "paths" / obj / f"{name}.yaml"
    file.parent.mkdir(parents=True, exist_ok=True)
    file.write_text(text, encoding="utf-8")
    return file


def test_a_vertices_file_gives_the_picks_with_object_and_name_from_its_location(
    tmp_path: Path,
) -> None:
    file = write(
        tmp_path,
        "sink_a",
        "front_edge_ltr",
        "description: front edge of sink_a, left to right\n"
        "series: front_edge_ltr\n"
        "vertices: [1203, 5512, 9034]\n",
    )
    assert read_path_spec(file) == PathSpec(
        name="front_edge_ltr",
        object="sink_a",
        file=file,
        series="front_edge_ltr",
        description="front edge of sink_a, left to right",
        points=None,
        vertices=(1203, 5512, 9034),
        transfer=None,
        follow="geodesic",
    )


def test_a_file_may_ask_for_the_path_to_follow_the_ridge_between_its_picks(
    tmp_path: Path,
) -> None:
    text = "series: s\npoints: [[0, 0, 0], [1, 0, 0]]\nfollow: ridge\n"
    assert read_path_spec(write(tmp_path, "sink_a", "rim", text)).follow == "ridge"
    assert format_path_spec("s", points=[[0, 0, 0], [1, 0, 0]], follow="ridge") == (
        "series: s\npoints: [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]\nfollow: ridge\n"
    )


def test_a_transfer_file_names_the_source_object_and_path(tmp_path: Path) -> None:
    file = write(tmp_path, "sink_a_twisted", "front", "series: s1\ntransfer: sink_a/front_ltr\n")
    spec = read_path_spec(file)
    assert (spec.object, spec.name) == ("sink_a_twisted", "front")
    assert spec.key == ("sink_a_twisted", "front")
    assert spec.transfer == ("sink_a", "front_ltr")
    assert spec.vertices is None
    assert spec.description == ""


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("series: s\nvertices: [1, 2]\ntransfer: a/b\n", "top level: give exactly one of"),
        ("series: s\n", "top level: give exactly one of"),
        ("series: s\nvertices: [4, -3, 7]\n", "at vertices/1: -3 is less than the minimum of 0"),
        ("series: s\nvertices: [4, 2.5]\n", "at vertices/1: 2.5 is not of type 'integer'"),
        ("series: s\nvertices: [4, '7']\n", "at vertices/1: '7' is not of type 'integer'"),
        ("series: s\nvertices: [4]\n", r"at vertices: \[4\] is too short"),
        ("vertices: [1, 2]\n", "top level: 'series' is a required property"),
        ("series: s\nvertices: [1, 2]\ncolour: red\n", "'colour' was unexpected"),
        ("series: s\ntransfer: front_ltr\n", "at transfer: 'front_ltr' does not match"),
        ("series: s\ntransfer: obj/front\n", "on this path's own object 'obj'"),
        (
            "series: s\nvertices: [1, 2]\nfollow: crest\n",
            r"at follow: 'crest' is not one of \['geodesic', 'ridge'\]",
        ),
        (
            "series: s\ntransfer: a/b\nfollow: ridge\n",
            "top level: a transferred path runs as its source does: give 'follow' in the source",
        ),
        ("series: s\nvertices: [1, 2\n", "invalid YAML"),
        ("", "top level: None is not of type 'object'"),
    ],
)
def test_an_invalid_path_file_is_a_config_error_naming_the_file_and_place(
    tmp_path: Path, text: str, message: str
) -> None:
    file = write(tmp_path, "obj", "p", text)
    with pytest.raises(ConfigError, match=message) as raised:
        read_path_spec(file)
    assert raised.value.path == file
    assert str(raised.value).startswith(f"{file}: ")


def test_a_missing_path_file_is_a_config_error(tmp_path: Path) -> None:
    file = tmp_path / "paths" / "obj" / "p.yaml"
    with pytest.raises(ConfigError, match="path file not found") as raised:
        read_path_spec(file)
    assert raised.value.path == file


def test_find_path_specs_finds_every_object_folder_sorted(tmp_path: Path) -> None:
    write(tmp_path, "sink_b", "back", "series: s2\ntransfer: sink_a/front\n")
    write(tmp_path, "sink_a", "front", "series: s1\nvertices: [3, 4]\n")
    write(tmp_path, "sink_a", "back", "series: s1\nvertices: [5, 6, 7]\n")
    (tmp_path / "paths" / "sink_a" / "notes.txt").write_text("not a path\n")
    nested = tmp_path / "paths" / "sink_a" / "old" / "deeper.yaml"
    nested.parent.mkdir()
    nested.write_text("not: [a, path\n")
    specs = find_path_specs(DataFolder(tmp_path))
    assert [s.key for s in specs] == [("sink_a", "back"), ("sink_a", "front"), ("sink_b", "back")]
    assert [s.vertices for s in specs] == [(5, 6, 7), (3, 4), None]
    assert [s.file for s in specs] == [
        tmp_path / "paths" / o / f"{n}.yaml" for o, n in [s.key for s in specs]
    ]


def test_a_dataset_without_paths_has_none(tmp_path: Path) -> None:
    assert find_path_specs(DataFolder(tmp_path)) == []


def test_an_invalid_file_among_the_paths_is_named(tmp_path: Path) -> None:
    write(tmp_path, "sink_a", "front", "series: s1\nvertices: [3, 4]\n")
    bad = write(tmp_path, "sink_b", "back", "series: s1\n")
    with pytest.raises(ConfigError) as raised:
        find_path_specs(DataFolder(tmp_path))
    assert raised.value.path == bad


def test_format_path_spec_round_trips_through_read_path_spec(tmp_path: Path) -> None:
    ids = np.random.default_rng(5).integers(0, 20000, 12)
    text = format_path_spec("front_edge_ltr", vertices=ids, description="front: left to right")
    spec = read_path_spec(write(tmp_path, "sink_a", "front", text))
    assert spec.vertices == tuple(int(v) for v in ids)
    assert (spec.series, spec.description, spec.transfer) == (
        "front_edge_ltr",
        "front: left to right",
        None,
    )
    text = format_path_spec("front_edge_ltr", transfer=("sink_a", "front"))
    assert text == "series: front_edge_ltr\ntransfer: sink_a/front\n"
    spec = read_path_spec(write(tmp_path, "sink_b", "front", text))
    assert (spec.transfer, spec.vertices, spec.description) == (("sink_a", "front"), None, "")


def test_format_path_spec_writes_the_vertex_ids_on_one_line() -> None:
    text = format_path_spec("s", vertices=[1203, 5512, 9034], description="front edge")
    assert text == "description: front edge\nseries: s\nvertices: [1203, 5512, 9034]\n"


@pytest.mark.parametrize(
    ("vertices", "transfer"), [(None, None), ([1, 2], ("a", "b")), ([1, -2], None)]
)
def test_format_path_spec_refuses_content_that_is_not_a_valid_path_file(
    vertices: list[int] | None, transfer: tuple[str, str] | None
) -> None:
    with pytest.raises(ConfigError) as raised:
        format_path_spec("s", vertices=vertices, transfer=transfer)
    assert raised.value.path is None
