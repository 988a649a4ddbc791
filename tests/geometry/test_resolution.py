"""No answer depends on the tessellation: the demo sinks decimated, and paths by points on the
faces of real meshes (benchmarks/bench_resolution.py measures the rest)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from prosip.geometry._open3d import o3d
from prosip.geometry.curvature import (
    SurfaceConfig,
    curvature_at,
    fitted_curvatures,
    principal_curvatures,
)
from prosip.geometry.geodesic import geodesic_through, vertex_components, with_vertices_at
from prosip.geometry.mesh import Mesh
from prosip.project.objects import load_mesh
from prosip.synth.sink import SINK_A, make_sink, sink_profile, sink_surface_point

HALF_WIDTH = 0.03


def decimated(mesh: Mesh, faces: int) -> Mesh:
    m = o3d.geometry.TriangleMesh(
        o3d.utility.Vector3dVector(mesh.vertices), o3d.utility.Vector3iVector(mesh.faces)
    ).simplify_quadric_decimation(faces)
    return Mesh(np.asarray(m.vertices), np.asarray(m.triangles))


@pytest.fixture(scope="module")
def sink() -> Mesh:
    return Mesh(*make_sink(SINK_A))


@pytest.fixture(scope="module")
def coarse(sink: Mesh) -> dict[int, Mesh]:
    """sink_a decimated to 20k faces, and that to 5k (a quarter of the time of decimating the
    250k mesh twice), made once for the module."""
    twenty = decimated(sink, 20000)
    return {20000: twenty, 5000: decimated(twenty, 5000)}


def front_edge(count: int = 40) -> np.ndarray:
    """Points along sink_a's front edge, a third of the way round its fillet, where its radius
    runs from 13 to 27 mm."""
    start, end = sink_profile(SINK_A).parts["front_edge"]
    theta = np.deg2rad(np.linspace(235.0, 305.0, count))
    return sink_surface_point(SINK_A, theta, np.full_like(theta, start + 0.35 * (end - start)))


def k_max_along(mesh: Mesh, config: SurfaceConfig, points: np.ndarray) -> np.ndarray:
    on = mesh.closest_points(points)
    if config.estimator == "sponge":  # at the points only, not at every vertex
        radius = config.fit_radius * HALF_WIDTH
        return fitted_curvatures(mesh, on.points, mesh.normals_at(on), radius)[0]
    return curvature_at(mesh, principal_curvatures(mesh, config, HALF_WIDTH), on).k_max


@pytest.mark.parametrize("faces", [5000, 20000])
def test_the_front_edges_curvature_on_a_decimated_sink_is_the_fine_ones(
    sink: Mesh, coarse: dict[int, Mesh], faces: int
) -> None:
    points = front_edge()
    fine = k_max_along(sink, SurfaceConfig(estimator="sponge"), points)
    decimated_k = k_max_along(coarse[faces], SurfaceConfig(estimator="sponge"), points)
    assert 35.0 < np.median(fine) < 75.0  # 1/R for R of 13-27 mm
    assert np.median(np.abs(decimated_k / fine - 1.0)) < 0.15  # measured 0.005 and 0.002


def test_the_per_vertex_reading_on_the_5k_sink_misses_the_edge(
    sink: Mesh, coarse: dict[int, Mesh]
) -> None:
    """The paper's per-vertex reading follows the tessellation: the check above can fail."""
    points = front_edge()
    vertex = SurfaceConfig(estimator="vertex")
    fine = k_max_along(sink, vertex, points)
    decimated_k = k_max_along(coarse[5000], vertex, points)
    assert np.median(np.abs(decimated_k / fine - 1.0)) > 0.3  # measured 0.65


# Every real mesh a path can be on (the bunny's non-manifold edges are refused when it loads).
REAL = ["sh3d_washbasin.obj", "sh3d_sink.obj", "sh3d_washbasinWithCabinet.obj", "ycb_bowl_16k.stl"]


@pytest.mark.parametrize("name", REAL)
def test_a_path_through_points_inside_faces_runs_through_them_on_every_real_mesh(
    realdata: Path, name: str
) -> None:
    mesh = load_mesh(realdata / "meshes" / name).mesh
    # The centroids of the biggest face and of two faces near it on its part: they lie as far
    # from every vertex as a point on the mesh can.
    rng = np.random.default_rng(4)
    first = int(np.argmax(mesh.face_areas))
    labels = vertex_components(mesh)[mesh.faces[:, 0]]
    centroids = mesh.corners.mean(axis=1)
    distance = np.linalg.norm(centroids - centroids[first], axis=1)
    distance[labels != labels[first]] = np.inf
    picks = centroids[np.argsort(distance)[[0, 10, 20]]] + rng.normal(0.0, 1e-9, (3, 3))
    on = mesh.closest_points(picks)
    assert np.linalg.norm(on.points - picks, axis=1).max() < 1e-6
    assert min(np.linalg.norm(mesh.vertices - p, axis=1).min() for p in picks) > 1e-4
    refined, ids = with_vertices_at(mesh, on)
    path = geodesic_through(refined, ids)
    for p in on.points:
        assert np.linalg.norm(path - p, axis=1).min() < 1e-9
