"""A triangle mesh with the queries the dataset stages need: closest points, ray casts,
smooth normals and interpolation of per-vertex values.

Open3D's ``RaycastingScene`` finds the candidate triangle (a BVH in float32; closest points run
about 35x faster than trimesh's proximity queries and ray casts three orders of magnitude
faster, see ``benchmarks/bench_geometry.py``); the point on that triangle is then recomputed in
float64 so that projected paths lie on the surface to far better than 1e-6 m.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosip.errors import MeshError

__all__ = ["Mesh", "SurfacePoints", "closest_points_on_triangles"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


def _open3d() -> Any:
    """Open3D, imported on first use: it takes about a second, and stages that only
    interpolate on the mesh never need it."""
    from prosip.geometry._open3d import o3d

    return o3d


# Open3D queries in float32, and its BVH traversal does not return on NaN or on coordinates
# beyond float32's range: such queries are refused before the call.
_QUERY_REACH = 1e6


def _checked_queries(values: ArrayLike, what: str) -> FloatArray:
    """(n, 3) query coordinates [m], refusing any that is not finite or beyond 1e6 m.

    Raises:
        MeshError: naming the first bad query's index.
    """
    q = np.asarray(values, dtype=np.float64).reshape(-1, 3)
    bad = ~(np.abs(q) <= _QUERY_REACH).all(axis=1)
    if bad.any():
        i = int(np.argmax(bad))
        raise MeshError(f"{what} {i} is {q[i].tolist()}: not a finite position near the mesh")
    return q


@dataclass(frozen=True)
class SurfacePoints:
    """Points on a mesh surface.

    Attributes:
        points: (n, 3) positions [m].
        face_ids: (n,) index of the triangle each point lies on.
        bary: (n, 3) barycentric coordinates of each point in its triangle.
    """

    points: FloatArray
    face_ids: IntArray
    bary: FloatArray


@dataclass(frozen=True, eq=False)
class Mesh:
    """An immutable triangle mesh in metres.

    Args:
        vertices: (V, 3) positions [m].
        faces: (F, 3) vertex ids, counter-clockwise seen from outside.
    """

    vertices: FloatArray
    faces: IntArray

    def __post_init__(self) -> None:
        v = np.ascontiguousarray(self.vertices, dtype=np.float64)
        f = np.ascontiguousarray(self.faces, dtype=np.int64)
        if v.ndim != 2 or v.shape[1] != 3 or f.ndim != 2 or f.shape[1] != 3:
            raise MeshError(
                f"expected vertices (V, 3) and faces (F, 3), got {v.shape} and {f.shape}"
            )
        if len(f) == 0:
            raise MeshError("the mesh has no faces")
        bad = np.flatnonzero(~np.isfinite(v).all(axis=1))
        if len(bad):
            raise MeshError(f"vertex {bad[0]} is not finite: {v[bad[0]].tolist()}")
        if f.min() < 0 or f.max() >= len(v):
            raise MeshError(
                f"face indices must lie in [0, {len(v) - 1}], found {f.min()}..{f.max()}"
            )
        object.__setattr__(self, "vertices", v)
        object.__setattr__(self, "faces", f)

    @cached_property
    def fingerprint(self) -> str:
        """A short hash of the vertices and faces: the tables and files computed on this mesh
        record it, so that a stage refuses them with another mesh."""
        digest = hashlib.sha256(self.vertices.tobytes())
        digest.update(self.faces.tobytes())
        return digest.hexdigest()[:16]

    @cached_property
    def corners(self) -> FloatArray:
        """(F, 3, 3) the three corner positions of every face [m]."""
        return self.vertices[self.faces]

    @cached_property
    def face_normals(self) -> FloatArray:
        """(F, 3) unit face normals (zero for degenerate faces)."""
        c = self.corners
        n = np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0])
        length = np.linalg.norm(n, axis=1, keepdims=True)
        return np.divide(n, length, out=np.zeros_like(n), where=length > 0)

    @cached_property
    def face_areas(self) -> FloatArray:
        """(F,) triangle areas [m^2]."""
        c = self.corners
        return 0.5 * np.linalg.norm(np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0]), axis=1)

    @cached_property
    def vertex_normals(self) -> FloatArray:
        """(V, 3) unit vertex normals, face normals weighted by the corner angle.

        Angle weighting makes the normal independent of how a smooth patch is triangulated.
        """
        c = self.corners
        weights = np.empty((len(self.faces), 3))
        for k in range(3):
            e1 = c[:, (k + 1) % 3] - c[:, k]
            e2 = c[:, (k + 2) % 3] - c[:, k]
            cos = np.einsum("ij,ij->i", e1, e2) / np.maximum(
                np.linalg.norm(e1, axis=1) * np.linalg.norm(e2, axis=1), 1e-300
            )
            weights[:, k] = np.arccos(np.clip(cos, -1.0, 1.0))
        normals = np.zeros_like(self.vertices)
        for k in range(3):
            contrib = self.face_normals * weights[:, k : k + 1]
            for axis in range(3):
                normals[:, axis] += np.bincount(
                    self.faces[:, k], weights=contrib[:, axis], minlength=len(self.vertices)
                )
        length = np.linalg.norm(normals, axis=1, keepdims=True)
        return np.divide(normals, length, out=np.zeros_like(normals), where=length > 0)

    @cached_property
    def scene(self) -> Any:
        """Open3D ``RaycastingScene`` of the mesh (built on first use)."""
        scene = _open3d().t.geometry.RaycastingScene()
        scene.add_triangles(
            _open3d().core.Tensor(self.vertices.astype(np.float32)),
            _open3d().core.Tensor(self.faces.astype(np.uint32)),
        )
        return scene

    @cached_property
    def vertex_faces(self) -> tuple[IntArray, IntArray]:
        """The faces around every vertex, as CSR: vertex v has faces ``ids[ptr[v]:ptr[v + 1]]``.

        Returns:
            ``ptr`` (V + 1,) and ``ids`` (3 F,).
        """
        order = np.argsort(self.faces.ravel(), kind="stable")
        counts = np.bincount(self.faces.ravel(), minlength=len(self.vertices))
        return np.concatenate([[0], np.cumsum(counts)]), order // 3

    @cached_property
    def extent(self) -> float:
        """Length of the bounding-box diagonal [m]."""
        return float(np.linalg.norm(self.vertices.max(axis=0) - self.vertices.min(axis=0)))

    def closest_points(self, points: ArrayLike) -> SurfacePoints:
        """Closest surface point to each query point.

        Args:
            points: (n, 3) query positions [m].
        """
        q = _checked_queries(points, "query point")
        result = self.scene.compute_closest_points(_open3d().core.Tensor(q.astype(np.float32)))
        face_ids = result["primitive_ids"].numpy().astype(np.int64)
        c = self.corners[face_ids]
        p, bary = closest_points_on_triangles(q, c[:, 0], c[:, 1], c[:, 2])
        # Open3D picks the triangle in float32: next to an edge or a vertex it may pick a
        # neighbour of the right one, so those points are decided again in float64.
        near_edge = np.flatnonzero(bary.min(axis=1) < 1e-3)
        if len(near_edge):
            face_ids[near_edge], p[near_edge], bary[near_edge] = self._closest_among_neighbours(
                q[near_edge], face_ids[near_edge]
            )
        return SurfacePoints(p, face_ids, bary)

    def _closest_among_neighbours(
        self, q: FloatArray, face_ids: IntArray
    ) -> tuple[IntArray, FloatArray, FloatArray]:
        """Closest points (m, 3) to q (m, 3) over each face and the faces sharing a vertex."""
        ptr, ids = self.vertex_faces
        corners = self.faces[face_ids].ravel()
        lengths = ptr[corners + 1] - ptr[corners]
        # One row per (query, candidate face): the ragged lists of the three corners, flattened.
        owner = np.repeat(np.repeat(np.arange(len(q)), 3), lengths)
        offset = np.arange(lengths.sum()) - np.repeat(np.cumsum(lengths) - lengths, lengths)
        candidates = ids[np.repeat(ptr[corners], lengths) + offset]
        c = self.corners[candidates]
        p, bary = closest_points_on_triangles(q[owner], c[:, 0], c[:, 1], c[:, 2])
        distance = np.linalg.norm(p - q[owner], axis=1)
        order = np.lexsort((distance, owner))
        best = order[np.unique(owner[order], return_index=True)[1]]
        return candidates[best], p[best], bary[best]

    def cast_rays(self, origins: ArrayLike, directions: ArrayLike) -> tuple[FloatArray, IntArray]:
        """First hit of each ray with the surface.

        Args:
            origins: (n, 3) ray origins [m].
            directions: (n, 3) unit ray directions.

        Returns:
            ``t`` (n,) distance to the hit along the ray [m] (``inf`` for a miss) and the hit
            triangle (n,) (-1 for a miss); the hit point is ``origins + t * directions``.
        """
        o = _checked_queries(origins, "ray origin")
        d = _checked_queries(directions, "ray direction")
        packed = np.empty((len(o), 6), dtype=np.float32)  # one cast, no float64 copy
        packed[:, :3], packed[:, 3:] = o, d
        rays = _open3d().core.Tensor(packed)
        face_ids = self.scene.cast_rays(rays)["primitive_ids"].numpy().astype(np.int64)
        hit = face_ids != _open3d().t.geometry.RaycastingScene.INVALID_ID
        face_ids = np.where(hit, face_ids, -1)
        # Intersect with the plane of the hit triangle in float64 (Open3D's t is float32).
        safe = np.maximum(face_ids, 0)
        n = self.face_normals[safe]
        denom = np.einsum("ij,ij->i", n, d)
        num = np.einsum("ij,ij->i", n, self.vertices[self.faces[safe, 0]] - o)
        t = num / np.where(np.abs(denom) > 1e-12, denom, 1e-12)
        return np.where(hit, t, np.inf), face_ids

    def interpolate(self, values: ArrayLike, face_ids: IntArray, bary: FloatArray) -> FloatArray:
        """Barycentric interpolation of per-vertex values.

        Args:
            values: (V, ...) one value per vertex.
            face_ids: (n,) triangles.
            bary: (n, 3) barycentric coordinates.

        Returns:
            (n, ...) interpolated values.
        """
        vals = np.asarray(values, dtype=np.float64)[self.faces[face_ids]]
        return np.einsum("nk,nk...->n...", bary, vals)

    def normals_at(self, surface: SurfacePoints) -> FloatArray:
        """(n, 3) outward unit normals at surface points, interpolated from the vertex normals."""
        n = self.interpolate(self.vertex_normals, surface.face_ids, surface.bary)
        return n / np.linalg.norm(n, axis=1, keepdims=True)


def closest_points_on_triangles(
    p: ArrayLike, a: ArrayLike, b: ArrayLike, c: ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """Closest point on each triangle to each query point, in float64.

    Region tests after Ericson, *Real-Time Collision Detection*, 5.1.5, vectorised.

    Args:
        p: (n, 3) query points; a, b, c: (n, 3) triangle corners [m].

    Returns:
        (n, 3) closest points and (n, 3) their barycentric coordinates.
    """
    p, a, b, c = (np.asarray(x, dtype=np.float64) for x in (p, a, b, c))
    ab, ac, ap = b - a, c - a, p - a
    d1 = np.einsum("ij,ij->i", ab, ap)
    d2 = np.einsum("ij,ij->i", ac, ap)
    bp = p - b
    d3 = np.einsum("ij,ij->i", ab, bp)
    d4 = np.einsum("ij,ij->i", ac, bp)
    cp = p - c
    d5 = np.einsum("ij,ij->i", ab, cp)
    d6 = np.einsum("ij,ij->i", ac, cp)
    va = d3 * d6 - d5 * d4
    vb = d5 * d2 - d1 * d6
    vc = d1 * d4 - d3 * d2

    def safe(num: FloatArray, den: FloatArray) -> FloatArray:
        return num / np.where(np.abs(den) > 0, den, 1.0)

    # Interior solution first; the region tests below override it where they apply.
    denom = va + vb + vc
    v = safe(vb, denom)
    w = safe(vc, denom)
    bary = np.stack([1.0 - v - w, v, w], axis=1)
    zero = np.zeros_like(d1)
    s_bc = safe(d4 - d3, (d4 - d3) + (d5 - d6))
    s_ac = safe(d2, d2 - d6)
    s_ab = safe(d1, d1 - d3)
    # Ericson's tests in reverse priority, so that a later (higher-priority) region wins.
    regions = [
        ((va <= 0) & (d4 - d3 >= 0) & (d5 - d6 >= 0), (zero, 1 - s_bc, s_bc)),
        ((vb <= 0) & (d2 >= 0) & (d6 <= 0), (1 - s_ac, zero, s_ac)),
        ((d6 >= 0) & (d5 <= d6), (zero, zero, zero + 1)),
        ((vc <= 0) & (d1 >= 0) & (d3 <= 0), (1 - s_ab, s_ab, zero)),
        ((d3 >= 0) & (d4 <= d3), (zero, zero + 1, zero)),
        ((d1 <= 0) & (d2 <= 0), (zero + 1, zero, zero)),
    ]
    for mask, coords in regions:
        bary[mask] = np.stack(coords, axis=1)[mask]
    points = bary[:, :1] * a + bary[:, 1:2] * b + bary[:, 2:3] * c
    return points, bary
