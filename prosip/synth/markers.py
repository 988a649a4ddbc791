"""The markers of the demo world's rigid body, as an OptiTrack system would report them.

Each marker sits at a fixed offset in the body frame; its measured position adds isotropic
noise of ``MARKER_NOISE_M`` per axis to the position the body pose gives. Motive's quality of a
marker falls linearly with that deviation, to 0 at its rigid-body deflection limit. The result
is what the Motive writer (:func:`prosip.io.tracking.motive.format_motive_csv`) exports.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

from prosip.errors import ConfigError
from prosip.geometry.rotations import matrix_from_quat
from prosip.io.tracking.frames import pose_arrays
from prosip.io.tracking.motive import MotiveMarkers

__all__ = ["MARKER_NOISE_M", "motive_markers"]

MARKER_NOISE_M = 3e-4
"""Per-axis standard deviation [m] of the simulated marker noise, typical of an OptiTrack volume."""

# Motive's default rigid-body deflection limit [m]: a marker this far off its expected place is
# no longer assigned to the body, so its quality drops to 0 there.
_MAX_DEFLECTION_M = 4e-3


def motive_markers(
    df: pd.DataFrame, offsets: ArrayLike, rng: np.random.Generator | None = None
) -> MotiveMarkers:
    """Markers at ``offsets`` on the body at the poses of the frame table ``df``.

    Args:
        df: (n, ...) frame table with ``t`` [s], ``px, py, pz`` [m] and ``qw, qx, qy, qz``; a
            frame is occluded where ``valid`` (if present) is False or a pose cell is NaN, and
            its markers are NaN.
        offsets: (m, 3) marker positions in the rigid-body frame [m].
        rng: draws the marker noise; None gives noise-free markers of quality 1.

    Raises:
        InputFormatError: ``df`` lacks pose columns or has non-finite times.
        ConfigError: ``offsets`` not of shape (m, 3).
    """
    offsets = np.asarray(offsets, dtype=float)
    if offsets.ndim != 2 or offsets.shape[1] != 3:
        raise ConfigError(f"marker_offsets must have shape (m, 3), got {offsets.shape}")
    _, p, q, visible = pose_arrays(df)
    # Occluded frames get the identity so that the conversion never sees NaN; they are blanked.
    rotations = matrix_from_quat(np.where(visible[:, None], q, [1.0, 0.0, 0.0, 0.0]))
    expected = p[:, None, :] + np.einsum("nij,mj->nmi", rotations, offsets)
    noise = (
        np.zeros_like(expected) if rng is None else rng.normal(0.0, MARKER_NOISE_M, expected.shape)
    )
    deviation = np.linalg.norm(noise, axis=2)
    blank = np.where(visible, 1.0, np.nan)
    return MotiveMarkers(
        expected=expected * blank[:, None, None],
        measured=(expected + noise) * blank[:, None, None],
        quality=np.clip(1.0 - deviation / _MAX_DEFLECTION_M, 0.0, 1.0) * blank[:, None],
        # max() keeps a body without markers at error 0 instead of dividing by zero.
        mean_error=deviation.sum(axis=1) / max(len(offsets), 1) * blank,
    )
