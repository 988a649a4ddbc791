"""Provenance: what made a table or a model file, stored in the file itself.

A file's provenance names the stage that wrote it, the prosip version and the git commit of its
source (when it runs from a checkout), the settings it was made with and their SHA-256, its
input files (path, size, SHA-256), and the *sources* at the start of its chain: the tracking
exports, meshes and descriptions that no prosip stage made. Settings and sources accumulate down
the chain: the dataset's provenance holds the filter, segmentation and projection settings of its
trials and every export it comes from.

It is deterministic, so that two runs of the same inputs write the same bytes wherever they
run: no time, no host, no absolute path. A path is recorded as given on the command line when
relative (the workflow's are), relative to the working folder when absolute and inside it, and
by its name alone otherwise (its size and SHA-256 still identify it).
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import zipfile
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from prosip import __version__
from prosip.errors import InputFormatError
from prosip.io.checkout import source_commit
from prosip.io.record import sidecar_path
from prosip.settings import Settings, dict_from_settings

__all__ = [
    "PROVENANCE_ARRAY",
    "PROVENANCE_KEY",
    "SIDECAR_KEY",
    "FileRecord",
    "Provenance",
    "canonical_json",
    "file_record",
    "make_provenance",
    "read_provenance",
    "record_provenance",
    "recorded_path",
]

PROVENANCE_KEY = b"prosip.provenance"
"""The key of a Parquet file's schema metadata that holds its provenance (JSON)."""

SIDECAR_KEY = "provenance"
"""The key of a record's JSON sidecar (a model file's), or of a JSON record (a simulation's
metrics), that holds its provenance."""

PROVENANCE_ARRAY = "provenance"
"""The array of an ``.npz`` without sidecar (a curvature file) that holds its provenance (JSON
text)."""

_CHUNK = 1 << 20


def canonical_json(value: Any) -> str:
    """``value`` as canonical JSON: sorted keys, no spaces, no NaN (the text that is hashed)."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), allow_nan=False)


@dataclass(frozen=True)
class FileRecord:
    """One file a result was made from.

    Attributes:
        path: as recorded (see the module docstring), with ``/`` separators.
        size: [bytes].
        sha256: of its bytes, hex.
    """

    path: str
    size: int
    sha256: str

    def to_json(self) -> dict[str, Any]:
        return {"path": self.path, "size": self.size, "sha256": self.sha256}


@dataclass(frozen=True)
class Provenance:
    """What made a file.

    Attributes:
        stage: the verb that made it (``filter``; ``prosip demonstration`` records the stage
            verbs it runs, so that its tables are those of the stage verbs byte for byte).
        prosip_version: the package version.
        git_commit: the commit of the source that ran, None outside a git checkout.
        arguments: the verb's options that shaped the result besides the settings (series,
            trial, object...).
        settings: config.yaml sections, of this stage and of every stage before it, as plain
            JSON values; a section that the inputs were made with in more than one way holds
            the list of them.
        inputs: the files the stage read.
        sources: the files at the start of the chain, sorted by path.
    """

    stage: str
    prosip_version: str
    git_commit: str | None
    arguments: Mapping[str, Any]
    settings: Mapping[str, Any]
    inputs: tuple[FileRecord, ...]
    sources: tuple[FileRecord, ...]

    @property
    def settings_sha256(self) -> str:
        """SHA-256 of the settings' canonical JSON, hex."""
        return hashlib.sha256(canonical_json(self.settings).encode()).hexdigest()

    def to_json(self) -> dict[str, Any]:
        """The provenance as plain JSON values, as stored."""
        return {
            "stage": self.stage,
            "prosip_version": self.prosip_version,
            "git_commit": self.git_commit,
            "arguments": dict(self.arguments),
            "settings": dict(self.settings),
            "settings_sha256": self.settings_sha256,
            "inputs": [f.to_json() for f in self.inputs],
            "sources": [f.to_json() for f in self.sources],
        }

    @classmethod
    def from_json(cls, value: Any, path: str | Path) -> Provenance:
        """The provenance stored in the file ``path``.

        Raises:
            InputFormatError: naming ``path``: the value is not a provenance record.
        """
        try:
            return cls(
                stage=str(value["stage"]),
                prosip_version=str(value["prosip_version"]),
                git_commit=value["git_commit"],
                arguments=dict(value["arguments"]),
                settings=dict(value["settings"]),
                inputs=tuple(_file_record_from(f) for f in value["inputs"]),
                sources=tuple(_file_record_from(f) for f in value["sources"]),
            )
        except (KeyError, TypeError, ValueError) as error:
            raise InputFormatError(
                f"its prosip provenance is malformed ({type(error).__name__}: {error})", path=path
            ) from error


def _file_record_from(value: Mapping[str, Any]) -> FileRecord:
    return FileRecord(str(value["path"]), int(value["size"]), str(value["sha256"]))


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
    """The provenance stored in a Parquet table, a model file (its sidecar), a report table
    (its CSVW sidecar) or a JSON record; None for a file without one (an export, a mesh, a
    table from elsewhere).

    Raises:
        InputFormatError: the stored provenance is malformed; the file cannot be read.
    """
    path = Path(path)
    if path.suffix == ".parquet":
        import pyarrow as pa  # only here: the record and curvature readers need none of it
        import pyarrow.parquet as pq

        try:
            stored = (pq.read_schema(path).metadata or {}).get(PROVENANCE_KEY)
        except (pa.ArrowException, OSError) as error:
            raise InputFormatError(f"not a readable Parquet table ({error})", path=path) from error
        return None if stored is None else Provenance.from_json(json.loads(stored), path)
    if path.suffix == ".npz":
        return _npz_provenance(path)
    if path.suffix == ".csv":
        return _csv_provenance(path)
    if path.suffix == ".json":
        return _json_provenance(path)
    return None


def _csv_provenance(path: Path) -> Provenance | None:
    """A report table's provenance, from its sidecar."""
    from prosip.io.csv_tables import csv_metadata_path, read_csv_metadata

    metadata = read_csv_metadata(path)
    if metadata is None or metadata.provenance is None:
        return None
    return Provenance.from_json(metadata.provenance, csv_metadata_path(path))


def _json_provenance(path: Path) -> Provenance | None:
    """A JSON record's (or a model's sidecar's) provenance."""
    from prosip.io.jsonfile import read_json  # it imports this module

    return record_provenance(read_json(path), path)


def record_provenance(value: Any, path: str | Path) -> Provenance | None:
    """The provenance under the ``provenance`` key of a JSON value read from ``path`` (a
    record, a model's sidecar); None if it has none.

    Raises:
        InputFormatError: naming ``path``: the stored provenance is malformed.
    """
    stored = value.get(SIDECAR_KEY) if isinstance(value, dict) else None
    return None if stored is None else Provenance.from_json(stored, path)


def _npz_provenance(path: Path) -> Provenance | None:
    """A record's provenance from its sidecar, or an archive's from its ``provenance`` array."""
    sidecar = sidecar_path(path)
    if sidecar.is_file():
        return _json_provenance(sidecar)
    try:
        with np.load(path, allow_pickle=False) as archive:
            if PROVENANCE_ARRAY not in archive.files:
                return None
            text = str(archive[PROVENANCE_ARRAY])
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
