"""Geometry throughput of prosip against trimesh on a large procedural sink mesh.

Measures, on a ring-sweep sink (``make_sink`` of ``SINK_A`` refined to at least ``--faces``
triangles):

1. projection: ``Mesh.closest_points`` (Open3D ``RaycastingScene`` + float64 refinement) on
   ``--queries`` points near the surface (surface points moved along the normal by -5..+20 mm)
   against ``trimesh.proximity.closest_point`` on the first ``--trimesh-queries`` of them, and how
   far the two answers lie apart;
2. face-neighbourhood projection as the dataset stage does it: ``face_gaps`` with
   ``face_pattern(0.02, 0.0015)``, ``contact_points`` and the reprojection of the contact point
   onto the mesh, for ``--poses`` sponge poses on the front edge, against trimesh's
   ``ray.intersects_first`` / ``ray.intersects_location`` on the rays of the first
   ``--trimesh-poses`` poses;
3. curvature: ``principal_curvatures`` (libigl) over all vertices against trimesh's
   ``discrete_mean_curvature_measure`` and ``discrete_gaussian_curvature_measure`` (2 mm ball) on
   ``--trimesh-vertices`` vertices.

prosip calls are timed best of ``--repeats`` after a warm-up (the Open3D BVH is built on the
first query and reported on its own row); trimesh calls are timed once, after their caches (rtree,
adjacency) are built, which are also reported on their own rows. The ratio column is prosip
throughput / trimesh throughput. Nothing is asserted: the script only prints.

Run from the repository root::

    .venv/bin/python benchmarks/bench_geometry.py [--faces N] [--queries M] [--trimesh-queries K]
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np
import trimesh
from numpy.typing import NDArray
from table import print_table

from prosip.dataset.contact import face_gaps, face_pattern
from prosip.dataset.projection import ProjectionConfig, contact_frames, contact_points
from prosip.geometry.curvature import SurfaceConfig, principal_curvatures
from prosip.geometry.mesh import Mesh, SurfacePoints
from prosip.synth.sink import SINK_A, SinkSpec, make_sink, sink_profile, sink_surface_point

FloatArray = NDArray[np.float64]
T = TypeVar("T")

# Face neighbourhood and contact band as the projection stage uses them by default.
PROJECTION = ProjectionConfig()
FACE_RADIUS, FACE_SPACING, BAND = PROJECTION.radius, PROJECTION.spacing, PROJECTION.band
STANDOFF = 0.05  # face_gaps' own default
CURVATURE_BALL = 0.002
HALF_WIDTH = 0.03  # the demo sponge's half-width [m]: the sponge estimator's scale


@dataclass(frozen=True)
class Row:
    """One line of the results table; ``ratio`` is prosip / trimesh throughput."""

    section: str
    operation: str
    library: str
    n: int
    seconds: float
    unit: str
    ratio: float | None = None

    @property
    def throughput(self) -> float:
        return self.n / self.seconds


def best_of(repeats: int, fn: Callable[[], T]) -> tuple[float, T]:
    """Smallest wall time [s] of ``repeats`` calls and the last result."""
    best = math.inf
    result: T
    for _ in range(repeats):
        start = time.perf_counter()
        result = fn()
        best = min(best, time.perf_counter() - start)
    return best, result


def once(fn: Callable[[], T]) -> tuple[float, T]:
    """Wall time [s] of one call and its result."""
    start = time.perf_counter()
    result = fn()
    return time.perf_counter() - start, result


def sink_spec(min_faces: int) -> SinkSpec:
    """``SINK_A`` with rings and profile spacing refined together until it has >= min_faces."""
    base = SINK_A
    scale = math.sqrt(min_faces / face_count(base))
    while True:
        spec = dataclasses.replace(
            base,
            n_theta=max(8, math.ceil(base.n_theta * scale)),
            fine_spacing=base.fine_spacing / scale,
            coarse_spacing=base.coarse_spacing / scale,
        )
        if face_count(spec) >= min_faces:
            return spec
        scale *= 1.01


def face_count(spec: SinkSpec) -> int:
    """Triangles of ``make_sink(spec)``: 2 (M - 2) n_theta for M profile samples."""
    return 2 * (len(sink_profile(spec).v) - 2) * spec.n_theta


def near_surface_points(mesh: Mesh, n: int, rng: np.random.Generator) -> FloatArray:
    """(n, 3) area-uniform surface points moved along the normal by -5..+20 mm [m]."""
    face_ids = rng.choice(len(mesh.faces), size=n, p=mesh.face_areas / mesh.face_areas.sum())
    bary = rng.dirichlet(np.ones(3), size=n)
    surface = SurfacePoints(np.einsum("nk,nkj->nj", bary, mesh.corners[face_ids]), face_ids, bary)
    offset = rng.uniform(-0.005, 0.020, size=(n, 1))
    return surface.points + offset * mesh.normals_at(surface)


def front_edge_poses(
    mesh: Mesh, spec: SinkSpec, n: int, rng: np.random.Generator
) -> NDArray[np.float64]:
    """(n, 4, 4) TCP poses pressed 0..3 mm into the front edge, tilted +-10 deg across it."""
    v0, v1 = sink_profile(spec).parts["front_edge"]
    theta = -np.pi / 2 + rng.uniform(-np.deg2rad(40.0), np.deg2rad(40.0), size=n)
    v = v0 + rng.uniform(0.05, 0.95, size=n) * (v1 - v0)
    surface = mesh.closest_points(sink_surface_point(spec, theta, v))
    normals = mesh.normals_at(surface)
    along = np.column_stack([-np.sin(theta), np.cos(theta), np.zeros(n)])
    R_oc = contact_frames(normals, along)
    tilt = rng.uniform(-np.deg2rad(10.0), np.deg2rad(10.0), size=n)
    c, s = np.cos(tilt), np.sin(tilt)
    about_x = np.zeros((n, 3, 3))
    about_x[:, 0, 0] = 1.0
    about_x[:, 1, 1], about_x[:, 1, 2], about_x[:, 2, 1], about_x[:, 2, 2] = c, -s, s, c
    poses = np.tile(np.eye(4), (n, 1, 1))
    poses[:, :3, :3] = R_oc @ about_x
    poses[:, :3, 3] = surface.points - rng.uniform(0.0, 0.003, size=(n, 1)) * normals
    return poses


def face_rays(poses: FloatArray, xy: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The rays ``face_gaps`` casts: (n m, 3) origins and directions."""
    local = np.zeros((len(xy), 3))
    local[:, :2] = xy
    local[:, 2] = -STANDOFF
    R = poses[:, :3, :3]
    origins = np.einsum("nij,mj->nmi", R, local) + poses[:, None, :3, 3]
    directions = np.broadcast_to(R[:, None, :, 2], origins.shape)
    return origins.reshape(-1, 3), np.ascontiguousarray(directions.reshape(-1, 3))


