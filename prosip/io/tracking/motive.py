"""OptiTrack Motive CSV exports: the reader, and the writer of the demo world's exports.

Checked on format 1.21 and 1.23 exports. Line 1 holds key/value pairs; the header rows Type,
Name, ID (unlabelled in 1.21) and the Rotation/Position row follow, then the row that starts with
``Frame,``. Each rigid body has a quaternion X, Y, Z, W and a position X, Y, Z; an occluded
frame leaves the whole block empty. The writer adds, like Motive, the body's Mean Marker Error
and, given ``MotiveMarkers``, a Rigid Body Marker block (expected position, Marker Quality) and a
Marker block (measured position) per marker.
"""

from __future__ import annotations

import csv
import io
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.errors import ConfigError, InputFormatError
from prosip.io.atomic import write_atomic
from prosip.io.tracking.assets import describe_assets, select_body
from prosip.io.tracking.cells import csv_cells, finite_rows, positive_float, read_cells
from prosip.io.tracking.frames import LENGTH_UNITS, Poses, pose_arrays

__all__ = ["MotiveMarkers", "format_motive_csv", "read_motive", "write_motive_csv"]

FloatArray = NDArray[np.float64]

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


class _Column(NamedTuple):
    """One column of a Motive export: its header cells and its (n,) values in file units."""

    kind: str
    name: str
    asset_id: str
    prop: str
    axis: str
    values: FloatArray


@dataclass(frozen=True)
class MotiveMarkers:
    """What Motive exports of the m markers of a rigid body over n frames; NaN cells stay empty.

    Attributes:
        expected: (n, m, 3) marker positions given by the body pose (Rigid Body Marker) [m].
        measured: (n, m, 3) measured marker positions (Marker) [m].
        quality: (n, m) Marker Quality in [0, 1].
        mean_error: (n,) the body's Mean Marker Error: mean distance between the measured and
            expected positions [m].
    """

    expected: FloatArray
    measured: FloatArray
    quality: FloatArray
    mean_error: FloatArray


def read_motive(path: Path, text: str, rigid_body: str | None) -> Poses:
    """Poses of one rigid body of a Motive CSV export."""
    header = _parse_motive_header(path, text)
    rate, units = _motive_settings(path, header.info)
    bodies = list(
        dict.fromkeys(
            n for k, n in zip(header.kinds, header.names, strict=True) if k == "Rigid Body"
        )
    )
    body = select_body(path, bodies, rigid_body, describe_assets(header.kinds, header.names))
    columns = [_time_column(path, header), *_pose_columns(path, header, body)]
    labels = [header.axes[columns[0]], *(f"{body} {prop} {axis}" for prop, axis in _MOTIVE_POSE)]
    first_line = header.frame_line + 1
    values = read_cells(path, header.data, ",", len(header.axes), columns, labels, first_line)
    _check_frame_count(path, header.info, len(values))
    pose = values[:, 1:]
    return Poses(
        t=values[:, 0],
        p=pose[:, :3] * LENGTH_UNITS[units],
        q=pose[:, 3:],
        valid=finite_rows(pose),
        first_line=first_line,
        attrs={
            "rate_hz": rate,
            "rigid_body": body,
            "source_format": f"motive-{header.info['Format Version']}",
            "length_units": units,
        },
    )


def _check_frame_count(path: Path, info: dict[str, str], rows: int) -> None:
    """Refuse an export with fewer frame rows than line 1 declares (a file cut short)."""
    declared = info.get("Total Exported Frames")
    if declared is not None and declared.strip().isdigit() and rows < int(declared):
        raise InputFormatError(
            f"line 1 declares {int(declared)} exported frames, but the file holds {rows}: "
            "it is truncated; export it again",
            path=path,
        )


