"""The force/torque sensor's export brought to the tracked samples (the instrumented tool).

The sensor sits between handle and sponge, reads the wrench the sponge passes on in its own
frame, at its own rate, on its own clock, with a bias. Three steps bring it to the dataset:

1. **Bias**: the mean of the unloaded readings before the sponge touches (the sensor's own
   offset and the sponge's weight), found where the pressing first rises (:func:`sensor_bias`).
2. **Clock**: the sensor's clock against the tracking's (:func:`clock_offset`). The tracked poses
   say how much foam the surface compresses at every sample (:mod:`prosip.geometry.pressing`),
   to which a foam's force is proportional; the offset is where the sensor's pressing force best
   correlates with it: coarsely from the two contact onsets, then to a fraction of a
   millisecond over the whole contact (touch-down and lift-off are its sharpest features),
   leaving out the samples the tracking filled in over an occlusion (a gap at lift-off moved the
   offset by 5 ms). The ratio of the two is the foam's modulus as the demonstrations show it.
3. **Frame**: the tool's calibration ``T_tool_sensor`` turns the wrench into the TCP's frame,
   about the TCP (:func:`wrench_in_tool`); the features stage turns it into the contact frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.dataset.filtering import lowpass
from prosip.errors import InputFormatError
from prosip.geometry.mesh import Mesh
from prosip.geometry.pressing import Foam, pressed_volume, surface_offsets
from prosip.tables.columns import WRENCH_COLUMNS
from prosip.tables.poses import poses_from_table

__all__ = [
    "Alignment",
    "align_wrench",
    "clock_offset",
    "contact_forces",
    "sensor_bias",
    "tracked",
    "wrench_in_tool",
]

FloatArray = NDArray[np.float64]

# The pressing's onset: where it first passes this share of its largest value.
_ONSET = 0.1
# A contact presses with this much at least [N] (people wipe with 10-27 N).
_MIN_PRESS = 1.0
# Unloaded readings end this long before the onset [s]; at least this many are needed.
_UNLOADED_MARGIN = 0.05
_MIN_UNLOADED = 20
# The fine search around the onsets' offset: its half-width and steps [s].
_COARSE = (0.1, 1e-3)
_FINE = (2e-3, 2e-5)
# The anti-aliasing filter's order, as the poses' filter's default.
_ORDER = 3
# Below this correlation the export does not belong to the tracked trial.
_MIN_CORRELATION = 0.5


@dataclass(frozen=True)
class Alignment:
    """How a force/torque export was brought to the tracking.

    Attributes:
        clock_offset: the sensor clock's time when the tracking clock reads 0 [s].
        bias: (6,) the unloaded reading removed, sensor frame [N, N m].
        correlation: of the sensor's pressing force with the tracked compression at that
            offset (1: proportional).
        foam_modulus: the foam's compressive modulus the two imply [Pa].
    """

    clock_offset: float
    bias: tuple[float, ...]
    correlation: float
    foam_modulus: float


def wrench_in_tool(wrench: FloatArray, T_tool_sensor: FloatArray) -> FloatArray:
    """(k, 6) wrenches (k, 6) of the sensor's frame in the TCP's frame, about the TCP."""
    R, p = T_tool_sensor[:3, :3], T_tool_sensor[:3, 3]
    force = wrench[:, :3] @ R.T
    return np.column_stack([force, wrench[:, 3:] @ R.T + np.cross(p, force)])


def _pressing(wrench: FloatArray, T_tool_sensor: FloatArray) -> FloatArray:
    """(k,) how hard the sponge is pressed [N]: the sensor's force along the tool's -z."""
    pressing: FloatArray = -(wrench[:, :3] @ T_tool_sensor[2, :3])
    return pressing


def _onset(t: FloatArray, pressing: FloatArray, what: str, minimum: float) -> float:
    """The time [s] the pressing (k,) first passes :data:`_ONSET` of its rise, which must be
    ``minimum`` at least."""
    rise = pressing - pressing[0]
    top = float(rise.max())
    if top < minimum:
        raise InputFormatError(
            f"the {what} never presses (its pressing rises by {top:.3g} at most): no contact to "
            "align the clocks by"
        )
    return float(t[int(np.argmax(rise >= _ONSET * top))])


def sensor_bias(ft: pd.DataFrame, T_tool_sensor: FloatArray) -> FloatArray:
    """(6,) the mean of the readings before the sponge is pressed (sensor frame).

    Raises:
        InputFormatError: fewer than 20 readings before the contact.
    """
    t = ft["t"].to_numpy(dtype=float)
    wrench = ft[list(WRENCH_COLUMNS)].to_numpy(dtype=float)
    onset = _onset(t, _pressing(wrench, T_tool_sensor), "force/torque export", _MIN_PRESS)
    unloaded = t < onset - _UNLOADED_MARGIN
    if unloaded.sum() < _MIN_UNLOADED:
        raise InputFormatError(
            f"the force/torque export has {int(unloaded.sum())} readings before the contact at "
            f"t={onset:.3f} s; removing its bias needs at least {_MIN_UNLOADED} unloaded ones "
            "(start the sensor's recording before the sponge touches)"
        )
    bias: FloatArray = wrench[unloaded].mean(axis=0)
    return bias


def _correlation(a: FloatArray, b: FloatArray) -> float:
    a, b = a - a.mean(), b - b.mean()
    norm = float(np.sqrt((a @ a) * (b @ b)))
    return float(a @ b) / norm if norm > 0.0 else 0.0


def tracked(t: FloatArray, t_raw: FloatArray, valid: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """(n,) whether each sample at ``t`` (n,) [s] lies outside every gap of more than two
    frames of the raw export (times ``t_raw`` (m,), ``valid`` (m,)): its pose was tracked, not
    filled in (over a single occluded frame the filled pose is as good as a tracked one; over
    a 75 ms gap at lift-off it moved the offset by 5 ms)."""
    occluded = np.concatenate([[False], ~valid, [False]])
    edges = np.flatnonzero(np.diff(occluded.astype(np.int8)))
    starts, ends = edges[0::2], edges[1::2] - 1  # first and last occluded frame of each gap
    long = ends - starts >= 2
    keep = np.ones(len(t), dtype=bool)
    for first, last in zip(starts[long], ends[long], strict=True):
        before, after = t_raw[max(first - 1, 0)], t_raw[min(last + 1, len(t_raw) - 1)]
        keep &= (t <= before) | (t >= after)
    return keep


def clock_offset(
    t_tracking: FloatArray,
    compression: FloatArray,
    t_sensor: FloatArray,
    pressing: FloatArray,
    trusted: NDArray[np.bool_] | None = None,
) -> tuple[float, float]:
    """The sensor clock's time at the tracking's zero [s], and the correlation there.

    Args:
        t_tracking: (n,) tracked samples' times [s]; compression: (n,) the foam they compress
            (any proportional measure, e.g. its volume).
        t_sensor: (k,) the sensor's times on its clock [s]; pressing: (k,) its pressing force
            without bias [N].
        trusted: (n,) the samples the correlation uses (default all): :func:`tracked`.
    """
    coarse = _onset(t_sensor, pressing, "force/torque export", _MIN_PRESS) - _onset(
        t_tracking, compression, "tracked sponge", 1e-12
    )
    use = np.ones(len(t_tracking), dtype=bool) if trusted is None else trusted
    times, reference = t_tracking[use], compression[use]

    def best(centre: float, half: float, step: float) -> tuple[float, float]:
        shifts = centre + np.arange(-half, half + 0.5 * step, step)
        scores = [_correlation(np.interp(times + s, t_sensor, pressing), reference) for s in shifts]
        k = int(np.argmax(scores))
        return float(shifts[k]), float(scores[k])

    return best(best(coarse, *_COARSE)[0], *_FINE)


def align_wrench(
    ft: pd.DataFrame,
    tool: pd.DataFrame,
    mesh: Mesh,
    foam: Foam,
    T_tool_sensor: FloatArray,
    cutoff_hz: float,
    trusted: NDArray[np.bool_] | None = None,
) -> tuple[pd.DataFrame, Alignment]:
    """The sensor's wrench at every tracked sample, in the tool frame, bias removed.

    Args:
        ft: the export (:func:`prosip.io.forcetorque.read_force_torque`): ``t`` on the
            sensor's clock [s], ``fx..tz`` in the sensor frame [N, N m].
        tool: the tracked samples: ``t`` [s] and the TCP ``tool_*`` in the object frame.
        mesh: the object; foam: the sponge (its size; its modulus is not used).
        T_tool_sensor: (4, 4) the sensor's frame in the TCP's.
        cutoff_hz: the readings are low-passed at this [Hz] before being resampled at the
            tracked samples (the poses' filter cut-off).
        trusted: (n,) the samples whose poses were tracked (:func:`tracked`; default all),
            the only ones the clocks are aligned by.

    Returns:
        ``t, fx..tz`` one row per tracked sample (tool frame, about the TCP; NaN where the
        export does not cover the sample), and how it was aligned.

    Raises:
        InputFormatError: no unloaded readings, no contact in either, a correlation under
            0.5 (the export of another trial), or the contact outside the export's time.
    """
    t_sensor = ft["t"].to_numpy(dtype=float)
    bias = sensor_bias(ft, T_tool_sensor)
    raw = ft[list(WRENCH_COLUMNS)].to_numpy(dtype=float) - bias
    rate = float(ft.attrs.get("rate_hz", 1.0 / np.median(np.diff(t_sensor))))
    smooth = lowpass(raw, rate, cutoff_hz, order=_ORDER)
    t = tool["t"].to_numpy(dtype=float)
    volume = pressed_volume(surface_offsets(mesh, poses_from_table(tool, "tool"), foam), foam)
    pressing = _pressing(smooth, T_tool_sensor)
    offset, correlation = clock_offset(t, volume, t_sensor, pressing, trusted)
    if correlation < _MIN_CORRELATION:
        raise InputFormatError(
            f"the force/torque export's pressing correlates with the tracked sponge's by "
            f"{correlation:.2f} at best (1: proportional); is it another trial's export?"
        )
    local = t + offset
    covered = (local >= t_sensor[0]) & (local <= t_sensor[-1])
    if not covered[volume > 0].all():
        raise InputFormatError(
            f"the force/torque export covers {t_sensor[0] - offset:.3f}-"
            f"{t_sensor[-1] - offset:.3f} s of the tracking's time, not all of the contact"
        )
    sampled = np.column_stack([np.interp(local, t_sensor, smooth[:, k]) for k in range(6)])
    sampled[~covered] = np.nan
    in_tool = wrench_in_tool(sampled, T_tool_sensor)
    pressed = volume > 0
    ratio = float(np.interp(local[pressed], t_sensor, pressing) @ volume[pressed]) / float(
        volume[pressed] @ volume[pressed]
    )
    table = pd.DataFrame(in_tool, columns=list(WRENCH_COLUMNS))
    table.insert(0, "t", t)
    alignment = Alignment(offset, tuple(float(b) for b in bias), correlation,
                          ratio * foam.thickness)  # fmt: skip
    return table, alignment


def contact_forces(wrench_in_tool_frame: FloatArray, R_contact_tool: FloatArray) -> FloatArray:
    """(n, 2) the normal force the sponge presses with and the force along the surface [N], from
    wrenches (n, 6) in the tool frame and the tool's rotations in the contact frames (n, 3, 3).

    The sensor reads what the surface pushes back with (out of the object, C's -z): the
    pressing force is its opposite along C's z."""
    force = np.einsum("nij,nj->ni", R_contact_tool, wrench_in_tool_frame[:, :3])
    return np.column_stack([-force[:, 2], np.linalg.norm(force[:, :2], axis=1)])
