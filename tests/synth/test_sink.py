"""Procedural sinks: the ring sweep of an analytic profile.

Curvature sign convention, as libigl's ``principal_curvature`` gives it on these outward-oriented
meshes: ``pv1 >= pv2`` at every vertex, and a convex part (front edge, inner rim) is positive
while the concave bowl is negative.
"""

from __future__ import annotations

import itertools
import time

import igl  # type: ignore[import-untyped]
import numpy as np
import pytest
from numpy.typing import NDArray

from prosip.errors import ConfigError
from prosip.synth.sink import (
    PART_NAMES,
    SINK_A,
    SINK_B,
    SinkSpec,
    make_sink,
    sink_profile,
    sink_surface_point,
)
from tests.synth.watertight import Mesh, assert_closed_single_outward

FRONT = -0.5 * np.pi
FILLETS = ("inner_rim", "front_edge", "bottom_fillet")


@pytest.fixture(scope="module", params=["SINK_A", "SINK_B"])
def sink(request: pytest.FixtureRequest) -> tuple[SinkSpec, Mesh]:
    """Each preset sink and its mesh."""
    spec = {"SINK_A": SINK_A, "SINK_B": SINK_B}[request.param]
    return spec, make_sink(spec)


@pytest.fixture(scope="module")
def curvature(sink: tuple[SinkSpec, Mesh]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """libigl's (pv1, pv2) principal curvatures [1/m] at every vertex of the sink."""
    _, (vertices, faces) = sink
    _, _, pv1, pv2, _ = igl.principal_curvature(vertices, faces)
    return pv1, pv2


def ring_vertices(spec: SinkSpec, part: str, theta: float, half_width: float) -> NDArray[np.int64]:
    """Vertex ids of the ring in the middle of ``part`` within ``half_width`` rad of ``theta``."""
    profile = sink_profile(spec)
    start, end = profile.parts[part]
    ring = int(np.argmin(np.abs(profile.v - 0.5 * (start + end))))
    angles = 2.0 * np.pi * np.arange(spec.n_theta) / spec.n_theta
    offset = np.angle(np.exp(1j * (angles - theta)))
    return 1 + (ring - 1) * spec.n_theta + np.flatnonzero(np.abs(offset) <= half_width)


def test_sink_is_closed_outward_genus_zero_and_fine(sink: tuple[SinkSpec, Mesh]) -> None:
    _, (vertices, faces) = sink
    assert vertices.dtype == np.float64 and faces.dtype == np.int64
    assert 150_000 <= len(faces) <= 260_000
    assert_closed_single_outward(vertices, faces)


def test_sink_bounds_are_the_outer_box(sink: tuple[SinkSpec, Mesh]) -> None:
    spec, (vertices, _) = sink
    np.testing.assert_allclose(vertices.min(axis=0), [-spec.A, -spec.B, 0.0], atol=1e-12)
    np.testing.assert_allclose(vertices.max(axis=0), [spec.A, spec.B, spec.z_top], atol=1e-12)


def test_sink_vertices_are_the_analytic_surface_points(sink: tuple[SinkSpec, Mesh]) -> None:
    spec, (vertices, _) = sink
    v = sink_profile(spec).v
    angles = 2.0 * np.pi * np.arange(spec.n_theta) / spec.n_theta
    rings = sink_surface_point(spec, np.tile(angles, len(v) - 2), np.repeat(v[1:-1], spec.n_theta))
    np.testing.assert_array_equal(rings, vertices[1:-1])
    poles = sink_surface_point(spec, 0.0, [0.0, v[-1]])
    np.testing.assert_allclose(poles, [[0.0, 0.0, spec.z_drain], [0.0, 0.0, 0.0]], atol=1e-15)
    np.testing.assert_allclose(vertices[[0, -1]], poles, atol=1e-15)


@pytest.mark.parametrize("part", FILLETS)
def test_analytic_fillet_points_lie_on_the_mesh(sink: tuple[SinkSpec, Mesh], part: str) -> None:
    spec, (vertices, faces) = sink
    start, end = sink_profile(spec).parts[part]
    rng = np.random.default_rng(7)
    theta, v = rng.uniform(0.0, 2.0 * np.pi, 3000), rng.uniform(start, end, 3000)
    points = sink_surface_point(spec, theta, v)
    squared, _, _ = igl.point_mesh_squared_distance(points, vertices, faces)
    assert np.sqrt(squared.max()) < 5e-5


def test_profile_parts_are_contiguous_and_sampled_at_ends(sink: tuple[SinkSpec, Mesh]) -> None:
    spec, _ = sink
    profile = sink_profile(spec)
    assert tuple(profile.parts) == PART_NAMES
    intervals = [profile.parts[name] for name in PART_NAMES]
    assert intervals[0][0] == 0.0 and intervals[-1][1] == profile.length
    assert all(a[1] == b[0] for a, b in itertools.pairwise(intervals))
    ends = np.array(intervals).ravel()
    assert np.all(np.isin(ends, profile.v))
    steps = np.diff(profile.v)
    assert np.all(steps > 0.0)
    for name, (start, end) in profile.parts.items():
        inside = (profile.v[1:] > start) & (profile.v[1:] <= end)
        limit = spec.fine_spacing if name in FILLETS else spec.coarse_spacing
        assert steps[inside].max() <= limit + 1e-12, name


def test_front_edge_runs_from_deck_to_outer_wall(sink: tuple[SinkSpec, Mesh]) -> None:
    spec, _ = sink
    start, end = sink_profile(spec).parts["front_edge"]
    points = sink_surface_point(spec, FRONT, [start, end])
    np.testing.assert_allclose(
        points,
        [[0, -(spec.B - spec.R_edge), spec.z_top], [0, -spec.B, spec.z_top - spec.R_edge]],
        atol=1e-12,
    )
    middle = sink_surface_point(spec, FRONT, 0.5 * (start + end))[0]
    centre = np.array([0.0, -(spec.B - spec.R_edge), spec.z_top - spec.R_edge])
    assert np.linalg.norm(middle - centre) == pytest.approx(spec.R_edge, abs=1e-12)
    assert middle[1] < centre[1] and middle[2] > centre[2]


def test_front_section_is_the_profile() -> None:
    profile = sink_profile(SINK_A)
    points = sink_surface_point(SINK_A, FRONT, profile.v)
    np.testing.assert_allclose(points[:, 0], 0.0, atol=1e-15)
    np.testing.assert_allclose(-points[:, 1], profile.r, atol=1e-15)
    np.testing.assert_array_equal(points[:, 2], profile.z)


@pytest.mark.parametrize("theta", [FRONT, 0.0])
def test_front_edge_curvature_is_one_over_its_radius(
    sink: tuple[SinkSpec, Mesh],
    curvature: tuple[NDArray[np.float64], NDArray[np.float64]],
    theta: float,
) -> None:
    spec, _ = sink
    pv1, pv2 = curvature
    ids = ring_vertices(spec, "front_edge", theta, 0.2)
    angles = 2.0 * np.pi * ((ids - 1) % spec.n_theta) / spec.n_theta
    radius = spec.edge_radius(angles)
    np.testing.assert_allclose(pv1[ids], 1.0 / radius, rtol=0.1)
    assert np.abs(pv2[ids] * radius).max() < 0.1


def test_inner_rim_is_convex_and_bowl_concave(
    sink: tuple[SinkSpec, Mesh], curvature: tuple[NDArray[np.float64], NDArray[np.float64]]
) -> None:
    spec, _ = sink
    pv1, pv2 = curvature
    assert np.all(pv1 >= pv2)
    rim = ring_vertices(spec, "inner_rim", FRONT, 0.2)
    np.testing.assert_allclose(pv1[rim], 1.0 / spec.r_in, rtol=0.1)
    bowl = ring_vertices(spec, "bowl", FRONT, 0.2)
    assert pv1[bowl].max() < 0.0


def test_deck_is_flat(
    sink: tuple[SinkSpec, Mesh], curvature: tuple[NDArray[np.float64], NDArray[np.float64]]
) -> None:
    spec, (vertices, _) = sink
    pv1, pv2 = curvature
    ids = ring_vertices(spec, "deck", 0.0, np.pi)
    assert len(ids) == spec.n_theta
    np.testing.assert_array_equal(vertices[ids, 2], spec.z_top)
    assert np.abs(pv1[ids]).max() < 1.0 and np.abs(pv2[ids]).max() < 1.0


def test_presets_differ_in_size_and_edge_radius() -> None:
    assert (SINK_A.A, SINK_A.B) != (SINK_B.A, SINK_B.B)
    assert SINK_A.R_edge != SINK_B.R_edge
    assert pytest.approx((0.275, 0.225)) == (SINK_A.A, SINK_A.B)
    assert pytest.approx((0.31, 0.24)) == (SINK_B.A, SINK_B.B)


def test_sink_generation_is_fast_and_deterministic() -> None:
    start = time.perf_counter()
    first = make_sink(SINK_B)
    assert time.perf_counter() - start < 5.0
    second = make_sink(SINK_B)
    np.testing.assert_array_equal(first[0], second[0])
    np.testing.assert_array_equal(first[1], second[1])


def test_surface_point_refuses_arc_length_off_the_profile() -> None:
    with pytest.raises(ValueError, match=r"index 1 is outside the profile"):
        sink_surface_point(SINK_A, 0.0, [0.1, sink_profile(SINK_A).length + 1e-3])


def test_spec_without_a_deck_is_refused() -> None:
    with pytest.raises(ConfigError, match="deck must have a positive width"):
        SinkSpec(a=0.2, b=0.15, B=0.17, D=0.1, z_top=0.15, r_in=0.012, R_edge=0.02)


def test_the_training_sinks_front_edge_changes_radius_along_the_front() -> None:
    start, end = sink_profile(SINK_A).parts["front_edge"]
    for degrees, radius in ((-40.0, 0.013), (0.0, 0.020), (40.0, 0.027), (90.0, 0.027)):
        theta = np.deg2rad(270.0 + degrees)
        assert float(SINK_A.edge_radius(theta)) == pytest.approx(radius, abs=1e-12)
        deck_side, wall_side = sink_surface_point(SINK_A, theta, [start, end])
        # the fillet drops by its radius from the deck to the top of the wall
        assert deck_side[2] - wall_side[2] == pytest.approx(radius, abs=1e-12)
    back = np.deg2rad([100.0, 80.0])  # mirror images about the x axis of -100 and -80 deg
    np.testing.assert_allclose(
        SINK_A.edge_radius(back), SINK_A.edge_radius(np.deg2rad([-100.0, -80.0])), atol=1e-15
    )
