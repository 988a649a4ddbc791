"""Where a file's sidecar is: ``<file name>-metadata.json`` beside it, for every file that
keeps its metadata beside itself (a report table's CSVW metadata, a model file's record).

This is the rule of the W3C's *CSV on the Web* recommendation (``validation.csv`` has
``validation.csv-metadata.json``), where CSVW tools look for a table's metadata; prosip uses it
for every kind of file, so ``models/0.npz`` has ``models/0.npz-metadata.json``.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["SIDECAR_SUFFIX", "sidecar_path"]

SIDECAR_SUFFIX = "-metadata.json"
"""What a sidecar's name adds to the name of its file."""


def sidecar_path(path: str | Path) -> Path:
    """The sidecar of the file ``path`` (``x.csv`` -> ``x.csv-metadata.json``, ``m.npz`` ->
    ``m.npz-metadata.json``)."""
    path = Path(path)
    return path.with_name(f"{path.name}{SIDECAR_SUFFIX}")
