"""Hypothesis strategies shared by the property tests: unit quaternions and rigid transforms.

Every property test runs with :data:`DETERMINISTIC` settings (a fixed example sequence, no
example database, no deadline), so that a run on a busy machine is the same run as on CI.
"""

from __future__ import annotations

import numpy as np
from hypothesis import settings
from hypothesis import strategies as st
from numpy.typing import NDArray

__all__ = ["DETERMINISTIC", "quaternions", "rigid_transforms"]

FloatArray = NDArray[np.float64]

DETERMINISTIC = settings(derandomize=True, deadline=None, database=None)
"""The settings every property test starts from (``max_examples`` is set per test)."""

_COMPONENT = st.floats(min_value=-1.0, max_value=1.0, allow_nan=False, allow_infinity=False)


@st.composite
def quaternions(draw: st.DrawFn) -> FloatArray:
    """(4,) a unit quaternion ``(w, x, y, z)`` of either sign, normalised from four components
    in [-1, 1] whose norm is at least 0.1 (so that the normalisation is well conditioned)."""
    q = np.array([draw(_COMPONENT) for _ in range(4)])
    norm = float(np.linalg.norm(q))
    if norm < 0.1:
        q, norm = np.array([1.0, 0.0, 0.0, 0.0]), 1.0
    return q / norm


def _matrix(q: FloatArray) -> FloatArray:
    """(3, 3) the rotation of a unit quaternion ``(w, x, y, z)``, written out."""
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


@st.composite
def rigid_transforms(draw: st.DrawFn, max_translation: float = 2.0) -> FloatArray:
    """(4, 4) a rigid transform: the rotation of a random unit quaternion, a translation with
    every component in ``[-max_translation, max_translation]`` [m]."""
    T = np.eye(4)
    T[:3, :3] = _matrix(draw(quaternions()))
    span = st.floats(min_value=-max_translation, max_value=max_translation, allow_nan=False)
    T[:3, 3] = [draw(span) for _ in range(3)]
    return T
