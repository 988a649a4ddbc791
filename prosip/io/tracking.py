"""Rigid-body tracking exports: readers of three formats and the OptiTrack Motive CSV writer.

Every reader gives the same frame table, one row per frame (``TRACKING_COLUMNS``):

- ``t`` [s], float64, strictly increasing;
- ``px, py, pz`` [m];
- ``qw, qx, qy, qz``: unit, scalar-first, sign-continuous over the valid frames;
- ``valid``: bool, False for occluded frames, whose pose cells are NaN;

and ``attrs``: ``rate_hz`` [Hz], ``rigid_body``, ``source_format`` (``motive-<version>``,
``qtm-6d-tsv`` or ``plain-csv``), ``length_units`` of the file (a key of ``LENGTH_UNITS``) and
``path``.

The format is recognised from the first line, not from the extension:

- OptiTrack Motive CSV (checked on format 1.21 and 1.23 exports): a line of key/value pairs,
  header rows Type, Name, ID (unlabelled in 1.21), the Rotation/Position row, then the row that
  starts with ``Frame,``. Each rigid body has a quaternion X, Y, Z, W and a position X, Y, Z;
  an occluded frame leaves the whole block empty.
- Qualisys QTM 6-DoF TSV: ``KEY<TAB>value`` lines, a row of field names, then per body the
  fields X, Y, Z [mm], three Euler angles [deg], Residual and Rot[0..8] (the rotation matrix,
  column-major), followed by an empty separator field. An occluded frame is all zeros with
  Residual -1. There is no time column: frames are 1/FREQUENCY apart.
- A plain CSV with the header ``t,x,y,z,qx,qy,qz,qw`` (metres, quaternion scalar-last).
"""

from __future__ import annotations

import csv
import io
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from prosip.dataset.columns import pose_columns
from prosip.errors import ConfigError, InputFormatError
from prosip.geometry.rotations import continuous_quats, matrix_from_quat, quat_from_matrix
from prosip.io.atomic import write_atomic

