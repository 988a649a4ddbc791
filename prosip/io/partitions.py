"""A table as a hive-partitioned Parquet dataset: ``<folder>/series=<s>/trial=<t>/part-0.parquet``.

DuckDB (``read_parquet('<folder>/**/*.parquet', hive_partitioning = true)``), polars
(``scan_parquet(folder, hive_partitioning=True)``) and pyarrow read the partition columns back
from the folder names, so a reader of one series opens that series' files only. As Hive
writers do, the files leave the partition columns out; each keeps the schema of its table kind
(with ``partitioning`` naming those columns) and its own provenance. The folder is replaced
whole and atomically.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from urllib.parse import quote

import pandas as pd

from prosip.io.atomic import atomic_folder
from prosip.io.tables import write_table
from prosip.tables.metadata import TableMeta
from prosip.tables.provenance import Provenance
from prosip.tables.schemas import TableKind

__all__ = ["PART_NAME", "partition_folder", "write_partitioned"]

PART_NAME = "part-0.parquet"
"""The one file of each partition (a trial is small: one file, one row group)."""


def partition_folder(keys: Mapping[str, str]) -> Path:
    """``series=<s>/trial=<t>``: each value percent-encoded where a folder name could not
    hold it (``/``, ``=``, ``%``...), as Hive does."""
    return Path(*(f"{name}={quote(str(value), safe=' -_.,+')}" for name, value in keys.items()))


def write_partitioned(
    table: pd.DataFrame,
    folder: str | Path,
    by: Sequence[str],
    kind: TableKind,
    meta: TableMeta,
    provenance: Callable[[tuple[str, ...]], Provenance | None],
) -> list[Path]:
    """Write ``table`` partitioned by the columns ``by`` (in order of first appearance of each
    key, rows in table order) to ``folder``; return the files, relative to ``folder``.

    Args:
        kind: the table kind whose schema each file carries.
        meta: the metadata record of every file.
        provenance: the provenance of the partition of the given key values.

    Raises:
        OutputError: naming ``folder``: it cannot be written.
    """
    written = []
    with atomic_folder(folder) as tmp:
        groups = table.groupby(list(by), sort=False, observed=True)
        for key, rows in groups:
            values = tuple(str(v) for v in (key if isinstance(key, tuple) else (key,)))
            file = partition_folder(dict(zip(by, values, strict=True))) / PART_NAME
            part = rows.drop(columns=list(by)).reset_index(drop=True)
            write_table(
                part, tmp / file, meta, kind=kind, provenance=provenance(values), partitioning=by
            )
            written.append(file)
    return written
