"""Principal curvatures and directions of a mesh, and their values at surface points.

libigl's quadric-fitting ``principal_curvature`` is used: it gives both principal curvatures and
their directions in one pass (trimesh's ball measures give one integral quantity per call and
no directions; see ``benchmarks/bench_geometry.py`` for the timings). Sign convention: with
outward normals, a convex edge has a positive maximum curvature ``k_max = 1 / radius``; a flat
region has zero.
"""

from __future__ import annotations

from dataclasses import dataclass

import igl
import numpy as np
from numpy.typing import NDArray

from prosip.errors import MeshError
from prosip.geometry.mesh import Mesh, SurfacePoints
from prosip.settings import Settings, setting

__all__ = [
    "Curvature",
    "CurvatureAt",
    "SurfaceConfig",
    "curvature_at",
    "normalise_curvature",
    "principal_curvatures",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Curvature:
    """Per-vertex principal curvatures of a mesh.

    Attributes:
        k_max, k_min: (V,) maximum and minimum principal curvature [1/m], ``k_max >= k_min``.
        d_max, d_min: (V, 3) the corresponding unit principal directions (sign arbitrary).
        quantile: the normalisation range runs from this quantile of ``k_min`` to the
            ``1 - quantile`` quantile of ``k_max``; 0 (the paper's choice) takes the minimum and
            maximum. A small positive value ignores the few vertices on sharp creases or open
            boundaries, whose estimates are unstable.
    """

    k_max: FloatArray
    k_min: FloatArray
    d_max: FloatArray
    d_min: FloatArray
    quantile: float = 0.0

    def __post_init__(self) -> None:
        if not 0.0 <= self.quantile < 0.5:
            raise MeshError(
                f"the curvature bounds quantile must lie in [0, 0.5), got {self.quantile}"
            )

    @property
    def bounds(self) -> tuple[float, float]:
        """The object's normalisation range [1/m]: its minimum and maximum principal curvature
        (or the quantiles set by ``quantile``)."""
        lo = float(np.quantile(self.k_min, self.quantile))
        hi = float(np.quantile(self.k_max, 1.0 - self.quantile))
        return lo, hi


@dataclass(frozen=True)
class CurvatureAt:
    """Principal curvatures at surface points.

    Attributes:
        k_max, k_min: (n,) principal curvatures [1/m].
        d_max: (n, 3) unit maximum principal direction, in the tangent plane.
    """

    k_max: FloatArray
    k_min: FloatArray
    d_max: FloatArray


@dataclass(frozen=True)
class SurfaceConfig(Settings):
    """How an object's curvature is estimated and normalised.

    Attributes:
        radius: libigl's fitting neighbourhood, in rings of average edge length.
        bounds_quantile: of the normalisation range, see :class:`Curvature` (0: min/max).
    """

    radius: int = setting(
        5, low=1, doc="libigl curvature fitting radius [rings of average edge length]"
    )
    bounds_quantile: float = setting(
        0.0,
        low=0,
        high=0.5,
        high_open=True,
        doc=(
            "normalise curvature by these quantiles of the object instead of its min and max (0, "
            "the paper's choice) [-]"
        ),
    )


def principal_curvatures(mesh: Mesh, config: SurfaceConfig | None = None) -> Curvature:
    """Principal curvatures at every vertex of an outward-oriented mesh (default settings if
    ``config`` is None)."""
    config = config or SurfaceConfig()
    d_max, d_min, k_max, k_min, _ = igl.principal_curvature(
        mesh.vertices, mesh.faces, config.radius
    )
    k_max, k_min, d_max, d_min = (
        np.asarray(x, dtype=np.float64) for x in (k_max, k_min, d_max, d_min)
    )
    return Curvature(k_max, k_min, d_max, d_min, quantile=config.bounds_quantile)


def curvature_at(mesh: Mesh, curvature: Curvature, surface: SurfacePoints) -> CurvatureAt:
    """Interpolate curvatures and the maximum direction at surface points.

    Directions are line fields: the three corner directions are sign-aligned before they are
    blended, then projected into the tangent plane.
    """
    k_max = mesh.interpolate(curvature.k_max, surface.face_ids, surface.bary)
    k_min = mesh.interpolate(curvature.k_min, surface.face_ids, surface.bary)
    corners = curvature.d_max[mesh.faces[surface.face_ids]]
    signs = np.sign(np.einsum("nkj,nj->nk", corners, corners[:, 0]))
    signs[signs == 0] = 1.0
    d = np.einsum("nk,nkj->nj", surface.bary * signs, corners)
    n = mesh.normals_at(surface)
    d -= np.einsum("ij,ij->i", d, n)[:, None] * n
    d /= np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-300)
    return CurvatureAt(k_max, k_min, d)


def normalise_curvature(k: FloatArray, bounds: tuple[float, float]) -> FloatArray:
    """Map curvatures [1/m] to the object-independent range [0, 1] given the object's bounds.

    Raises:
        MeshError: the bounds are empty.
    """
    lo, hi = bounds
    if not hi > lo:
        raise MeshError(f"curvature bounds [{lo}, {hi}] 1/m are empty: nothing to normalise by")
    return (np.asarray(k, dtype=float) - lo) / (hi - lo)
