"""Gap filling, zero-phase Butterworth filtering and filter-based downsampling (paper IV-A.1).

Occluded frames are interpolated when the gap is short (linear in position, slerp in
rotation); a longer gap splits the recording into parts, which are filtered separately so that
the filter never smears across missing data. Each part is then low-pass filtered (third-order
Butterworth, run forwards and backwards) and resampled on a grid of the target rate that is
aligned to multiples of the sampling period, so that two recordings of the same motion land on
the same timestamps.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import NDArray
from scipy.interpolate import CubicSpline
from scipy.spatial.transform import Rotation, Slerp

from prosip.errors import InputFormatError, SettingError
from prosip.geometry.rotations import continuous_quats
from prosip.settings import Settings, setting
from prosip.tables.columns import pose_columns

__all__ = ["FilterConfig", "filter_trajectory", "lowpass", "split_at_gaps"]

POSITION = ["px", "py", "pz"]
QUAT = ["qw", "qx", "qy", "qz"]


@dataclass(frozen=True)
class FilterConfig(Settings):
    """Settings of the filtering stage.

    Attributes:
        max_gap_s: longest run of occluded frames [s] that is interpolated; longer splits.
        cutoff_hz: Butterworth cut-off frequency [Hz]; must lie below half the target rate.
        order: Butterworth order (the paper uses 3).
        target_rate_hz: rate of the output [Hz].
        min_part_s: parts shorter than this [s] are dropped.
    """

    max_gap_s: float = setting(
        0.1, low=0, doc="longest gap interpolated [s]; longer ones split the trial"
    )
    cutoff_hz: float = setting(
        12.0, low=0, low_open=True, doc="Butterworth cut-off [Hz]; below half the target rate"
    )
    order: int = setting(3, low=1, high=10, doc="Butterworth order (the paper's: 3)")
    target_rate_hz: float = setting(
        200.0, low=0, low_open=True, high=10000.0, doc="rate after downsampling [Hz]"
    )
    min_part_s: float = setting(0.5, low=0, doc="shorter parts are dropped [s]")

    def check(self) -> None:
        if self.cutoff_hz >= self.target_rate_hz / 2:
            raise SettingError(
                "cutoff_hz",
                f"is {self.cutoff_hz} Hz; it must lie below half the target rate "
                f"({self.target_rate_hz / 2} Hz) for the downsampling not to alias",
            )


def split_at_gaps(
    t: NDArray[np.float64], valid: NDArray[np.bool_], rate_hz: float, max_gap_s: float
) -> list[slice]:
    """Index ranges of the parts between gaps longer than ``max_gap_s``: occluded frames, or a
    jump in the time column (a paused recording).

    Args:
        t: (n,) frame times [s].
        valid: (n,) True where the frame holds a pose.
        rate_hz: sampling rate [Hz].

    Returns:
        Slices over the frames; each starts and ends on a valid frame.
    """
    idx = np.flatnonzero(valid)
    if len(idx) == 0:
        return []
    # A gap of k missing frames spans k + 1 sampling periods between valid neighbours.
    breaks = np.flatnonzero(np.diff(t[idx]) > max_gap_s + 0.5 / rate_hz)
    starts = np.concatenate([[idx[0]], idx[breaks + 1]])
    ends = np.concatenate([idx[breaks], [idx[-1]]])
    return [slice(int(a), int(b) + 1) for a, b in zip(starts, ends, strict=True)]


def _fill(
    t: NDArray[np.float64], p: NDArray[np.float64], q: NDArray[np.float64], valid: NDArray[np.bool_]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Interpolate positions linearly and rotations by slerp over the invalid frames."""
    if valid.all():
        return p, q
    tv = t[valid]
    p_out = np.column_stack([np.interp(t, tv, p[valid, k]) for k in range(3)])
    slerp = Slerp(tv, Rotation.from_quat(q[valid], scalar_first=True))
    q_out = q.copy()
    q_out[~valid] = slerp(t[~valid]).as_quat(scalar_first=True)
    return p_out, continuous_quats(q_out)


