"""Paths along the crest of an edge: between picked vertices, the line of largest curvature.

On a rounded rim the geodesic between picks (:mod:`prosip.geometry.geodesic`) cuts the corner
wherever the rim bends in plan: it leaves the crest for the flat beside it. A ridge path is
instead a minimal path in a metric that is cheap on the crest and dear off it (Cohen and Kimmel,
"Global minimum for active contour models: a minimal path approach", 1997): between two picks
it minimises ``integral P ds`` with the potential

    P = 1 + beta * (1 - kappa / kappa_ref)_+,   beta = 10,

``kappa`` the larger principal curvature in magnitude, ``max(|k_max|, |k_min|)`` (a convex rim
and a concave crease alike), fitted within a radius by the sponge estimator
(:func:`prosip.geometry.curvature.fitted_curvatures`, which reads the same on any tessellation
of the surface), and ``kappa_ref`` the smaller of its values at the two picks. Ground at least
as curved as both picks costs its length and flat ground eleven times its length: the path
leaves the crest only for a shortcut across the flat more than eleven times shorter, and no
ground more curved than the picks draws it away from their crest. Where a pick is on no edge
(``kappa_ref`` under a tenth of ``1 / radius``: bent round more than ten fit radii, where the
fit's noise would steer the path) every point costs its length, and the minimal path is the
geodesic (:func:`prosip.geometry.geodesic.geodesic_through`; the edges' shortest path would
only approximate it, on a regular grid as any of many staircases).

The minimal path is found by Dijkstra on the mesh's edge graph, an edge costing its length
times the mean of ``P`` at its two ends. Where the crest crosses faces instead of running along
edges that path zigzags between the vertices either side of it; it is smoothed
(:func:`_smoothed`) and put back on the surface, the picks kept exactly.
"""

from __future__ import annotations

import weakref
from collections.abc import Iterable
from itertools import pairwise
from typing import SupportsIndex

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray
from scipy.sparse.csgraph import dijkstra

from prosip.errors import ConfigError
from prosip.geometry.curvature import fitted_curvatures
from prosip.geometry.geodesic import checked_picks, geodesic_through
from prosip.geometry.mesh import Mesh

