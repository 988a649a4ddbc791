"""Report tables: CSV files whose schema and provenance sit in a sidecar beside them.

A CSV file holds no metadata, so a report table's (``validation.csv``) is in
``validation.csv-metadata.json``, where the W3C's *CSV on the Web* recommendation (CSVW) looks
for the metadata of a table: a ``tableSchema`` with each column's name, datatype, description
(``dc:description``) and unit (``schema:unitText``), and, under the keys a Parquet table uses,
``prosip.schema`` (the table kind and its schema version) and ``prosip.provenance``. Reading a
report table checks its sidecar when it has one: a table of another kind or schema version, or
a column in another unit, is a one-line :class:`~prosip.errors.SchemaError`. A CSV without a
sidecar (a user's own) is read as it is.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from prosip.errors import InputFormatError, SchemaError
from prosip.io.arrow_schema import StoredSchema, expected_schema
from prosip.io.atomic import write_atomic
from prosip.io.sidecar import check_sidecar_free, sidecar_path
from prosip.tables.provenance import PROVENANCE_KEY, Provenance
from prosip.tables.schemas import SCHEMAS, TableKind, require_columns

__all__ = [
    "CSVW_TYPES",
    "CSV_SCHEMA_KEY",
    "CsvColumn",
    "CsvMetadata",
    "read_csv_metadata",
    "read_csv_table",
    "write_csv_table",
]

CSV_SCHEMA_KEY = "prosip.schema"
"""The key of a sidecar that holds the table kind and version (its provenance is under
:data:`~prosip.tables.provenance.PROVENANCE_KEY`)."""

CSVW_TYPES = {"float": "double", "int": "integer", "bool": "boolean", "str": "string"}
"""CSVW's datatype of a column of each declared kind."""


@dataclass(frozen=True)
class CsvColumn:
    """A column as a sidecar describes it: its name, CSVW datatype, unit and description."""

    name: str
    datatype: str
    unit: str
    description: str


@dataclass(frozen=True)
class CsvMetadata:
    """What a report table's sidecar says.

    Attributes:
        schema: its table kind and schema version.
        columns: its columns, in the order of the CSV's header.
        provenance: its provenance as stored (plain JSON values), None if it has none.
    """

    schema: StoredSchema
    columns: tuple[CsvColumn, ...]
    provenance: dict[str, Any] | None


def write_csv_table(
    table: pd.DataFrame,
    path: str | Path,
    kind: TableKind,
    provenance: Provenance,
    float_format: str,
) -> None:
    """Write ``table`` as a report table of ``kind`` to ``path`` (CSV, numbers as
    ``float_format``) and its schema and provenance to its sidecar, both atomically.

    Raises:
        OutputError: the sidecar's place holds a file prosip did not write.
    """
    schema = SCHEMAS[kind]
    columns = []
    for name in table.columns:
        declared = schema.column(str(name))
        column = {"name": str(name), "titles": str(name)}
        if declared is not None:
            column |= {
                "datatype": CSVW_TYPES[declared.kind],
                "dc:description": declared.description,
                "schema:unitText": declared.unit,
            }
        columns.append(column)
    sidecar = {
        "@context": "http://www.w3.org/ns/csvw",
        "url": Path(path).name,
        "dc:description": schema.description,
        "tableSchema": {"columns": columns},
        CSV_SCHEMA_KEY: {"kind": str(kind), "version": schema.version},
        PROVENANCE_KEY: provenance.to_json(),
    }
    text = json.dumps(sidecar, indent=1, allow_nan=False)
    check_sidecar_free(path, CSV_SCHEMA_KEY)
    write_atomic(path, lambda tmp: table.to_csv(tmp, index=False, float_format=float_format))
    write_atomic(sidecar_path(path), lambda tmp: tmp.write_text(text + "\n", "utf-8"))


def read_csv_metadata(path: str | Path) -> CsvMetadata | None:
    """The sidecar of the CSV table ``path``; None if it has none.

    Raises:
        SchemaError: naming the sidecar: not JSON, or without a well-formed table kind and
            version or column list.
    """
    sidecar = sidecar_path(path)
    if not sidecar.is_file():
        return None
    try:
        value = json.loads(sidecar.read_text(encoding="utf-8"))
        stored = value[CSV_SCHEMA_KEY]
        schema = StoredSchema(str(stored["kind"]), int(stored["version"]))
        columns = tuple(
            CsvColumn(
                str(c["name"]),
                str(c.get("datatype", "string")),
                str(c.get("schema:unitText", "")),
                str(c.get("dc:description", "")),
            )
            for c in value["tableSchema"]["columns"]
        )
        provenance = value.get(PROVENANCE_KEY)
    except (UnicodeDecodeError, ValueError, KeyError, TypeError, AttributeError) as error:
        raise SchemaError(
            f"not a prosip report table's metadata ({type(error).__name__}: {error})", path=sidecar
        ) from error
    return CsvMetadata(schema, columns, provenance if isinstance(provenance, dict) else None)


def read_csv_table(
    path: str | Path,
    columns: Iterable[str] = (),
    kind: TableKind | None = None,
    **options: Any,
) -> pd.DataFrame:
    """Read a report table (CSV) with at least one row and the ``columns``; ``options`` go to
    :func:`pandas.read_csv`. Given its ``kind``, a sidecar must say that kind, this prosip's
    schema version and the declared unit of every declared column.

    Raises:
        InputFormatError: the file is missing or a folder, not UTF-8 CSV, has no rows, or
            lacks a required column.
        SchemaError: its sidecar names another kind, another version or another unit.
    """
    path = Path(path)
    if not path.is_file():
        raise InputFormatError(
            "is a folder, not a CSV table" if path.is_dir() else "file not found", path=path
        )
    if kind is not None:
        _check_metadata(path, kind)
    try:
        table = pd.read_csv(path, **options)
    except (pd.errors.EmptyDataError, pd.errors.ParserError, UnicodeDecodeError) as err:
        reason = " ".join(str(err).split())
        raise InputFormatError(f"not a readable CSV table ({reason})", path=path) from err
    if table.empty:
        raise InputFormatError("the CSV table has no rows", path=path)
    require_columns(table, columns, path)
    return table


def _check_metadata(path: Path, kind: TableKind) -> None:
    """Refuse a report table whose sidecar is another kind's, version's or unit's."""
    metadata = read_csv_metadata(path)
    if metadata is None:
        return
    schema = expected_schema(metadata.schema, kind, path)
    for column in metadata.columns:
        declared = schema.column(column.name)
        if declared is not None and column.unit != declared.unit:
            raise SchemaError(
                f"column {column.name!r} of the {schema.kind} table (schema version "
                f"{schema.version}) has unit {column.unit!r} in {sidecar_path(path).name}; "
                f"its unit is {declared.unit!r} ({declared.description})",
                path=path,
            )
