"""The frame table every tracking reader gives, and the per-frame poses it is made from.

The table's columns are ``TRACKING_COLUMNS`` (see :mod:`prosip.io.tracking`); a reader hands
its poses as read (``Poses``) to ``frame_table``, which checks the times and the quaternion
norms the same way for every format. ``pose_arrays`` is the way back, for the writer.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.errors import InputFormatError
from prosip.geometry.rotations import continuous_quats
from prosip.tables.columns import pose_columns

__all__ = [
    "LENGTH_UNITS",
    "NEAR_ORIGIN",
    "RATES_HZ",
    "TOP_SPEED",
    "TRACKING_COLUMNS",
    "Poses",
    "check_near_one",
    "frame_table",
    "pose_arrays",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

TRACKING_COLUMNS = ("t", *pose_columns(), "valid")

LENGTH_UNITS = {"Meters": 1.0, "Centimeters": 0.01, "Millimeters": 0.001}
"""Metres per unit, for each value of the Motive ``Length Units`` setting."""

# Quaternion norms and matrix determinants this far from 1 mean misread columns; the printed
# precision of real exports keeps them within 1e-4.
_UNIT_TOLERANCE = 1e-2

REACH = 50.0
"""No tracked position lies farther than this from the tracking system's origin [m]: optical
tracking volumes are a few metres to tens of metres across. Beyond it the length units are
wrong (millimetres read as metres)."""

RATES_HZ = (10.0, 10_000.0)
"""The frame rates an optical tracking system records a hand-held tool at [Hz] (30-360 Hz is
usual). Outside them the time unit is wrong (milliseconds read as seconds) or so is the rate."""

TOP_SPEED = 30.0
"""No hand moves a tool faster than this [m/s] (a pitcher's hand reaches about 20 m/s; people
wipe at 0.1-0.3 m/s). Faster between neighbouring frames, a row is in another length unit."""

NEAR_ORIGIN = 0.005
"""A tracked tool is never within this of the tracking origin for a whole take [m]; a take
that is has positions in metres read as millimetres (a tracking volume of 5 m becomes 5 mm)."""

# The time column's step may differ from the export's frame period this much (Motive rounds its
# times to milliseconds: a 360 Hz export steps 2.8 or 2.7 ms); more means another time unit.
_PERIOD_TOLERANCE = 0.25


@dataclass(frozen=True)
class Poses:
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


def frame_table(path: Path, poses: Poses) -> pd.DataFrame:
    """The checked output table of raw poses: unit, sign-continuous quaternions, NaN if occluded.

    Raises:
        InputFormatError: naming the row: missing or non-increasing times, a frame rate
            outside :data:`RATES_HZ`, a time step that is not the frame period, a quaternion
            that is not unit, a position beyond :data:`REACH`, a step between visible frames
            faster than :data:`TOP_SPEED`; every frame occluded, or all within
            :data:`NEAR_ORIGIN` of the origin.
    """
    _check_time(path, poses.t, poses.first_line)
    rate_hz = float(str(poses.attrs["rate_hz"]))
    _check_rate(path, rate_hz)
    _check_period(path, poses.t, rate_hz)
    if not poses.valid.any():
        raise InputFormatError(
            f"all {len(poses.t)} frames of rigid body {poses.attrs['rigid_body']!r} are occluded",
            path=path,
        )
    norms = np.linalg.norm(poses.q, axis=1)
    check_near_one(path, norms, poses.valid, poses.first_line, "quaternion norm")
    _check_reach(path, poses)
    _check_jumps(path, poses)
    _check_spread(path, poses)
    q = np.full_like(poses.q, np.nan)
    q[poses.valid] = continuous_quats(poses.q[poses.valid] / norms[poses.valid, None])
    p = np.where(poses.valid[:, None], poses.p, np.nan)
    table = pd.DataFrame(np.column_stack([poses.t, p, q]), columns=list(TRACKING_COLUMNS[:-1]))
    table["valid"] = poses.valid
    table.attrs.update(poses.attrs, path=str(path))
    return table


def check_near_one(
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


def pose_arrays(df: pd.DataFrame) -> tuple[FloatArray, FloatArray, FloatArray, BoolArray]:
    """Times (n,) [s], positions (n, 3) [m], quaternions (n, 4) and visibility (n,) of a table.

    A frame is visible where ``valid`` (if present) is True and no pose cell is NaN.

    Raises:
        InputFormatError: ``df`` lacks pose columns or has non-finite times.
    """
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


def _check_rate(path: Path, rate_hz: float) -> None:
    """Refuse a frame rate outside :data:`RATES_HZ`."""
    low, high = RATES_HZ
    if not low <= rate_hz <= high:
        raise InputFormatError(
            f"a frame rate of {rate_hz:.6g} Hz ({1.0 / rate_hz:.6g} s a frame), outside the "
            f"{low:g}-{high:g} Hz of optical tracking: are the times in another unit than "
            "seconds (ms), or is the rate wrong?",
            path=path,
        )


def _check_period(path: Path, t: FloatArray, rate_hz: float) -> None:
    """Refuse a time column whose median step is not the frame period 1 / rate_hz."""
    if len(t) < 2:
        return
    step = float(np.median(np.diff(t)))
    if abs(step * rate_hz - 1.0) > _PERIOD_TOLERANCE:
        raise InputFormatError(
            f"the time column advances {step:.6g} per frame, but the frame rate is "
            f"{rate_hz:g} Hz ({1.0 / rate_hz:.6g} s a frame): is the time in another unit "
            "(ms), or the rate wrong?",
            path=path,
        )


def _check_reach(path: Path, poses: Poses) -> None:
    """Refuse a valid frame farther than REACH from the origin, naming its row."""
    p = np.where(poses.valid[:, None], poses.p, 0.0)
    # scaled so that a coordinate of 1e300 does not overflow the norm to inf
    scale = np.maximum(np.abs(p).max(axis=1), 1e-300)
    distance = scale * np.linalg.norm(p / scale[:, None], axis=1)
    far = ~(distance <= REACH)
    if far.any():
        i = _first(far)
        units = poses.attrs.get("length_units", "metres")
        raise InputFormatError(
            f"a position {distance[i]:.6g} m from the tracking origin, beyond {REACH:g} m: the "
            f"file's length units are {units}; are the positions in another unit?",
            path=path,
            row=poses.first_line + i,
        )


def _check_jumps(path: Path, poses: Poses) -> None:
    """Refuse a visible frame that lies farther from the visible frame before it than a hand
    moves a tool in the time between them (:data:`TOP_SPEED`), naming its row."""
    rows = np.flatnonzero(poses.valid)
    p = poses.p[rows]
    step = np.linalg.norm(np.diff(p, axis=0), axis=1)
    speed = step / np.diff(poses.t[rows])
    fast = ~(speed <= TOP_SPEED)
    if fast.any():
        i = _first(fast)
        before, after = float(np.linalg.norm(p[i])), float(np.linalg.norm(p[i + 1]))
        ratio = max(before, after) / max(min(before, after), 1e-12)
        raise InputFormatError(
            f"the position jumps {step[i]:.6g} m from the visible row before ({speed[i]:.4g} "
            f"m/s, faster than a hand moves a tool, {TOP_SPEED:g} m/s); its distance from the "
            f"origin is {ratio:.4g} times the other's: does a row hold another length unit than "
            f"the file's {poses.attrs.get('length_units', 'metres')}?",
            path=path,
            row=poses.first_line + int(rows[i + 1]),
        )


def _check_spread(path: Path, poses: Poses) -> None:
    """Refuse a take whose visible positions all lie within :data:`NEAR_ORIGIN` of the
    origin."""
    farthest = float(np.linalg.norm(poses.p[poses.valid], axis=1).max())
    if farthest < NEAR_ORIGIN:
        raise InputFormatError(
            f"every position lies within {NEAR_ORIGIN * 1e3:g} mm of the tracking origin "
            f"(the farthest {farthest * 1e3:.3g} mm): no tracked tool stays there for a whole "
            f"take; the file's length units are {poses.attrs.get('length_units', 'metres')}: "
            "are the positions in another unit (metres read as millimetres)?",
            path=path,
        )


def _first(mask: BoolArray) -> int:
    """Index of the first True of a boolean mask (n,) that holds at least one."""
    return int(np.argmax(mask))
