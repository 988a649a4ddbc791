"""``prosip info``: the schema, units, schema version, settings and their hash, and every
source file with its checksum, of a table or a model file; one line for any other file."""

from __future__ import annotations

import hashlib
from pathlib import Path

import pandas as pd
import pytest

from prosip.cli import main
from prosip.io.provenance import read_provenance
from tests.chain import SERIES, TRIALS, Chain


def _info(path: Path, capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(["info", str(path)])
    out, err = capsys.readouterr()
    return code, out, err


def test_info_on_the_dataset_shows_units_version_settings_hash_and_every_source_export(
    chain: Chain, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = _info(chain.features, capsys)
    assert code == 0
    lines = out.splitlines()
    assert lines[0] == f"{chain.features}: dataset table, schema version 2"
    assert any(line.split()[:3] == ["d_z", "double", "m"] for line in lines)
    assert any(line.split()[:3] == ["phi", "double", "rad"] for line in lines)
    made = read_provenance(chain.features)
    assert made is not None
    assert f"settings sha256: {made.settings_sha256}" in lines
    shown = {line.split(": {")[0].strip() for line in lines if line.startswith("  ")}
    assert {"filter", "projection", "segmentation"} <= shown
    for trial in TRIALS:
        export = chain.export(trial)
        digest = hashlib.sha256(export.read_bytes()).hexdigest()
        shown = f"  demo/demos/{SERIES}/{trial}.csv  {export.stat().st_size} bytes  sha256 {digest}"
        assert shown in lines


def test_info_on_a_model_file_shows_its_arrays_and_what_it_was_trained_on(
    chain: Chain, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = _info(chain.models[0], capsys)
    assert code == 0
    assert out.startswith(f"{chain.models[0]}: prosip-submodel, format version 2")
    assert "made by: prosip train" in out and "\n  model: {" in out
    assert "  results/features.parquet  " in out
    assert any(line.split()[:2] == ["mu_z", "float64"] for line in out.splitlines())


def test_info_on_a_table_prosip_did_not_write_is_refused_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    own = tmp_path / "mine.parquet"
    pd.DataFrame({"x": [1.0]}).to_parquet(own)
    code, out, err = _info(own, capsys)
    assert (code, out) == (1, "")
    assert err == f"prosip info: error: {own}: is a Parquet table without prosip metadata (no " \
        "table kind, schema or provenance): no prosip stage wrote it\n"  # fmt: skip


def test_info_on_another_kind_of_file_is_refused_in_one_line(
    chain: Chain, capsys: pytest.CaptureFixture[str]
) -> None:
    code, _, err = _info(chain.path_file, capsys)
    assert code == 1 and err.count("\n") == 1
    assert "is not a prosip table (.parquet), report table (.csv with its" in err


def test_info_on_a_csv_without_its_sidecar_says_it_is_missing(
    chain: Chain, capsys: pytest.CaptureFixture[str]
) -> None:
    code, _, err = _info(chain.export(), capsys)
    assert code == 1 and err.count("\n") == 1
    assert f"{chain.export()}: is a CSV table without its sidecar trial_00.csv-metadata.json" in err


def test_info_on_a_report_table_shows_its_columns_units_and_provenance(
    chain: Chain, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = _info(chain.evaluation, capsys)
    assert code == 0
    lines = out.splitlines()
    assert lines[:2] == [f"{chain.evaluation}: evaluation table, schema version 2", "rows: 1"]
    assert any(line.split()[:3] == ["pos_err_median_mm", "double", "mm"] for line in lines)
    assert "made by: prosip evaluate" in out and "  results/motion.parquet  " in out


def test_info_on_a_validation_record_shows_its_keys_and_provenance(
    chain: Chain, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = _info(chain.simulation, capsys)
    assert code == 0
    assert out.startswith(f"{chain.simulation}: JSON record\n")
    assert any(line.split()[:2] == ["contact_fraction", "float"] for line in out.splitlines())
    assert "made by: prosip simulate" in out and "  results/trajectory.parquet  " in out


def test_info_on_a_curvature_file_shows_the_mesh_it_was_computed_on(
    chain: Chain, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = _info(chain.surface, capsys)
    assert code == 0
    assert out.startswith(f"{chain.surface}: array file, format version none stored")
    assert "made by: prosip surface" in out and "  demo/objects/sink_a.ply  " in out
