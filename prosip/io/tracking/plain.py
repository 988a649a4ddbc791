"""Reading a plain CSV of one rigid body: the header ``t,x,y,z,qx,qy,qz,qw`` (columns in any
order), times [s], positions [m] and scalar-last quaternions; an empty pose cell marks an
occluded frame."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from prosip.errors import InputFormatError
from prosip.io.tracking.cells import csv_cells, finite_rows, read_cells
from prosip.io.tracking.frames import Poses

__all__ = ["PLAIN_CSV_COLUMNS", "read_plain"]

PLAIN_CSV_COLUMNS = ("t", "x", "y", "z", "qx", "qy", "qz", "qw")

# The file's columns in the order of the frame table (quaternion scalar-first).
_PLAIN_ORDER = ("t", "x", "y", "z", "qw", "qx", "qy", "qz")


def read_plain(path: Path, text: str, rigid_body: str | None) -> Poses:
    """Poses of a plain CSV ``t,x,y,z,qx,qy,qz,qw`` (columns in any order)."""
    first, _, data = text.partition("\n")
    names = [cell.strip() for cell in csv_cells(first)]
    missing = [c for c in PLAIN_CSV_COLUMNS if c not in names]
    extra = [c for c in names if c not in PLAIN_CSV_COLUMNS]
    if missing or extra:
        raise InputFormatError(
            f"a plain CSV must have the header {','.join(PLAIN_CSV_COLUMNS)}; "
            f"missing columns: {', '.join(missing) or 'none'}; "
            f"unexpected columns: {', '.join(extra) or 'none'}",
            path=path,
            row=1,
        )
    columns = [names.index(c) for c in _PLAIN_ORDER]
    values = read_cells(path, data, ",", len(names), columns, _PLAIN_ORDER, 2)
    if len(values) < 2:
        raise InputFormatError("a plain CSV needs at least 2 frames to give its rate", path=path)
    return Poses(
        t=values[:, 0],
        p=values[:, 1:4],
        q=values[:, 4:],
        valid=finite_rows(values[:, 1:]),
        first_line=2,
        attrs={
            "rate_hz": 1.0 / float(np.median(np.diff(values[:, 0]))),
            "rigid_body": path.stem if rigid_body is None else rigid_body,
            "source_format": "plain-csv",
            "length_units": "Meters",
        },
    )
