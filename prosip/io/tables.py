"""Parquet tables with a small JSON metadata record (sampling rate, provenance).

Written atomically: a failed write leaves no file behind.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from prosip.errors import InputFormatError
from prosip.io.atomic import atomic_path
from prosip.tables.schemas import SCHEMAS, require_columns

__all__ = ["read_csv_table", "read_table", "write_table"]

_META_KEY = b"prosip"


def write_table(
    table: pd.DataFrame, path: str | Path, meta: Mapping[str, Any] | None = None
) -> None:
    """Write a table to Parquet with ``meta`` (JSON-serialisable) in its schema metadata."""
    arrow = pa.Table.from_pandas(table, preserve_index=False)
    merged = {**(arrow.schema.metadata or {}), _META_KEY: json.dumps(dict(meta or {})).encode()}
    with atomic_path(path) as tmp:
        pq.write_table(arrow.replace_schema_metadata(merged), tmp)


def read_table(
    path: str | Path, kind: str | None = None, columns: Iterable[str] | None = None
) -> tuple[pd.DataFrame, dict[str, Any]]:
    """Read a table and its metadata, checking it against the schema of its ``kind`` (see
    :data:`prosip.tables.schemas.SCHEMAS`).

    Args:
        kind: the table kind; None for a table without a schema (no value checks).
        columns: the columns the reader needs (default: every column of the kind's schema).

    Raises:
        InputFormatError: the file is missing or a folder, not Parquet, has no rows, does not
            fit the kind's schema (a missing column, a wrong type, a non-finite or implausible
            value), or lacks a required column.
    """
    path = Path(path)
    if not path.exists():
        raise InputFormatError("file not found", path=path)
    if not path.is_file():
        raise InputFormatError("is a folder, not a Parquet table", path=path)
    _check_parquet_file(path)
    try:
        arrow = pq.read_table(path)
        table = arrow.to_pandas()
        meta = json.loads((arrow.schema.metadata or {}).get(_META_KEY, b"{}"))
    except (pa.ArrowException, OSError, ValueError) as err:
        reason = " ".join(str(err).replace(str(path), "the file").split())
        raise InputFormatError(f"not a readable Parquet table ({reason})", path=path) from err
    if kind is not None:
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


def read_csv_table(path: str | Path, columns: Iterable[str] = (), **options: Any) -> pd.DataFrame:
    """Read a report table (CSV) with at least one row and the ``columns``; ``options`` go to
    :func:`pandas.read_csv`.

    Raises:
        InputFormatError: the file is missing or a folder, not UTF-8 CSV, has no rows, or
            lacks a required column.
    """
    path = Path(path)
    if not path.is_file():
        raise InputFormatError(
            "is a folder, not a CSV table" if path.is_dir() else "file not found", path=path
        )
    try:
        table = pd.read_csv(path, **options)
    except (pd.errors.EmptyDataError, pd.errors.ParserError, UnicodeDecodeError) as err:
        reason = " ".join(str(err).split())
        raise InputFormatError(f"not a readable CSV table ({reason})", path=path) from err
    if table.empty:
        raise InputFormatError("the CSV table has no rows", path=path)
    require_columns(table, columns, path)
    return table
