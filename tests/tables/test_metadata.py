"""Stage metadata: each family's dataclass writes the JSON object the stages always wrote (the
same keys in the same order, the same values) and reads it back equal; a missing key or a value
of another type is one line naming the file and the key."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from prosip.errors import InputFormatError
from prosip.tables.metadata import (
    ConditionedMeta,
    Conditioning,
    ContactTimes,
    DatasetMeta,
    ObjectTrialMeta,
    PathMeta,
    RunMeta,
    TrackedBody,
    TrajectoryMeta,
    TrialMeta,
    motion_meta_from_json,
)

FILE = Path("results/demo/demos/ltr/t01/projected.parquet")

EXPORTED = TrialMeta(240.0, TrackedBody("sponge", "data/demo/demos/ltr/t01.csv"))
TRUTH = TrialMeta(240.0, ContactTimes(0.8125, 4.25))
PATH = PathMeta("data/demo/paths/sink_b/front.yaml", "front_edge_ltr", (0.0004, 0.00125))
CONDITIONED = ConditionedMeta.on(
    PATH,
    Conditioning(
        series=("front_edge_ltr", "front_edge_rtl"),
        aggregation="intent",
        used=("all", "front_edge_ltr"),
        features="mean",
        curvature="tool",
        in_range_fraction=(1.0, 0.75, 0.5),
        extrapolated_fraction=0.125,
    ),
)
RATIOS = {"velocity": 0.5, "acceleration": 0.25, "torque": 0.125, "tcp_speed": 1.0}

# Each record as the stages wrote it before it was typed (cli/dataset.py, paths.py, model.py,
# robot.py and synth.py of 57650ce): the dataclass must write exactly this.
CASES: list[tuple[str, Any, Callable[[Any, Path], Any], dict[str, Any]]] = [
    ("raw", EXPORTED, TrialMeta.from_json,
     {"rate_hz": 240.0, "rigid_body": "sponge", "source": "data/demo/demos/ltr/t01.csv"}),
    ("truth", TRUTH, TrialMeta.from_json, {"rate_hz": 240.0, "t_touch": 0.8125, "t_leave": 4.25}),
    ("segmented", ObjectTrialMeta(EXPORTED, "sink_a", "ab12"), ObjectTrialMeta.from_json,
     {"rate_hz": 240.0, "rigid_body": "sponge", "source": "data/demo/demos/ltr/t01.csv",
      "object": "sink_a", "mesh": "ab12"}),
    ("reference_segmented", ObjectTrialMeta(TRUTH, "sink_a", "ab12"), ObjectTrialMeta.from_json,
     {"rate_hz": 240.0, "t_touch": 0.8125, "t_leave": 4.25, "object": "sink_a", "mesh": "ab12"}),
    ("dataset", DatasetMeta(12), DatasetMeta.from_json, {"trials": 12}),
    ("path", PATH, PathMeta.from_json,
     {"path_file": PATH.path_file, "series": "front_edge_ltr",
      "snap_distances": [0.0004, 0.00125]}),
    ("baseline_motion", PATH, motion_meta_from_json, PATH.to_json()),
    ("conditioned_motion", CONDITIONED, motion_meta_from_json,
     {"path_file": PATH.path_file, "series": ["front_edge_ltr", "front_edge_rtl"],
      "snap_distances": [0.0004, 0.00125], "aggregation": "intent",
      "used": ["all", "front_edge_ltr"], "features": "mean", "curvature": "tool",
      "in_range_fraction": [1.0, 0.75, 0.5], "extrapolated_fraction": 0.125}),
    ("trajectory", TrajectoryMeta(CONDITIONED, "sink_b", "m.parquet", 0.05, 500.0, RATIOS),
     TrajectoryMeta.from_json,
     {**CONDITIONED.to_json(), "object": "sink_b", "motion": "m.parquet", "tcp_speed": 0.05,
      "rate_hz": 500.0, "limit_ratios": RATIOS}),
    ("baseline_trajectory", TrajectoryMeta(PATH, "sink_b", "m.parquet", 0.05, 500.0, RATIOS),
     TrajectoryMeta.from_json,
     {**PATH.to_json(), "object": "sink_b", "motion": "m.parquet", "tcp_speed": 0.05,
      "rate_hz": 500.0, "limit_ratios": RATIOS}),
    ("run", RunMeta("sink_b", "front", "t.parquet", ((0.1, 0.2, 0.0), (0.1, 0.2125, 0.0)),
                    (0, 3)), RunMeta.from_json,
     {"object": "sink_b", "path": "front", "trajectory": "t.parquet",
      "cleaned_points": [[0.1, 0.2, 0.0], [0.1, 0.2125, 0.0]], "cleaned_steps": [0, 3]}),
]  # fmt: skip


@pytest.mark.parametrize(
    ("meta", "read", "stored"), [c[1:] for c in CASES], ids=[c[0] for c in CASES]
)
def test_metadata_writes_the_json_of_before_and_reads_it_back_equal(
    meta: Any, read: Callable[[Any, Path], Any], stored: dict[str, Any]
) -> None:
    text = json.dumps(meta.to_json())
    assert text == json.dumps(stored)  # the same keys, order and values: the same bytes
    assert read(json.loads(text), FILE) == meta


def test_an_integer_stored_where_a_number_is_asked_for_is_written_back_as_stored() -> None:
    read = TrialMeta.from_json({"rate_hz": 240, "t_touch": 1, "t_leave": 2.5}, FILE)
    assert json.dumps(read.to_json()) == '{"rate_hz": 240, "t_touch": 1, "t_leave": 2.5}'


def test_keys_a_family_does_not_know_are_ignored_on_read() -> None:
    stored = {**EXPORTED.to_json(), "note": "written by a newer prosip"}
    assert TrialMeta.from_json(stored, FILE) == EXPORTED


REFUSED: list[tuple[str, Callable[[Any, Path], Any], dict[str, Any], str]] = [
    ("no_mesh", ObjectTrialMeta.from_json,
     {"rate_hz": 240.0, "rigid_body": "b", "source": "x.csv", "object": "sink_a"},
     "its prosip metadata lacks the key 'mesh'"),
    ("no_rate", TrialMeta.from_json, {"rigid_body": "b", "source": "x.csv"},
     "its prosip metadata lacks the key 'rate_hz'"),
    ("rate_as_text", TrialMeta.from_json, {"rate_hz": "240", "t_touch": 0, "t_leave": 1},
     "its prosip metadata 'rate_hz' is '240'; it must be a number"),
    ("neither_export_nor_truth", TrialMeta.from_json, {"rate_hz": 240.0},
     "its prosip metadata lacks the key 't_touch'"),
    ("trials_as_float", DatasetMeta.from_json, {"trials": 2.5},
     "its prosip metadata 'trials' is 2.5; it must be an integer"),
    ("series_of_numbers", ConditionedMeta.from_json, {**CONDITIONED.to_json(), "series": [1, 2]},
     "its prosip metadata 'series' is [1, 2]; it must be a list of strings"),
    ("ratio_as_text", TrajectoryMeta.from_json,
     {**PATH.to_json(), "object": "o", "motion": "m", "tcp_speed": 0.05, "rate_hz": 500.0,
      "limit_ratios": {"velocity": "high"}},
     "its prosip metadata 'limit_ratios' is {'velocity': 'high'}; it must be an object of "
     "numbers"),
    ("cleaned_points_missing", RunMeta.from_json, {"object": "o", "path": "p", "trajectory": "t"},
     "its prosip metadata lacks the key 'cleaned_points'"),
    ("cleaned_point_of_two", RunMeta.from_json,
     {"object": "o", "path": "p", "trajectory": "t", "cleaned_points": [[0.1, 0.2]],
      "cleaned_steps": [0]},
     "its prosip metadata 'cleaned_points' is [[0.1, 0.2]]; it must be a list of [x, y, z] "
     "number triples"),
    ("not_an_object", PathMeta.from_json, ["path_file"],
     "its prosip metadata is not a JSON object"),
]  # fmt: skip


@pytest.mark.parametrize(
    ("read", "stored", "fault"), [r[1:] for r in REFUSED], ids=[r[0] for r in REFUSED]
)
def test_a_missing_key_or_a_value_of_another_type_is_one_line_naming_file_and_key(
    read: Callable[[Any, Path], Any], stored: Any, fault: str
) -> None:
    with pytest.raises(InputFormatError) as refused:
        read(stored, FILE)
    assert str(refused.value) == f"{FILE}: {fault}"