def format_motive_csv(
    df: pd.DataFrame,
    *,
    rigid_body: str,
    rate_hz: float,
    length_units: str = "Meters",
    take_name: str = "prosip demo",
    markers: MotiveMarkers | None = None,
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
        markers: the body's markers over the n frames, written as Motive's marker blocks, and
            their Mean Marker Error; None writes no marker blocks and a Mean Marker Error of 0.

    Raises:
        InputFormatError: ``df`` lacks pose columns or has non-finite times.
        ConfigError: a non-positive rate, unknown units or markers not of n frames.
    """
    scale = _writer_scale(rate_hz, length_units)
    t, p, q, visible = pose_arrays(df)
    blank = np.where(visible, 1.0, np.nan)
    error = np.where(visible, 0.0, np.nan)
    marker_columns: list[_Column] = []
    if markers is not None:
        error = _checked(markers, len(t)).mean_error
        marker_columns = _marker_columns(rigid_body, markers, scale)
    body = _body_columns(rigid_body, p * blank[:, None] / scale, q * blank[:, None], error / scale)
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
    return _motive_text(info, [*body, *marker_columns], t)


def write_motive_csv(path: str | Path, text: str) -> Path:
    """Write the text of ``format_motive_csv`` to ``path`` atomically, keeping its CRLF endings."""
    return write_atomic(path, lambda tmp: tmp.write_text(text, encoding="utf-8", newline=""))


def _parse_motive_header(path: Path, text: str) -> _MotiveHeader:
    """The header of a Motive CSV, found by its ``Frame,`` row rather than by a line count."""
    match = _FRAME_ROW.search(text)
    if match is None:
        raise InputFormatError("not a Motive CSV header: no row starts with 'Frame,'", path=path)
    lines = [line.rstrip("\r") for line in text[: match.start()].split("\n")[:-1]]
    axes = csv_cells(match.group())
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
    cells = csv_cells(line)
    return dict(zip(cells[::2], cells[1::2], strict=False))


def _asset_rows(path: Path, lines: Sequence[str]) -> tuple[dict[str, list[str]], list[str]]:
    """The Type/Name/ID rows by label, and the Rotation/Position row, of the header lines."""
    rows = [csv_cells(line) for line in lines[1:] if line.strip()]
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
    rate = positive_float(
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
    """Indices of the position X, Y, Z and quaternion W, X, Y, Z columns of ``body``.

    Raises:
        InputFormatError: a column is missing, or two rigid bodies share the name.
    """
    index: dict[tuple[str, str], int] = {}
    for i, (kind, name, prop, axis) in enumerate(
        zip(header.kinds, header.names, header.props, header.axes, strict=True)
    ):
        if kind != "Rigid Body" or name != body:
            continue
        if (prop, axis) in index:
            raise InputFormatError(
                f"two rigid bodies are named {body!r} (their {prop} {axis} in columns "
                f"{index[prop, axis] + 1} and {i + 1}): rename one in Motive and export again",
                path=path,
                row=header.frame_line,
            )
        index[prop, axis] = i
    missing = [f"{prop} {axis}" for prop, axis in _MOTIVE_POSE if (prop, axis) not in index]
    if missing:
        raise InputFormatError(
            f"missing columns of rigid body {body!r}: {', '.join(missing)}",
            path=path,
            row=header.frame_line,
        )
    return [index[key] for key in _MOTIVE_POSE]


def _writer_scale(rate_hz: float, length_units: str) -> float:
    """Metres per unit of ``length_units``, after checking the writer's settings."""
    if not (np.isfinite(rate_hz) and rate_hz > 0.0):
        raise ConfigError(f"rate_hz must be a positive frame rate [Hz], got {rate_hz}")
    if length_units not in LENGTH_UNITS:
        raise ConfigError(f"length_units {length_units!r} is not one of {', '.join(LENGTH_UNITS)}")
    return LENGTH_UNITS[length_units]


def _checked(markers: MotiveMarkers, n: int) -> MotiveMarkers:
    """``markers``, after checking that they hold the shapes of m markers over ``n`` frames."""
    m = markers.expected.shape[1] if markers.expected.ndim == 3 else -1
    shapes = {
        "expected": (markers.expected.shape, (n, m, 3)),
        "measured": (markers.measured.shape, (n, m, 3)),
        "quality": (markers.quality.shape, (n, m)),
        "mean_error": (markers.mean_error.shape, (n,)),
    }
    wrong = [f"{name} {got}" for name, (got, want) in shapes.items() if got != want]
    if wrong:
        raise ConfigError(
            f"markers must cover the {n} frames of the table as (n, m, 3) positions, (n, m) "
            f"qualities and an (n,) error; got {', '.join(wrong)}"
        )
    return markers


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


def _marker_columns(body: str, markers: MotiveMarkers, scale: float) -> list[_Column]:
    """Rigid Body Marker blocks (expected position, quality), then Marker blocks (measured)."""
    expected: list[_Column] = []
    measured: list[_Column] = []
    for k in range(markers.expected.shape[1]):
        name = f"{body}:Marker{k + 1}"
        expected += _xyz("Rigid Body Marker", name, "1", "Position", markers.expected[:, k] / scale)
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
    frames = np.column_stack([t, *(c.values for c in columns)])
    cells = [[str(k) for k in range(len(t))], *(_six_decimals(x) for x in frames.T)]
    out.write("".join(",".join(row) + "\r\n" for row in zip(*cells, strict=True)))
    return out.getvalue()


def _six_decimals(values: FloatArray) -> list[str]:
    """Each value with 6 decimals, an empty cell for NaN: the cells ``DataFrame.to_csv`` writes
    with ``float_format="%.6f"``, in a third of its time (it formats a cell at a time through
    pandas' formatter)."""
    return ["" if v != v else f"{v:.6f}" for v in values.tolist()]
