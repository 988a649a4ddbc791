"""Distortions of meshes that keep vertex and face ids, for testing skill transfer.

The paper's distorted sinks are a sink after "torsion around the z- and x-axis by 45 deg": each
slice perpendicular to an axis is rotated rigidly about that axis by an angle growing linearly
along it. Only vertex positions change, so a path given as vertex or face ids on the original
mesh names the corresponding places on the distorted one; reuse the original faces unchanged.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosip.errors import MeshError

__all__ = ["Axis", "torsion", "twisted"]

FloatArray = NDArray[np.float64]
Axis = Literal["x", "y", "z"]

_AXIS_INDEX: dict[str, int] = {"x": 0, "y": 1, "z": 2}


def torsion(
    vertices: ArrayLike, axis: Axis, total_angle: float, centre: ArrayLike | None = None
) -> FloatArray:
    """Twist vertices about a line parallel to a coordinate axis.

    Every vertex is rotated right-handedly about the line through ``centre`` parallel to
    ``axis`` by ``total_angle * (t - t_min) / (t_max - t_min)``, where t is its coordinate along
    the axis: the slice at the minimum stays, the one at the maximum turns by ``total_angle``.

    Args:
        vertices: (V, 3) positions [m].
        axis: the twist axis.
        total_angle: rotation of the maximum-coordinate slice [rad].
        centre: (3,) a point of the twist line [m]; default the centre of the bounding box.

    Returns:
        (V, 3) twisted positions [m], in the same order.

    Raises:
        MeshError: if the vertices are not (V, 3) finite values or have no extent along
            ``axis``.
    """
    points = _checked_vertices(vertices)
    k = _AXIS_INDEX[axis]
    low, high = points.min(axis=0), points.max(axis=0)
    if high[k] <= low[k]:
        raise MeshError(f"cannot twist about {axis}: the vertices have no extent along it")
    pivot = 0.5 * (low + high) if centre is None else np.asarray(centre, dtype=float)
    angle = total_angle * (points[:, k] - low[k]) / (high[k] - low[k])
    # (u, w) is the plane perpendicular to the axis with u x w = axis, so that the rotation
    # u -> w is right-handed about the axis.
    u, w = (k + 1) % 3, (k + 2) % 3
    du, dw = points[:, u] - pivot[u], points[:, w] - pivot[w]
    cos, sin = np.cos(angle), np.sin(angle)
    points[:, u] = pivot[u] + cos * du - sin * dw
    points[:, w] = pivot[w] + sin * du + cos * dw
    return points


def twisted(vertices: ArrayLike, angle: float = np.pi / 4) -> FloatArray:
    """The paper's distortion: torsion about z, then about x, each by ``angle`` [rad].

    Each torsion twists about the bounding-box centre of its own input.

    Args:
        vertices: (V, 3) positions [m].
        angle: total twist of each torsion [rad].

    Returns:
        (V, 3) distorted positions [m], in the same order.
    """
    return torsion(torsion(vertices, "z", angle), "x", angle)


def _checked_vertices(vertices: ArrayLike) -> FloatArray:
    """(V, 3) float copy of ``vertices``; MeshError if not a non-empty finite (V, 3) array."""
    points = np.array(vertices, dtype=float)
    if points.ndim != 2 or points.shape[1] != 3 or len(points) == 0:
        raise MeshError(f"vertices must be a non-empty (V, 3) array, got shape {points.shape}")
    bad = np.flatnonzero(~np.isfinite(points).all(axis=1))
    if len(bad):
        raise MeshError(f"vertex {bad[0]} is not finite: {points[bad[0]].tolist()}")
    return points