def bench_projection(
    mesh: Mesh, tm: Any, queries: FloatArray, subset: int, repeats: int
) -> tuple[list[Row], list[str]]:
    seconds, ours = best_of(repeats, lambda: mesh.closest_points(queries))
    prosip = Row("projection", "Mesh.closest_points", "prosip", len(queries), seconds, "points/s")
    sub = queries[:subset]
    theirs_s, (points, distance, _) = once(lambda: trimesh.proximity.closest_point(tm, sub))
    theirs = Row(
        "projection",
        "proximity.closest_point",
        "trimesh",
        len(sub),
        theirs_s,
        "points/s",
        prosip.throughput / (len(sub) / theirs_s),
    )
    ours_points = ours.points[:subset]
    ours_distance = np.linalg.norm(sub - ours_points, axis=1)
    apart = np.linalg.norm(points - ours_points, axis=1)
    notes = [
        f"projection check on {len(sub):,} points: max |distance prosip - trimesh| = "
        f"{np.abs(ours_distance - distance).max() * 1e6:.3f} um, max point separation = "
        f"{apart.max() * 1e6:.3f} um, {int((apart > 1e-6).sum())} points > 1 um apart; prosip's "
        f"point is nearer or equal (within 1 nm) for "
        f"{100 * np.mean(ours_distance <= distance + 1e-9):.2f} %, nearer by up to "
        f"{max(0.0, (distance - ours_distance).max()) * 1e6:.3f} um, farther by up to "
        f"{max(0.0, (ours_distance - distance).max()) * 1e6:.3f} um",
    ]
    return [prosip, theirs], notes