def lowpass(
    x: NDArray[np.float64], rate_hz: float, cutoff_hz: float, order: int
) -> NDArray[np.float64]:
    """Zero-phase Butterworth low-pass along axis 0 of x (n, ...).

    The signal is extended at both ends by odd reflection over about ten time constants of the
    filter (or as far as it goes), so that a uniform motion passes unchanged to its very ends;
    scipy's default extension of a few samples lets the ends drift by millimetres.
    """
    # imported here: scipy.signal takes most of a second to import (it imports scipy.stats),
    # and most of the verbs that import this module never filter
    from scipy.signal import butter, sosfiltfilt

    sos = butter(order, cutoff_hz, fs=rate_hz, output="sos")
    padlen = min(len(x) - 1, int(np.ceil(10.0 * rate_hz / cutoff_hz)))
    return sosfiltfilt(sos, x, axis=0, padlen=padlen) if padlen > 0 else x


def _resample(
    t: NDArray[np.float64], x: NDArray[np.float64], rate_hz: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Cubic interpolation on the grid k / rate_hz inside [t[0], t[-1]]."""
    k0 = int(np.ceil(t[0] * rate_hz - 1e-9))
    k1 = int(np.floor(t[-1] * rate_hz + 1e-9))
    grid = np.arange(k0, k1 + 1) / rate_hz
    return grid, CubicSpline(t, x, axis=0)(grid)


def _filter_part(part: pd.DataFrame, rate_hz: float, config: FilterConfig) -> pd.DataFrame:
    t = part["t"].to_numpy(dtype=float)
    valid = part["valid"].to_numpy(dtype=bool)
    p, q = _fill(t, part[POSITION].to_numpy(dtype=float), part[QUAT].to_numpy(dtype=float), valid)
    q = continuous_quats(q)
    x = lowpass(np.hstack([p, q]), rate_hz, config.cutoff_hz, config.order)
    grid, x = _resample(t, x, config.target_rate_hz)
    x[:, 3:] /= np.linalg.norm(x[:, 3:], axis=1, keepdims=True)
    out = pd.DataFrame(x, columns=pose_columns())
    out.insert(0, "t", grid)
    return out


def filter_trajectory(raw: pd.DataFrame, rate_hz: float, config: FilterConfig) -> pd.DataFrame:
    """Filter and downsample one tracked recording.

    Args:
        raw: table with ``t`` [s], ``px,py,pz`` [m], ``qw,qx,qy,qz``, ``valid``.
        rate_hz: the recording's frame rate [Hz].
        config: the stage settings.

    Returns:
        Table with ``part`` (0, 1, ... between long gaps), ``t`` [s] on the target grid,
        ``px..qz``; quaternions unit and sign-continuous within each part.

    Raises:
        InputFormatError: the target rate exceeds the recording's, or no part is long enough.
    """
    if config.target_rate_hz > rate_hz + 1e-9:
        raise InputFormatError(
            f"target rate {config.target_rate_hz} Hz exceeds the recording's {rate_hz} Hz"
        )
    parts = []
    t, valid = raw["t"].to_numpy(float), raw["valid"].to_numpy(bool)
    for k, sl in enumerate(split_at_gaps(t, valid, rate_hz, config.max_gap_s)):
        part = raw.iloc[sl]
        if part["t"].iloc[-1] - part["t"].iloc[0] < config.min_part_s:
            continue
        filtered = _filter_part(part, rate_hz, config)
        filtered.insert(0, "part", k)
        parts.append(filtered)
    if not parts:
        raise InputFormatError(
            f"no stretch of valid frames lasts {config.min_part_s} s between gaps longer "
            f"than {config.max_gap_s} s"
        )
    out = pd.concat(parts, ignore_index=True)
    out["part"] = out["part"].rank(method="dense").astype(np.int64) - 1
    return out
