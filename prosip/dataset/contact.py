"""The gap between the sponge's cleaning face and the surface, over a neighbourhood of the face.

Rays are cast from a disc of points on the face plane, along the face normal (the TCP's z axis,
out of the face). The signed gap ``h`` at a face point is the distance along that normal to the
surface: positive in front of the face, negative where the surface pushes into the (soft)
sponge. Segmentation takes the smallest gap (the closest plane-to-plane distance); projection
takes the points that come within a thin band of it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from prosip.geometry.mesh import Mesh

__all__ = ["FaceGaps", "FacePattern", "face_gaps", "face_pattern"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class FacePattern:
    """Sample points of the neighbourhood on the cleaning face.

    Attributes:
        xy: (m, 2) positions in the TCP frame's x-y plane [m].
        taper: (m,) weights falling smoothly to zero at the rim, so that points entering or
            leaving the neighbourhood do not make the contact point jump.
    """

    xy: FloatArray
    taper: FloatArray


@dataclass(frozen=True)
class FaceGaps:
    """Gaps of one batch of tool poses.

    Attributes:
        h: (n, m) signed gap at every face point [m], ``inf`` where the ray misses.
        points: (n, m, 3) surface points hit [m] (NaN on a miss).
    """

    h: FloatArray
    points: FloatArray

    @property
    def distance(self) -> FloatArray:
        """(n,) closest plane-to-plane distance between face and surface [m]."""
        return self.h.min(axis=1)


def face_pattern(radius: float, spacing: float) -> FacePattern:
    """A square grid of points clipped to a disc of ``radius`` [m] on the face.

    A disc, not the whole rectangle, keeps the neighbourhood invariant to the tool's rotation
    about its normal.
    """
    k = int(np.floor(radius / spacing))
    g = np.arange(-k, k + 1) * spacing
    xy = np.stack(np.meshgrid(g, g, indexing="ij"), axis=-1).reshape(-1, 2)
    rho = np.linalg.norm(xy, axis=1) / radius
    keep = rho <= 1.0
    return FacePattern(xy[keep], 1.0 - rho[keep] ** 4)


def face_gaps(
    mesh: Mesh, T_object_tool: FloatArray, pattern: FacePattern, standoff: float = 0.05
) -> FaceGaps:
    """Signed gaps between the face and the surface for every pose.

    Args:
        mesh: the object, in the object frame.
        T_object_tool: (n, 4, 4) TCP poses [m].
        pattern: the face neighbourhood.
        standoff: rays start this far behind the face [m], so that surface pushed into the
            sponge (negative gap) is still found.
    """
    origins = _ray_origins(T_object_tool, pattern.xy, standoff)
    directions = np.broadcast_to(T_object_tool[:, None, :3, 2], origins.shape)
    t, _ = mesh.cast_rays(origins.reshape(-1, 3), directions.reshape(-1, 3))
    t = t.reshape(origins.shape[:2])
    with np.errstate(invalid="ignore"):
        points = origins + directions * np.where(np.isfinite(t), t, np.nan)[..., None]
    return FaceGaps(t - standoff, points)


def _ray_origins(T_object_tool: FloatArray, xy: FloatArray, standoff: float) -> FloatArray:
    """(n, m, 3) the face points ``xy`` (m, 2), ``standoff`` [m] behind the face, of every
    pose (n, 4, 4), in the object frame [m].

    R @ (x, y, -standoff) + p, summed in the order ``np.einsum("nij,mj->nmi")`` sums it (x,
    then the standoff, then y), so that the points are those it gives to the bit, at a third
    of its time: the standoff term is the same for every face point.
    """
    R, p = T_object_tool[:, None, :3, :3], T_object_tool[:, None, :3, 3]
    behind = R[..., 2] * -standoff
    return ((R[..., 0] * xy[None, :, 0, None] + behind) + R[..., 1] * xy[None, :, 1, None]) + p
