"""Reading and writing a force/torque sensor export, ``demos/<series>/<trial>.ft.csv``: the 6-axis
F/T sensor between the handle and the sponge of the instrumented cleaning tool, recorded at its
own rate (typically 500-1000 Hz) on its own clock.

The file: optional comment lines starting with ``#`` (the writer writes one), the header
``t,fx,fy,fz,tx,ty,tz``, then one row a sample: time [s] on the sensor's clock, force [N] and
torque [N m] in the sensor frame.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.errors import InputFormatError
from prosip.io.atomic import atomic_path
from prosip.tables.columns import FT_COLUMNS

__all__ = [
    "FT_COLUMNS",
    "FT_MAX_FORCE_N",
    "FT_MAX_TORQUE_NM",
    "FT_MIN_ROWS",
    "FT_RATES_HZ",
    "format_force_torque_csv",
    "read_force_torque",
    "write_force_torque_csv",
]

FloatArray = NDArray[np.float64]

FT_RATES_HZ = (20.0, 20000.0)
"""The median sample rates [Hz] a force/torque export may have (a time step in seconds)."""

FT_MAX_FORCE_N = 5000.0
"""The largest absolute force [N] read: a hand-held tool's sensor reads under a few hundred N."""

FT_MAX_TORQUE_NM = 500.0
"""The largest absolute torque [N m] read."""

FT_MIN_ROWS = 10
"""The fewest samples an export may have."""

_COMMENT = "# prosip force/torque export: sensor frame, t [s], force [N], torque [N m]"
_HEADER = ",".join(FT_COLUMNS)
_NAN_WORDS = ("nan", "+nan", "-nan")
_RATE_SLACK = 1e-6


def read_force_torque(path: str | Path) -> pd.DataFrame:
    """The samples of a force/torque export.

    Args:
        path: the export, ``demos/<series>/<trial>.ft.csv``.

    Returns:
        (n, 7) float64 table with exactly the columns :data:`FT_COLUMNS` (n >= 10): ``t`` [s]
        strictly increasing on the sensor's clock, ``fx, fy, fz`` [N] and ``tx, ty, tz``
        [N m] in the sensor frame; ``attrs`` ``rate_hz`` (float, 1 / the median time step
        [Hz]) and ``path`` (str).

    Raises:
        InputFormatError: naming the file, and the 1-based line where it applies: the file is
            missing, unreadable or empty; its header is not :data:`FT_COLUMNS`; a row has
            another number of cells, or a cell that is not a finite number; fewer than
            :data:`FT_MIN_ROWS` rows; time not strictly increasing; a median rate outside
            :data:`FT_RATES_HZ` (time in milliseconds); a force beyond
            :data:`FT_MAX_FORCE_N` or a torque beyond :data:`FT_MAX_TORQUE_NM` (another unit).
    """
    path = Path(path)
    text = _read_text(path)
    lines = text.split("\n")
    header = _header_index(path, lines)
    _check_header(path, lines[header], header + 1)
    first_line = header + 2  # the 1-based line of the first row
    rows = lines[header + 1 :]
    while rows and not rows[-1].strip():
        rows.pop()
    if len(rows) < FT_MIN_ROWS:
        raise InputFormatError(
            f"has {len(rows)} rows after its header; a force/torque export needs at least "
            f"{FT_MIN_ROWS} to give its rate",
            path=path,
        )
    data = "\n".join(rows)
    _check_widths(path, data, first_line)
    values = _numbers(path, data, first_line)
    _check_time(path, values[:, 0], first_line)
    rate_hz = _check_rate(path, values[:, 0])
    _check_magnitude(path, values, (1, 2, 3), FT_MAX_FORCE_N, first_line)
    _check_magnitude(path, values, (4, 5, 6), FT_MAX_TORQUE_NM, first_line)
    frame = pd.DataFrame(values, columns=list(FT_COLUMNS))
    frame.attrs["rate_hz"] = rate_hz
    frame.attrs["path"] = str(path)
    return frame


