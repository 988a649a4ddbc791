"""Report tables: the CSV's sidecar (CSVW) declares each column's datatype, unit and
description, the table kind and version and the provenance; reading checks it."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

from prosip.errors import InputFormatError, SchemaError
from prosip.io.csv_tables import read_csv_metadata, read_csv_table, write_csv_table
from prosip.io.provenance import make_provenance, read_provenance
from prosip.io.sidecar import sidecar_path
from prosip.tables.schemas import SCHEMAS, TableKind

SUMMARY = pd.DataFrame(
    {
        "method": ["prosip", "promp"],
        "series": ["ltr", "ltr"],
        "n_trials": [3, 3],
        "n_points": [300, 300],
        "log_lik": [12.5, 3.25],
        "rmse_xi": [0.001, 0.002],
        "rmse_d": [0.0005, 0.001],
        "rmse_q": [0.01, 0.02],
    }
)


def _written(tmp_path: Path) -> Path:
    (tmp_path / "rows.csv").write_text("method\nprosip\n")
    path = tmp_path / "model_evaluation.csv"
    made = make_provenance("report-model-evaluation", None, [tmp_path / "rows.csv"])
    write_csv_table(SUMMARY, path, TableKind.MODEL_SUMMARY, made, "%.6g")
    return path


def _edit_sidecar(path: Path, edit: dict[str, object]) -> None:
    sidecar = sidecar_path(path)
    value = json.loads(sidecar.read_text())
    sidecar.write_text(json.dumps(value | edit))


def test_the_sidecar_declares_every_columns_datatype_unit_and_description(
    tmp_path: Path,
) -> None:
    path = _written(tmp_path)
    assert sidecar_path(path).name == "model_evaluation.csv-metadata.json"
    metadata = read_csv_metadata(path)
    assert metadata is not None
    assert (metadata.schema.kind, metadata.schema.version) == ("model_summary", 2)
    schema = SCHEMAS[TableKind.MODEL_SUMMARY]
    assert [c.name for c in metadata.columns] == list(SUMMARY.columns)
    for column in metadata.columns:
        declared = schema.column(column.name)
        assert declared is not None
        assert (column.unit, column.description) == (declared.unit, declared.description)
    by_name = {c.name: c.datatype for c in metadata.columns}
    assert (by_name["method"], by_name["n_trials"], by_name["rmse_xi"]) == (
        "string",
        "integer",
        "double",
    )
    sidecar = json.loads(sidecar_path(path).read_text())
    assert sidecar["@context"] == "http://www.w3.org/ns/csvw" and sidecar["url"] == path.name


def test_the_provenance_of_a_report_table_is_read_from_its_sidecar(tmp_path: Path) -> None:
    path = _written(tmp_path)
    made = read_provenance(path)
    assert made is not None and made.stage == "report-model-evaluation"
    assert [f.path for f in made.inputs] == [(tmp_path / "rows.csv").name]
    assert len(made.settings_sha256) == 64


def test_a_report_table_reads_back_as_written(tmp_path: Path) -> None:
    table = read_csv_table(_written(tmp_path), ["method", "rmse_q"], "model_summary")
    pd.testing.assert_frame_equal(table, SUMMARY)


def test_a_report_table_of_another_kind_is_refused_naming_the_file(tmp_path: Path) -> None:
    path = _written(tmp_path)
    with pytest.raises(SchemaError) as error:
        read_csv_table(path, kind=TableKind.VALIDATION)
    assert str(error.value) == f"{path}: is a model_summary table, not a validation table"


def test_a_report_table_of_an_older_schema_version_is_refused(tmp_path: Path) -> None:
    path = _written(tmp_path)
    _edit_sidecar(path, {"prosip.schema": {"kind": "model_summary", "version": 1}})
    with pytest.raises(SchemaError, match="schema version 1 of the model_summary table; this "):
        read_csv_table(path, kind=TableKind.MODEL_SUMMARY)


def test_a_report_column_in_another_unit_is_refused_naming_the_column(tmp_path: Path) -> None:
    path = _written(tmp_path)
    sidecar = json.loads(sidecar_path(path).read_text())
    for column in sidecar["tableSchema"]["columns"]:
        if column["name"] == "rmse_d":
            column["schema:unitText"] = "mm"
    sidecar_path(path).write_text(json.dumps(sidecar))
    with pytest.raises(SchemaError) as error:
        read_csv_table(path, kind=TableKind.MODEL_SUMMARY)
    message = str(error.value)
    assert message.startswith(f"{path}: column 'rmse_d' of the model_summary table")
    assert "has unit 'mm'" in message and "its unit is 'm'" in message


def test_a_malformed_sidecar_is_a_schema_error_naming_the_sidecar(tmp_path: Path) -> None:
    path = _written(tmp_path)
    sidecar_path(path).write_text('{"tableSchema": 3}')
    with pytest.raises(SchemaError) as error:
        read_csv_table(path, kind=TableKind.MODEL_SUMMARY)
    assert str(error.value).startswith(f"{sidecar_path(path)}: not a prosip report table's")


def test_a_csv_without_sidecar_is_read_as_it_is(tmp_path: Path) -> None:
    path = tmp_path / "mine.csv"
    SUMMARY.to_csv(path, index=False)
    assert read_csv_metadata(path) is None and read_provenance(path) is None
    table = read_csv_table(path, ["method"], TableKind.MODEL_SUMMARY)
    assert list(table["method"]) == ["prosip", "promp"]


def test_an_empty_report_table_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "empty.csv"
    path.write_text("method,series\n")
    with pytest.raises(InputFormatError, match="the CSV table has no rows"):
        read_csv_table(path)
