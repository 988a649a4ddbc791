"""The provenance record: what made a table, a model file or a report, as plain JSON values.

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

This module is the record alone; :mod:`prosip.io.provenance` makes one from a stage's input
files and reads it back out of any file kind.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from prosip.errors import InputFormatError

__all__ = [
    "PROVENANCE_KEY",
    "FileRecord",
    "Provenance",
    "canonical_json",
    "provenance_in",
]

PROVENANCE_KEY = "prosip.provenance"
"""The one name of a file's provenance (its canonical JSON) in every format: the key of a
Parquet file's schema metadata (UTF-8 encoded), of a JSON record, of a model's or a report
table's sidecar, and the name of an ``.npz`` archive's array."""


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


def provenance_in(value: Any, path: str | Path) -> Provenance | None:
    """The provenance under :data:`PROVENANCE_KEY` of a JSON value read from ``path`` (a
    record, a sidecar); None if it has none.

    Raises:
        InputFormatError: naming ``path``: the stored provenance is malformed.
    """
    stored = value.get(PROVENANCE_KEY) if isinstance(value, dict) else None
    return None if stored is None else Provenance.from_json(stored, path)
