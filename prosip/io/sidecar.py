"""Where a file's sidecar is: ``<file name>-metadata.json`` beside it, for every file that
keeps its metadata beside itself (a report table's CSVW metadata, a model file's record).

This is the rule of the W3C's *CSV on the Web* recommendation (``validation.csv`` has
``validation.csv-metadata.json``), where CSVW tools look for a table's metadata; prosip uses it
for every kind of file, so ``models/0.npz`` has ``models/0.npz-metadata.json``.
"""

from __future__ import annotations

import json
from pathlib import Path

from prosip.errors import OutputError

__all__ = ["SIDECAR_SUFFIX", "check_sidecar_free", "sidecar_path"]

SIDECAR_SUFFIX = "-metadata.json"
"""What a sidecar's name adds to the name of its file."""


def sidecar_path(path: str | Path) -> Path:
    """The sidecar of the file ``path`` (``x.csv`` -> ``x.csv-metadata.json``, ``m.npz`` ->
    ``m.npz-metadata.json``)."""
    path = Path(path)
    return path.with_name(f"{path.name}{SIDECAR_SUFFIX}")


def check_sidecar_free(path: str | Path, key: str) -> None:
    """Refuse to write the sidecar of ``path`` over a file prosip did not write: an existing
    ``<file name>-metadata.json`` that is not a JSON object with ``key`` (the one every
    sidecar of its kind has) is someone else's.

    Raises:
        OutputError: naming the sidecar.
    """
    sidecar = sidecar_path(path)
    if not sidecar.exists():
        return
    try:
        value = json.loads(sidecar.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        value = None
    if not (isinstance(value, dict) and key in value):
        raise OutputError(
            f"is not a sidecar prosip wrote (it has no {key!r}), and the sidecar of {path} "
            "would be written over it: move it, or give another output",
            path=sidecar,
        )
