"""Principal curvatures of meshes (libigl) and their values at surface points."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.typing import NDArray

from prosip.errors import MeshError
from prosip.geometry.curvature import (
    Curvature,
    SurfaceConfig,
    curvature_at,
    fitted_curvatures,
    normalise_curvature,
    principal_curvatures,
)
from prosip.geometry.mesh import Mesh, SurfacePoints
from prosip.geometry.sampling import area_samples, thinned
from tests.dataset.shapes import EdgeSpec, cylinder, plane_grid, rounded_edge, sphere

RADIUS = 0.02
HALF_WIDTH = 0.03
FloatArray = NDArray[np.float64]
ESTIMATORS = [SurfaceConfig(estimator="sponge"), SurfaceConfig(estimator="vertex")]


def estimated(mesh: Mesh, config: SurfaceConfig) -> Curvature:
    return principal_curvatures(mesh, config, HALF_WIDTH)


@pytest.fixture(scope="module", params=ESTIMATORS, ids=lambda c: c.estimator)
def tube(request: pytest.FixtureRequest) -> tuple[Mesh, Curvature]:
    mesh = cylinder(RADIUS, length=0.2)
    return mesh, estimated(mesh, request.param)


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


@pytest.mark.parametrize("config", ESTIMATORS, ids=lambda c: c.estimator)
def test_a_sphere_has_curvature_one_over_radius_in_every_direction(config: SurfaceConfig) -> None:
    curvature = estimated(sphere(0.05), config)
    np.testing.assert_allclose(curvature.k_max * 0.05, 1.0, rtol=0.04)
    np.testing.assert_allclose(curvature.k_min * 0.05, 1.0, rtol=0.04)
    assert np.all(curvature.k_max >= curvature.k_min)


@pytest.mark.parametrize("config", ESTIMATORS, ids=lambda c: c.estimator)
def test_a_plane_has_zero_curvature(config: SurfaceConfig) -> None:
    curvature = estimated(plane_grid(), config)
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


def loop_fit(mesh: Mesh, point: np.ndarray, normal: np.ndarray, radius: float) -> np.ndarray:
    """The sponge estimator's (k_max, k_min) at one point, by a plain least-squares fit of
    n_t = c + S d_t over the sample cloud: the oracle of the vectorised sums."""
    spacing = radius / 8
    cloud = thinned(area_samples(mesh, spacing), spacing)
    d = cloud.points - point
    keep = (np.linalg.norm(d, axis=1) <= radius) & (cloud.normals @ normal >= -0.5)
    d, n = d[keep], cloud.normals[keep]
    w = cloud.areas[keep] * (1 - np.sum(d * d, axis=1) / radius**2) ** 2
    mean_normal = (w[:, None] * n).sum(axis=0)
    mean_normal /= np.linalg.norm(mean_normal)
    t1 = np.cross(mean_normal, [1.0, 0.0, 0.0] if abs(mean_normal[0]) < 0.9 else [0.0, 1.0, 0.0])
    t1 /= np.linalg.norm(t1)
    basis = np.stack([t1, np.cross(mean_normal, t1)])
    x, y = (d @ basis.T).T
    design = np.zeros((2 * len(x), 5))  # unknowns c1, c2, s11, s12, s22
    design[0::2] = np.column_stack([np.ones_like(x), 0 * x, x, y, 0 * x])
    design[1::2] = np.column_stack([0 * x, np.ones_like(x), 0 * x, x, y])
    target = (n @ basis.T).ravel()
    root = np.sqrt(np.repeat(w, 2))
    s = np.linalg.lstsq(design * root[:, None], target * root, rcond=None)[0][2:]
    return np.linalg.eigvalsh(np.array([[s[0], s[1]], [s[1], s[2]]]))[::-1]


def test_the_sponge_fit_matches_a_plain_least_squares_fit_point_by_point() -> None:
    mesh = rounded_edge(EdgeSpec(radius=0.012))
    rng = np.random.default_rng(5)
    ids = rng.choice(len(mesh.vertices), 12, replace=False)
    k_max, k_min, _, _ = fitted_curvatures(mesh, mesh.vertices[ids], mesh.vertex_normals[ids], 0.02)
    for k, v in enumerate(ids):
        expected = loop_fit(mesh, mesh.vertices[v], mesh.vertex_normals[v], 0.02)
        np.testing.assert_allclose([k_max[k], k_min[k]], expected, rtol=1e-6, atol=1e-6)


def _low_poly_edge_reading(
    fit_radius: float, edge_reach: float = SurfaceConfig().edge_reach
) -> tuple[FloatArray, FloatArray]:
    """k_max along a 20 mm fillet meshed finely (32 chords, 2 mm faces) and as a CAD export
    has it (three 10 mm chords for the whole 90 degrees, faces 20 mm long), halfway round."""
    fine = rounded_edge(EdgeSpec(radius=0.02))
    coarse = rounded_edge(EdgeSpec(radius=0.02, arc_segments=3, spacing=0.02))
    assert len(coarse.faces) < 0.03 * len(fine.faces)
    x = np.linspace(-0.04, 0.04, 21)  # a sponge half-width from the open ends
    mid = -0.02 + 0.02 * np.sqrt(0.5)
    points = np.column_stack([x, np.full_like(x, mid), np.full_like(x, mid)])
    config = SurfaceConfig(estimator="sponge", fit_radius=fit_radius, edge_reach=edge_reach)
    fine_k, coarse_k = (
        curvature_at(m, estimated(m, config), m.closest_points(points)).k_max
        for m in (fine, coarse)
    )
    return fine_k, coarse_k


def test_the_sponge_estimator_reads_a_low_poly_edge_as_the_fine_one() -> None:
    """Fitted within the default 15 mm (fit_radius 0.5), wider than the CAD export's chords."""
    fine, coarse = _low_poly_edge_reading(SurfaceConfig().fit_radius)
    # 1/R: the 15 mm fit radius lies within the fillet's 31 mm arc
    assert 48.0 < np.median(fine) < 52.0
    np.testing.assert_allclose(coarse, fine, rtol=0.05)


