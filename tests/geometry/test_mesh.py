"""Closest points, ray casts, normals and interpolation of the triangle mesh."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.typing import NDArray

from prosip.errors import MeshError
from prosip.geometry.mesh import Mesh
from tests.dataset.shapes import (
    brute_force_closest,
    cylinder,
    plane_grid,
    sphere,
)

FloatArray = NDArray[np.float64]


def generator(seed: int = 5) -> np.random.Generator:
    """A seeded random generator."""
    return np.random.default_rng(seed)


def random_surface_points(mesh: Mesh, gen: np.random.Generator, n: int) -> FloatArray:
    """(n, 3) uniformly placed points on random triangles."""
    faces = gen.integers(len(mesh.faces), size=n)
    bary = gen.dirichlet([1.0, 1.0, 1.0], size=n)
    return np.einsum("nk,nkj->nj", bary, mesh.corners[faces])


def test_closest_points_on_a_plane_are_the_float64_foot_points() -> None:
    gen = generator()
    queries = np.column_stack([gen.uniform(-0.09, 0.09, (500, 2)), gen.uniform(-0.05, 0.05, 500)])
    surface = plane_grid().closest_points(queries)
    np.testing.assert_allclose(surface.points[:, :2], queries[:, :2], rtol=0, atol=1e-9)
    np.testing.assert_allclose(surface.points[:, 2], 0.0, rtol=0, atol=1e-15)


def test_closest_points_on_a_sphere_are_the_analytic_vertex_and_face_feet() -> None:
    mesh = sphere(0.05)
    vertex_queries = 1.3 * mesh.vertices
    centroids = mesh.corners.mean(axis=1)
    face_queries = centroids + 0.004 * mesh.face_normals
    at_vertices = mesh.closest_points(vertex_queries)
    at_faces = mesh.closest_points(face_queries)
    np.testing.assert_allclose(at_vertices.points, mesh.vertices, rtol=0, atol=1e-9)
    np.testing.assert_allclose(at_faces.points, centroids, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(at_faces.face_ids, np.arange(len(mesh.faces)))


def test_closest_points_lie_on_their_triangle() -> None:
    mesh = sphere(0.05)
    gen = generator()
    queries = gen.normal(scale=0.05, size=(400, 3))
    surface = mesh.closest_points(queries)
    assert surface.points.dtype == np.float64
    assert np.all(surface.bary >= -1e-12) and np.all(surface.bary <= 1 + 1e-12)
    np.testing.assert_allclose(surface.bary.sum(axis=1), 1.0, atol=1e-12)
    rebuilt = np.einsum("nk,nkj->nj", surface.bary, mesh.corners[surface.face_ids])
    np.testing.assert_allclose(rebuilt, surface.points, rtol=0, atol=1e-15)


def test_closest_points_agree_with_brute_force_for_random_queries_near_a_sphere() -> None:
    mesh = sphere(0.05, subdivisions=3)
    gen = generator()
    queries = 0.05 * gen.normal(size=(150, 3))
    expected, _ = brute_force_closest(mesh, queries)
    distance = np.linalg.norm(mesh.closest_points(queries).points - queries, axis=1)
    np.testing.assert_allclose(distance, np.linalg.norm(expected - queries, axis=1), atol=1e-9)


def test_closest_points_are_exact_next_to_a_shared_edge() -> None:
    # A sphere 0.3 m from the origin, as an object placed in its frame; each query sits 2 mm
    # above a triangle, its foot 0.1-3 um inside the triangle from an edge it shares.
    mesh = Mesh(sphere(0.05, subdivisions=3).vertices + 0.3, sphere(0.05, subdivisions=3).faces)
    gen = generator()
    faces = gen.integers(len(mesh.faces), size=300)
    corners = mesh.corners[faces]
    along = gen.uniform(0.2, 0.8, 300)[:, None]
    on_edge = corners[:, 0] + along * (corners[:, 1] - corners[:, 0])
    inwards = corners[:, 2] - on_edge
    inwards /= np.linalg.norm(inwards, axis=1, keepdims=True)
    foot = on_edge + gen.uniform(1e-7, 3e-6, 300)[:, None] * inwards
    queries = foot + 0.002 * mesh.face_normals[faces]
    np.testing.assert_allclose(brute_force_closest(mesh, queries)[0], foot, rtol=0, atol=1e-12)
    np.testing.assert_allclose(mesh.closest_points(queries).points, foot, rtol=0, atol=1e-9)


def test_cast_rays_hit_a_plane_at_the_analytic_distance() -> None:
    gen = generator()
    n = 400
    origins = np.column_stack([gen.uniform(-0.05, 0.05, (n, 2)), gen.uniform(0.005, 0.04, n)])
    tilt, heading = gen.uniform(0, np.deg2rad(40), n), gen.uniform(0, 2 * np.pi, n)
    directions = np.column_stack(
        [np.sin(tilt) * np.cos(heading), np.sin(tilt) * np.sin(heading), -np.cos(tilt)]
    )
    mesh = plane_grid()
    t, faces = mesh.cast_rays(origins, directions)
    np.testing.assert_allclose(t, origins[:, 2] / np.cos(tilt), rtol=0, atol=1e-12)
    hits = origins + t[:, None] * directions
    lo, hi = mesh.corners[faces].min(axis=1), mesh.corners[faces].max(axis=1)
    assert np.all(hits[:, :2] >= lo[:, :2] - 1e-6) and np.all(hits[:, :2] <= hi[:, :2] + 1e-6)


def test_rays_that_miss_give_infinity_and_minus_one() -> None:
    origins = np.array([[0.0, 0.0, 0.01], [0.3, 0.0, 0.01], [0.0, 0.0, 0.01]])
    directions = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]])
    t, faces = plane_grid().cast_rays(origins, directions)
    np.testing.assert_array_equal(t, np.inf)
    np.testing.assert_array_equal(faces, -1)


def test_vertex_normals_of_a_sphere_are_radial() -> None:
    mesh = sphere(0.05)
    radial = mesh.vertices / np.linalg.norm(mesh.vertices, axis=1, keepdims=True)
    cos = np.einsum("ij,ij->i", mesh.vertex_normals, radial)
    assert np.arccos(np.clip(cos, -1, 1)).max() < 0.005
    np.testing.assert_allclose(np.linalg.norm(mesh.vertex_normals, axis=1), 1.0, atol=1e-14)


def test_vertex_normals_of_a_cylinder_and_a_plane_are_exact() -> None:
    mesh = cylinder(0.02)
    radial = mesh.vertices * [0.0, 1.0, 1.0] / 0.02
    np.testing.assert_allclose(mesh.vertex_normals, radial, atol=1e-13)
    np.testing.assert_allclose(plane_grid().vertex_normals - [0.0, 0.0, 1.0], 0.0, atol=1e-15)


def test_normals_at_surface_points_of_a_plane_point_up() -> None:
    mesh = plane_grid()
    surface = mesh.closest_points(random_surface_points(mesh, generator(), 50))
    np.testing.assert_allclose(mesh.normals_at(surface) - [0.0, 0.0, 1.0], 0.0, atol=1e-15)


def test_interpolate_is_exact_on_linear_vertex_fields() -> None:
    mesh = sphere(0.05, subdivisions=3)
    gen = generator()
    A, b = gen.normal(size=(3, 3)), gen.normal(size=3)
    surface = mesh.closest_points(gen.normal(scale=0.05, size=(200, 3)))
    vector = mesh.interpolate(mesh.vertices @ A.T + b, surface.face_ids, surface.bary)
    scalar = mesh.interpolate(mesh.vertices @ A[0] + b[0], surface.face_ids, surface.bary)
    np.testing.assert_allclose(vector, surface.points @ A.T + b, rtol=0, atol=1e-13)
    np.testing.assert_allclose(scalar, surface.points @ A[0] + b[0], rtol=0, atol=1e-13)


def test_face_areas_and_extent_of_a_plane() -> None:
    mesh = plane_grid(half_size=0.1)
    assert mesh.face_areas.sum() == pytest.approx(0.04, rel=1e-12)
    assert mesh.extent == pytest.approx(0.2 * np.sqrt(2), rel=1e-12)


def test_a_mesh_without_faces_is_rejected() -> None:
    with pytest.raises(MeshError, match="no faces"):
        Mesh(np.zeros((3, 3)), np.zeros((0, 3), dtype=int))


def test_a_non_finite_vertex_is_rejected_by_its_index() -> None:
    vertices = np.eye(4, 3)
    vertices[3] = [0.0, np.nan, 1.0]
    with pytest.raises(MeshError, match=r"vertex 3 is not finite"):
        Mesh(vertices, np.array([[0, 1, 2], [1, 2, 3]]))


@pytest.mark.parametrize("bad", [-1, 4])
def test_face_indices_out_of_range_are_rejected(bad: int) -> None:
    with pytest.raises(MeshError, match=r"\[0, 3\]"):
        Mesh(np.eye(4, 3), np.array([[0, 1, 2], [1, 2, bad]]))


def test_wrongly_shaped_arrays_are_rejected() -> None:
    with pytest.raises(MeshError, match="expected vertices"):
        Mesh(np.zeros((4, 2)), np.array([[0, 1, 2]]))


@pytest.mark.parametrize("bad", [np.nan, np.inf, 1e300])
def test_queries_open3d_cannot_answer_are_refused_before_the_call(bad: float) -> None:
    mesh = plane_grid()
    points = np.zeros((5, 3))
    points[3, 1] = bad
    with pytest.raises(MeshError, match=r"query point 3 is .* not a finite position"):
        mesh.closest_points(points)
    with pytest.raises(MeshError, match=r"ray origin 3 is"):
        mesh.cast_rays(points, np.tile([0.0, 0.0, -1.0], (5, 1)))