def format_force_torque_csv(frame: pd.DataFrame) -> str:
    """The text of a force/torque export of ``frame``.

    Args:
        frame: (n, >= 7) table with the columns :data:`FT_COLUMNS` (others are left out):
            ``t`` [s], ``fx, fy, fz`` [N], ``tx, ty, tz`` [N m] in the sensor frame.

    Returns:
        The comment line, the header and one row a sample (``t`` with 6 decimals, the others
        with 5), each ending in ``\\n``.

    Raises:
        ValueError: ``frame`` lacks a column of :data:`FT_COLUMNS` (a programming error).
    """
    missing = [c for c in FT_COLUMNS if c not in frame.columns]
    if missing:
        raise ValueError(
            f"a force/torque frame needs the columns {', '.join(FT_COLUMNS)}; "
            f"missing: {', '.join(missing)}"
        )
    values = frame[list(FT_COLUMNS)].to_numpy(dtype=np.float64)
    buffer = io.StringIO()
    buffer.write(f"{_COMMENT}\n{_HEADER}\n")
    np.savetxt(buffer, values, fmt=["%.6f"] + ["%.5f"] * 6, delimiter=",", newline="\n")
    return buffer.getvalue()


def write_force_torque_csv(path: str | Path, text: str) -> None:
    """Write ``text`` (from :func:`format_force_torque_csv`) to ``path`` atomically, making its
    parent folders.

    Raises:
        OutputError: naming ``path``: it cannot be written (a folder, a read-only parent).
    """
    with atomic_path(path) as tmp:
        tmp.write_bytes(text.encode("utf-8"))


def _read_text(path: Path) -> str:
    """The text of the file, with ``\\n`` line endings and without a byte-order mark."""
    try:
        raw = path.read_bytes()
    except OSError as err:
        raise InputFormatError(
            f"cannot be read ({err.strerror or err}): a force/torque export "
            "demos/<series>/<trial>.ft.csv is expected there",
            path=path,
        ) from err
    text = raw.decode("utf-8", errors="replace").removeprefix("\ufeff")
    if not text.strip():
        raise InputFormatError(
            f"is empty; a force/torque export has the header {_HEADER} and rows of numbers",
            path=path,
        )
    return text.replace("\r\n", "\n")


def _header_index(path: Path, lines: list[str]) -> int:
    """The 0-based index of the header: the first line that is not blank or a ``#`` comment."""
    for i, line in enumerate(lines):
        stripped = line.strip()
        if stripped and not stripped.startswith("#"):
            return i
    raise InputFormatError(
        f"has only comment lines; a force/torque export needs the header {_HEADER} and rows "
        "of numbers after them",
        path=path,
    )


def _check_header(path: Path, line: str, row: int) -> None:
    """Refuse a header that is not :data:`FT_COLUMNS` (cells stripped, in any case)."""
    names = tuple(cell.strip().lower() for cell in line.split(","))
    if names != FT_COLUMNS:
        found = line.strip()
        shown = found if len(found) <= 80 else found[:77] + "..."
        raise InputFormatError(
            f"the header is {shown!r}; a force/torque export's header must be {_HEADER} "
            "(t [s], force [N], torque [N m] in the sensor frame)",
            path=path,
            row=row,
        )


def _check_widths(path: Path, data: str, first_line: int) -> None:
    """Refuse a row of ``data`` (the rows joined by ``\\n``) with another number of cells than
    the header's 7 (commas counted in the bytes: UTF-8 has no ``,`` or ``\\n`` inside a
    character)."""
    raw = np.frombuffer(data.encode("utf-8"), dtype=np.uint8)
    ends = np.flatnonzero(raw == ord("\n"))
    commas = np.bincount(
        np.searchsorted(ends, np.flatnonzero(raw == ord(","))), minlength=len(ends) + 1
    )
    wrong = np.flatnonzero(commas + 1 != len(FT_COLUMNS))
    if len(wrong):
        i = int(wrong[0])
        raise InputFormatError(
            f"the row has {commas[i] + 1} cells where the header has {len(FT_COLUMNS)} "
            f"({_HEADER}): the file is cut short or damaged, or uses decimal commas (the "
            "decimal separator must be '.')",
            path=path,
            row=first_line + i,
        )