__all__ = [
    "LENGTH_UNITS",
    "MARKER_NOISE_M",
    "PLAIN_CSV_COLUMNS",
    "TRACKING_COLUMNS",
    "format_motive_csv",
    "read_tracking",
    "write_motive_csv",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

TRACKING_COLUMNS = ("t", *pose_columns(), "valid")
PLAIN_CSV_COLUMNS = ("t", "x", "y", "z", "qx", "qy", "qz", "qw")

LENGTH_UNITS = {"Meters": 1.0, "Centimeters": 0.01, "Millimeters": 0.001}
"""Metres per unit, for each value of the Motive ``Length Units`` setting."""

MARKER_NOISE_M = 3e-4
"""Per-axis standard deviation [m] of the simulated marker noise, typical of an OptiTrack volume."""

# Motive's default rigid-body deflection limit [m]: a marker this far off its expected place is
# no longer assigned to the body, so its quality drops to 0 there.
_MAX_DEFLECTION_M = 4e-3

# Quaternion norms and matrix determinants this far from 1 mean misread columns; the printed
# precision of real exports keeps them within 1e-4.
_UNIT_TOLERANCE = 1e-2

# Error messages list at most this many asset names, so that a take with hundreds of unlabelled
# markers still gives a readable message.
_LISTED = 8

_SUPPORTED = (
    "supported formats: OptiTrack Motive CSV (format 1.21 or 1.23, Rotation Type Quaternion), "
    "Qualisys QTM 6-DoF TSV, and a plain CSV with the header " + ",".join(PLAIN_CSV_COLUMNS)
)

_MOTIVE_POSE = (
    ("Position", "X"),
    ("Position", "Y"),
    ("Position", "Z"),
    ("Rotation", "W"),
    ("Rotation", "X"),
    ("Rotation", "Y"),
    ("Rotation", "Z"),
)
_ASSET_ROWS = ("Type", "Name", "ID")
_LABEL_COLUMNS = 2
_FRAME_ROW = re.compile(r"^Frame,[^\n]*", re.MULTILINE)
_QTM_KEY = re.compile(r"([A-Z][A-Z0-9_]*)\t([^\n]*)(?:\n|$)")
_QTM_FIELDS = ("X", "Y", "Z", *(f"Rot[{i}]" for i in range(9)), "Residual")
_PLAIN_ORDER = ("t", "x", "y", "z", "qw", "qx", "qy", "qz")


@dataclass(frozen=True)
class _Poses:
    """Per-frame poses of one body as read, before the checks shared by all formats.

    Attributes:
        t: (n,) times [s].
        p: (n, 3) positions [m].
        q: (n, 4) scalar-first quaternions, not yet normalised.
        valid: (n,) False for occluded frames.
        first_line: 1-based line of the file that holds frame 0.
        attrs: the ``attrs`` of the table except ``path``.
    """

    t: FloatArray
    p: FloatArray
    q: FloatArray
    valid: BoolArray
    first_line: int
    attrs: dict[str, object]


_Reader = Callable[[Path, str, "str | None"], _Poses]


@dataclass(frozen=True)
class _MotiveHeader:
    """The header of a Motive CSV, with every per-column row cut to the width of the Frame row.

    Attributes:
        info: key/value pairs of line 1.
        kinds: Type row (``Rigid Body``, ``Marker``, ...).
        names: Name row.
        props: the Rotation/Position row.
        axes: the ``Frame,`` row (``Frame``, ``Time``, ``X``, ...).
        frame_line: 1-based line of the ``Frame,`` row.
        data: the text after that row.
    """

    info: dict[str, str]
    kinds: list[str]
    names: list[str]
    props: list[str]
    axes: list[str]
    frame_line: int
    data: str


@dataclass(frozen=True)
class _QtmHeader:
    """The header of a QTM TSV.

    Attributes:
        keys: the values of each ``KEY<TAB>value...`` line.
        fields: the field names of one body (``X``, ``Y``, ..., ``Rot[8]``).
        width: number of fields of the first data row.
        data_line: 1-based line of the first data row.
        data: the text from that row on.
    """

    keys: dict[str, list[str]]
    fields: list[str]
    width: int
    data_line: int
    data: str


class _Column(NamedTuple):
    """One column of a Motive export: its header cells and its (n,) values in file units."""

    kind: str
    name: str
    asset_id: str
    prop: str
    axis: str
    values: FloatArray


@dataclass(frozen=True)
class _Markers:
    """Simulated markers of a rigid body over n frames (m markers); NaN where occluded.

    Attributes:
        solved: (n, m, 3) expected positions from the body pose [m].
        measured: (n, m, 3) measured positions [m].
        quality: (n, m) Motive marker quality in [0, 1].
        error: (n,) mean distance between measured and expected positions [m].
    """

    solved: FloatArray
    measured: FloatArray
    quality: FloatArray
    error: FloatArray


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
    return _frame_table(path, reader(path, text, rigid_body))


def format_motive_csv(
    df: pd.DataFrame,
    *,
    rigid_body: str,
    rate_hz: float,
    length_units: str = "Meters",
    take_name: str = "prosip demo",
    marker_offsets: ArrayLike | None = None,
    rng: np.random.Generator | None = None,
) -> str:
    """The text of a Motive 1.23 CSV export of one rigid body: the inverse of ``read_tracking``.

    Numbers have 6 decimals in every unit, like Motive's; lines end with CRLF.

    Args:
        df: (n, ...) frame table with ``t`` [s], ``px, py, pz`` [m] and ``qw, qx, qy, qz``. A
            frame is occluded where ``valid`` (if present) is False or a pose cell is NaN: its
            rigid-body cells are left empty.
        rigid_body: the body's name.
        rate_hz: Capture and Export Frame Rate [Hz].
        length_units: a key of ``LENGTH_UNITS``; positions are written in it.
        take_name: Take Name of the header.
        marker_offsets: (m, 3) marker positions in the rigid-body frame [m]. With them the export
            has, like Motive's, a Rigid Body Marker block (expected position, Marker Quality) and
            a Marker block (measured position) per marker, and the body's Mean Marker Error is
            theirs; without them the Mean Marker Error is 0.
        rng: draws the marker noise (``MARKER_NOISE_M`` per axis); None gives noise-free markers
            of quality 1.

    Raises:
        InputFormatError: ``df`` lacks pose columns or has non-finite times.
        ConfigError: a non-positive rate, unknown units or marker offsets not of shape (m, 3).
    """
    scale = _writer_scale(rate_hz, length_units)
    t, p, q, visible = _writer_poses(df)
    markers = _simulated_markers(p, q, visible, marker_offsets, rng)
    blank = np.where(visible, 1.0, np.nan)[:, None]
    body = _body_columns(rigid_body, p * blank / scale, q * blank, markers.error / scale)
    info = {
        "Format Version": "1.23",
        "Take Name": take_name,
        "Take Notes": "",
        "Capture Frame Rate": f"{rate_hz:.6f}",
        "Export Frame Rate": f"{rate_hz:.6f}",
        "Total Frames in Take": str(len(t)),
        "Total Exported Frames": str(len(t)),
        "Rotation Type": "Quaternion",
        "Length Units": length_units,
        "Coordinate Space": "Global",
    }
    return _motive_text(info, [*body, *_marker_columns(rigid_body, markers, scale)], t)


def write_motive_csv(path: str | Path, text: str) -> Path:
    """Write the text of ``format_motive_csv`` to ``path`` atomically, keeping its CRLF endings."""
    return write_atomic(path, lambda tmp: tmp.write_text(text, encoding="utf-8", newline=""))


def _reader_for(path: Path, text: str) -> _Reader:
    """The reader of the format of ``text``, told from its first line."""
    first = _head_lines(text, 1)[0]
    if first.startswith("Format Version,"):
        return _read_motive
    if first.startswith("NO_OF_FRAMES\t"):
        return _read_qtm
    if first.split(",")[0].strip() == "t":
        return _read_plain
    if first.split(",")[0] == "Trajectories":
        raise _vicon_refusal(path, text)
    raise InputFormatError(
        f"not a supported tracking file (first line {first[:80]!r}); {_SUPPORTED}", path=path, row=1
    )


def _vicon_refusal(path: Path, text: str) -> InputFormatError:
    """The error for a Vicon Nexus Trajectories export, listing its markers (line 3)."""
    names = [cell for cell in _csv_cells(_head_lines(text, 3)[-1]) if cell]
    assets = _describe_assets(["Marker"] * len(names), names)
    return InputFormatError(
        "this is a Vicon Nexus Trajectories CSV export, which holds markers only: "
        f"no rigid body found; assets seen: {assets}; {_SUPPORTED}",
        path=path,
    )


def _frame_table(path: Path, poses: _Poses) -> pd.DataFrame:
    """The checked output table of raw poses: unit, sign-continuous quaternions, NaN if occluded."""
    _check_time(path, poses.t, poses.first_line)
    if not poses.valid.any():
        raise InputFormatError(
            f"all {len(poses.t)} frames of rigid body {poses.attrs['rigid_body']!r} are occluded",
            path=path,
        )
    norms = np.linalg.norm(poses.q, axis=1)
    _check_near_one(path, norms, poses.valid, poses.first_line, "quaternion norm")
    q = np.full_like(poses.q, np.nan)
    q[poses.valid] = continuous_quats(poses.q[poses.valid] / norms[poses.valid, None])
    p = np.where(poses.valid[:, None], poses.p, np.nan)
    table = pd.DataFrame(np.column_stack([poses.t, p, q]), columns=list(TRACKING_COLUMNS[:-1]))
    table["valid"] = poses.valid
    table.attrs.update(poses.attrs, path=str(path))
    return table


def _check_time(path: Path, t: FloatArray, first_line: int) -> None:
    """Refuse missing or not strictly increasing times (n,) [s], naming the row."""
    missing = ~np.isfinite(t)
    if missing.any():
        raise InputFormatError(
            "the time cell is empty", path=path, row=first_line + _first(missing)
        )
    back = np.diff(t) <= 0.0
    if back.any():
        i = _first(back) + 1
        raise InputFormatError(
            f"time {t[i]:.6f} s does not come after {t[i - 1]:.6f} s of the row before: "
            "time must be strictly increasing",
            path=path,
            row=first_line + i,
        )


def _check_near_one(
    path: Path, values: FloatArray, valid: BoolArray, first_line: int, what: str
) -> None:
    """Refuse the first valid frame whose ``what`` (``values``, (n,)) is not 1, naming its row."""
    bad = valid & ~(np.abs(values - 1.0) <= _UNIT_TOLERANCE)
    if bad.any():
        i = _first(bad)
        raise InputFormatError(
            f"{what} is {values[i]:.6g}, not 1: are the columns in the documented order?",
            path=path,
            row=first_line + i,
        )


def _finite_rows(values: FloatArray) -> BoolArray:
    """(n,) True where every cell of the row of ``values`` (n, k) is finite."""
    return np.asarray(np.isfinite(values).all(axis=1))


def _first(mask: BoolArray) -> int:
    """Index of the first True of a boolean mask (n,) that holds at least one."""
    return int(np.argmax(mask))


def _read_cells(
    path: Path,
    data: str,
    sep: str,
    width: int,
    columns: Sequence[int],
    labels: Sequence[str],
    first_line: int,
) -> FloatArray:
    """Numbers of some columns of the data part of a file.

    Args:
        data: the text after the header; its first line is line ``first_line`` of the file.
        sep: the field separator.
        width: number of fields of a row, from the header.
        columns: the 0-based fields to read.
        labels: their names, for messages.

    Returns:
        (n, len(columns)) floats; empty cells are NaN.
    """
    data = data.rstrip("\r\n")
    if not data:
        raise InputFormatError("no frames after the header", path=path, row=first_line)
    try:
        cells = pd.read_csv(
            io.StringIO(data),
            sep=sep,
            header=None,
            names=list(range(width)),
            usecols=list(columns),
            dtype=str,
            skip_blank_lines=False,
        )[list(columns)]
    except ValueError as err:
        raise InputFormatError(
            f"data rows do not match the {width} columns of the header: {err}", path=path
        ) from err
    values = np.column_stack(
        [pd.to_numeric(cells[c], errors="coerce").to_numpy(dtype=float) for c in columns]
    )
    bad = np.isnan(values) & cells.notna().to_numpy()
    if bad.any():
        i, j = (int(k) for k in np.argwhere(bad)[0])
        raise InputFormatError(
            f"cell {cells.iat[i, j]!r} in column {columns[j] + 1} ({labels[j]}) is not a number",
            path=path,
            row=first_line + i,
        )
    return values


def _select_body(path: Path, bodies: Sequence[str], requested: str | None, assets: str) -> str:
    """The rigid body to read among ``bodies``; ``assets`` describes the file when it has none."""
    if not bodies:
        raise InputFormatError(f"no rigid body found; assets seen: {assets}", path=path)
    if requested is None:
        if len(bodies) == 1:
            return bodies[0]
        raise InputFormatError(
            f"{len(bodies)} rigid bodies found ({', '.join(bodies)}): pass rigid_body to choose",
            path=path,
        )
    if requested not in bodies:
        raise InputFormatError(
            f"no rigid body named {requested!r}; rigid bodies found: {', '.join(bodies)}",
            path=path,
        )
    return requested


def _describe_assets(kinds: Sequence[str], names: Sequence[str]) -> str:
    """``"Marker: a, b, ... (18 in all)"`` per asset kind of the columns, or ``"no assets"``."""
    groups: dict[str, list[str]] = {}
    for kind, name in dict.fromkeys(zip(kinds, names, strict=True)):
        if kind:
            groups.setdefault(kind, []).append(name)
    return "; ".join(f"{kind}: {_listing(group)}" for kind, group in groups.items()) or "no assets"


def _listing(names: Sequence[str]) -> str:
    """The first ``_LISTED`` names, and how many there are in all if that is more."""
    shown = ", ".join(names[:_LISTED])
    return shown if len(names) <= _LISTED else f"{shown}, ... ({len(names)} in all)"


def _head_lines(text: str, n: int) -> list[str]:
    """The first ``n`` lines of ``text`` (fewer if it is shorter), without line endings."""
    return [line.rstrip("\r") for line in text.split("\n", n)[:n]]


def _csv_cells(line: str) -> list[str]:
    """The cells of one CSV line."""
    return next(csv.reader([line.rstrip("\r")]), [])


def _positive_float(path: Path, text: str, what: str, row: int | None) -> float:
    """``text`` as a positive finite number, or an error naming ``what``."""
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not (np.isfinite(value) and value > 0.0):
        raise InputFormatError(f"{what} {text!r} is not a positive number", path=path, row=row)
    return value


def _read_motive(path: Path, text: str, rigid_body: str | None) -> _Poses:
    """Poses of one rigid body of a Motive CSV export."""
    header = _parse_motive_header(path, text)
    rate, units = _motive_settings(path, header.info)
    bodies = list(
        dict.fromkeys(
            n for k, n in zip(header.kinds, header.names, strict=True) if k == "Rigid Body"
        )
    )
    body = _select_body(path, bodies, rigid_body, _describe_assets(header.kinds, header.names))
    columns = [_time_column(path, header), *_pose_columns(path, header, body)]
    labels = [header.axes[columns[0]], *(f"{body} {prop} {axis}" for prop, axis in _MOTIVE_POSE)]
    first_line = header.frame_line + 1
    values = _read_cells(path, header.data, ",", len(header.axes), columns, labels, first_line)
    pose = values[:, 1:]
    return _Poses(
        t=values[:, 0],
        p=pose[:, :3] * LENGTH_UNITS[units],
        q=pose[:, 3:],
        valid=_finite_rows(pose),
        first_line=first_line,
        attrs={
            "rate_hz": rate,
            "rigid_body": body,
            "source_format": f"motive-{header.info['Format Version']}",
            "length_units": units,
        },
    )


def _parse_motive_header(path: Path, text: str) -> _MotiveHeader:
    """The header of a Motive CSV, found by its ``Frame,`` row rather than by a line count."""
    match = _FRAME_ROW.search(text)
    if match is None:
        raise InputFormatError("not a Motive CSV header: no row starts with 'Frame,'", path=path)
    lines = [line.rstrip("\r") for line in text[: match.start()].split("\n")[:-1]]
    axes = _csv_cells(match.group())
    named, props = _asset_rows(path, lines)
    return _MotiveHeader(
        info=_key_values(lines[0]),
        kinds=_fit(named["Type"], len(axes)),
        names=_fit(named["Name"], len(axes)),
        props=_fit(props, len(axes)),
        axes=axes,
        frame_line=len(lines) + 1,
        data=text[match.end() + 1 :],
    )


def _key_values(line: str) -> dict[str, str]:
    """The key/value pairs of line 1 of a Motive CSV (``Format Version,1.23,Take Name,...``)."""
    cells = _csv_cells(line)
    return dict(zip(cells[::2], cells[1::2], strict=False))


def _asset_rows(path: Path, lines: Sequence[str]) -> tuple[dict[str, list[str]], list[str]]:
    """The Type/Name/ID rows by label, and the Rotation/Position row, of the header lines."""
    rows = [_csv_cells(line) for line in lines[1:] if line.strip()]
    if not rows:
        raise InputFormatError(
            "not a Motive CSV header: no Type, Name, ID rows before the 'Frame,' row",
            path=path,
            row=len(lines) + 1,
        )
    *assets, props = rows
    labels = [row[1] if len(row) > 1 else "" for row in assets]
    if not any(labels) and len(assets) == len(_ASSET_ROWS):
        # Format 1.21 leaves these rows unlabelled but writes them in this order.
        labels = list(_ASSET_ROWS)
    named = dict(zip(labels, assets, strict=True))
    if not {"Type", "Name"} <= named.keys():
        raise InputFormatError(
            "not a Motive CSV header: expected the rows Type, Name, ID before the "
            f"Rotation/Position row, found rows labelled {labels}",
            path=path,
            row=len(lines) + 1,
        )
    return named, props


def _fit(row: Sequence[str], width: int) -> list[str]:
    """``row`` cut or padded with empty cells to ``width`` cells; the Frame and Time columns,
    which hold the row labels (``Type``, ``Name``, ...), become empty."""
    cells = row[_LABEL_COLUMNS:width]
    return [*[""] * _LABEL_COLUMNS, *cells, *[""] * (width - _LABEL_COLUMNS - len(cells))]


def _motive_settings(path: Path, info: dict[str, str]) -> tuple[float, str]:
    """Export frame rate [Hz] and length units of line 1; refuse non-quaternion rotations."""
    rotation = _info_value(path, info, "Rotation Type")
    if rotation != "Quaternion":
        raise InputFormatError(
            f"Rotation Type {rotation!r} is not supported: export with Rotation Type Quaternion",
            path=path,
            row=1,
        )
    units = _info_value(path, info, "Length Units")
    if units not in LENGTH_UNITS:
        raise InputFormatError(
            f"Length Units {units!r} is not one of {', '.join(LENGTH_UNITS)}", path=path, row=1
        )
    rate = _positive_float(
        path, _info_value(path, info, "Export Frame Rate"), "Export Frame Rate", 1
    )
    return rate, units


def _info_value(path: Path, info: dict[str, str], key: str) -> str:
    """The value of ``key`` in line 1 of a Motive CSV."""
    if key not in info:
        raise InputFormatError(f"Motive header line 1 has no {key!r}", path=path, row=1)
    return info[key]


def _time_column(path: Path, header: _MotiveHeader) -> int:
    """Index of the time column (``Time (Seconds)``, or ``Time`` in format 1.21)."""
    found = [i for i, axis in enumerate(header.axes) if axis.startswith("Time")]
    if not found:
        raise InputFormatError(
            "missing columns: the 'Frame,' row has no Time column", path=path, row=header.frame_line
        )
    return found[0]


def _pose_columns(path: Path, header: _MotiveHeader, body: str) -> list[int]:
    """Indices of the position X, Y, Z and quaternion W, X, Y, Z columns of ``body``."""
    index = {
        (prop, axis): i
        for i, (kind, name, prop, axis) in enumerate(
            zip(header.kinds, header.names, header.props, header.axes, strict=True)
        )
        if kind == "Rigid Body" and name == body
    }
    missing = [f"{prop} {axis}" for prop, axis in _MOTIVE_POSE if (prop, axis) not in index]
    if missing:
        raise InputFormatError(
            f"missing columns of rigid body {body!r}: {', '.join(missing)}",
            path=path,
            row=header.frame_line,
        )
    return [index[key] for key in _MOTIVE_POSE]


def _read_qtm(path: Path, text: str, rigid_body: str | None) -> _Poses:
    """Poses of one body of a QTM 6-DoF TSV export."""
    header = _parse_qtm_header(text)
    included = header.keys.get("DATA_INCLUDED", [""])[0]
    if included != "6D":
        markers = header.keys.get("MARKER_NAMES", [])
        assets = _describe_assets(["Marker"] * len(markers), markers)
        raise InputFormatError(
            f"QTM TSV with DATA_INCLUDED {included!r} is not a 6-DoF export: "
            f"no rigid body found; assets seen: {assets}",
            path=path,
        )
    rate = _positive_float(path, header.keys.get("FREQUENCY", [""])[0], "FREQUENCY", None)
    bodies = header.keys.get("BODY_NAMES", [])
    body = _select_body(path, bodies, rigid_body, "no assets")
    columns = _qtm_columns(path, header, bodies.index(body), len(bodies))
    labels = [f"{body} {field}" for field in _QTM_FIELDS]
    values = _read_cells(path, header.data, "\t", header.width, columns, labels, header.data_line)
    # QTM marks a frame in which it could not fit the body with Residual -1.
    valid = _finite_rows(values) & (values[:, -1] != -1.0)
    # Rot[0..8] is column-major; occluded frames get the identity until they are blanked.
    matrices = np.where(
        valid[:, None, None], values[:, 3:12].reshape(-1, 3, 3).transpose(0, 2, 1), np.eye(3)
    )
    _check_near_one(
        path, np.linalg.det(matrices), valid, header.data_line, "rotation matrix determinant"
    )
    return _Poses(
        t=np.arange(len(values)) / rate,
        p=values[:, :3] * LENGTH_UNITS["Millimeters"],
        q=quat_from_matrix(matrices),
        valid=valid,
        first_line=header.data_line,
        attrs={
            "rate_hz": rate,
            "rigid_body": body,
            "source_format": "qtm-6d-tsv",
            "length_units": "Millimeters",
        },
    )


def _parse_qtm_header(text: str) -> _QtmHeader:
    """The ``KEY<TAB>value`` lines, the field-name row and the data part of a QTM TSV."""
    keys: dict[str, list[str]] = {}
    position = 0
    line_count = 0
    while match := _QTM_KEY.match(text, position):
        keys[match.group(1)] = match.group(2).rstrip("\r\t").split("\t")
        position = match.end()
        line_count += 1
    field_line, _, data = text[position:].partition("\n")
    return _QtmHeader(
        keys=keys,
        fields=[field.strip() for field in field_line.rstrip("\r").split("\t")],
        width=len(_head_lines(data, 1)[0].split("\t")),
        data_line=line_count + 2,
        data=data,
    )


def _qtm_columns(path: Path, header: _QtmHeader, index: int, n_bodies: int) -> list[int]:
    """Indices of the ``_QTM_FIELDS`` of body number ``index`` of ``n_bodies``."""
    missing = [field for field in _QTM_FIELDS if field not in header.fields]
    if missing:
        raise InputFormatError(
            f"missing columns in the QTM field row: {', '.join(missing)}",
            path=path,
            row=header.data_line - 1,
        )
    n_fields = len(header.fields)
    # QTM writes an empty separator field after each body; accept rows without it as well.
    strides = {n_bodies * n_fields: n_fields, n_bodies * (n_fields + 1): n_fields + 1}
    if header.width not in strides:
        raise InputFormatError(
            f"data rows have {header.width} fields, but {n_bodies} bodies of {n_fields} fields "
            f"need {' or '.join(map(str, strides))}",
            path=path,
            row=header.data_line,
        )
    offset = index * strides[header.width]
    return [offset + header.fields.index(field) for field in _QTM_FIELDS]


def _read_plain(path: Path, text: str, rigid_body: str | None) -> _Poses:
    """Poses of a plain CSV ``t,x,y,z,qx,qy,qz,qw`` (columns in any order)."""
    first, _, data = text.partition("\n")
    names = [cell.strip() for cell in _csv_cells(first)]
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
    values = _read_cells(path, data, ",", len(names), columns, _PLAIN_ORDER, 2)
    if len(values) < 2:
        raise InputFormatError("a plain CSV needs at least 2 frames to give its rate", path=path)
    return _Poses(
        t=values[:, 0],
        p=values[:, 1:4],
        q=values[:, 4:],
        valid=_finite_rows(values[:, 1:]),
        first_line=2,
        attrs={
            "rate_hz": 1.0 / float(np.median(np.diff(values[:, 0]))),
            "rigid_body": path.stem if rigid_body is None else rigid_body,
            "source_format": "plain-csv",
            "length_units": "Meters",
        },
    )


def _writer_scale(rate_hz: float, length_units: str) -> float:
    """Metres per unit of ``length_units``, after checking the writer's settings."""
    if not (np.isfinite(rate_hz) and rate_hz > 0.0):
        raise ConfigError(f"rate_hz must be a positive frame rate [Hz], got {rate_hz}")
    if length_units not in LENGTH_UNITS:
        raise ConfigError(f"length_units {length_units!r} is not one of {', '.join(LENGTH_UNITS)}")
    return LENGTH_UNITS[length_units]


def _writer_poses(df: pd.DataFrame) -> tuple[FloatArray, FloatArray, FloatArray, BoolArray]:
    """Times (n,) [s], positions (n, 3) [m], quaternions (n, 4) and visibility (n,) of a table."""
    missing = [c for c in ("t", *pose_columns()) if c not in df.columns]
    if missing:
        raise InputFormatError(f"the frame table has no columns {', '.join(missing)}")
    t = df["t"].to_numpy(dtype=float)
    if not np.isfinite(t).all():
        raise InputFormatError("the frame table has non-finite times t")
    pose = df[pose_columns()].to_numpy(dtype=float)
    visible = np.isfinite(pose).all(axis=1)
    if "valid" in df.columns:
        visible &= df["valid"].to_numpy(dtype=bool)
    return t, pose[:, :3], pose[:, 3:], visible


def _simulated_markers(
    p: FloatArray,
    q: FloatArray,
    visible: BoolArray,
    offsets: ArrayLike | None,
    rng: np.random.Generator | None,
) -> _Markers:
    """Markers at ``offsets`` (m, 3) [m] on the body at poses ``p`` (n, 3) [m], ``q`` (n, 4)."""
    offsets = np.zeros((0, 3)) if offsets is None else np.asarray(offsets, dtype=float)
    if offsets.ndim != 2 or offsets.shape[1] != 3:
        raise ConfigError(f"marker_offsets must have shape (m, 3), got {offsets.shape}")
    # Occluded frames get the identity so that the conversion never sees NaN; they are blanked.
    rotations = matrix_from_quat(np.where(visible[:, None], q, [1.0, 0.0, 0.0, 0.0]))
    solved = p[:, None, :] + np.einsum("nij,mj->nmi", rotations, offsets)
    noise = np.zeros_like(solved) if rng is None else rng.normal(0.0, MARKER_NOISE_M, solved.shape)
    deviation = np.linalg.norm(noise, axis=2)
    blank = np.where(visible, 1.0, np.nan)
    return _Markers(
        solved=solved * blank[:, None, None],
        measured=(solved + noise) * blank[:, None, None],
        quality=np.clip(1.0 - deviation / _MAX_DEFLECTION_M, 0.0, 1.0) * blank[:, None],
        # max() keeps a body without markers at error 0 instead of dividing by zero.
        error=deviation.sum(axis=1) / max(len(offsets), 1) * blank,
    )


def _xyz(kind: str, name: str, asset_id: str, prop: str, values: FloatArray) -> list[_Column]:
    """The X, Y, Z columns of ``values`` (n, 3)."""
    return [_Column(kind, name, asset_id, prop, axis, values[:, i]) for i, axis in enumerate("XYZ")]


def _body_columns(body: str, p: FloatArray, q: FloatArray, error: FloatArray) -> list[_Column]:
    """Rigid Body block: quaternion X, Y, Z, W (q (n, 4) scalar-first), position, marker error."""
    rotation = [
        _Column("Rigid Body", body, "1", "Rotation", axis, q[:, i])
        for axis, i in zip("XYZW", (1, 2, 3, 0), strict=True)
    ]
    return [
        *rotation,
        *_xyz("Rigid Body", body, "1", "Position", p),
        _Column("Rigid Body", body, "1", "Mean Marker Error", "", error),
    ]


def _marker_columns(body: str, markers: _Markers, scale: float) -> list[_Column]:
    """Rigid Body Marker blocks (expected position, quality), then Marker blocks (measured)."""
    expected: list[_Column] = []
    measured: list[_Column] = []
    for k in range(markers.solved.shape[1]):
        name = f"{body}:Marker{k + 1}"
        expected += _xyz("Rigid Body Marker", name, "1", "Position", markers.solved[:, k] / scale)
        expected.append(
            _Column("Rigid Body Marker", name, "1", "Marker Quality", "", markers.quality[:, k])
        )
        measured += _xyz("Marker", name, f"1:{k + 1}", "Position", markers.measured[:, k] / scale)
    return [*expected, *measured]


def _motive_text(info: dict[str, str], columns: Sequence[_Column], t: FloatArray) -> str:
    """The Motive 1.23 CSV text: line 1 ``info``, an empty line, five header rows, the frames."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\r\n")
    writer.writerow([cell for pair in info.items() for cell in pair])
    writer.writerow([])
    writer.writerow(["", "Type", *(c.kind for c in columns)])
    writer.writerow(["", "Name", *(c.name for c in columns)])
    writer.writerow(["", "ID", *(c.asset_id for c in columns)])
    writer.writerow(["", "", *(c.prop for c in columns)])
    writer.writerow(["Frame", "Time (Seconds)", *(c.axis for c in columns)])
    frames = pd.DataFrame(np.column_stack([t, *(c.values for c in columns)]))
    frames.insert(0, "frame", np.arange(len(t)))
    frames.to_csv(out, header=False, index=False, float_format="%.6f", lineterminator="\r\n")
    return out.getvalue()
