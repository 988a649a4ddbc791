"""Broken dataset descriptions (dataset.yaml) given to ``prosip transform`` and ``plan``."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
import yaml

from tests.bad_inputs.conftest import assert_refused, run
from tests.chain import SERIES, Chain, ok

Description = dict[str, Any]


def _set(keys: str, value: Any) -> Callable[[Description], Description]:
    """A mutation setting the value at a slash-separated key path."""

    def mutate(raw: Description) -> Description:
        *parents, last = keys.split("/")
        node = raw
        for key in parents:
            node = node[key]
        node[last] = value
        return raw

    return mutate


def _scaled(keys: str, factor: float) -> Callable[[Description], Description]:
    def mutate(raw: Description) -> Description:
        node = raw
        for key in keys.split("/"):
            node = node[key]
        node[:] = [v * factor for v in node]
        return raw

    return mutate


def _without(keys: str) -> Callable[[Description], Description]:
    def mutate(raw: Description) -> Description:
        *parents, last = keys.split("/")
        node = raw
        for key in parents:
            node = node[key]
        del node[last]
        return raw

    return mutate


T_BODY_TOOL = "tool/T_body_tool"
T_OBJECT_TRACKING = "sessions/lab_session_1/T_object_tracking"

VARIANTS: list[tuple[str, Callable[[Description], Description], str]] = [
    ("nan_in_tool_offset", _set(f"{T_BODY_TOOL}/position", [float("nan"), 0.0, -0.05]),
     r"at tool/T_body_tool/position/0: nan is not a finite number"),
    ("tool_offset_in_mm", _scaled(f"{T_BODY_TOOL}/position", 1000.0),
     r"at tool/T_body_tool/position: 4 m is beyond the 0.5 m .* millimetres"),
    ("tracking_frame_in_mm", _scaled(f"{T_OBJECT_TRACKING}/position", 1000.0),
     r"T_object_tracking/position: 420 m is beyond the 50 m"),
    ("zero_quaternion", _set(f"{T_BODY_TOOL}/quaternion_wxyz", [0.0, 0.0, 0.0, 0.0]),
     r"at tool/T_body_tool/quaternion_wxyz: the quaternion .* has norm 0"),
    ("inf_sponge_size", _set("tool/sponge_size", [float("inf"), 0.06, 0.03]),
     r"at tool/sponge_size/0: inf is not a finite number"),
    ("negative_sponge_size", _set("tool/sponge_size", [-0.09, 0.06, 0.03]),
     r"at tool/sponge_size/0: -0.09 is less than or equal to the minimum of 0"),
    ("text_sponge_size", _set("tool/sponge_size", "big"), r"at tool/sponge_size: .*'big'"),
    ("unknown_key", _set("colour", "blue"), r"'colour' was unexpected"),
    ("series_on_an_unknown_object", _set(f"series/{SERIES}/object", "vase"),
     r"names object 'vase', which is not defined"),
    ("series_in_an_unknown_session", _set(f"series/{SERIES}/session", "lab_session_9"),
     r"names session 'lab_session_9', which is not defined"),
    ("no_tool", _without("tool"), r"'tool' is a required property"),
]  # fmt: skip


def _description_copy(
    chain: Chain, folder: Path, mutate: Callable[[Description], Description]
) -> Path:
    """dataset.yaml of the chain, mutated, in ``folder`` beside links to its objects."""
    folder.mkdir(parents=True, exist_ok=True)
    for name in ("objects", "demos", "truth", "paths"):
        (folder / name).symlink_to(chain.data / name)
    raw = yaml.safe_load(chain.description.read_text(encoding="utf-8"))
    path = folder / "dataset.yaml"
    path.write_text(yaml.safe_dump(mutate(raw), sort_keys=False), encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("mutate", "fault"), [v[1:] for v in VARIANTS], ids=[v[0] for v in VARIANTS]
)
def test_a_broken_description_is_refused_naming_the_key(
    chain: Chain,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    mutate: Callable[[Description], Description],
    fault: str,
) -> None:
    description = _description_copy(chain, tmp_path / "data", mutate)
    out = tmp_path / "tool.parquet"
    argv = ["transform", str(chain.stage("filtered")), "--dataset", str(description)]
    argv += ["--series", SERIES, "--out", str(out)]
    assert_refused(run(argv, capsys), "transform", description, fault, [out])
    # Fixed, the same command goes on.
    description.write_text(chain.description.read_text(encoding="utf-8"), encoding="utf-8")
    ok(*argv)
    assert out.is_file()


def test_an_object_placed_in_millimetres_is_refused_by_plan(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    description = _description_copy(
        chain, tmp_path / "data", _scaled("robot/objects/sink_a/position", 1000.0)
    )
    out = tmp_path / "trajectory.parquet"
    argv = ["plan", "--dataset", str(description), "--motion", str(chain.motion), "--out", str(out)]
    assert_refused(run(argv, capsys), "plan", description, r"robot/objects/sink_a/position", [out])


@pytest.mark.parametrize(
    ("content", "fault"),
    [
        (b"", r"at top level: None is not of type 'object'"),
        (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\xff\xfe", r"not a text file"),
        (b"objects: [\n", r"invalid YAML"),
        (b"- just\n- a list\n", r"top level: .* not of type 'object'"),
    ],
    ids=["empty", "binary_garbage", "cut_yaml", "a_list"],
)
def test_an_unreadable_description_is_refused(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str], content: bytes, fault: str
) -> None:
    description = tmp_path / "dataset.yaml"
    description.write_bytes(content)
    out = tmp_path / "tool.parquet"
    argv = ["transform", str(chain.stage("filtered")), "--dataset", str(description)]
    argv += ["--series", SERIES, "--out", str(out)]
    assert_refused(run(argv, capsys), "transform", description, fault, [out])


def test_a_dataset_folder_without_a_description_is_named(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "tool.parquet"
    argv = ["transform", str(chain.stage("filtered")), "--dataset", str(tmp_path)]
    argv += ["--series", SERIES, "--out", str(out)]
    assert_refused(run(argv, capsys), "transform", tmp_path / "dataset.yaml", r"not found", [out])


def test_an_unknown_series_lists_the_series_of_the_dataset(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "tool.parquet"
    argv = ["transform", str(chain.stage("filtered")), "--dataset", str(chain.description)]
    argv += ["--series", "mopping", "--out", str(out)]
    result = run(argv, capsys)
    assert_refused(result, "transform", chain.description, r"mopping.*front_edge_ltr", [out])