def test_a_fit_radius_smaller_than_the_chords_reads_a_low_poly_edge_wrong() -> None:
    """At 7.5 mm (fit_radius 0.25) the fit sees one 10 mm chord, flat, halfway along it, and
    the 30-degree creases between the chords within the reach: the README says to keep the
    radius above such chords."""
    fine, coarse = _low_poly_edge_reading(0.25)
    assert 48.0 < np.median(fine) < 52.0
    assert np.median(coarse) > 1.4 * np.median(fine)  # measured 82 against 50: a crease
    fine, coarse = _low_poly_edge_reading(0.25, edge_reach=0.0)
    assert np.median(coarse) < 0.6 * np.median(fine)  # measured 20 against 50: the chord


def test_a_sharp_crease_reads_as_sharp_as_the_fit_radius_allows() -> None:
    """A 90-degree edge with no fillet (radius 0.1 mm) reads 768 / (105 pi) / R = 2.33 / R.

    Each face is a half-plane at 45 degrees to the fit's tangent plane: n_t = sin 45 sign(x) at
    x = rho cos 45, rho the distance from the crease. The weighted slope over the ball is
    E[w rho] / E[w rho^2] = (2 * 8/105) / ((pi/2) * 1/24) / R with w = (1 - r^2/R^2)^2.
    """
    crease = rounded_edge(EdgeSpec(radius=1e-4, arc_segments=1, spacing=0.005))
    point = np.array([[0.0, -1e-4 + 1e-4 * np.sqrt(0.5), -1e-4 + 1e-4 * np.sqrt(0.5)]])
    curvature = estimated(crease, SurfaceConfig(estimator="sponge"))
    at = curvature_at(crease, curvature, crease.closest_points(point))
    radius = curvature.radius
    assert radius is not None
    assert at.k_max[0] * radius == pytest.approx(768 / (105 * np.pi), rel=0.02)
    assert abs(at.k_min[0]) * radius < 0.05


def across_a_fillet(config: SurfaceConfig, fractions: FloatArray) -> FloatArray:
    """k_max [1/m] at points ``fractions`` of the way round a finely meshed 20 mm fillet, from
    the deck (0) to the front face (1), on a slab deep and tall enough that its other edges lie
    beyond the fit radius and the reach of the points tested."""
    radius = 0.02
    edge = rounded_edge(EdgeSpec(radius=radius, width=0.12, height=0.1))
    angle = 0.5 * np.pi * (1.0 - np.asarray(fractions))
    y, z = -radius + radius * np.cos(angle), -radius + radius * np.sin(angle)
    points = np.column_stack([np.zeros_like(y), y, z])
    return curvature_at(edge, estimated(edge, config), edge.closest_points(points)).k_max


@pytest.mark.parametrize("config", ESTIMATORS, ids=lambda c: c.estimator)
def test_a_fillet_reads_its_radius_wherever_across_it_the_point_lies(
    config: SurfaceConfig,
) -> None:
    """The sponge spans the edge: from 5 % to 95 % of the way round, it meets the fillet's
    curvature (the largest within the 15 mm reach across it)."""
    k_max = across_a_fillet(config, np.linspace(0.05, 0.95, 10))
    np.testing.assert_allclose(k_max * 0.02, 1.0, rtol=0.05)


def test_read_at_the_point_alone_the_sponge_fit_falls_off_towards_the_flats() -> None:
    """Reach 0 (the paper's reading at the point): 5 % of the way round a 20 mm fillet, the
    15 mm fit also covers the flat deck beside it."""
    at_point = SurfaceConfig(estimator="sponge", edge_reach=0.0)
    ends, middle = (
        across_a_fillet(at_point, np.array([0.05, 0.95])),
        across_a_fillet(at_point, np.array([0.5])),
    )
    assert middle[0] * 0.02 == pytest.approx(1.0, rel=0.05)
    assert (ends < 0.75 * middle[0]).all()


def test_a_flat_beyond_the_reach_and_the_fit_radius_of_an_edge_reads_flat() -> None:
    """35 mm from the fillet, past the 15 mm reach plus the 15 mm fit radius."""
    edge = rounded_edge(EdgeSpec(radius=0.02, width=0.12, height=0.1))
    curvature = estimated(edge, SurfaceConfig())
    at = curvature_at(edge, curvature, edge.closest_points(np.array([[0.0, -0.055, 0.0]])))
    assert abs(at.k_max[0]) < 0.5  # [1/m], against 50 on the fillet


def test_a_negative_reach_is_refused() -> None:
    mesh = sphere(0.05)
    curvature = estimated(mesh, SurfaceConfig(estimator="vertex"))
    with pytest.raises(MeshError, match="reach must be 0 or more"):
        Curvature(curvature.k_max, curvature.k_min, curvature.d_max, curvature.d_min, reach=-0.01)
