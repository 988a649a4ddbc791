"""The JSON record of the validation metrics: a lossless round trip, and strict keys."""

from __future__ import annotations

import json

import pytest

from prosip.errors import InputFormatError
from prosip.sim.metrics import metrics_from_record, record_from_metrics
from tests.sim.examples import clean_metrics


def test_the_record_survives_a_json_round_trip_unchanged() -> None:
    metrics = clean_metrics(
        mujoco_warnings={"mjWARN_BADQACC": 2},
        link_object_hits=3,
        link_object_hit_first_s=1.25,
        link_object_hit_links=["iiwa_link_4"],
    )
    text = json.dumps(record_from_metrics(metrics))
    assert metrics_from_record(json.loads(text)) == metrics


def test_the_record_has_one_key_per_field_in_field_order() -> None:
    record = record_from_metrics(clean_metrics())
    assert len(record) == 47
    assert list(record)[:4] == ["duration_s", "steps", "timestep_s", "contact_fraction"]


def test_a_record_with_missing_and_unknown_keys_is_refused_naming_them_and_the_file() -> None:
    record = record_from_metrics(clean_metrics())
    del record["mean_force_n"], record["realtime_factor"]
    record["normal_force_mean_N"] = 1.0
    message = (
        r"runs/a\.json: validation metrics: missing mean_force_n, realtime_factor; "
        r"unknown normal_force_mean_N \(expected the keys duration_s, steps, "
    )
    with pytest.raises(InputFormatError, match=message):
        metrics_from_record(record, source="runs/a.json")