__all__ = ["ridge_through"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

# How much dearer flat ground is than the crest, less one. Measured once on the counter top of
# tests/geometry/test_ridge.py bent round 80 mm instead of 250, picks 170 degrees apart (the
# crest half as long again as the chord): 1 lets the path stray 1.2 mm, 3 keeps it within
# 0.25 mm; 10 leaves margin.
_BETA = 10.0

# A pick reading less curved than this many inverse fit radii is on no edge.
_FLAT = 0.1

# Taubin's lambda|mu smoothing ("A signal processing approach to fair surface design", 1995):
# the lambda step removes the zigzag between two rows of vertices (the three-point average's
# highest frequency) outright, the mu step undoes the lambda step's shrinking of the path's own
# bend, which a plain average would pull towards the chord between the picks: the very corner
# cutting a ridge path is for. Three pairs: on the decimated counter top of
# tests/geometry/test_ridge.py they bring the path from 0.61 mm off the crest to 0.23 mm, and
# five, there or on the jittered one, at most 0.02 mm closer.
_LAMBDA, _MU = 0.5, -0.53
_SMOOTHING_PAIRS = 3

# Weak keys: the cache must not keep meshes alive that the caller has dropped.
_KAPPA: weakref.WeakKeyDictionary[Mesh, dict[float, FloatArray]] = weakref.WeakKeyDictionary()


def ridge_through(mesh: Mesh, vertex_ids: Iterable[SupportsIndex], radius: float) -> FloatArray:
    """The surface polyline through the picked vertices in order, along the crest between them.

    Consecutive picks are joined by the minimal path of the module docstring: the line of
    largest curvature where the picks lie on an edge, the geodesic where one does not. Each
    pick appears exactly, as the vertex position, in the result. Along an edge the path is the
    edge path smoothed by three pairs of Taubin's lambda|mu steps of the three-point average
    (``p_i += w ((p_{i-1} + p_{i+1}) / 2 - p_i)`` with ``w = 0.5`` then ``-0.53``), the picks
    held, each step put back on the surface at its closest points.

    Args:
        mesh: the surface.
        vertex_ids: the picked vertex ids, at least two, no id equal to the one before it.
        radius: the curvature fit radius [m], e.g. ``surface.fit_radius`` sponge half-widths.

    Returns:
        (n, 3) the polyline's points [m]: the picks and, between them, the smoothed vertices of
        the edge paths or the geodesics' points, each join between segments once.

    Raises:
        ConfigError: fewer than two picks, an id out of range, an id repeating the one before
            it, two consecutive picks on different connected components (as
            :func:`prosip.geometry.geodesic.geodesic_through`), or a radius that is not
            positive.
        MeshError: a segment between picks on no edge, on a mesh that is not a manifold (as
            :func:`prosip.geometry.geodesic.geodesic_through`).
    """
    ids = checked_picks(mesh, vertex_ids)
    if not radius > 0:
        raise ConfigError(f"the curvature fit radius of a ridge path must be positive: {radius}")
    kappa = _kappa(mesh, radius)
    edges = _edges(mesh)
    lengths = np.linalg.norm(mesh.vertices[edges[:, 1]] - mesh.vertices[edges[:, 0]], axis=1)
    parts = []
    for k, (a, b) in enumerate(pairwise(ids)):
        reference = min(kappa[a], kappa[b])
        if reference * radius < _FLAT:
            segment = geodesic_through(mesh, [a, b])
        else:
            weights = lengths * _mean_potential(kappa, edges, reference)
            path = _cheapest_path(len(mesh.vertices), edges, weights, a, b)
            segment = _smoothed(mesh, mesh.vertices[path])
        # Every segment after the first starts at the pick that ended the one before.
        parts.append(segment if k == 0 else segment[1:])
    return np.concatenate(parts)


def _kappa(mesh: Mesh, radius: float) -> FloatArray:
    """(V,) ``max(|k_max|, |k_min|)`` at every vertex [1/m], fitted within ``radius`` [m];
    cached per mesh and radius, for the several paths of one object."""
    cached = _KAPPA.setdefault(mesh, {})
    if radius not in cached:
        k_max, k_min, _, _ = fitted_curvatures(mesh, mesh.vertices, mesh.vertex_normals, radius)
        cached[radius] = np.maximum(np.abs(k_max), np.abs(k_min))
    return cached[radius]


def _edges(mesh: Mesh) -> IntArray:
    """(E, 2) every edge of the mesh once, the smaller vertex id first."""
    f = mesh.faces
    pairs = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    return np.unique(np.sort(pairs, axis=1), axis=0)


def _mean_potential(kappa: FloatArray, edges: IntArray, reference: float) -> FloatArray:
    """(E,) the potential ``P`` of the module docstring averaged over every edge's two ends
    [-], for a segment whose picks read ``kappa_ref = reference`` [1/m]."""
    potential = 1.0 + _BETA * np.clip(1.0 - kappa / reference, 0.0, 1.0)
    return 0.5 * (potential[edges[:, 0]] + potential[edges[:, 1]])


def _cheapest_path(n: int, edges: IntArray, weights: FloatArray, a: int, b: int) -> IntArray:
    """(m,) the vertex ids of the cheapest path from a to b (both included) over the undirected
    edges (E, 2) between n vertices, of the given weights (E,); a and b are connected (checked
    with the picks)."""
    # The sparse graph reads a zero weight as no edge: two coincident vertices must stay joined.
    weights = np.maximum(weights, np.finfo(np.float64).tiny)
    graph = sp.csr_array((weights, (edges[:, 0], edges[:, 1])), shape=(n, n))
    _, previous = dijkstra(graph, directed=False, indices=[a], return_predecessors=True)
    path = [b]
    while path[-1] != a:
        path.append(int(previous[0, path[-1]]))
    return np.array(path[::-1], dtype=np.int64)


def _smoothed(mesh: Mesh, points: FloatArray) -> FloatArray:
    """(m, 3) an edge path's points (m, 3) [m] after the smoothing of :func:`ridge_through`,
    each step put back on the surface; the two ends are kept exactly."""
    out = points.copy()
    if len(out) < 3:
        return out
    for w in (_LAMBDA, _MU) * _SMOOTHING_PAIRS:
        inner = out[1:-1] + w * (0.5 * (out[:-2] + out[2:]) - out[1:-1])
        out[1:-1] = mesh.closest_points(inner).points
    return out
