"""Principal curvatures and directions of a mesh, and their values at surface points.

Two estimators (``surface.estimator``):

- ``sponge`` (the default): the curvature the sponge meets, the same for the same physical
  surface whatever its tessellation. The surface is replaced by area-uniform samples spaced an
  eighth of the fit radius (:mod:`prosip.geometry.sampling`; on a mesh of more than 4 m^2 at
  the default radius, wider, so that there are at most 4 million), and at each query point the
  shape
  operator ``S`` (the derivative of the unit normal along the tangent plane, ``dn = S dx``) is
  fitted by weighted least squares to the samples' normals within a sphere of the fit radius
  (weights: area times ``(1 - r^2 / R^2)^2``). A fit of normals, not of heights, stays defined on
  a fold or a sharp CAD edge, where a 90-degree crease reads ``2.33 / R`` (as a fillet of 0.43
  R would). The fit radius is a number of
  sponge half-widths: an edge much sharper than the sponge reads as sharp as the sponge can
  feel. Samples facing more than 120 degrees away from the query point's normal (the far side
  of a thin wall) are not the surface the sponge touches and are left out.
- ``vertex``: the paper's reading, libigl's quadric-fitting ``principal_curvature`` at the
  mesh's own vertices over a number of rings, interpolated between them. It follows the
  tessellation: on a CAD model with faces tens of millimetres long a rounded edge reads as flat
  (``benchmarks/bench_resolution.py``).

Either way :func:`curvature_at` reads the maximum curvature the sponge meets: the largest
within ``surface.edge_reach`` sponge half-widths across the edge (15 mm for the demo sponge), as
the sponge spans a fillet wherever across it its contact point runs.

The default fit radius is half the sponge's half-width (15 mm for the demo sponge): wider than
the facets of a CAD export's rounded edge, so that a low-poly model reads as its fine mesh. A
quarter (7.5 mm) reads what libigl does on the fine demo meshes within 1 % at a fillet's middle,
but a CAD fillet of 10 mm chords at 40 % of its curvature halfway along a chord and 164 % at the
creases between them, and it costs about four times as much.

Sign convention: with outward normals, a convex edge has a positive maximum curvature
``k_max = 1 / radius``; a flat region has zero.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass
from itertools import chain
from typing import Any, Literal

import igl
import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from prosip.errors import MeshError
from prosip.geometry.mesh import Mesh, SurfacePoints
from prosip.geometry.sampling import SurfaceSamples, area_samples, thinned
from prosip.settings import Settings, setting

__all__ = [
    "PAPER_READING",
    "Curvature",
    "CurvatureAt",
    "SurfaceConfig",
    "curvature_at",
    "fitted_curvatures",
    "normalise_curvature",
    "principal_curvatures",
    "quadric_curvatures",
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
        radius: the fit radius of the ``sponge`` estimator [m], with which
            :func:`curvature_at` fits again at every surface point; None for the ``vertex``
            estimator, whose values are interpolated between the vertices.
        samples: the ``sponge`` estimator's samples of the mesh for that radius, kept so that
            the fits at surface points in another process need not sample the mesh again
            (seconds on a 250k-face mesh); None: sampled when first needed.
        reach: how far across an edge the sponge meets it [m]: :func:`curvature_at` reads the
            largest maximum curvature within this distance along the maximum principal
            direction; 0 reads it at the point itself (the paper's).
    """

    k_max: FloatArray
    k_min: FloatArray
    d_max: FloatArray
    d_min: FloatArray
    quantile: float = 0.0
    radius: float | None = None
    samples: SurfaceSamples | None = None
    reach: float = 0.0

    def __post_init__(self) -> None:
        if not 0.0 <= self.quantile < 0.5:
            raise MeshError(
                f"the curvature bounds quantile must lie in [0, 0.5), got {self.quantile}"
            )
        if self.radius is not None and not (np.isfinite(self.radius) and self.radius > 0):
            raise MeshError(f"the curvature fit radius must be positive, got {self.radius} m")
        if self.samples is not None and self.radius is None:
            raise MeshError("samples of the sponge estimator need its fit radius")
        if not (np.isfinite(self.reach) and self.reach >= 0):
            raise MeshError(f"the curvature's reach must be 0 or more, got {self.reach} m")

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
    """How an object's curvature is estimated and normalised (see the module docstring).

    Attributes:
        estimator: ``sponge`` fits at the sponge's scale, ``vertex`` reads libigl's per-vertex
            fit (the paper's).
        fit_radius: the ``sponge`` estimator's fit radius, in sponge half-widths.
        edge_reach: how far across an edge the sponge meets it, in sponge half-widths
            (:attr:`Curvature.reach`; 0: at the contact point, the paper's reading).
        radius: the ``vertex`` estimator's neighbourhood, in rings of average edge length.
        bounds_quantile: of the normalisation range, see :class:`Curvature` (0: min/max).
    """

    estimator: Literal["sponge", "vertex"] = setting(
        "sponge",
        doc=(
            "sponge: curvature fitted within fit_radius of every point on area-uniform samples, "
            "the same whatever the tessellation; vertex: libigl's fit at the mesh's vertices "
            "over `radius` rings, interpolated between them (the paper's)"
        ),
    )
    fit_radius: float = setting(
        0.5,
        low=0,
        high=10,
        low_open=True,
        doc="the sponge estimator's fit radius [sponge half-widths]",
    )
    edge_reach: float = setting(
        0.5,
        low=0,
        high=10,
        doc=(
            "the maximum curvature is the largest within this distance of the point across the "
            "edge, as the sponge spans it; 0: at the point (the paper's) [sponge half-widths]"
        ),
    )
    radius: int = setting(
        5, low=1, doc="the vertex estimator's fitting radius [rings of average edge length]"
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

    def fit_radius_m(self, half_width: float) -> float:
        """The ``sponge`` estimator's fit radius [m] for a sponge of half-width ``half_width``
        [m] (also the radius ridge paths are fitted within, whichever the estimator)."""
        return self.fit_radius * half_width


PAPER_READING = SurfaceConfig(estimator="vertex", edge_reach=0.0)
"""The paper's curvature: libigl's at the mesh's vertices, interpolated, at the point itself."""


def principal_curvatures(mesh: Mesh, config: SurfaceConfig, half_width: float) -> Curvature:
    """Principal curvatures at every vertex of an outward-oriented mesh, for a sponge of
    half-width ``half_width`` [m] (which sets the ``sponge`` estimator's fit radius and the
    reach across edges)."""
    reach = config.edge_reach * half_width
    if config.estimator == "sponge":
        radius = config.fit_radius_m(half_width)
        fit = fitted_curvatures(mesh, mesh.vertices, mesh.vertex_normals, radius)
        samples = _cloud(mesh, radius).samples
        return Curvature(
            *fit, quantile=config.bounds_quantile, radius=radius, samples=samples, reach=reach
        )
    return quadric_curvatures(mesh, config.radius, quantile=config.bounds_quantile, reach=reach)


def quadric_curvatures(
    mesh: Mesh, radius: int, ball: bool = False, quantile: float = 0.0, reach: float = 0.0
) -> Curvature:
    """libigl's quadric fit at every vertex: over ``radius`` rings of neighbours, or (``ball``)
    over the vertices within ``radius`` mean edge lengths; ``quantile`` and ``reach`` as
    :class:`Curvature`'s."""
    d_max, d_min, k_max, k_min, _ = igl.principal_curvature(
        mesh.vertices, mesh.faces, radius, not ball
    )
    k_max, k_min, d_max, d_min = (
        np.asarray(x, dtype=np.float64) for x in (k_max, k_min, d_max, d_min)
    )
    return Curvature(k_max, k_min, d_max, d_min, quantile=quantile, reach=reach)


def curvature_at(mesh: Mesh, curvature: Curvature, surface: SurfacePoints) -> CurvatureAt:
    """The curvatures the sponge meets at surface points: those at the points (:func:`_at`),
    with the maximum curvature raised to the largest within ``curvature.reach`` across the edge.

    The sponge spans an edge: it meets a fillet's curvature wherever across the fillet its
    contact point runs, where a reading at the point alone falls off towards the flats beside
    it (by the fit radius, for the ``sponge`` estimator). The points across are taken along the
    maximum principal direction at a third of the reach apart, put back on the surface, and
    count only where the surface there faces the same side (not the far side of a thin wall).
    """
    at = _at(mesh, curvature, surface)
    if curvature.reach == 0.0 or len(surface.points) == 0:
        return at
    n = mesh.normals_at(surface)
    offsets = curvature.reach * _ACROSS[:, None, None] * at.d_max[None]
    across = mesh.closest_points((surface.points[None] + offsets).reshape(-1, 3))
    facing = np.einsum("ij,ij->i", mesh.normals_at(across), np.tile(n, (len(_ACROSS), 1))) > 0
    there = np.where(facing, _at(mesh, curvature, across).k_max, -np.inf)
    k_max = np.maximum(at.k_max, there.reshape(len(_ACROSS), -1).max(axis=0))
    return CurvatureAt(k_max, at.k_min, at.d_max)


# Where across the edge curvature_at looks, in reaches: a third of the reach apart, so that a
# fillet's middle lies within a sixth of the reach of one of them.
_ACROSS = np.array([-1.0, -2.0 / 3.0, -1.0 / 3.0, 1.0 / 3.0, 2.0 / 3.0, 1.0])


def _at(mesh: Mesh, curvature: Curvature, surface: SurfacePoints) -> CurvatureAt:
    """Curvatures and the maximum direction at surface points: fitted there again for the
    ``sponge`` estimator, interpolated between the face's corners for the ``vertex`` one.

    Interpolated directions are line fields: the three corner directions are sign-aligned
    before they are blended. Either way the direction is projected into the tangent plane of
    the mesh's interpolated normal.
    """
    n = mesh.normals_at(surface)
    if curvature.radius is not None:
        fit = fitted_curvatures(mesh, surface.points, n, curvature.radius, curvature.samples)
        k_max, k_min, d, _ = fit
    else:
        k_max = mesh.interpolate(curvature.k_max, surface.face_ids, surface.bary)
        k_min = mesh.interpolate(curvature.k_min, surface.face_ids, surface.bary)
        corners = curvature.d_max[mesh.faces[surface.face_ids]]
        signs = np.sign(np.einsum("nkj,nj->nk", corners, corners[:, 0]))
        signs[signs == 0] = 1.0
        d = np.einsum("nk,nkj->nj", surface.bary * signs, corners)
    d = d - np.einsum("ij,ij->i", d, n)[:, None] * n
    d /= np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-300)
    return CurvatureAt(k_max, k_min, d)


