"""Comparison of a dataset with its noise-free reference (the demo world's acceptance check).

The reference is the output of the same stages run on the true, noise-free tool poses; the
dataset made from the noisy tracking exports must agree with it sample by sample, and its
interaction phases must start and end where the simulated sponge really touched and left the
surface, and its force must be the person's, its sensor's clock aligned to the simulated one.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.geometry.rotations import angle_between_quats
from prosip.tables.columns import XI_COLUMNS

__all__ = [
    "compare_with_reference",
    "force_errors",
    "summary",
    "switching_errors",
    "transform_quats",
    "xi_errors",
]

KEYS = ["series", "trial", "t_key"]


def _keyed(table: pd.DataFrame) -> pd.DataFrame:
    # Both tables lie on the grid k / rate; rounding makes the float timestamps join exactly.
    return table.assign(t_key=np.round(table["t"].to_numpy() * 1e6).astype(np.int64))


def xi_errors(
    xi: NDArray[np.float64], truth: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Position error [m] and rotation error [rad] (n,) between two xi arrays (n, 6)."""
    position = np.linalg.norm(xi[:, :3] - truth[:, :3], axis=1)
    rotation = angle_between_quats(transform_quats(xi), transform_quats(truth))
    return position, rotation


def transform_quats(xi: NDArray[np.float64]) -> NDArray[np.float64]:
    """(n, 4) unit quaternions (w >= 0) of xi (n, 6), w rebuilt from the vector part."""
    qv = xi[:, 3:]
    return np.column_stack([np.sqrt(np.clip(1.0 - np.sum(qv**2, axis=1), 0.0, None)), qv])


def summary(
    values: NDArray[np.float64], name: str, scale: float, unit: str = ""
) -> dict[str, float]:
    """``<name>_median<unit>`` and ``<name>_p95<unit>`` of ``values`` times ``scale``."""
    return {
        f"{name}_median{unit}": float(np.median(values) * scale),
        f"{name}_p95{unit}": float(np.percentile(values, 95) * scale),
    }


def compare_with_reference(dataset: pd.DataFrame, reference: pd.DataFrame) -> dict[str, float]:
    """Errors of the dataset against the reference on the samples both have.

    Returns:
        ``matched`` (samples in both), ``matched_fraction`` (of the reference), and median and
        95th percentile of the contact-point distance [mm], the xi position error [mm] and the
        xi rotation error [deg].
    """
    merged = _keyed(dataset).merge(_keyed(reference), on=KEYS, suffixes=("", "_ref"))
    eta = [f"eta_p{a}" for a in "xyz"]
    contact = np.linalg.norm(
        merged[eta].to_numpy() - merged[[f"{c}_ref" for c in eta]].to_numpy(), axis=1
    )
    position, rotation = xi_errors(
        merged[list(XI_COLUMNS)].to_numpy(), merged[[f"{c}_ref" for c in XI_COLUMNS]].to_numpy()
    )
    return {
        "matched": len(merged),
        "matched_fraction": float(len(merged) / len(reference)),
        **summary(contact, "contact_mm", 1e3),
        **summary(position, "xi_position_mm", 1e3),
        **summary(np.rad2deg(rotation), "xi_rotation_deg", 1.0),
    }


def switching_errors(
    dataset: pd.DataFrame, truth: Mapping[tuple[str, str], tuple[float, float]], rate_hz: float
) -> dict[str, float]:
    """How far the detected interaction phases start and end from the true switching times.

    Args:
        dataset: the features table (interaction samples only).
        truth: true (touch, leave) times [s] of each (series, trial) recording.
        rate_hz: sampling rate of the dataset [Hz].

    Returns:
        ``switch_trials`` compared, and the median and maximum absolute error of the start and
        the end of contact, in samples.
    """
    recording = dataset["trial"].str.replace(r"-\d+$", "", regex=True).rename("recording")
    span = dataset.groupby([dataset["series"], recording])["t"].agg(["min", "max"]).reset_index()
    times = pd.DataFrame(
        [(s, r, touch, leave) for (s, r), (touch, leave) in truth.items()],
        columns=["series", "recording", "touch", "leave"],
    )
    both = span.merge(times, on=["series", "recording"])
    start = (both["min"] - both["touch"]).abs().to_numpy() * rate_hz
    end = (both["max"] - both["leave"]).abs().to_numpy() * rate_hz
    return {
        "switch_trials": len(both),
        "switch_start_median_samples": float(np.median(start)),
        "switch_start_max_samples": float(start.max()),
        "switch_end_median_samples": float(np.median(end)),
        "switch_end_max_samples": float(end.max()),
    }


def force_errors(
    dataset: pd.DataFrame, truth: Mapping[tuple[str, str], tuple[float, pd.DataFrame]]
) -> dict[str, float]:
    """How far the dataset's force and its sensor's clock are from the simulated person's.

    Args:
        dataset: the features table with ``f_n`` [N] and ``ft_clock_offset`` [s].
        truth: of each (series, trial) recording, the sensor clock's simulated offset [s] and
            the truth table (``t`` [s], ``f_n`` [N]).

    Returns:
        ``force_trials`` compared; the largest absolute clock-offset error [ms]; and the median
        and 95th percentile of the normal force's absolute error [N] and of the true normal
        force [N].
    """
    recording = dataset["trial"].str.replace(r"-\d+$", "", regex=True)
    offset_errors, force_errors, pressed = [], [], []
    for (series, trial), rows in dataset.groupby([dataset["series"], recording]):
        offset, table = truth[(str(series), str(trial))]
        offset_errors.append(float(rows["ft_clock_offset"].iloc[0]) - offset)
        true_force = np.interp(rows["t"], table["t"], table["f_n"])
        force_errors.append(np.abs(rows["f_n"].to_numpy() - true_force))
        pressed.append(true_force)
    return {
        "force_trials": len(offset_errors),
        "clock_offset_max_error_ms": float(np.max(np.abs(offset_errors)) * 1e3),
        **summary(np.concatenate(force_errors), "normal_force_error", 1.0, "_n"),
        **summary(np.concatenate(pressed), "normal_force", 1.0, "_n"),
    }
