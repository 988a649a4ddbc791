"""Provenance in files: the record of what a stage makes from its input files
(:func:`make_provenance`: their sizes and SHA-256, and the settings and sources of every input
that has a provenance), and the provenance read back out of any prosip file
(:func:`read_provenance`: a Parquet table, a model file, a report table, a JSON record, a
curvature file).

The record itself is :class:`prosip.tables.provenance.Provenance`; each file format writes it
under :data:`~prosip.tables.provenance.PROVENANCE_KEY`. This module reads every format, so
it imports the format modules and none of them imports it.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import zipfile
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from prosip import __version__
from prosip.errors import InputFormatError
from prosip.io.checkout import source_commit
from prosip.io.csv_tables import read_csv_metadata
from prosip.io.jsonfile import read_json
from prosip.io.sidecar import sidecar_path
from prosip.settings import Settings, dict_from_settings
from prosip.tables.provenance import (
    PROVENANCE_KEY,
    FileRecord,
    Provenance,
    canonical_json,
    provenance_in,
)

__all__ = ["file_record", "make_provenance", "read_provenance", "recorded_path"]

_CHUNK = 1 << 20


def recorded_path(path: str | Path) -> str:
    """``path`` as provenance records it: as given when relative, relative to the working
    folder when absolute and inside it, else its name alone."""
    path = Path(path)
    if path.is_absolute():
        try:
            path = path.relative_to(Path.cwd())
        except ValueError:
            path = Path(path.name)
    return path.as_posix()


def file_record(path: str | Path) -> FileRecord:
    """The record of an input file (its digest is computed once per process and file)."""
    stat = os.stat(path)
    version = (stat.st_dev, stat.st_ino, stat.st_size, stat.st_mtime_ns)
    return FileRecord(recorded_path(path), stat.st_size, _digest(os.path.realpath(path), version))


@functools.lru_cache(maxsize=4096)
def _digest(real_path: str, version: tuple[int, int, int, int]) -> str:
    """SHA-256 of a file, hex; keyed by its inode, size and modification time too, so that a
    file written again (atomically: a new inode) is hashed again. A mesh of ~10 MB takes ~20 ms;
    the stages of a trial in one process share its digest."""
    del version  # the cache key only
    sha = hashlib.sha256()
    with open(real_path, "rb") as stream:
        while chunk := stream.read(_CHUNK):
            sha.update(chunk)
    return sha.hexdigest()


def read_provenance(path: str | Path) -> Provenance | None:
    """The provenance stored in a Parquet table, a model file (its sidecar), a curvature file,
    a report table (its CSVW sidecar) or a JSON record; None for a file without one (an
    export, a mesh, a table from elsewhere).

    Raises:
        InputFormatError: the stored provenance is malformed; the file cannot be read.
    """
    path = Path(path)
    if path.suffix == ".parquet":
        return _parquet_provenance(path)
    if path.suffix == ".npz":
        return _npz_provenance(path)
    if path.suffix == ".csv":
        return _csv_provenance(path)
    if path.suffix == ".json":
        return provenance_in(read_json(path), path)
    return None


def _parquet_provenance(path: Path) -> Provenance | None:
    """A Parquet table's provenance, from its footer alone."""
    try:
        stored = (pq.read_schema(path).metadata or {}).get(PROVENANCE_KEY.encode())
    except (pa.ArrowException, OSError) as error:
        raise InputFormatError(f"not a readable Parquet table ({error})", path=path) from error
    return None if stored is None else Provenance.from_json(json.loads(stored), path)


def _csv_provenance(path: Path) -> Provenance | None:
    """A report table's provenance, from its sidecar."""
    metadata = read_csv_metadata(path)
    if metadata is None or metadata.provenance is None:
        return None
    return Provenance.from_json(metadata.provenance, sidecar_path(path))


def _npz_provenance(path: Path) -> Provenance | None:
    """A record's provenance from its sidecar, or an archive's from its own array."""
    sidecar = sidecar_path(path)
    if sidecar.is_file():
        return provenance_in(read_json(sidecar), sidecar)
    try:
        with np.load(path, allow_pickle=False) as archive:
            if PROVENANCE_KEY not in archive.files:
                return None
            text = str(archive[PROVENANCE_KEY])
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as error:
        raise InputFormatError(f"not a readable .npz archive ({error})", path=path) from error
    try:
        return Provenance.from_json(json.loads(text), path)
    except json.JSONDecodeError as error:
        raise InputFormatError(f"its provenance is not JSON ({error})", path=path) from error


def make_provenance(
    stage: str,
    settings: Mapping[str, Settings | Mapping[str, Any]] | None = None,
    inputs: Iterable[str | Path] = (),
    arguments: Mapping[str, Any] | None = None,
) -> Provenance:
    """The provenance of what ``stage`` makes from ``inputs`` with ``settings`` (by
    config.yaml section), inheriting the settings and sources of every input that has one.

    Call it after the inputs are read: an unreadable input is refused by its reader first.
    """
    files = [Path(p) for p in dict.fromkeys(str(p) for p in inputs)]
    records = [file_record(p) for p in files]
    upstream = [_inherited(p) for p in files]
    own = {name: _plain(value) for name, value in (settings or {}).items()}
    sources = {
        (r.path, r.sha256): r
        for record, made in zip(records, upstream, strict=True)
        for r in (made.sources if made is not None and made.inputs else (record,))
    }
    return Provenance(
        stage=stage,
        prosip_version=__version__,
        git_commit=source_commit(),
        arguments=dict(arguments or {}),
        settings=_merged([own, *(m.settings for m in upstream if m is not None)]),
        inputs=tuple(records),
        sources=tuple(sorted(sources.values(), key=lambda r: (r.path, r.sha256))),
    )


def _inherited(path: Path) -> Provenance | None:
    """An input's own provenance; None for one without (or unreadable as a prosip file: its
    reader already took it, so it counts as a source)."""
    try:
        return read_provenance(path)
    except InputFormatError:
        return None


def _plain(value: Settings | Mapping[str, Any]) -> dict[str, Any]:
    plain = dict_from_settings(value) if isinstance(value, Settings) else dict(value)
    return json.loads(canonical_json(plain))  # what a reader of the file will see


def _merged(layers: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """The sections of every layer; a section set in more than one way becomes the sorted list
    of its distinct values (a section that is a list already holds such values)."""
    values: dict[str, dict[str, Any]] = {}
    for layer in layers:
        for section, value in layer.items():
            for one in value if isinstance(value, list) else [value]:
                values.setdefault(section, {})[canonical_json(one)] = one
    return {
        section: next(iter(distinct.values()))
        if len(distinct) == 1
        else [distinct[key] for key in sorted(distinct)]
        for section, distinct in sorted(values.items())
    }