# Samples an eighth of a fit radius apart: enough for the fit to vary by a few percent at most
# between tessellations (benchmarks/bench_resolution.py), few enough for a 250k-face mesh in
# seconds.
_SAMPLES_PER_RADIUS = 8
# At most this many samples (about 90 bytes each for the fit): a large object (a kitchen unit's
# 10 m^2 of CAD faces) gets samples spaced wider than an eighth of the radius instead.
_MAX_CLOUD = 4_000_000
# Samples whose normal is farther than this from the query point's (cos 120 deg) are left out.
_FACING = -0.5
# Query points fitted at once: bounds the memory of their pairs with samples to a few hundred MB.
_QUERIES_PER_CHUNK = 10_000


@dataclass(frozen=True)
class _Cloud:
    """A mesh's samples for fits of one radius, their k-d tree, and per sample the terms the
    fit sums: ``1, n (3), p (3), p p^T (6), n p^T (9)`` (n, 22) in absolute coordinates."""

    samples: SurfaceSamples
    tree: cKDTree
    terms: FloatArray


# Weak keys: the cache must not keep meshes alive that the caller has dropped.
_CLOUDS: weakref.WeakKeyDictionary[Mesh, dict[float, _Cloud]] = weakref.WeakKeyDictionary()
_UPPER = ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))


