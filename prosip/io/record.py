"""Records: named float arrays in ``<name>.npz`` with a JSON sidecar ``<name>.npz-metadata.json``
(:func:`prosip.io.sidecar.sidecar_path`).

The sidecar holds the record's format tag and version, the package version, whatever the
writer describes the arrays with, and (under ``arrays``) the file name, the array names and the
SHA-256 of the ``.npz``, so that a pair that does not belong together is detected. Both files
are written to temporary names and moved into place only once both are complete.
"""

from __future__ import annotations

import hashlib
import io
import json
import zipfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from prosip import __version__
from prosip.errors import InputFormatError
from prosip.io.atomic import atomic_path
from prosip.io.sidecar import check_sidecar_free, sidecar_path

__all__ = ["RecordFormat", "read_record", "write_record"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class RecordFormat:
    """A kind of record.

    Attributes:
        tag: the sidecar's ``format`` value.
        version: the newest format version this package reads and writes.
        what: what a record of this kind is, for messages ("prosip sub-model").
        arrays: the names of its arrays, in file order.
    """

    tag: str
    version: int
    what: str
    arrays: tuple[str, ...]


def write_record(
    path: str | Path,
    kind: RecordFormat,
    arrays: Mapping[str, FloatArray],
    meta: Mapping[str, Any],
) -> Path:
    """Write a record: ``arrays`` (in ``kind.arrays`` order) to ``path`` and the sidecar of
    ``meta`` (after the format tag, version and package version); return ``path``.

    Raises:
        InputFormatError: ``path`` does not end in ``.npz``, or a value cannot be stored (e.g.
            a non-finite number in ``meta``); then neither file is written.
        OutputError: the sidecar's place holds a file prosip did not write.
    """
    path = _npz_path(path, kind)
    check_sidecar_free(path, "format")
    try:
        with atomic_path(path) as npz_tmp, atomic_path(sidecar_path(path)) as json_tmp:
            with npz_tmp.open("wb") as stream:
                named: dict[str, Any] = {name: arrays[name] for name in kind.arrays}
                np.savez(stream, **named)
            digest = hashlib.sha256(npz_tmp.read_bytes()).hexdigest()
            sidecar = {
                "format": kind.tag,
                "format_version": kind.version,
                "prosip_version": __version__,
                **meta,
                "arrays": {"file": path.name, "names": list(kind.arrays), "sha256": digest},
            }
            text = json.dumps(sidecar, indent=1, allow_nan=False)
            json_tmp.write_text(text + "\n", encoding="utf-8")
    except ValueError as error:
        raise InputFormatError(f"cannot write the {kind.what}: {error}", path=path) from error
    return path


def read_record(
    path: str | Path, kind: RecordFormat
) -> tuple[dict[str, Any], dict[str, FloatArray]]:
    """The sidecar content and the arrays of the record written to ``path`` (the ``.npz``).

    Raises:
        InputFormatError: naming the file: not named .npz, missing, truncated, not a record of
            ``kind``, written by a newer format version, or the two files do not belong
            together.
    """
    path = _npz_path(path, kind)
    sidecar = sidecar_path(path)
    meta = _read_sidecar(sidecar, kind)
    try:
        digest = str(meta["arrays"]["sha256"])
    except (KeyError, TypeError) as error:
        raise InputFormatError(
            f"sidecar lacks the array checksum ({error})", path=sidecar
        ) from error
    return meta, _read_arrays(path, digest, kind)


def _npz_path(path: str | Path, kind: RecordFormat) -> Path:
    path = Path(path)
    if path.suffix != ".npz":
        raise InputFormatError(f"a {kind.what} file name must end in .npz", path=path)
    return path


def _read_sidecar(sidecar: Path, kind: RecordFormat) -> dict[str, Any]:
    """The parsed sidecar, checked to be a record of ``kind`` in a readable format version."""
    if not sidecar.is_file():
        raise InputFormatError(
            f"{kind.what} sidecar not found; a {kind.what} is <name>.npz with "
            "<name>.npz-metadata.json beside it",
            path=sidecar,
        )
    try:
        meta = json.loads(sidecar.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise InputFormatError(
            f"not valid JSON, truncated or not a {kind.what} file ({error})", path=sidecar
        ) from error
    if not isinstance(meta, dict):
        raise InputFormatError(f"not a {kind.what} file: the JSON is not an object", path=sidecar)
    found = meta.get("format")
    if found != kind.tag:
        raise InputFormatError(
            f"not a {kind.what} file: format is {found!r}, expected {kind.tag!r}", path=sidecar
        )
    version = meta.get("format_version")
    if not isinstance(version, int) or version < 1:
        raise InputFormatError(
            f"format_version is {version!r}; expected an integer >= 1", path=sidecar
        )
    if version > kind.version:
        raise InputFormatError(
            f"written in {kind.what} format version {version} (prosip "
            f"{meta.get('prosip_version')}); this prosip {__version__} reads versions up to "
            f"{kind.version}: upgrade prosip",
            path=sidecar,
        )
    return meta


def _read_arrays(path: Path, digest: str, kind: RecordFormat) -> dict[str, FloatArray]:
    if not path.is_file():
        raise InputFormatError(f"{kind.what} file not found", path=path)
    raw = path.read_bytes()
    if hashlib.sha256(raw).hexdigest() != digest:
        raise InputFormatError(
            f"does not match its sidecar {sidecar_path(path).name} (SHA-256 differs): it is "
            "truncated, replaced or from another save; write it again",
            path=path,
        )
    try:
        with np.load(io.BytesIO(raw), allow_pickle=False) as archive:
            missing = [name for name in kind.arrays if name not in archive.files]
            if missing:
                raise InputFormatError(f"not a {kind.what} archive: lacks {missing}", path=path)
            return {name: np.asarray(archive[name], dtype=np.float64) for name in kind.arrays}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as error:
        raise InputFormatError(f"not a readable .npz archive ({error})", path=path) from error