def _numbers(path: Path, data: str, first_line: int) -> FloatArray:
    """(n, 7) numbers of the rows ``data`` (each of 7 cells), or an error naming the first
    cell that is not a finite number, its line and column."""
    try:
        values = pd.read_csv(
            io.StringIO(data), header=None, names=list(FT_COLUMNS), dtype=np.float64
        ).to_numpy(dtype=np.float64)
    except ValueError:  # a cell that is not a number
        pass
    else:
        if len(values) == data.count("\n") + 1 and np.isfinite(values).all():
            return values
    # A cell that is not a finite number: the cells as text, to name the first.
    return _located_numbers(path, data, first_line)


def _located_numbers(path: Path, data: str, first_line: int) -> FloatArray:
    """:func:`_numbers` with the cells read as text (slower): an error names the first cell
    that is not a finite number."""
    cells = pd.read_csv(
        io.StringIO(data),
        header=None,
        names=list(FT_COLUMNS),
        dtype=str,
        na_filter=False,
        skip_blank_lines=False,
    )
    texts = [cells[c].str.strip() for c in FT_COLUMNS]
    values = np.column_stack(
        [pd.to_numeric(t, errors="coerce").to_numpy(dtype=np.float64) for t in texts]
    )
    bad = ~np.isfinite(values)
    if bad.any():
        i, j = (int(k) for k in np.argwhere(bad)[0])
        cell = str(texts[j].iat[i])
        if np.isinf(values[i, j]):
            problem = "is infinite"
        elif cell.lower() in _NAN_WORDS:
            problem = "is NaN"
        elif not cell:
            problem = "is empty"
        else:
            problem = "is not a number"
        raise InputFormatError(
            f"cell {cell!r} in column {j + 1} ({FT_COLUMNS[j]}) {problem}; every cell of a "
            "force/torque export must be a finite number",
            path=path,
            row=first_line + i,
        )
    return values


def _check_time(path: Path, t: FloatArray, first_line: int) -> None:
    """Refuse times (n,) [s] that are not strictly increasing, naming the line."""
    back = np.flatnonzero(np.diff(t) <= 0.0)
    if len(back):
        i = int(back[0]) + 1
        how = "repeats" if t[i] == t[i - 1] else "comes before"
        raise InputFormatError(
            f"time {t[i]:.6f} s {how} {t[i - 1]:.6f} s of the row before: t must be strictly "
            "increasing",
            path=path,
            row=first_line + i,
        )


def _check_rate(path: Path, t: FloatArray) -> float:
    """The median rate [Hz] of strictly increasing times (n,) [s], refused outside
    :data:`FT_RATES_HZ`."""
    step = float(np.median(np.diff(t)))
    rate_hz = 1.0 / step
    low, high = FT_RATES_HZ
    if step >= 0.5:
        raise InputFormatError(
            f"the median time step is {step:g}, a rate of {rate_hz:g} Hz if in seconds: is "
            f"its time in milliseconds? t must be in seconds (a force/torque sensor records "
            f"at {low:g}-{high:g} Hz)",
            path=path,
        )
    # a relative slack for times rounded in the file (20 Hz at 6 decimals reads as 19.99999)
    if not low * (1 - _RATE_SLACK) <= rate_hz <= high * (1 + _RATE_SLACK):
        raise InputFormatError(
            f"the median rate {rate_hz:.6g} Hz (time step {step:g} s) is outside the "
            f"{low:g}-{high:g} Hz of a force/torque sensor: t must be in seconds",
            path=path,
        )
    return rate_hz


def _check_magnitude(
    path: Path, values: FloatArray, columns: tuple[int, ...], limit: float, first_line: int
) -> None:
    """Refuse forces [N] or torques [N m] ``values[:, columns]`` beyond ``limit`` in absolute
    value, naming the largest, its line and column."""
    size = np.abs(values[:, list(columns)])
    i, k = (int(n) for n in np.unravel_index(int(np.argmax(size)), size.shape))
    if size[i, k] > limit:
        j = columns[k]
        what, unit, other = ("force", "N", "mN") if j <= 3 else ("torque", "N m", "N mm")
        raise InputFormatError(
            f"{what} {values[i, j]:.6g} in column {j + 1} ({FT_COLUMNS[j]}) is beyond "
            f"{limit:g} {unit} in absolute value: a hand-held tool's sensor reads under a few "
            f"hundred N; is it in another unit such as {other}? {what}s must be in {unit}",
            path=path,
            row=first_line + i,
        )
