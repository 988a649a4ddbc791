"""Polylines: arc length and resampling."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosip.errors import ConfigError

__all__ = ["arc_length", "resample"]

FloatArray = NDArray[np.float64]


def arc_length(points: FloatArray) -> FloatArray:
    """(n,) cumulative arc length along a polyline (n, 3) [m], starting at 0."""
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])


def resample(points: ArrayLike, spacing: float) -> FloatArray:
    """Points at equal arc-length steps along a polyline, both ends included.

    The number of points m is the smallest for which the step does not exceed ``spacing``:
    ``m = ceil(L / spacing) + 1`` for a polyline of length L, and the step is ``L / (m - 1)``.

    Args:
        points: (n, 3) the polyline [m], n >= 2.
        spacing: the largest allowed step [m], > 0.

    Returns:
        (m, 3) points on the polyline [m], m >= 2.

    Raises:
        ConfigError: a spacing that is not positive and finite, fewer than two points, or a
            polyline of zero length.
    """
    if not (np.isfinite(spacing) and spacing > 0):
        raise ConfigError(f"the resampling spacing must be positive and finite, got {spacing}")
    p = np.asarray(points, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3 or len(p) < 2:
        raise ConfigError(f"a polyline needs (n, 3) points with n >= 2, got shape {p.shape}")
    # Repeated points would make the arc length stall, which interpolation cannot invert.
    keep = np.concatenate([[True], np.linalg.norm(np.diff(p, axis=0), axis=1) > 0])
    p = p[keep]
    s = arc_length(p)
    if s[-1] == 0:
        raise ConfigError("the polyline has zero length: all its points coincide")
    m = int(np.ceil(s[-1] / spacing)) + 1
    targets = np.linspace(0.0, s[-1], m)
    return np.column_stack([np.interp(targets, s, p[:, k]) for k in range(3)])
