"""A table kind's declared schema (:data:`prosip.tables.schemas.SCHEMAS`) in Arrow: written into
a Parquet file's fields and schema metadata, and checked against them on read.

Each declared column's field carries its ``unit`` and ``description`` in the field metadata
and is stored as its declared Arrow type; the schema metadata key ``prosip.schema`` holds the
table kind, the schema version and, for a file of a partitioned dataset, the columns its
folders name. A file without that key (a table from elsewhere, or from a prosip before schema
version 2) has no stored schema to check: its values are checked as any table's.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import pyarrow as pa

from prosip.errors import SchemaError
from prosip.tables.schemas import SCHEMAS, Column, TableKind, TableSchema, table_kind

__all__ = [
    "SCHEMA_KEY",
    "StoredSchema",
    "check_arrow_schema",
    "expected_schema",
    "stored_schema",
    "with_schema",
]

SCHEMA_KEY = b"prosip.schema"
"""The key of a Parquet file's schema metadata that names its table kind and schema version."""

UNIT, DESCRIPTION = b"unit", b"description"
"""The keys of a field's metadata."""

_STRINGS = (pa.string(), pa.large_string())


@dataclass(frozen=True)
class StoredSchema:
    """What a file's ``prosip.schema`` metadata says.

    Attributes:
        kind: the table kind's name as stored (one of :class:`TableKind`'s values in a file
            this prosip can read).
        version: the schema version it was written with.
        partitioning: the columns its folders name (``series``, ``trial``), for a file of a
            partitioned dataset; empty for a whole table.
    """

    kind: str
    version: int
    partitioning: tuple[str, ...] = ()


def with_schema(arrow: pa.Table, kind: TableKind, partitioning: Sequence[str] = ()) -> pa.Table:
    """``arrow`` with the schema of ``kind``: each declared column as its declared Arrow type
    (an integer or a narrower float widened, a large string as a string) with its unit and
    description, and the ``prosip.schema`` metadata. Undeclared columns are kept as they are."""
    schema = SCHEMAS[kind]
    fields, columns = [], []
    for field, values in zip(arrow.schema, arrow.columns, strict=True):
        declared = schema.column(field.name)
        if declared is not None:
            values = _cast(values, pa.type_for_alias(declared.arrow_type))
            field = pa.field(field.name, values.type, field.nullable, _field_metadata(declared))
        fields.append(field)
        columns.append(values)
    record: dict[str, object] = {"kind": str(kind), "version": schema.version}
    if partitioning:
        record["partitioning"] = list(partitioning)
    metadata = {**(arrow.schema.metadata or {}), SCHEMA_KEY: json.dumps(record).encode()}
    return pa.Table.from_arrays(columns, schema=pa.schema(fields, metadata=metadata))


def _field_metadata(column: Column) -> dict[bytes, bytes]:
    return {UNIT: column.unit.encode(), DESCRIPTION: column.description.encode()}


def _cast(values: pa.ChunkedArray, target: pa.DataType) -> pa.ChunkedArray:
    """``values`` as ``target`` where that loses nothing; as they are otherwise (the reader
    then names the column and its type)."""
    if values.type == target:
        return values
    try:
        return values.cast(target, safe=True)
    except (pa.ArrowInvalid, pa.ArrowNotImplementedError):
        return values


def stored_schema(schema: pa.Schema, path: str | Path) -> StoredSchema | None:
    """The ``prosip.schema`` record of a file's Arrow schema, None if it has none.

    Raises:
        SchemaError: naming ``path``: the record is malformed.
    """
    raw = (schema.metadata or {}).get(SCHEMA_KEY)
    if raw is None:
        return None
    try:
        record = json.loads(raw)
        return StoredSchema(
            str(record["kind"]), int(record["version"]), tuple(record.get("partitioning", ()))
        )
    except (ValueError, KeyError, TypeError) as error:
        raise SchemaError(
            f"its prosip.schema metadata is malformed ({error})", path=path
        ) from error


def check_arrow_schema(schema: pa.Schema, kind: TableKind, path: str | Path) -> None:
    """Refuse a file whose stored schema is not that of ``kind`` at this prosip's version.

    A file without a stored schema passes (see the module docstring).

    Raises:
        SchemaError: one line naming ``path`` and the column: a table of another kind, of an
            older or a newer schema version, a declared column of another Arrow type or unit.
    """
    stored = stored_schema(schema, path)
    if stored is None:
        return
    expected = expected_schema(stored, kind, path)
    for field in schema:
        declared = expected.column(field.name)
        if declared is not None:
            _check_field(field, declared, expected, path)


def expected_schema(stored: StoredSchema, kind: TableKind, path: str | Path) -> TableSchema:
    """The schema a file of stored schema ``stored`` is read with where a ``kind`` table is
    asked for.

    Raises:
        SchemaError: naming ``path``: a table of another kind, or of another schema version
            than this prosip's (saying what to do).
    """
    known = table_kind(stored.kind)
    expected = None if known is None else SCHEMAS[known]
    if expected is None or not expected.serves_as(kind):
        raise SchemaError(f"is a {stored.kind} table, not a {kind} table", path=path)
    if stored.version == expected.version:
        return expected
    remedy = (
        "make it again with this prosip (run its stage again)"
        if stored.version < expected.version
        else "upgrade prosip to read it"
    )
    raise SchemaError(
        f"was written with schema version {stored.version} of the {expected.kind} table; this "
        f"prosip reads version {expected.version}: {remedy}",
        path=path,
    )


def _check_field(field: pa.Field, column: Column, schema: TableSchema, path: str | Path) -> None:
    """The stored type and unit of one declared column."""
    target = pa.type_for_alias(column.arrow_type)
    allowed = _STRINGS if target in _STRINGS else (target,)
    where = f"column {field.name!r} of the {schema.kind} table (schema version {schema.version})"
    if field.type not in allowed:
        raise SchemaError(
            f"{where} is stored as {field.type}; it must be {target} ({column.description})",
            path=path,
        )
    unit = (field.metadata or {}).get(UNIT)
    if unit is None or unit.decode(errors="replace") != column.unit:
        found = "no unit" if unit is None else f"unit {unit.decode(errors='replace')!r}"
        raise SchemaError(
            f"{where} has {found} in its field metadata; its unit is {column.unit!r} "
            f"({column.description})",
            path=path,
        )
