"""Every table of a finished run (the small chain, tests/chain.py) carries its kind's schema
(each column's Arrow type, unit and description, the kind and version) and its provenance
(settings and their hash; inputs and sources that are on disk with the recorded size and
SHA-256), and so does every model file."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import pandas as pd
import pytest

from prosip.cli import main
from prosip.io.fileinfo import describe_file
from prosip.io.provenance import recorded_path
from prosip.model.evaluation import per_series
from prosip.tables.provenance import FileRecord
from prosip.tables.schemas import SCHEMAS, TableKind
from tests.chain import Chain, ok


def _kind(path: Path, chain: Chain) -> str:
    """The table kind a file of the chain must be, by where it is."""
    if path.is_relative_to(chain.data / "truth"):
        return "truth"
    if path == chain.features or path.is_relative_to(chain.by_trial):
        return "dataset"
    if path == chain.simulation_run:
        return "run"
    if path.parent.parent.parent == chain.results:  # <series>/<trial>/<stage>.parquet
        return path.stem
    return path.stem  # path, motion, trajectory


def _tables(chain: Chain) -> list[Path]:
    return sorted([*chain.results.rglob("*.parquet"), *chain.data.rglob("*.parquet")])


def _on_disk(record: FileRecord, chain: Chain) -> None:
    """The file a record names (relative to the chain's folder, where it ran) has its size
    and checksum."""
    path = chain.data.parent / record.path
    assert path.stat().st_size == record.size, record.path
    assert hashlib.sha256(path.read_bytes()).hexdigest() == record.sha256, record.path


def test_the_chain_writes_a_parquet_table_of_every_kind(chain: Chain) -> None:
    kinds = {_kind(path, chain) for path in _tables(chain)}
    assert kinds == {kind for kind, schema in SCHEMAS.items() if schema.stored_as == "parquet"}


def test_a_report_tables_columns_are_those_its_schema_declares(chain: Chain) -> None:
    columns = pd.read_csv(chain.evaluation).columns
    assert [str(c) for c in columns] == [c.name for c in SCHEMAS[TableKind.EVALUATION].columns]


@pytest.mark.parametrize("which", ["tables", "models"])
def test_every_table_and_model_file_carries_its_schema_and_provenance(
    chain: Chain, which: str
) -> None:
    files = _tables(chain) if which == "tables" else [*chain.models, chain.surface]
    assert len(files) >= (20 if which == "tables" else 3)
    for path in files:
        info = describe_file(path)
        if which == "tables":
            kind = _kind(path, chain)
            schema = SCHEMAS[kind]
            assert (info.what, info.version) == (f"{kind} table", schema.version), path
            for field in info.fields:
                declared = schema.column(field.name)
                assert declared is not None, f"{path}: undeclared column {field.name}"
                assert (field.unit, field.description) == (declared.unit, declared.description)
        made = info.provenance
        assert made is not None, path
        assert len(made.settings_sha256) == 64
        assert made.inputs or made.stage == "synth", path
        for record in (*made.inputs, *made.sources):
            _on_disk(record, chain)


def test_the_datasets_sources_are_the_exports_the_description_and_the_mesh(
    chain: Chain,
) -> None:
    made = describe_file(chain.features).provenance
    assert made is not None
    assert [f.path for f in made.sources] == [
        "demo/dataset.yaml",
        "demo/demos/front_edge_ltr/trial_00.csv",
        "demo/demos/front_edge_ltr/trial_00.ft.csv",
        "demo/demos/front_edge_ltr/trial_01.csv",
        "demo/demos/front_edge_ltr/trial_01.ft.csv",
        "demo/objects/sink_a.ply",
    ]
    assert set(made.settings) == {"filter", "segmentation", "projection", "surface"}


def test_the_report_table_and_the_validation_record_carry_their_provenance(
    chain: Chain,
) -> None:
    table, record = describe_file(chain.evaluation), describe_file(chain.simulation)
    assert (table.what, table.version) == (
        "evaluation table",
        SCHEMAS[TableKind.EVALUATION].version,
    )
    assert [f.name for f in table.fields] == [c.name for c in SCHEMAS[TableKind.EVALUATION].columns]
    assert all(f.description for f in table.fields)
    for made in (table.provenance, record.provenance):
        assert made is not None and len(made.settings_sha256) == 64
        for file in (*made.inputs, *made.sources):
            _on_disk(file, chain)
    assert table.provenance is not None and record.provenance is not None
    assert "demo/objects/sink_a.ply" in {f.path for f in table.provenance.sources}
    assert "simulation" in record.provenance.settings


def test_the_validation_report_has_the_columns_its_schema_declares(
    chain: Chain, tmp_path: Path
) -> None:
    out, markdown = tmp_path / "validation.csv", tmp_path / "validation.md"
    ok("report-validation", str(chain.simulation), "--out", str(out), "--markdown", str(markdown))
    declared = [c.name for c in SCHEMAS[TableKind.VALIDATION].columns]
    assert [str(c) for c in pd.read_csv(out).columns] == declared
    made = describe_file(out).provenance
    assert made is not None and [f.path for f in made.inputs] == [recorded_path(chain.simulation)]
    footer = markdown.read_text().splitlines()[-1]
    assert footer.startswith("Made by `prosip report-validation` (prosip ")
    assert f"settings SHA-256 {made.settings_sha256[:16]}" in footer
    assert "`validation.csv-metadata.json`" in footer


def test_the_model_evaluation_summary_has_the_columns_its_schema_declares() -> None:
    names = [c.name for c in SCHEMAS[TableKind.MODEL_EVALUATION].columns]
    rows = pd.DataFrame([["prosip", "ltr", "t1", 10, -1.0, 0.1, 0.1, 0.1, 2.0]], columns=names)
    summary = [c.name for c in SCHEMAS[TableKind.MODEL_SUMMARY].columns]
    assert [str(c) for c in per_series(rows).columns] == summary


def test_the_summary_prints_each_paths_share_outside_the_training_range(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out, markdown = tmp_path / "validation.csv", tmp_path / "validation.md"
    ok("report-validation", str(chain.simulation), "--out", str(out), "--markdown", str(markdown))
    fraction = float(pd.read_csv(out)["out_of_range"].iloc[0])
    capsys.readouterr()
    ok("summary", str(out))
    printed = capsys.readouterr().out.splitlines()
    assert printed[0].endswith(f"simulated paths meet every target ({out})")
    assert (
        printed[1].startswith("  sink_a/")
        and f"{fraction:.0%} outside the training range" in (printed[1])
    )


def test_a_failed_path_is_a_row_with_its_error_and_no_measures(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    failure = tmp_path / "failed.json"
    error = "prosip plan: error: the path is out of reach"
    failure.write_text(json.dumps({"object": "sink_b", "path": "far", "failure": error}))
    out, markdown = tmp_path / "validation.csv", tmp_path / "validation.md"
    runs = [str(chain.simulation), str(failure)]
    ok("report-validation", *runs, "--out", str(out), "--markdown", str(markdown))
    table = pd.read_csv(out, keep_default_na=False, na_values=[""])
    assert table["failure"].fillna("").tolist() == ["", error]
    assert table.loc[1, ["duration_s", "mean_force_n"]].isna().all()
    assert table.loc[0, "duration_s"] > 0
    ok("info", "--verify", str(out))
    capsys.readouterr()
    ok("summary", str(out))
    printed = capsys.readouterr().out.splitlines()
    met = int(table.loc[0, "shortfall"] == "")
    assert printed[0].startswith(f"{met} of 2 simulated paths meet every target; 1 failed (below)")
    assert printed[2] == f"  sink_b/far: failed: {error}"


def test_a_failure_record_without_its_path_is_refused(chain: Chain, tmp_path: Path) -> None:
    failure = tmp_path / "failed.json"
    failure.write_text(json.dumps({"object": "sink_b", "failure": "prosip plan: error: x"}))
    out, markdown = tmp_path / "validation.csv", tmp_path / "validation.md"
    run = ["report-validation", str(failure), "--out", str(out), "--markdown", str(markdown)]
    assert main(run) == 1 and not out.exists()
