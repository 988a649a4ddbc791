"""Small procedural test meshes and tool-pose builders with known geometry.

Every mesh is in metres and outward oriented (counter-clockwise seen from outside). The
extruded shapes (cylinder, rounded edge) run along the x axis; their cross-section lies in the
y-z plane.

Tool poses follow the package conventions: the TCP sits at the centre of the sponge's cleaning
face, its z axis points out of the face towards the surface; a face *pressed* by ``depth`` lies
that far inside the object (a negative depth is a gap).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
import trimesh
from numpy.typing import ArrayLike, NDArray

from prosip.geometry.mesh import Mesh
from prosip.tables.columns import pose_columns
from prosip.tables.poses import table_from_poses

__all__ = [
    "HEADING",
    "UP",
    "EdgeSpec",
    "brute_force_closest",
    "cylinder",
    "cylinder_normal",
    "edge_normal",
    "edge_trial",
    "face_pose",
    "in_contact",
    "on_cylinder",
    "plane_grid",
    "plane_stroke",
    "random_quats",
    "random_transforms",
    "raw_table",
    "rotation_matrix",
    "rounded_edge",
    "smooth_step",
    "sphere",
    "tool_table",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

"""Reason of the tests that fail until the contact-path smoothing treats the phase ends."""

"""Reason of the tests that fail until closest points are exact in float64."""


def _grid_faces(nu: int, nv: int, wrap_v: bool) -> IntArray:
    """Triangles of a vertex grid indexed ``u * nv + v``; the normal is along d/du x d/dv."""
    grid = np.meshgrid(np.arange(nu - 1), np.arange(nv if wrap_v else nv - 1), indexing="ij")
    i, j = grid[0].ravel(), grid[1].ravel()
    jn = (j + 1) % nv
    a, b, c, d = i * nv + j, (i + 1) * nv + j, (i + 1) * nv + jn, i * nv + jn
    return np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])


def plane_grid(half_size: float = 0.1, cells: int = 50) -> Mesh:
    """The square ``[-half_size, half_size]^2`` of the plane z = 0, normal +z."""
    g = np.linspace(-half_size, half_size, cells + 1)
    x, y = np.meshgrid(g, g, indexing="ij")
    vertices = np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)])
    return Mesh(vertices, _grid_faces(cells + 1, cells + 1, wrap_v=False))


def _extrusion(profile: FloatArray, length: float, segments: int, capped: bool) -> Mesh:
    """Sweep a closed cross-section along x over ``[-length/2, length/2]``.

    Args:
        profile: (m, 2) the loop in (y, z), clockwise seen from +x (then the swept normals
            point outwards), without repeating the first point; convex if ``capped``.
        segments: number of steps along x.
        capped: close the ends with fans around the cross-section's centroid.
    """
    xs = np.linspace(-length / 2, length / 2, segments + 1)
    m = len(profile)
    vertices = np.column_stack(
        [np.repeat(xs, m), np.tile(profile[:, 0], len(xs)), np.tile(profile[:, 1], len(xs))]
    )
    faces = _grid_faces(len(xs), m, wrap_v=True)
    if capped:
        centre = profile.mean(axis=0)
        hubs = len(vertices) + np.arange(2)
        vertices = np.vstack([vertices, [[xs[0], *centre], [xs[-1], *centre]]])
        j = np.arange(m)
        jn = (j + 1) % m
        base = (len(xs) - 1) * m
        first = np.column_stack([np.full(m, hubs[0]), j, jn])
        last = np.column_stack([np.full(m, hubs[1]), base + jn, base + j])
        faces = np.vstack([faces, first, last])
    return Mesh(vertices, faces)


def cylinder(
    radius: float = 0.02,
    length: float = 0.2,
    sections: int = 192,
    segments: int = 100,
    capped: bool = False,
) -> Mesh:
    """A cylinder about the x axis; the polar angle is measured from +z towards +y.

    The surface point at polar angle ``a`` and axial position ``x`` is
    ``(x, radius sin a, radius cos a)``.
    """
    a = 2 * np.pi * np.arange(sections) / sections
    return _extrusion(radius * np.column_stack([np.sin(a), np.cos(a)]), length, segments, capped)


def cylinder_normal(polar: ArrayLike) -> FloatArray:
    """(n, 3) outward normal of the x-axis cylinder at polar angle ``polar`` [rad] (0: +z)."""
    a = np.asarray(polar, dtype=float).reshape(-1)
    return np.column_stack([np.zeros_like(a), np.sin(a), np.cos(a)])


def on_cylinder(
    radius: float,
    polar: ArrayLike,
    axial: ArrayLike,
    depth: ArrayLike = 0.0,
    across: float = 0.0,
    yaw: ArrayLike = 0.0,
    around: bool = False,
) -> FloatArray:
    """(n, 4, 4) a sponge face tangent to the x-axis cylinder at (``polar``, ``axial``).

    Args:
        depth: how far the face is pressed in [m].
        across: offset of the TCP from the line of tangency, around the cylinder [m].
        yaw: rotation about the normal from the reference direction [rad].
        around: the reference direction runs around the cylinder (else along its axis).
    """
    polar, axial = (np.asarray(v, dtype=float).reshape(-1) for v in (polar, axial))
    n = max(len(polar), len(axial))
    normal = cylinder_normal(np.broadcast_to(polar, (n,)))
    around_dir = np.column_stack([np.zeros(n), normal[:, 2], -normal[:, 1]])
    point = radius * normal + across * around_dir
    point[:, 0] += axial
    tangent = around_dir if around else [1.0, 0.0, 0.0]
    return face_pose(point, normal, tangent, depth, yaw)


def sphere(radius: float = 0.05, subdivisions: int = 4) -> Mesh:
    """An icosphere about the origin (all vertices exactly on the sphere)."""
    ico = trimesh.creation.icosphere(subdivisions=subdivisions, radius=radius)
    return Mesh(np.asarray(ico.vertices), np.asarray(ico.faces))


@dataclass(frozen=True)
class EdgeSpec:
    """A slab along x with one filleted edge of known radius: the rounded edge of a sink's deck.

    The flat top is z = 0, the front face y = 0; the edge between them is the quarter cylinder
    of ``radius`` about the line ``y = z = -radius``. The slab is ``width`` deep (y in
    [-width, 0]), ``height`` tall and ``length`` long; its three other long edges are rounded
    with ``corner_radius`` and its ends are left open, so that the surface has no sharp crease
    (libigl's curvature is ill-conditioned on creases). ``arc_segments`` chords make up the
    test fillet; the flat faces and the length are meshed at ``spacing``.
    """

    radius: float = 0.012
    corner_radius: float = 0.008
    width: float = 0.06
    height: float = 0.04
    length: float = 0.16
    arc_segments: int = 32
    spacing: float = 0.002

    @property
    def axis(self) -> FloatArray:
        """(y, z) of the fillet's axis."""
        return np.array([-self.radius, -self.radius])


def _segment(a: ArrayLike, b: ArrayLike, spacing: float) -> FloatArray:
    """Points from a (included) to b (excluded) at about ``spacing``."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    n = max(1, int(np.ceil(np.linalg.norm(b - a) / spacing)))
    return a + np.linspace(0.0, 1.0, n, endpoint=False)[:, None] * (b - a)


def _arc(centre: ArrayLike, radius: float, start: float, stop: float, n: int) -> FloatArray:
    """n points of a circular arc in (y, z) from angle ``start`` (included) to ``stop``."""
    angle = np.linspace(start, stop, n, endpoint=False)
    return np.asarray(centre) + radius * np.column_stack([np.cos(angle), np.sin(angle)])


def rounded_edge(spec: EdgeSpec | None = None, capped: bool = False) -> Mesh:
    """The slab of :class:`EdgeSpec` (default settings when ``spec`` is None).

    Args:
        capped: close the ends with flat caps (which brings sharp creases back).
    """
    s = spec or EdgeSpec()
    r, c, w, h, sp = s.radius, s.corner_radius, s.width, s.height, s.spacing
    n = max(4, round(0.5 * np.pi * c / sp))
    half = 0.5 * np.pi
    profile = np.vstack(
        [
            _segment([-w + c, 0.0], [-r, 0.0], sp),
            _arc(s.axis, r, half, 0.0, s.arc_segments),
            _segment([0.0, -r], [0.0, -h + c], sp),
            _arc([-c, -h + c], c, 0.0, -half, n),
            _segment([-c, -h], [-w + c, -h], sp),
            _arc([-w + c, -h + c], c, -half, -np.pi, n),
            _segment([-w, -h + c], [-w, -c], sp),
            _arc([-w + c, -c], c, np.pi, half, n),
        ]
    )
    return _extrusion(profile, s.length, round(s.length / sp), capped)


def edge_normal(beta: ArrayLike) -> FloatArray:
    """(n, 3) outward normal of the fillet at angle ``beta`` [rad] (0: front face, pi/2: top)."""
    beta = np.asarray(beta, dtype=float).reshape(-1)
    return np.column_stack([np.zeros_like(beta), np.cos(beta), np.sin(beta)])


def _rows(v: ArrayLike, n: int, width: int) -> FloatArray:
    """``v`` broadcast to (n, width) float rows."""
    return np.broadcast_to(np.asarray(v, dtype=float).reshape(-1, width), (n, width)).copy()


def face_pose(
    point: ArrayLike,
    normal: ArrayLike,
    tangent: ArrayLike,
    depth: ArrayLike = 0.0,
    yaw: ArrayLike = 0.0,
) -> FloatArray:
    """(n, 4, 4) TCP poses of a face lying in the plane through ``point`` with ``normal``.

    Args:
        point: (n, 3) where the face centre would be without pressing [m].
        normal: (n, 3) outward unit surface normals; the TCP z axis is their opposite.
        tangent: (n, 3) reference direction in the plane (the contact frame's x axis).
        depth: (n,) how far the face is pushed along -normal [m].
        yaw: (n,) rotation of the TCP about its z axis from the reference direction [rad].
    """
    n = max(
        np.size(v) // k for v, k in ((point, 3), (normal, 3), (tangent, 3), (depth, 1), (yaw, 1))
    )
    point, normal, tangent = (_rows(v, n, 3) for v in (point, normal, tangent))
    depth, yaw = (_rows(v, n, 1) for v in (depth, yaw))
    z = -normal / np.linalg.norm(normal, axis=1, keepdims=True)
    x0 = tangent - np.einsum("ij,ij->i", tangent, z)[:, None] * z
    x0 /= np.linalg.norm(x0, axis=1, keepdims=True)
    y0 = np.cross(z, x0)
    c, s = np.cos(yaw), np.sin(yaw)
    T = np.zeros((n, 4, 4))
    T[:, :3, 0] = c * x0 + s * y0
    T[:, :3, 1] = -s * x0 + c * y0
    T[:, :3, 2] = z
    T[:, :3, 3] = point + depth * z
    T[:, 3, 3] = 1.0
    return T


def raw_table(
    t: ArrayLike, p: ArrayLike, q: ArrayLike, valid: ArrayLike | None = None
) -> pd.DataFrame:
    """A tracking export ``t, px..qz, valid``; the pose of invalid frames is NaN."""
    t = np.asarray(t, dtype=float)
    valid = np.ones(len(t), dtype=bool) if valid is None else np.asarray(valid, dtype=bool)
    x = np.hstack([np.broadcast_to(p, (len(t), 3)), np.broadcast_to(q, (len(t), 4))])
    x = np.where(valid[:, None], x, np.nan)
    out = pd.DataFrame(x, columns=pose_columns())
    out.insert(0, "t", t)
    out["valid"] = valid
    return out


def tool_table(T_object_tool: FloatArray, rate_hz: float, part: int = 0) -> pd.DataFrame:
    """A tool table ``part, t, tool_px..tool_qz`` sampled at ``rate_hz`` from t = 0."""
    out = table_from_poses(T_object_tool, "tool")
    out.insert(0, "t", np.arange(len(T_object_tool)) / rate_hz)
    out.insert(0, "part", part)
    return out


def in_contact(T_object_tool: FloatArray, rate_hz: float, phase: int = 0) -> pd.DataFrame:
    """A segmented tool table whose every sample belongs to interaction ``phase``."""
    table = tool_table(T_object_tool, rate_hz)
    table["phase"] = phase
    return table


UP = np.array([0.0, 0.0, 1.0])
HEADING = np.array([1.0, 0.3, 0.0]) / np.linalg.norm([1.0, 0.3, 0.0])


def plane_stroke(
    n: int = 200, depth: float = 0.003, yaw: float = 0.35
) -> tuple[FloatArray, FloatArray]:
    """A straight 100 mm stroke over the plane z = 0 along ``HEADING`` at constant speed.

    Returns:
        (n, 3) the TCP's foot points and (n, 4, 4) the poses of the flat sponge, pressed by
        ``depth`` and yawed by ``yaw`` about the normal from the heading.
    """
    feet = np.outer(np.linspace(-0.05, 0.05, n), HEADING)
    return feet, face_pose(feet, UP, HEADING, depth, yaw)


def smooth_step(t: ArrayLike, t0: float, t1: float) -> FloatArray:
    """0 before t0, 1 after t1, a C1 cubic in between."""
    u = np.clip((np.asarray(t, dtype=float) - t0) / (t1 - t0), 0.0, 1.0)
    return u * u * (3 - 2 * u)


def edge_trial(
    spec: EdgeSpec, rate_hz: float = 200.0, duration: float = 1.6, gap: float = 0.015
) -> FloatArray:
    """(n, 4, 4) TCP poses of one stroke along the rounded edge of ``spec``, in its frame.

    The sponge slides along x at constant speed, tilted over the fillet (its face tangent at a
    fillet angle swinging around 45 deg), yawed about the normal; it approaches from ``gap``
    [m], presses in by up to 2 mm and retreats again.
    """
    t = np.arange(round(duration * rate_hz)) / rate_hz
    u = t / duration
    beta = np.deg2rad(45.0 + 12.0 * np.sin(2 * np.pi * u))
    normal = edge_normal(beta)
    axial = -0.05 + 0.1 * u
    point = np.column_stack([axial, np.zeros_like(u), np.zeros_like(u)])
    point[:, 1:] = spec.axis + spec.radius * normal[:, 1:]
    press = smooth_step(u, 0.05, 0.25) - smooth_step(u, 0.75, 0.95)
    depth = -gap + (gap + 0.002) * press + 0.0005 * np.sin(6 * np.pi * u) * press
    yaw = np.deg2rad(15.0 + 10.0 * np.sin(2 * np.pi * u))
    return face_pose(point, normal, [1.0, 0.0, 0.0], depth, yaw)


def _segment_feet(p: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """Closest points to p on the segments a-b (broadcast)."""
    ab = b - a
    t = np.einsum("...j,...j->...", p - a, ab) / np.einsum("...j,...j->...", ab, ab)
    return a + np.clip(t, 0.0, 1.0)[..., None] * ab


def brute_force_closest(
    mesh: Mesh, queries: ArrayLike, chunk: int = 32
) -> tuple[FloatArray, IntArray]:
    """The exact closest surface points (n, 3) and their triangles (n,), trying every triangle.

    Independent of the package: the foot on each triangle's plane where it falls inside the
    triangle, else the nearest point on its edges, all in float64.
    """
    queries = np.asarray(queries, dtype=float).reshape(-1, 3)
    a, b, c = (mesh.corners[:, k] for k in range(3))
    n = mesh.face_normals
    points, faces = np.empty_like(queries), np.empty(len(queries), dtype=np.int64)
    for start in range(0, len(queries), chunk):
        q = queries[start : start + chunk, None, :]
        foot = q - np.einsum("kfj,fj->kf", q - a, n)[..., None] * n
        inside = np.ones(foot.shape[:2], dtype=bool)
        for u, v in ((a, b), (b, c), (c, a)):
            inside &= np.einsum("kfj,fj->kf", np.cross(v - u, foot - u), n) >= 0
        edges = np.stack([_segment_feet(q, u, v) for u, v in ((a, b), (b, c), (c, a))])
        nearest = np.argmin(np.linalg.norm(edges - q, axis=-1), axis=0)
        on_edge = np.take_along_axis(edges, nearest[None, ..., None], axis=0)[0]
        candidates = np.where(inside[..., None], foot, on_edge)
        best = np.argmin(np.linalg.norm(candidates - q, axis=-1), axis=1)
        points[start : start + chunk] = candidates[np.arange(len(q)), best]
        faces[start : start + chunk] = best
    return points, faces


def random_quats(rng: np.random.Generator, n: int) -> FloatArray:
    """(n, 4) uniformly random unit quaternions (w, x, y, z), either sign."""
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def rotation_matrix(q: ArrayLike) -> FloatArray:
    """(n, 3, 3) rotation matrices of unit quaternions (n, 4) (w, x, y, z), written out."""
    w, x, y, z = np.atleast_2d(np.asarray(q, dtype=float)).T
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        axis=1,
    )


def random_transforms(rng: np.random.Generator, n: int, scale: float = 1.0) -> FloatArray:
    """(n, 4, 4) random rigid transforms with translations of about ``scale`` [m]."""
    T = np.zeros((n, 4, 4))
    T[:, :3, :3] = rotation_matrix(random_quats(rng, n))
    T[:, :3, 3] = rng.normal(scale=scale, size=(n, 3))
    T[:, 3, 3] = 1.0
    return T