def bench_face_rays(
    mesh: Mesh, tm: Any, poses: FloatArray, subset: int, repeats: int
) -> tuple[list[Row], list[str]]:
    pattern = face_pattern(FACE_RADIUS, FACE_SPACING)
    m = len(pattern.xy)

    def stage() -> FloatArray:
        # As the projection stage's _project_phase does it, up to the raw (unsmoothed) path:
        # the tangent point on the face, level with the closest gap, reprojected onto the mesh.
        gaps = face_gaps(mesh, poses, pattern, STANDOFF)
        xy = contact_points(gaps, pattern, BAND)
        local = np.column_stack([xy, gaps.distance])
        raw = np.einsum("nij,nj->ni", poses[:, :3, :3], local) + poses[:, :3, 3]
        return mesh.closest_points(raw).points

    seconds, _ = best_of(repeats, stage)
    n = len(poses)
    samples = Row(
        "face rays", "face_gaps + contact_points + reproject", "prosip", n, seconds, "samples/s"
    )
    rays = Row(
        "face rays", "face_gaps + contact_points + reproject", "prosip", n * m, seconds, "rays/s"
    )
    origins, directions = face_rays(poses[:subset], pattern.xy)
    first_s, first_tri = once(lambda: tm.ray.intersects_first(origins, directions))
    loc_s, (locations, ray_ids, _) = once(
        lambda: tm.ray.intersects_location(origins, directions, multiple_hits=False)
    )
    k = len(origins)
    rows = [
        samples,
        rays,
        Row(
            "face rays",
            "ray.intersects_first",
            "trimesh",
            k,
            first_s,
            "rays/s",
            rays.throughput / (k / first_s),
        ),
        Row(
            "face rays",
            "ray.intersects_location",
            "trimesh",
            k,
            loc_s,
            "rays/s",
            rays.throughput / (k / loc_s),
        ),
    ]
    t, tri = mesh.cast_rays(origins, directions)
    hits = origins + directions * t[:, None]
    both = np.isfinite(t[ray_ids])
    apart = np.linalg.norm(hits[ray_ids[both]] - locations[both], axis=1)
    notes = [
        f"face pattern: {m} rays per pose ({FACE_RADIUS * 1000:g} mm disc, "
        f"{FACE_SPACING * 1000:g} mm grid); trimesh on the rays of {subset} poses ({k:,} rays)",
        f"ray check on {k:,} rays: same first triangle for {100 * np.mean(tri == first_tri):.2f} %"
        f", hits prosip {int((tri >= 0).sum()):,} / trimesh {len(ray_ids):,}, max hit-point "
        f"separation = {apart.max() * 1e6 if len(apart) else float('nan'):.3f} um",
    ]
    return rows, notes


def bench_curvature(
    mesh: Mesh, tm: Any, subset: int, repeats: int, rng: np.random.Generator
) -> tuple[list[Row], list[str]]:
    vertex, sponge = SurfaceConfig(estimator="vertex"), SurfaceConfig()
    seconds, _ = best_of(repeats, lambda: principal_curvatures(mesh, vertex, HALF_WIDTH))
    nv = len(mesh.vertices)
    prosip = Row("curvature", "principal_curvatures (igl)", "prosip", nv, seconds, "vertices/s")
    # A new Mesh each time: the sample cloud is cached per mesh, and building it is the cost.
    sponge_s, _ = best_of(
        repeats, lambda: principal_curvatures(Mesh(mesh.vertices, mesh.faces), sponge, HALF_WIDTH)
    )
    ids = rng.choice(nv, size=min(subset, nv), replace=False)
    points = mesh.vertices[ids]
    mean = trimesh.curvature.discrete_mean_curvature_measure
    gauss = trimesh.curvature.discrete_gaussian_curvature_measure
    h_s, _ = once(lambda: mean(tm, points, CURVATURE_BALL))
    k_s, _ = once(lambda: gauss(tm, points, CURVATURE_BALL))
    n = len(points)
    rows = [
        prosip,
        Row("curvature", "principal_curvatures (sponge)", "prosip", nv, sponge_s, "vertices/s"),
        Row(
            "curvature",
            "discrete_mean_curvature_measure",
            "trimesh",
            n,
            h_s,
            "vertices/s",
            prosip.throughput / (n / h_s),
        ),
        Row(
            "curvature",
            "discrete_gaussian_curvature_measure",
            "trimesh",
            n,
            k_s,
            "vertices/s",
            prosip.throughput / (n / k_s),
        ),
        Row(
            "curvature",
            "mean + gaussian measures",
            "trimesh",
            n,
            h_s + k_s,
            "vertices/s",
            prosip.throughput / (n / (h_s + k_s)),
        ),
    ]
    notes = [
        f"curvature: libigl quadric fit (radius 5 rings) gives both principal curvatures and "
        f"directions; trimesh's measures are integrals over a {CURVATURE_BALL * 1000:g} mm ball, "
        f"one quantity per call",
    ]
    return rows, notes


