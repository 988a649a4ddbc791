"""Principal curvatures of meshes (libigl) and their values at surface points."""

from __future__ import annotations

import numpy as np
import pytest

from prosip.errors import MeshError
from prosip.geometry.curvature import (
    Curvature,
    curvature_at,
    normalise_curvature,
    principal_curvatures,
)
from prosip.geometry.mesh import Mesh, SurfacePoints
from tests.dataset.shapes import cylinder, plane_grid, sphere

RADIUS = 0.02


@pytest.fixture(scope="module")
def tube() -> tuple[Mesh, Curvature]:
    mesh = cylinder(RADIUS, length=0.2)
    return mesh, principal_curvatures(mesh)


def away_from_the_rims(mesh: Mesh) -> np.ndarray:
    """Vertices of the open cylinder at least 40 mm from its open ends."""
    return np.abs(mesh.vertices[:, 0]) < 0.06


def test_a_cylinder_has_curvature_one_over_radius_across_and_zero_along(
    tube: tuple[Mesh, Curvature],
) -> None:
    mesh, curvature = tube
    inner = away_from_the_rims(mesh)
    np.testing.assert_allclose(curvature.k_max[inner] * RADIUS, 1.0, rtol=0.02)
    np.testing.assert_allclose(curvature.k_min[inner] * RADIUS, 0.0, atol=0.01)


def test_the_maximum_direction_of_a_cylinder_runs_around_it(
    tube: tuple[Mesh, Curvature],
) -> None:
    mesh, curvature = tube
    inner = away_from_the_rims(mesh)
    d_max, d_min = curvature.d_max[inner], curvature.d_min[inner]
    assert np.abs(d_max[:, 0]).max() < 0.01  # perpendicular to the axis (x)
    assert np.abs(np.einsum("ij,ij->i", d_max, mesh.vertex_normals[inner])).max() < 1e-6
    assert np.abs(d_min[:, 0]).min() > 0.99
    np.testing.assert_allclose(np.linalg.norm(d_max, axis=1), 1.0, atol=1e-9)


def test_a_sphere_has_curvature_one_over_radius_in_every_direction() -> None:
    curvature = principal_curvatures(sphere(0.05))
    np.testing.assert_allclose(curvature.k_max * 0.05, 1.0, rtol=0.04)
    np.testing.assert_allclose(curvature.k_min * 0.05, 1.0, rtol=0.04)
    assert np.all(curvature.k_max >= curvature.k_min)


def test_a_plane_has_zero_curvature() -> None:
    curvature = principal_curvatures(plane_grid())
    assert np.abs(curvature.k_max).max() < 1e-6
    assert np.abs(curvature.k_min).max() < 1e-6


def test_curvature_bounds_are_the_extreme_principal_curvatures() -> None:
    curvature = Curvature(
        k_max=np.array([3.0, 7.0, 5.0]),
        k_min=np.array([-2.0, 1.0, 0.0]),
        d_max=np.eye(3),
        d_min=np.eye(3),
    )
    assert curvature.bounds == (-2.0, 7.0)


def test_curvature_at_interpolates_values_and_aligns_direction_signs() -> None:
    mesh = plane_grid(half_size=0.1, cells=20)
    gen = np.random.default_rng(11)
    v = mesh.vertices
    signs = np.where(gen.random(len(v)) < 0.5, -1.0, 1.0)[:, None]
    direction = np.array([np.cos(0.4), np.sin(0.4), 0.0])
    curvature = Curvature(
        k_max=50.0 + 200.0 * v[:, 0],
        k_min=-3.0 + 40.0 * v[:, 1],
        d_max=signs * direction,
        d_min=signs * np.cross([0.0, 0.0, 1.0], direction),
    )
    faces = gen.integers(len(mesh.faces), size=100)
    bary = gen.dirichlet([1.0, 1.0, 1.0], size=100)
    points = np.einsum("nk,nkj->nj", bary, mesh.corners[faces])
    at = curvature_at(mesh, curvature, SurfacePoints(points, faces, bary))
    np.testing.assert_allclose(at.k_max, 50.0 + 200.0 * points[:, 0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(at.k_min, -3.0 + 40.0 * points[:, 1], rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.abs(at.d_max @ direction), 1.0, rtol=0, atol=1e-12)


def test_curvature_at_keeps_the_maximum_direction_in_the_tangent_plane(
    tube: tuple[Mesh, Curvature],
) -> None:
    mesh, curvature = tube
    alpha = np.linspace(0, 2 * np.pi, 60, endpoint=False)
    queries = np.column_stack(
        [np.linspace(-0.05, 0.05, 60), RADIUS * np.sin(alpha), RADIUS * np.cos(alpha)]
    )
    surface = mesh.closest_points(1.05 * queries)
    at = curvature_at(mesh, curvature, surface)
    normals = mesh.normals_at(surface)
    np.testing.assert_allclose(np.einsum("ij,ij->i", at.d_max, normals), 0.0, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(at.d_max, axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(at.k_max * RADIUS, 1.0, rtol=0.02)


def test_normalise_curvature_maps_the_bounds_to_zero_and_one() -> None:
    out = normalise_curvature(np.array([-20.0, 30.0, 80.0]), (-20.0, 80.0))
    np.testing.assert_allclose(out, [0.0, 0.5, 1.0], rtol=0, atol=1e-15)


def test_bounds_quantile_ignores_a_few_outlying_vertices() -> None:
    rng = np.random.default_rng(8)
    k_max = rng.uniform(0.0, 50.0, 1000)
    k_min = rng.uniform(-10.0, 0.0, 1000)
    k_max[:3], k_min[:3] = 5000.0, -3000.0  # a crease's unstable estimates
    directions = np.tile([1.0, 0.0, 0.0], (1000, 1))
    exact = Curvature(k_max, k_min, directions, directions)
    robust = Curvature(k_max, k_min, directions, directions, quantile=0.01)
    assert exact.bounds == (-3000.0, 5000.0)
    lo, hi = robust.bounds
    assert -10.0 <= lo < -9.5 and 49.0 < hi <= 50.0


def test_bounds_quantile_outside_zero_to_a_half_is_refused() -> None:
    directions = np.zeros((2, 3))
    with pytest.raises(MeshError, match="quantile"):
        Curvature(np.ones(2), np.zeros(2), directions, directions, quantile=0.5)
