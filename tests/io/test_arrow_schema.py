"""The schema of a table kind in its Parquet file: written with every table, checked on read.
A table of another kind or schema version, or with a column of another type or unit, is refused
in one line naming the file and the column; a table from elsewhere is read by its values."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from prosip.cli import main
from prosip.errors import InputFormatError, SchemaError
from prosip.io.arrow_schema import SCHEMA_KEY
from prosip.io.tables import read_table, write_table
from prosip.tables.schemas import SCHEMAS, TableKind
from tests.model.synthetic_demos import synthetic_frame

VERSION = SCHEMAS[TableKind.FEATURES].version


def _features(path: Path, kind: TableKind = TableKind.FEATURES) -> Path:
    write_table(synthetic_frame(seed=4, trials_per_series=(1,), n_points=20), path, kind=kind)
    return path


def _rewritten(path: Path, field: str | None = None, **record: object) -> Path:
    """The file at ``path`` with its ``prosip.schema`` record updated by ``record``, and the
    unit of column ``field`` (if given) made ``mm``."""
    table = pq.read_table(path)
    schema = table.schema
    if field is not None:
        index = schema.get_field_index(field)
        metadata = {**(schema.field(index).metadata or {}), b"unit": b"mm"}
        schema = schema.set(index, schema.field(index).with_metadata(metadata))
    stored = {**json.loads(schema.metadata[SCHEMA_KEY]), **record}
    schema = schema.with_metadata({**schema.metadata, SCHEMA_KEY: json.dumps(stored).encode()})
    pq.write_table(table.cast(schema), path)
    return path


def _refused(path: Path, kind: TableKind) -> str:
    with pytest.raises(SchemaError) as refused:
        read_table(path, kind)
    message = str(refused.value)
    assert "\n" not in message and message.startswith(f"{path}: ")
    return message


def test_each_declared_column_is_stored_with_its_type_unit_and_description(
    tmp_path: Path,
) -> None:
    schema = pq.read_schema(_features(tmp_path / "features.parquet"))
    assert json.loads(schema.metadata[SCHEMA_KEY]) == {"kind": "features", "version": VERSION}
    d_z, phi, series = (schema.field(name) for name in ("d_z", "phi", "series"))
    assert (d_z.type, d_z.metadata[b"unit"]) == (pa.float64(), b"m")
    assert (phi.type, phi.metadata[b"unit"]) == (pa.float64(), b"rad")
    assert series.type == pa.string() and series.metadata[b"unit"] == b""
    assert schema.field("sample").type == pa.int64()
    assert b"contact frame C" in schema.field("d_x").metadata[b"description"]


def test_a_table_of_the_previous_schema_version_is_refused_in_one_line(tmp_path: Path) -> None:
    old = _rewritten(_features(tmp_path / "old.parquet"), version=VERSION - 1)
    message = _refused(old, TableKind.FEATURES)
    assert f"schema version {VERSION - 1} of the features table" in message
    assert f"reads version {VERSION}" in message and "run its stage again" in message


def test_a_table_of_a_newer_schema_version_asks_for_a_newer_prosip(tmp_path: Path) -> None:
    new = _rewritten(_features(tmp_path / "new.parquet"), version=VERSION + 1)
    assert "upgrade prosip" in _refused(new, TableKind.FEATURES)


def test_a_column_whose_unit_metadata_is_wrong_is_refused_naming_it(tmp_path: Path) -> None:
    millimetres = _rewritten(_features(tmp_path / "mm.parquet"), field="d_z")
    message = _refused(millimetres, TableKind.FEATURES)
    assert "column 'd_z' of the features table" in message
    assert "unit 'mm' in its field metadata; its unit is 'm'" in message


def test_a_column_stored_as_another_arrow_type_is_refused_naming_it(tmp_path: Path) -> None:
    path = _features(tmp_path / "float32.parquet")
    table = pq.read_table(path)
    index = table.schema.get_field_index("kappa1")
    narrow = table.schema.set(index, table.schema.field(index).with_type(pa.float32()))
    pq.write_table(table.cast(narrow), path)
    assert "column 'kappa1' of the features table (schema version 2) is stored as float" in (
        _refused(path, TableKind.FEATURES)
    )


def test_a_table_of_another_kind_is_refused(tmp_path: Path) -> None:
    path = _features(tmp_path / "features.parquet")
    assert _refused(path, TableKind.PATH) == f"{path}: is a features table, not a path table"


def test_the_dataset_is_read_where_a_features_table_is_asked_for_not_the_reverse(
    tmp_path: Path,
) -> None:
    dataset = _features(tmp_path / "dataset.parquet", kind=TableKind.DATASET)
    assert len(read_table(dataset, TableKind.FEATURES)) == 20
    trial = _features(tmp_path / "trial.parquet")
    assert "is a features table, not a dataset table" in _refused(trial, TableKind.DATASET)


def test_a_missing_column_is_named_with_the_file(tmp_path: Path) -> None:
    path = tmp_path / "features.parquet"
    table = synthetic_frame(seed=4, trials_per_series=(1,), n_points=20).drop(columns="phi")
    write_table(table, path, kind=TableKind.FEATURES)
    with pytest.raises(InputFormatError, match=rf"^{path}: is not a features table: missing co"):
        read_table(path, TableKind.FEATURES)


def test_a_users_own_table_without_prosip_metadata_is_read_by_its_values(tmp_path: Path) -> None:
    own = tmp_path / "mine.parquet"
    table = synthetic_frame(seed=4, trials_per_series=(1,), n_points=20)
    table.to_parquet(own)
    read = read_table(own, TableKind.FEATURES)
    pd.testing.assert_frame_equal(read, table, check_dtype=False)
    table.assign(d_z=table["d_z"] * 1000).to_parquet(own)  # millimetres: its values tell
    with pytest.raises(InputFormatError, match=r"column 'd_z' .* outside \[-0.1, 0.1\] m"):
        read_table(own, TableKind.FEATURES)


def test_train_refuses_a_dataset_of_the_previous_schema_version_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    dataset = _features(tmp_path / "old.parquet", kind=TableKind.DATASET)
    old = _rewritten(dataset, version=VERSION - 1)
    out = tmp_path / "all.npz"
    assert main(["train", "--features", str(old), "--series", "all", "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert err.startswith(f"prosip train: error: {old}: was written with schema version 1")
    assert not out.exists()
