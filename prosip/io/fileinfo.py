"""What a prosip table or model file says about itself: its schema and its provenance, read
without reading its data (``prosip info``)."""

from __future__ import annotations

import json
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from prosip.errors import InputFormatError
from prosip.io.arrow_schema import DESCRIPTION, UNIT, stored_schema
from prosip.io.csv_tables import read_csv_metadata
from prosip.io.jsonfile import read_json
from prosip.io.provenance import read_provenance
from prosip.io.sidecar import sidecar_path
from prosip.io.tables import META_KEY
from prosip.tables.provenance import PROVENANCE_KEY, Provenance, provenance_in

__all__ = ["Field", "FileInfo", "describe_file"]


@dataclass(frozen=True)
class Field:
    """One column of a table (or one array of a model file).

    Attributes:
        name: its name.
        type: its Arrow type (``double``), or an array's shape (``float64 (4, 12)``).
        unit: its unit by the file's metadata (``""`` for none).
        description: its description by the file's metadata.
    """

    name: str
    type: str
    unit: str
    description: str


@dataclass(frozen=True)
class FileInfo:
    """A prosip file's self-description.

    Attributes:
        what: ``features table``, ``prosip-submodel``...
        version: its schema (or record format) version.
        fields: its columns or arrays.
        rows: the table's rows (None for a model file).
        row_groups: the Parquet row groups (None for a model file).
        partitioning: the columns the folders of a partitioned dataset name.
        meta: what the stage recorded besides (sampling rate, object...).
        provenance: what made it (None for a file from before provenance was stored).
    """

    what: str
    version: int | None
    fields: tuple[Field, ...]
    rows: int | None
    row_groups: int | None
    partitioning: tuple[str, ...]
    meta: dict[str, Any]
    provenance: Provenance | None


def describe_file(path: str | Path) -> FileInfo:
    """The schema and provenance of a prosip table (``.parquet``), report table (``.csv`` with
    its CSVW sidecar), JSON record (``.json``) or model file (``.npz`` with its
    ``.npz-metadata.json`` sidecar).

    Raises:
        InputFormatError: naming ``path``: missing, unreadable, of another format, or a
            table, record or archive that no prosip stage wrote (no prosip metadata).
    """
    path = Path(path)
    if not path.is_file():
        raise InputFormatError("is a folder, not a file" if path.is_dir() else "file not found",
                               path=path)  # fmt: skip
    if path.suffix == ".parquet":
        return _table_info(path)
    if path.suffix == ".npz":
        return _model_info(path)
    if path.suffix == ".csv":
        return _csv_info(path)
    if path.suffix == ".json":
        return _json_info(path)
    raise InputFormatError(
        "is not a prosip table (.parquet), report table (.csv with its -metadata.json sidecar), "
        "JSON record or model file (.npz with its -metadata.json sidecar)",
        path=path,
    )


def _table_info(path: Path) -> FileInfo:
    """A Parquet table's fields, stored schema and provenance, from its footer alone."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    try:
        parquet = pq.ParquetFile(path)
    except (pa.ArrowException, OSError) as error:
        raise InputFormatError(f"not a readable Parquet table ({error})", path=path) from error
    schema = parquet.schema_arrow
    stored = stored_schema(schema, path)
    provenance = read_provenance(path)
    if stored is None and provenance is None:
        raise InputFormatError(
            "is a Parquet table without prosip metadata (no table kind, schema or provenance): "
            "no prosip stage wrote it",
            path=path,
        )
    fields = tuple(
        Field(
            f.name,
            str(f.type),
            (f.metadata or {}).get(UNIT, b"").decode(errors="replace"),
            (f.metadata or {}).get(DESCRIPTION, b"").decode(errors="replace"),
        )
        for f in schema
    )
    meta = json.loads((schema.metadata or {}).get(META_KEY, b"{}"))
    return FileInfo(
        what=f"{stored.kind} table" if stored else "table",
        version=stored.version if stored else None,
        fields=fields,
        rows=parquet.metadata.num_rows,
        row_groups=parquet.metadata.num_row_groups,
        partitioning=stored.partitioning if stored else (),
        meta=meta if isinstance(meta, dict) else {},
        provenance=provenance,
    )


_MODEL_META = ("prosip_version", "index", "training")
"""What a model's sidecar shows besides its arrays and provenance (not its basis and EM log)."""


def _model_info(path: Path) -> FileInfo:
    """A model file (a record with its sidecar), or an archive that carries its provenance in
    itself (a curvature file)."""
    sidecar = sidecar_path(path)
    try:
        meta = json.loads(sidecar.read_text(encoding="utf-8")) if sidecar.is_file() else {}
        with np.load(path, allow_pickle=False) as archive:
            arrays = {name: archive[name] for name in archive.files}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile, UnicodeDecodeError) as error:
        raise InputFormatError(f"not a readable prosip model file ({error})", path=path) from error
    provenance = read_provenance(path)
    if not isinstance(meta, dict) or ("format" not in meta and provenance is None):
        raise InputFormatError(
            f"has no sidecar {sidecar.name} naming a prosip format, nor provenance of its own: "
            "not a prosip model or curvature file",
            path=path,
        )
    fields = tuple(
        Field(name, f"{array.dtype} {tuple(array.shape)}", "", "")
        for name, array in arrays.items()
        if name != PROVENANCE_KEY
    )
    return FileInfo(
        what=str(meta.get("format", "array file")),
        version=meta.get("format_version"),
        fields=fields,
        rows=None,
        row_groups=None,
        partitioning=(),
        meta={k: meta[k] for k in _MODEL_META if k in meta},
        provenance=provenance,
    )


def _csv_info(path: Path) -> FileInfo:
    """A report table's columns, schema and provenance, from its sidecar."""
    metadata = read_csv_metadata(path)
    if metadata is None:
        raise InputFormatError(
            f"is a CSV table without its sidecar {sidecar_path(path).name}: no prosip "
            "stage wrote it, or the sidecar was not copied with it",
            path=path,
        )
    try:
        with path.open("rb") as stream:
            rows = max(sum(1 for _ in stream) - 1, 0)
    except OSError as error:
        raise InputFormatError(f"not readable ({error.strerror})", path=path) from error
    return FileInfo(
        what=f"{metadata.schema.kind} table",
        version=metadata.schema.version,
        fields=tuple(Field(c.name, c.datatype, c.unit, c.description) for c in metadata.columns),
        rows=rows,
        row_groups=None,
        partitioning=(),
        meta={},
        provenance=read_provenance(path),
    )


def _json_info(path: Path) -> FileInfo:
    """A JSON record's keys and its provenance."""
    value = read_json(path)
    provenance = provenance_in(value, path)
    if not isinstance(value, dict) or provenance is None:
        raise InputFormatError(
            f"is a JSON file without a {PROVENANCE_KEY!r} key: no prosip stage wrote it",
            path=path,
        )
    fields = tuple(
        Field(str(key), type(item).__name__, "", "")
        for key, item in value.items()
        if key != PROVENANCE_KEY
    )
    return FileInfo("JSON record", None, fields, None, None, (), {}, provenance)
