"""Records: arrays with a checksummed JSON sidecar, written together or not at all."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import prosip
from prosip.errors import InputFormatError
from prosip.io.record import RecordFormat, read_record, write_record
from prosip.io.sidecar import sidecar_path

KIND = RecordFormat("test-record", 2, "test record", ("a", "b"))


def test_a_record_round_trips_with_its_description_in_order(tmp_path: Path) -> None:
    arrays = {"b": np.eye(2), "a": np.arange(3.0)}
    path = write_record(tmp_path / "r.npz", KIND, arrays, {"note": "x", "n": 3})
    meta, back = read_record(path, KIND)
    assert list(meta) == ["format", "format_version", "prosip_version", "note", "n", "arrays"]
    assert (meta["format"], meta["format_version"]) == ("test-record", 2)
    assert meta["prosip_version"] == prosip.__version__
    assert list(back) == ["a", "b"]
    np.testing.assert_array_equal(back["b"], np.eye(2))


def test_a_sidecar_of_another_record_is_refused(tmp_path: Path) -> None:
    path = write_record(tmp_path / "r.npz", KIND, {"a": np.ones(1), "b": np.ones(1)}, {})
    other = write_record(tmp_path / "o.npz", KIND, {"a": np.zeros(1), "b": np.ones(1)}, {})
    sidecar_path(path).write_text(sidecar_path(other).read_text())
    with pytest.raises(InputFormatError, match="SHA-256 differs"):
        read_record(path, KIND)


def test_an_older_reader_refuses_a_newer_version(tmp_path: Path) -> None:
    path = write_record(tmp_path / "r.npz", KIND, {"a": np.ones(1), "b": np.ones(1)}, {})
    older = RecordFormat("test-record", 1, "test record", ("a", "b"))
    with pytest.raises(InputFormatError, match=r"format version 2 .* up to 1: upgrade"):
        read_record(path, older)
    assert json.loads(sidecar_path(path).read_text())["format_version"] == 2


def test_a_record_s_sidecar_is_named_by_the_csvw_rule_of_a_report_table(tmp_path: Path) -> None:
    path = write_record(tmp_path / "0.npz", KIND, {"a": np.ones(1), "b": np.ones(1)}, {})
    assert sorted(p.name for p in tmp_path.iterdir()) == ["0.npz", "0.npz-metadata.json"]
    assert sidecar_path(path) == tmp_path / "0.npz-metadata.json"
    assert sidecar_path("report/validation.csv") == Path("report/validation.csv-metadata.json")
