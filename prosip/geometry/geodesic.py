"""Paths on a mesh surface: geodesics through picked vertices or surface points, and transfer
of points to a mesh with the same vertex and face ids.

The geodesics are exact shortest paths on the polyhedral surface (locally shortest at least),
found by potpourri3d's edge-flip solver (Sharp and Crane, "You Can Find Geodesic Paths in
Triangle Meshes by Just Flipping Edges", 2020), which starts from the Dijkstra path along the
edges and straightens it by intrinsic edge flips.
"""

from __future__ import annotations

import operator
import weakref
from collections.abc import Iterable
from itertools import pairwise
from typing import SupportsIndex

import numpy as np
import potpourri3d as pp3d
import scipy.sparse as sp
from numpy.typing import ArrayLike, NDArray
from scipy.sparse.csgraph import connected_components

from prosip.errors import ConfigError, MeshError
from prosip.geometry.mesh import Mesh, SurfacePoints, closest_points_on_triangles

__all__ = [
    "checked_picks",
    "geodesic_through",
    "transfer",
    "vertex_components",
    "with_vertices_at",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


# Weak keys: the caches must not keep meshes alive that the caller has dropped.
_SOLVERS: weakref.WeakKeyDictionary[Mesh, pp3d.EdgeFlipGeodesicSolver]
_SOLVERS = weakref.WeakKeyDictionary()
_COMPONENTS: weakref.WeakKeyDictionary[Mesh, IntArray] = weakref.WeakKeyDictionary()


def vertex_components(mesh: Mesh) -> IntArray:
    """(V,) the connected component of every vertex, joined by the mesh edges (0, 1, ...).

    A vertex no face uses is a component of its own.
    """
    edges = np.concatenate([mesh.faces[:, [0, 1]], mesh.faces[:, [1, 2]], mesh.faces[:, [2, 0]]])
    n = len(mesh.vertices)
    adjacency = sp.coo_array((np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(n, n))
    _, labels = connected_components(adjacency, directed=False)
    return labels.astype(np.int64)


def _solver(mesh: Mesh) -> pp3d.EdgeFlipGeodesicSolver:
    """The cached edge-flip solver of ``mesh``.

    Raises:
        MeshError: potpourri3d rejects the mesh (e.g. an edge shared by three faces).
    """
    if mesh not in _SOLVERS:
        try:
            _SOLVERS[mesh] = pp3d.EdgeFlipGeodesicSolver(mesh.vertices, mesh.faces)
        except RuntimeError as err:
            raise MeshError(f"no geodesics on this mesh, it is not a manifold: {err}") from err
    return _SOLVERS[mesh]


def checked_picks(mesh: Mesh, vertex_ids: Iterable[SupportsIndex]) -> list[int]:
    """The picked ids as ints, after checking that consecutive ones can be joined on the
    surface (the checks of every path through picks: geodesic or ridge).

    Raises:
        ConfigError: fewer than two ids, an id out of range, an id repeating the one before it,
            or two consecutive ids on different connected components.
    """
    ids = [operator.index(v) for v in vertex_ids]
    if len(ids) < 2:
        raise ConfigError(f"a path needs at least two picked vertices, got {len(ids)}")
    n = len(mesh.vertices)
    for k, v in enumerate(ids):
        if not 0 <= v < n:
            raise ConfigError(
                f"picked vertex {k} (id {v}) is out of range: the mesh has vertex ids 0..{n - 1}"
            )
    if mesh not in _COMPONENTS:
        _COMPONENTS[mesh] = vertex_components(mesh)
    components = _COMPONENTS[mesh]
    for k, (a, b) in enumerate(pairwise(ids)):
        if a == b:
            raise ConfigError(f"picked vertex {k + 1} (id {b}) repeats the vertex before it")
        if components[a] != components[b]:
            raise ConfigError(
                f"picked vertices {k} (id {a}) and {k + 1} (id {b}) lie on different connected "
                f"components of the mesh ({components[a]} and {components[b]}): no surface "
                "path joins them"
            )
    return ids


def geodesic_through(mesh: Mesh, vertex_ids: Iterable[SupportsIndex]) -> FloatArray:
    """The surface polyline through the picked vertices in order.

    Consecutive picks are joined by the geodesic between them; each pick is pinned (the
    solver's ``find_geodesic_path_poly`` would straighten the whole polyline and cut corners at
    the picks), and appears exactly, as the vertex position, in the result.

    Args:
        mesh: the surface.
        vertex_ids: the picked vertex ids, at least two, no id equal to the one before it.

    Returns:
        (n, 3) the polyline's points [m]: the picks and where the path crosses mesh edges, each
        join between segments once.

    Raises:
        ConfigError: fewer than two picks, an id out of range, an id repeating the one before
            it, or two consecutive picks on different connected components.
        MeshError: the mesh is not a manifold, or the solver fails on a segment.
    """
    solver = _solver(mesh)
    ids = checked_picks(mesh, vertex_ids)
    parts = []
    for k, (a, b) in enumerate(pairwise(ids)):
        try:
            segment = np.asarray(solver.find_geodesic_path(a, b), dtype=np.float64)
        except RuntimeError as err:
            raise MeshError(
                f"no geodesic between picked vertices {k} (id {a}) and {k + 1} (id {b}): {err}"
            ) from err
        # Every segment after the first starts at the pick that ended the one before.
        parts.append(segment if k == 0 else segment[1:])
    return np.concatenate(parts)


def transfer(source: Mesh, target: Mesh, points: ArrayLike) -> FloatArray:
    """Move points on the source surface to the same places on a mesh with the same ids.

    Each point's closest point on the source gives a face and barycentric coordinates; the
    same face and coordinates on the target give the transferred point. For a rigidly moved
    target this is the moved point; for a distorted one (e.g. twisted, see
    :mod:`prosip.geometry.distortion`) it is the corresponding surface point.

    Args:
        source: the mesh the points lie on.
        target: the same mesh with other vertex positions.
        points: (n, 3) positions on (or near) the source surface [m].

    Returns:
        (n, 3) positions on the target surface [m].

    Raises:
        MeshError: the meshes' faces differ (then face and vertex ids name different places).
    """
    if source.faces.shape != target.faces.shape or len(source.vertices) != len(target.vertices):
        raise MeshError(
            f"cannot transfer between meshes with different ids: the source has "
            f"{len(source.vertices)} vertices and {len(source.faces)} faces, the target "
            f"{len(target.vertices)} and {len(target.faces)}"
        )
    differs = np.flatnonzero((source.faces != target.faces).any(axis=1))
    if len(differs):
        f = differs[0]
        raise MeshError(
            f"cannot transfer between meshes with different ids: face {f} has vertices "
            f"{source.faces[f].tolist()} on the source, {target.faces[f].tolist()} on the target "
            f"({len(differs)} faces differ)"
        )
    on_source = source.closest_points(points)
    return target.interpolate(target.vertices, on_source.face_ids, on_source.bary)


# A pick this close to a corner becomes the corner, this close to an edge a point on the edge:
# closer, the split would leave a sliver the geodesic solver cannot resolve.
_MERGE = 1e-4


def with_vertices_at(mesh: Mesh, surface: SurfacePoints) -> tuple[Mesh, IntArray]:
    """The same surface with a vertex at each of the surface points, and those vertices' ids.

    A point inside a face splits it in three, a point on an edge splits the faces on that edge
    in two, and a point at a corner is that vertex; within 0.1 mm of a corner or an edge a
    point is taken to be on it. The mesh's own vertices keep their ids and the new ones follow,
    so a geodesic through the returned ids runs on the original surface through the points.

    Args:
        mesh: the surface.
        surface: points on it, e.g. from :meth:`Mesh.closest_points`.

    Returns:
        The refined mesh and (n,) the vertex id of every point.
    """
    vertices, faces = mesh.vertices.copy(), mesh.faces.copy()
    origin = np.arange(len(faces))  # the face of ``mesh`` each current face lies in
    ids = np.empty(len(surface.points), dtype=np.int64)
    for k, (point, face) in enumerate(zip(surface.points, surface.face_ids, strict=True)):
        inside = np.flatnonzero(origin == face)
        c = vertices[faces[inside]]
        found, _ = closest_points_on_triangles(
            np.broadcast_to(point, (len(inside), 3)), c[:, 0], c[:, 1], c[:, 2]
        )
        f = int(inside[np.argmin(np.linalg.norm(found - point, axis=1))])
        corners = vertices[faces[f]]
        near = np.linalg.norm(corners - point, axis=1)
        if near.min() < _MERGE:
            ids[k] = faces[f, int(near.argmin())]
            continue
        ids[k] = new = len(vertices)
        edge = _on_edge(corners, point)
        if edge is None:
            vertices = np.vstack([vertices, point])
            a, b, c_ = faces[f]
            faces[f] = (a, b, new)
            faces = np.vstack([faces, [(b, c_, new), (c_, a, new)]])
            origin = np.concatenate([origin, [origin[f], origin[f]]])
        else:
            j, on = edge
            vertices = np.vstack([vertices, on])
            u, v = faces[f, j], faces[f, (j + 1) % 3]
            faces, origin = _split_edge(faces, origin, int(u), int(v), new)
    return Mesh(vertices, faces), ids


def _on_edge(corners: FloatArray, point: FloatArray) -> tuple[int, FloatArray] | None:
    """The edge ``j`` (from corner j to j + 1) within 0.1 mm of the point, and the point moved
    onto it; None if the point lies farther from every edge."""
    for j in range(3):
        a, b = corners[j], corners[(j + 1) % 3]
        t = np.clip(np.dot(point - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
        on = a + t * (b - a)
        if np.linalg.norm(on - point) < _MERGE:
            return j, on
    return None


def _split_edge(
    faces: IntArray, origin: IntArray, u: int, v: int, new: int
) -> tuple[IntArray, IntArray]:
    """Every face on the edge u-v split in two at vertex ``new``, keeping its orientation."""
    added, added_origin = [], []
    for f in np.flatnonzero((faces == u).any(axis=1) & (faces == v).any(axis=1)):
        i = int(np.flatnonzero(faces[f] == u)[0])
        # The face read as (x, y, w) with its edge x -> y being u-v in its own direction.
        if faces[f, (i + 1) % 3] == v:
            x, y, w = u, v, int(faces[f, (i + 2) % 3])
        else:
            x, y, w = v, u, int(faces[f, (i + 1) % 3])
        faces[f] = (x, new, w)
        added.append((new, y, w))
        added_origin.append(origin[f])
    return np.vstack([faces, added]), np.concatenate([origin, added_origin])