def print_results(rows: list[Row]) -> None:
    header = ("section", "operation", "library", "n", "seconds", "throughput", "ratio")
    cells = [
        (
            r.section,
            r.operation,
            r.library,
            f"{r.n:,}",
            f"{r.seconds:.4f}",
            f"{r.throughput:,.0f} {r.unit}" if r.unit else "",
            f"{r.ratio:.1f}x" if r.ratio is not None else "",
        )
        for r in rows
    ]
    print_table(header, cells, right={3, 4, 5, 6})


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--faces", type=int, default=300_000, help="minimum mesh face count")
    parser.add_argument("--queries", type=int, default=200_000, help="projection queries")
    parser.add_argument(
        "--trimesh-queries", type=int, default=5_000, help="projection queries given to trimesh"
    )
    parser.add_argument("--poses", type=int, default=20_000, help="sponge poses on the front edge")
    parser.add_argument(
        "--trimesh-poses", type=int, default=5, help="poses whose face rays trimesh casts"
    )
    parser.add_argument(
        "--trimesh-vertices", type=int, default=5_000, help="vertices for trimesh's curvature"
    )
    parser.add_argument("--repeats", type=int, default=3, help="best of this many prosip runs")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    total = time.perf_counter()

    spec = sink_spec(args.faces)
    build_s, (vertices, faces) = once(lambda: make_sink(spec))
    mesh = Mesh(vertices, faces)
    queries = near_surface_points(mesh, args.queries, rng)
    # The Open3D scene is built lazily and its BVH committed on the first query.
    bvh_s, _ = once(lambda: mesh.closest_points(queries[:1]))
    mesh.closest_points(queries)  # warm-up
    mesh.cast_rays(queries[:1000], np.tile([0.0, 0.0, -1.0], (1000, 1)))  # warm-up
    print(
        f"sink: SINK_A with n_theta={spec.n_theta}, fine_spacing={spec.fine_spacing * 1000:.3f} mm,"
        f" coarse_spacing={spec.coarse_spacing * 1000:.3f} mm -> {len(faces):,} faces, "
        f"{len(vertices):,} vertices; {args.queries:,} queries at -5..+20 mm from the surface; "
        f"seed {args.seed}; prosip best of {args.repeats}"
    )

    tm = trimesh.Trimesh(vertices, faces, process=False)
    rtree_s, _ = once(lambda: tm.triangles_tree)
    # Caches of the curvature measures (adjacency, vertex tree), built on their first call.
    cache_s, _ = once(
        lambda: (
            trimesh.curvature.discrete_mean_curvature_measure(tm, vertices[:1], CURVATURE_BALL),
            trimesh.curvature.discrete_gaussian_curvature_measure(tm, vertices[:1], CURVATURE_BALL),
        )
    )
    nf = len(faces)
    rows = [
        Row("setup", "make_sink", "prosip", nf, build_s, ""),
        Row("setup", "BVH build (scene + first query)", "prosip", nf, bvh_s, ""),
        Row("setup", "rtree build (triangles_tree)", "trimesh", nf, rtree_s, ""),
        Row("setup", "curvature caches (first call)", "trimesh", nf, cache_s, ""),
    ]
    notes: list[str] = []
    poses = front_edge_poses(mesh, spec, args.poses, rng)
    for section_rows, section_notes in (
        bench_projection(mesh, tm, queries, args.trimesh_queries, args.repeats),
        bench_face_rays(mesh, tm, poses, args.trimesh_poses, args.repeats),
        bench_curvature(mesh, tm, args.trimesh_vertices, args.repeats, rng),
    ):
        rows += section_rows
        notes += section_notes

    print()
    print_results(rows)
    print()
    print("ratio = prosip throughput / trimesh throughput (same section)")
    for note in notes:
        print(note)
    print(f"total benchmark time {time.perf_counter() - total:.1f} s")


if __name__ == "__main__":
    main()
