"""The process speed of the demonstrations: how fast the person moved the contact over the
surface, the default TCP speed limit of the robot's time parametrization."""

from __future__ import annotations

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.errors import ConfigError, InputFormatError

__all__ = ["process_speed", "tcp_speed_limit"]

_CONTACT = ["eta_px", "eta_py", "eta_pz"]
_HAND_SPEEDS = (0.001, 2.0)
"""[m/s] what a hand wipes at, from a slow careful stroke to a fast scrub: a demonstrated speed
outside is a unit or a sidecar gone wrong, not a speed to plan a robot at."""
_PHASE = ["series", "trial", "part", "phase"]


def process_speed(features: pd.DataFrame) -> float:
    """Median speed of the contact point over all interaction samples [m/s].

    Args:
        features: the dataset's feature table (columns ``series, trial, part, phase, t`` and
            the contact point ``eta_px, eta_py, eta_pz`` [m]); speeds are taken between
            consecutive samples of one interaction phase, never across phases or trials.

    Raises:
        InputFormatError: columns are missing, or no phase has two samples.
    """
    missing = [c for c in [*_PHASE, "t", *_CONTACT] if c not in features.columns]
    if missing:
        raise InputFormatError(f"feature table lacks the columns {', '.join(missing)}")
    speeds = [
        _phase_speeds(phase.sort_values("t"))
        for _, phase in features.groupby(_PHASE, sort=False, observed=True)
    ]
    values = np.concatenate(speeds) if speeds else np.empty(0)
    if values.size == 0:
        raise InputFormatError("no interaction phase has two samples to take a speed from")
    return float(np.median(values))


def _phase_speeds(phase: pd.DataFrame) -> NDArray[np.float64]:
    """Speeds (n - 1,) [m/s] between consecutive samples of one phase."""
    step = np.linalg.norm(np.diff(phase[_CONTACT].to_numpy(), axis=0), axis=1)
    dt = np.diff(phase["t"].to_numpy())
    return step[dt > 0] / dt[dt > 0]


def tcp_speed_limit(configured: float | None, demonstrated: float | None) -> float:
    """The robot's TCP speed limit [m/s]: the configured one, else the demonstrations' median
    speed (:func:`process_speed`, as the models record it).

    Raises:
        ConfigError: neither is given.
        InputFormatError: the demonstrated speed is not one a hand wipes at (1 mm/s to
            2 m/s).
    """
    if configured is not None:
        return configured
    if demonstrated is None:
        raise ConfigError(
            "no TCP speed limit: set robot.tcp_speed, or give models that record the "
            "demonstrations' median speed"
        )
    low, high = _HAND_SPEEDS
    if not low <= demonstrated <= high:
        raise InputFormatError(
            f"the models record the demonstrations' median speed as {demonstrated:.4g} m/s, "
            f"outside what a hand wipes at ({low:g} to {high:g} m/s): is it in another unit? "
            "Set robot.tcp_speed to plan at a speed of your own"
        )
    return demonstrated