def _cloud(mesh: Mesh, radius: float, samples: SurfaceSamples | None = None) -> _Cloud:
    """The cached sample cloud of ``mesh`` for fits of ``radius`` [m], made of ``samples``
    (those :class:`Curvature` kept) when it is not cached yet, else sampled."""
    clouds = _CLOUDS.setdefault(mesh, {})
    if radius not in clouds:
        if samples is None:
            area = float(mesh.face_areas.sum())
            spacing = max(radius / _SAMPLES_PER_RADIUS, float(np.sqrt(area / _MAX_CLOUD)))
            samples = thinned(area_samples(mesh, spacing), spacing)
        p, n = samples.points, samples.normals
        terms = np.column_stack(
            [
                np.ones(len(p)),
                n,
                p,
                *(p[:, a] * p[:, b] for a, b in _UPPER),
                *(n[:, a] * p[:, b] for a in range(3) for b in range(3)),
            ]
        )
        clouds[radius] = _Cloud(samples, cKDTree(p), terms)
    return clouds[radius]


def fitted_curvatures(
    mesh: Mesh,
    points: FloatArray,
    normals: FloatArray,
    radius: float,
    samples: SurfaceSamples | None = None,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """The ``sponge`` estimator at points on or near the surface (the module docstring).

    Args:
        mesh: the surface.
        points: (n, 3) query points [m].
        normals: (n, 3) their unit outward normals, which pick the side of a thin wall.
        radius: the fit radius [m].
        samples: the mesh's samples for this radius, as :class:`Curvature` keeps them (None:
            sampled, once a mesh and radius).

    Returns:
        ``k_max, k_min`` (n,) [1/m] and the unit principal directions ``d_max, d_min`` (n, 3),
        in the tangent plane of ``normals``; a point with no sample within the radius reads
        as flat.
    """
    cloud = _cloud(mesh, radius, samples)
    q = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    n = np.asarray(normals, dtype=np.float64).reshape(-1, 3)
    moments = np.empty((len(q), 22))
    for start in range(0, len(q), _QUERIES_PER_CHUNK):
        rows = slice(start, start + _QUERIES_PER_CHUNK)
        moments[rows] = _centred_moments(cloud, q[rows], n[rows], radius)
    return _principal(moments, n)


def _centred_moments(
    cloud: _Cloud, q: FloatArray, normals: FloatArray, radius: float
) -> FloatArray:
    """(m, 22) per query point: the weighted sums of ``1, n, d, d d^T, n d^T`` over its samples
    (``d`` from the query point to the sample), laid out as :class:`_Cloud`'s terms."""
    # Not sparse_distance_matrix: it leaves out a sample lying exactly at the query point.
    found: Any = cloud.tree.query_ball_point(q, radius, return_sorted=False)  # (m,) of lists
    counts = np.fromiter(map(len, found), dtype=np.int64, count=len(q))
    i = np.repeat(np.arange(len(q)), counts)
    j = np.fromiter(chain.from_iterable(found), dtype=np.int64, count=int(counts.sum()))
    d = cloud.samples.points[j] - q[i]
    w = cloud.samples.areas[j] * np.maximum(1.0 - np.einsum("ij,ij->i", d, d) / radius**2, 0) ** 2
    w[np.einsum("ij,ij->i", cloud.samples.normals[j], normals[i]) < _FACING] = 0.0
    kernel = sp.csr_array((w, (i, j)), shape=(len(q), len(cloud.terms)))
    s = kernel @ cloud.terms
    # Shift the absolute sums to the query point: d = p - q.
    w_sum, n_sum, p_sum = s[:, :1], s[:, 1:4], s[:, 4:7]
    d_sum = p_sum - w_sum * q
    out = np.concatenate([w_sum, n_sum, d_sum, np.empty((len(q), 15))], axis=1)
    for k, (a, b) in enumerate(_UPPER):
        out[:, 7 + k] = (
            s[:, 7 + k]
            - p_sum[:, a] * q[:, b]
            - q[:, a] * p_sum[:, b]
            + w_sum[:, 0] * q[:, a] * q[:, b]
        )
    for a in range(3):
        for b in range(3):
            out[:, 13 + 3 * a + b] = s[:, 13 + 3 * a + b] - n_sum[:, a] * q[:, b]
    return out


def _principal(
    moments: FloatArray, normals: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Principal curvatures and directions from the fit's moments (:func:`_centred_moments`)."""
    w = moments[:, 0]
    safe = np.maximum(w, 1e-300)[:, None, None]
    n_sum, d_sum = moments[:, 1:4], moments[:, 4:7]
    dd = np.empty((len(w), 3, 3))
    for k, (a, b) in enumerate(_UPPER):
        dd[:, a, b] = dd[:, b, a] = moments[:, 7 + k]
    nd = moments[:, 13:22].reshape(-1, 3, 3)
    # Centred: the fit has an intercept, the normal at the query point itself.
    dd -= np.einsum("ni,nj->nij", d_sum, d_sum) / safe
    nd -= np.einsum("ni,nj->nij", n_sum, d_sum) / safe
    n = np.where((w > 0)[:, None], n_sum, normals)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    helper = np.where((np.abs(n[:, :1]) < 0.9), [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    t1 = np.cross(n, helper)
    t1 /= np.linalg.norm(t1, axis=1, keepdims=True)
    basis = np.stack([t1, np.cross(n, t1)], axis=1)  # (n, 2, 3)
    A = np.einsum("nai,nij,nbj->nab", basis, dd, basis)
    C = np.einsum("nai,nij,nbj->nab", basis, nd, basis)
    # Least squares for a symmetric S in C = S A: three unknowns s11, s12, s22.
    a11, a12, a22 = A[:, 0, 0], A[:, 0, 1], A[:, 1, 1]
    zero = np.zeros_like(a11)
    M = np.stack(
        [
            np.stack([a11, a12, zero], axis=1),
            np.stack([a12, a11 + a22, a12], axis=1),
            np.stack([zero, a12, a22], axis=1),
        ],
        axis=1,
    )
    M += (1e-12 * (a11 + a22) + 1e-300)[:, None, None] * np.eye(3)
    rhs = np.stack([C[:, 0, 0], C[:, 0, 1] + C[:, 1, 0], C[:, 1, 1]], axis=1)
    s = np.linalg.solve(M, rhs[:, :, None])[:, :, 0]
    S = np.stack([np.stack([s[:, 0], s[:, 1]], 1), np.stack([s[:, 1], s[:, 2]], 1)], axis=1)
    values, vectors = np.linalg.eigh(S)
    d_max = np.einsum("na,nai->ni", vectors[:, :, 1], basis)
    # Into the tangent plane of the given normal, where the callers measure angles.
    d_max -= np.einsum("ij,ij->i", d_max, normals)[:, None] * normals
    d_max /= np.maximum(np.linalg.norm(d_max, axis=1, keepdims=True), 1e-300)
    return values[:, 1], values[:, 0], d_max, np.cross(normals, d_max)


def normalise_curvature(k: FloatArray, bounds: tuple[float, float]) -> FloatArray:
    """Map curvatures [1/m] to the object-independent range [0, 1] given the object's bounds.

    Raises:
        MeshError: the bounds are empty.
    """
    lo, hi = bounds
    if not hi > lo:
        raise MeshError(f"curvature bounds [{lo}, {hi}] 1/m are empty: nothing to normalise by")
    return (np.asarray(k, dtype=float) - lo) / (hi - lo)
