"""Parquet tables with their schema, their provenance and a small JSON metadata record.

A table written with its kind carries that kind's declared schema (:mod:`prosip.io.arrow_schema`:
Arrow types, units, descriptions, kind and version) and, given one, its provenance
(:mod:`prosip.tables.provenance`) under the schema metadata key ``prosip.provenance``; the key
``prosip`` holds what the stage records for the next (sampling rate, object, ...). Written
atomically: a failed write leaves no file behind. Row groups hold at most
:data:`ROW_GROUP_ROWS` rows, with min/max statistics, so a reader of one series skips the
others'.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any, TypeVar

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from prosip.errors import InputFormatError
from prosip.io.arrow_schema import check_arrow_schema, with_schema
from prosip.io.atomic import atomic_path
from prosip.tables.metadata import TableMeta
from prosip.tables.provenance import PROVENANCE_KEY, Provenance, canonical_json
from prosip.tables.schemas import SCHEMAS, TableKind, require_columns

__all__ = ["META_KEY", "ROW_GROUP_ROWS", "read_table", "read_table_with_meta", "write_table"]

META_KEY = b"prosip"
"""The key of a Parquet file's schema metadata that holds the stage's metadata record."""

ROW_GROUP_ROWS = 1 << 16
"""Rows per row group: a few MB of a features table, many trials' worth."""

M = TypeVar("M")


def write_table(
    table: pd.DataFrame,
    path: str | Path,
    meta: TableMeta | None = None,
    *,
    kind: TableKind | None = None,
    provenance: Provenance | None = None,
    partitioning: Sequence[str] = (),
) -> None:
    """Write a table to Parquet with ``meta`` in its schema metadata (:mod:`prosip.tables.metadata`;
    none: an empty object).

    Args:
        kind: the table kind: its schema goes into the file (None: a table without one).
        provenance: what made it, stored with it.
        partitioning: the columns a partitioned dataset's folders name, which this file of it
            lacks (see :mod:`prosip.io.partitions`).
    """
    arrow = pa.Table.from_pandas(table, preserve_index=False)
    if kind is not None:
        arrow = with_schema(arrow, kind, partitioning)
    record = {} if meta is None else meta.to_json()
    merged = {**(arrow.schema.metadata or {}), META_KEY: json.dumps(record).encode()}
    if provenance is not None:
        merged[PROVENANCE_KEY.encode()] = canonical_json(provenance.to_json()).encode()
    with atomic_path(path) as tmp:
        pq.write_table(arrow.replace_schema_metadata(merged), tmp, row_group_size=ROW_GROUP_ROWS)


def read_table(
    path: str | Path, kind: TableKind | None = None, columns: Iterable[str] | None = None
) -> pd.DataFrame:
    """Read a table, checking it against the schema of its ``kind`` (see
    :data:`prosip.tables.schemas.SCHEMAS`): the schema stored in the file, if it has one (its
    kind, version, Arrow types and units), and the values.

    Args:
        kind: the table kind; None for a table without a schema (no checks).
        columns: the columns the reader needs (default: every column of the kind's schema).

    Raises:
        InputFormatError: the file is missing or a folder, not Parquet, has no rows, does not
            fit the kind's schema (a missing column, a wrong type, a non-finite or implausible
            value), lacks a required column, or its metadata record is not a JSON object;
            SchemaError (an InputFormatError): its stored schema is another kind's or
            version's, or a column's type or unit is not the declared one.
    """
    return _read(Path(path), kind, columns)[0]


def read_table_with_meta(
    path: str | Path,
    kind: TableKind | None,
    meta: Callable[[Any, Path], M],
    columns: Iterable[str] | None = None,
) -> tuple[pd.DataFrame, M]:
    """:func:`read_table`, and the table's metadata record read by ``meta`` (a ``from_json``
    of :mod:`prosip.tables.metadata`: the stored JSON object and the path).

    Raises:
        InputFormatError: as :func:`read_table`; naming the file and the key: the metadata
            lacks a key ``meta`` needs, or holds a value of another type.
    """
    path = Path(path)
    table, stored = _read(path, kind, columns)
    return table, meta(stored, path)


def _read(
    path: Path, kind: TableKind | None, columns: Iterable[str] | None
) -> tuple[pd.DataFrame, dict[str, Any]]:
    """The checked table and its metadata record as stored."""
    if not path.exists():
        raise InputFormatError("file not found", path=path)
    if not path.is_file():
        raise InputFormatError("is a folder, not a Parquet table", path=path)
    _check_parquet_file(path)
    try:
        arrow = pq.read_table(path)
        table = arrow.to_pandas()
        meta = json.loads((arrow.schema.metadata or {}).get(META_KEY, b"{}"))
    except (pa.ArrowException, OSError, ValueError) as err:
        reason = " ".join(str(err).replace(str(path), "the file").split())
        raise InputFormatError(f"not a readable Parquet table ({reason})", path=path) from err
    if kind is not None:
        check_arrow_schema(arrow.schema, kind, path)
        if table.empty:
            raise InputFormatError(f"the {kind} table has no rows", path=path)
        SCHEMAS[kind].check(table, path, columns)
    else:
        require_columns(table, columns or (), path)
    if not isinstance(meta, dict):
        raise InputFormatError("the table's prosip metadata is not a JSON object", path=path)
    return table, meta


def _check_parquet_file(path: Path) -> None:
    """Refuse an empty file, or one without Parquet's magic bytes at both ends (a file cut
    short, or another format under a .parquet name)."""
    size = path.stat().st_size
    if size == 0:
        raise InputFormatError("is empty (0 bytes), not a Parquet table", path=path)
    with path.open("rb") as stream:
        head = stream.read(4)
        stream.seek(max(size - 4, 0))
        tail = stream.read(4)
    if head != b"PAR1" or tail != b"PAR1":
        raise InputFormatError(
            "is not a Parquet table (no Parquet magic bytes at its start and end): it is cut "
            "short or in another format",
            path=path,
        )
