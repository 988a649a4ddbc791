"""Rigid-body tracking exports: one reader per format behind ``read_tracking``.

Every reader gives the same frame table, one row per frame (``TRACKING_COLUMNS``):

- ``t`` [s], float64, strictly increasing;
- ``px, py, pz`` [m];
- ``qw, qx, qy, qz``: unit, scalar-first, sign-continuous over the valid frames;
- ``valid``: bool, False for occluded frames, whose pose cells are NaN;

and ``attrs``: ``rate_hz`` [Hz], ``rigid_body``, ``source_format`` (``motive-<version>``,
``qtm-6d-tsv`` or ``plain-csv``), ``length_units`` of the file (a key of ``LENGTH_UNITS``) and
``path``.

The format is recognised from the first line, not from the extension: OptiTrack Motive CSV
(:mod:`~prosip.io.tracking.motive`, which also writes the demo world's exports), Qualisys QTM
6-DoF TSV (:mod:`~prosip.io.tracking.qtm`) and a plain CSV with the header
``t,x,y,z,qx,qy,qz,qw`` (:mod:`~prosip.io.tracking.plain`). A Vicon Nexus Trajectories export,
which holds markers only, is refused with the list of its markers.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pandas as pd

from prosip.errors import InputFormatError
from prosip.io.tracking.assets import describe_assets
from prosip.io.tracking.cells import csv_cells, head_lines
from prosip.io.tracking.frames import LENGTH_UNITS, TRACKING_COLUMNS, Poses, frame_table
from prosip.io.tracking.motive import read_motive
from prosip.io.tracking.plain import PLAIN_CSV_COLUMNS, read_plain
from prosip.io.tracking.qtm import read_qtm

__all__ = ["LENGTH_UNITS", "PLAIN_CSV_COLUMNS", "TRACKING_COLUMNS", "read_tracking"]

_Reader = Callable[[Path, str, "str | None"], Poses]

_SUPPORTED = (
    "supported formats: OptiTrack Motive CSV (format 1.21 or 1.23, Rotation Type Quaternion), "
    "Qualisys QTM 6-DoF TSV, and a plain CSV with the header " + ",".join(PLAIN_CSV_COLUMNS)
)


def read_tracking(path: str | Path, rigid_body: str | None = None) -> pd.DataFrame:
    """The frame table of one rigid body of a tracking export (see the module docstring).

    Args:
        path: a Motive CSV, QTM 6-DoF TSV or plain CSV file, recognised from its content.
        rigid_body: the body to read; None takes the only one and refuses a choice of several.
            A plain CSV holds one unnamed body, named ``rigid_body`` or else the file stem.

    Returns:
        (n, 9) table with the columns ``TRACKING_COLUMNS`` and its ``attrs``.

    Raises:
        InputFormatError: unsupported or malformed file, missing columns, non-numeric cells,
            non-increasing time, no (or an unknown) rigid body, all frames occluded; with the
            path and, where it applies, the 1-based line.
    """
    path = Path(path)
    text = path.read_bytes().decode("utf-8", errors="replace").removeprefix("\ufeff")
    reader = _reader_for(path, text)
    return frame_table(path, reader(path, text, rigid_body))


def _reader_for(path: Path, text: str) -> _Reader:
    """The reader of the format of ``text``, told from its first line."""
    first = head_lines(text, 1)[0]
    if first.startswith("Format Version,"):
        return read_motive
    if first.startswith("NO_OF_FRAMES\t"):
        return read_qtm
    if first.split(",")[0].strip() == "t":
        return read_plain
    if first.split(",")[0] == "Trajectories":
        raise _vicon_refusal(path, text)
    raise InputFormatError(
        f"not a supported tracking file (first line {first[:80]!r}); {_SUPPORTED}", path=path, row=1
    )


def _vicon_refusal(path: Path, text: str) -> InputFormatError:
    """The error for a Vicon Nexus Trajectories export, listing its markers (line 3)."""
    names = [cell for cell in csv_cells(head_lines(text, 3)[-1]) if cell]
    assets = describe_assets(["Marker"] * len(names), names)
    return InputFormatError(
        "this is a Vicon Nexus Trajectories CSV export, which holds markers only: "
        f"no rigid body found; assets seen: {assets}; {_SUPPORTED}",
        path=path,
    )
