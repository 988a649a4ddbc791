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

__all__ = ["read_table", "require_columns", "write_table"]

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
    path: str | Path, columns: Iterable[str] = ()
) -> tuple[pd.DataFrame, dict[str, Any]]:
    """Read a table and its metadata, checking that ``columns`` are present.

    Raises:
        InputFormatError: the file is missing, not Parquet, or lacks a required column.
    """
    path = Path(path)
    if not path.is_file():
        raise InputFormatError("file not found", path=path)
    try:
        arrow = pq.read_table(path)
    except (pa.ArrowInvalid, OSError) as err:
        raise InputFormatError(f"not a readable Parquet table ({err})", path=path) from err
    table = arrow.to_pandas()
    require_columns(table, columns, path)
    raw = (arrow.schema.metadata or {}).get(_META_KEY, b"{}")
    return table, json.loads(raw)


def require_columns(
    table: pd.DataFrame, columns: Iterable[str], path: str | Path | None = None
) -> None:
    """Raise :class:`InputFormatError` naming the columns of ``columns`` missing from ``table``."""
    missing = [c for c in columns if c not in table.columns]
    if missing:
        raise InputFormatError(
            f"missing column(s) {', '.join(missing)}; "
            f"the table has {', '.join(map(str, table.columns))}",
            path=path,
        )
