"""Geodesics through picked vertices, even resampling, and transfer between meshes with the same
ids."""

from __future__ import annotations

from itertools import pairwise

import numpy as np
import pytest
from numpy.typing import NDArray

from prosip.errors import ConfigError, MeshError
from prosip.geometry.distortion import torsion
from prosip.geometry.geodesic import (
    geodesic_through,
    transfer,
    vertex_components,
    with_vertices_at,
)
from prosip.geometry.mesh import Mesh
from prosip.geometry.polyline import arc_length, resample
from tests.dataset.shapes import cylinder, plane_grid, random_transforms

FloatArray = NDArray[np.float64]

CELLS = 50
"""Cells per side of the flat test grid; its vertex (i, j) has id ``i * (CELLS + 1) + j``."""


def grid_id(i: int, j: int) -> int:
    """Id of vertex (i, j) of ``plane_grid(cells=CELLS)`` (i along x, j along y)."""
    return i * (CELLS + 1) + j


def distance_to_segment(p: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """(n,) distance of the points p (n, 3) from the segment a-b."""
    t = np.clip((p - a) @ (b - a) / ((b - a) @ (b - a)), 0.0, 1.0)
    return np.linalg.norm(p - (a + t[:, None] * (b - a)), axis=1)


def on_polyline(points: FloatArray, polyline: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Distance (m,) of each point from the polyline (n, 3) and its arc-length position (m,)."""
    a, b = polyline[:-1], polyline[1:]
    ab = b - a
    t = np.einsum("msj,sj->ms", points[:, None] - a, ab) / np.einsum("sj,sj->s", ab, ab)
    t = np.clip(t, 0.0, 1.0)
    feet = a + t[..., None] * ab
    distance = np.linalg.norm(feet - points[:, None], axis=2)
    best = distance.argmin(axis=1)
    rows = np.arange(len(points))
    s = arc_length(polyline)
    return distance[rows, best], s[best] + t[rows, best] * np.linalg.norm(ab[best], axis=1)


def surface_samples(mesh: Mesh, n: int, seed: int) -> tuple[NDArray[np.int64], FloatArray]:
    """n random faces and barycentric coordinates at least 0.05 from every edge."""
    rng = np.random.default_rng(seed)
    faces = rng.integers(0, len(mesh.faces), n)
    bary = 0.05 + 0.85 * rng.dirichlet(np.ones(3), n)
    return faces, bary


def test_a_geodesic_on_a_flat_grid_is_the_straight_segment() -> None:
    mesh = plane_grid(0.1, CELLS)
    a, b = grid_id(3, 7), grid_id(44, 29)
    path = geodesic_through(mesh, [a, b])
    start, end = mesh.vertices[a], mesh.vertices[b]
    assert len(path) > 2
    np.testing.assert_array_equal(path[[0, -1]], [start, end])
    assert distance_to_segment(path, start, end).max() < 1e-9
    assert arc_length(path)[-1] == pytest.approx(np.linalg.norm(end - start), abs=1e-9)


def test_a_geodesic_on_a_cylinder_is_the_helix_a_straight_line_when_unrolled() -> None:
    radius, sections, rings = 0.02, 192, 101
    mesh = cylinder(radius, 0.2, sections, rings - 1)
    # Vertex (ring u, section j) has id u * sections + j: 70 rings along the axis (0.14 m) and
    # 55 sections around it (1.8 rad), a direction no mesh edge has.
    a, b = 10 * sections + 5, 80 * sections + 60
    path = geodesic_through(mesh, [a, b])
    polar = np.unwrap(np.arctan2(path[:, 1], path[:, 2]))
    unrolled = np.column_stack([radius * polar, path[:, 0]])
    chord = unrolled[-1] - unrolled[0]
    normal = np.array([-chord[1], chord[0]]) / np.linalg.norm(chord)
    off_line = np.abs((unrolled - unrolled[0]) @ normal)
    # The prism's facets unroll exactly onto a plane; measuring position by polar angle instead
    # of along the chords bends each facet's piece by O(radius * h^3), h the half facet angle.
    h = np.pi / sections
    assert off_line.max() < radius * h**3
    helix = np.hypot(radius * (polar[-1] - polar[0]), path[-1, 0] - path[0, 0])
    assert polar[-1] - polar[0] == pytest.approx(55 * 2 * h)
    assert arc_length(path)[-1] == pytest.approx(helix, rel=0.005)


def test_a_path_through_three_picks_passes_through_each_exactly_in_order() -> None:
    mesh = cylinder(0.02, 0.2, 96, 60)
    picks = [5 * 96 + 10, 30 * 96 + 40, 55 * 96 + 20]
    path = geodesic_through(mesh, picks)
    rows = [np.flatnonzero((path == mesh.vertices[v]).all(axis=1)) for v in picks]
    assert [len(r) for r in rows] == [1, 1, 1]
    order = [int(r[0]) for r in rows]
    assert order[0] == 0
    assert order[0] < order[1] < order[2] == len(path) - 1
    # Each join between the segments is in the polyline once.
    assert np.linalg.norm(np.diff(path, axis=0), axis=1).min() > 0


def test_points_inside_faces_on_edges_and_at_corners_become_vertices_of_the_same_surface() -> None:
    mesh = plane_grid(0.1, 4)  # cells 50 mm wide: picks far from any vertex
    picks = np.array(
        [
            [-0.07, -0.03, 0.0],  # inside a face
            [-0.02, 0.05, 0.0],  # on the grid line y = 0.05
            [0.05, 0.05, 0.0],  # at a corner
            [0.031, -0.062, 0.0],  # inside another face
            [0.0305, -0.0605, 0.0],  # inside the face the point before split
        ]
    )
    refined, ids = with_vertices_at(mesh, mesh.closest_points(picks))
    np.testing.assert_array_equal(refined.vertices[: len(mesh.vertices)], mesh.vertices)
    np.testing.assert_allclose(refined.vertices[ids], picks, atol=1e-12)
    assert ids[2] < len(mesh.vertices)  # the corner is the mesh's own vertex
    assert refined.face_areas.sum() == pytest.approx(mesh.face_areas.sum(), rel=1e-12)
    assert refined.face_areas.min() > 0 and (refined.face_normals[:, 2] > 0.999).all()
    path = geodesic_through(refined, ids)
    for a, b in pairwise(picks):  # on a plane the geodesics are the segments between picks
        inside = (np.linalg.norm(path - a, axis=1) + np.linalg.norm(path - b, axis=1)) < (
            np.linalg.norm(b - a) + 1e-9
        )
        assert inside.sum() >= 2


def test_resample_keeps_the_ends_and_spaces_the_points_evenly_on_the_polyline() -> None:
    rng = np.random.default_rng(4)
    polyline = np.cumsum(rng.normal(scale=0.01, size=(20, 3)), axis=0)
    length = arc_length(polyline)[-1]
    spacing = 0.003
    out = resample(polyline, spacing)
    assert len(out) == int(np.ceil(length / spacing)) + 1
    np.testing.assert_allclose(out[[0, -1]], polyline[[0, -1]], atol=1e-15)
    distance, s = on_polyline(out, polyline)
    assert distance.max() < 1e-12
    step = length / (len(out) - 1)
    assert step <= spacing
    np.testing.assert_allclose(np.diff(s), step, atol=1e-12)


def test_resample_ignores_repeated_points() -> None:
    polyline = np.array([[0.0, 0, 0], [0.0, 0, 0], [0.01, 0, 0], [0.01, 0, 0], [0.01, 0.01, 0]])
    out = resample(polyline, 0.0035)
    np.testing.assert_allclose(np.linalg.norm(np.diff(out, axis=0), axis=1)[[0, -1]], 0.02 / 6)
    assert len(out) == 7


@pytest.mark.parametrize(
    ("points", "spacing", "message"),
    [
        ([[0.0, 0, 0], [1, 0, 0]], 0.0, "spacing must be positive"),
        ([[0.0, 0, 0], [1, 0, 0]], np.nan, "spacing must be positive"),
        ([[0.0, 0, 0]], 0.1, "n >= 2"),
        ([[1.0, 2, 3], [1.0, 2, 3]], 0.1, "zero length"),
    ],
)
def test_resample_rejects_bad_input(
    points: list[list[float]], spacing: float, message: str
) -> None:
    with pytest.raises(ConfigError, match=message):
        resample(np.array(points), spacing)


def test_transfer_onto_a_rigidly_moved_copy_gives_the_moved_points() -> None:
    source = plane_grid(0.1, 20)
    T = random_transforms(np.random.default_rng(7), 1)[0]
    target = Mesh(source.vertices @ T[:3, :3].T + T[:3, 3], source.faces)
    faces, bary = surface_samples(source, 200, seed=8)
    points = source.interpolate(source.vertices, faces, bary)
    moved = transfer(source, target, points)
    np.testing.assert_allclose(moved, points @ T[:3, :3].T + T[:3, 3], atol=1e-9)
    np.testing.assert_allclose(transfer(target, source, moved), points, atol=1e-9)


def test_transfer_onto_a_twisted_copy_keeps_faces_and_barycentric_coordinates() -> None:
    source = plane_grid(0.1, 20)
    target = Mesh(torsion(source.vertices, "x", np.pi / 2), source.faces)
    faces, bary = surface_samples(source, 200, seed=9)
    points = source.interpolate(source.vertices, faces, bary)
    twisted = transfer(source, target, points)
    on_target = target.closest_points(twisted)
    np.testing.assert_array_equal(on_target.face_ids, faces)
    np.testing.assert_allclose(on_target.bary, bary, atol=1e-9)
    np.testing.assert_allclose(on_target.points, twisted, atol=1e-12)
    np.testing.assert_allclose(transfer(target, source, twisted), points, atol=1e-9)
    # The twist moves the points: this is not the identity.
    assert np.linalg.norm(twisted - points, axis=1).max() > 0.05


def test_transfer_refuses_meshes_whose_faces_differ() -> None:
    source = plane_grid(0.1, 10)
    rolled = Mesh(source.vertices, np.roll(source.faces, 1, axis=1))
    with pytest.raises(MeshError, match=r"face 0 has vertices .* \(200 faces differ\)"):
        transfer(source, rolled, source.vertices[:3])
    smaller = plane_grid(0.1, 9)
    with pytest.raises(MeshError, match="121 vertices and 200 faces, the target 100 and 162"):
        transfer(source, smaller, source.vertices[:3])


def test_an_out_of_range_vertex_id_is_named_with_the_valid_range() -> None:
    mesh = plane_grid(0.1, CELLS)
    with pytest.raises(ConfigError, match=r"picked vertex 1 \(id 2601\) .* vertex ids 0\.\.2600"):
        geodesic_through(mesh, [0, 2601])
    with pytest.raises(ConfigError, match=r"picked vertex 0 \(id -1\) is out of range"):
        geodesic_through(mesh, [-1, 5])


def test_picks_on_different_connected_components_are_named() -> None:
    grid = plane_grid(0.1, 10)
    n = len(grid.vertices)
    two = Mesh(
        np.vstack([grid.vertices, grid.vertices + np.array([0.5, 0.0, 0.0])]),
        np.vstack([grid.faces, grid.faces + n]),
    )
    np.testing.assert_array_equal(np.unique(vertex_components(two)), [0, 1])
    assert len(geodesic_through(two, [n + 3, n + 50])) >= 2
    with pytest.raises(
        ConfigError, match=r"picked vertices 1 \(id 7\) and 2 \(id 130\) lie on different"
    ):
        geodesic_through(two, [2, 7, n + 9])


@pytest.mark.parametrize(("picks", "count"), [([], 0), ([5], 1)])
def test_fewer_than_two_picks_are_refused(picks: list[int], count: int) -> None:
    with pytest.raises(ConfigError, match=f"at least two picked vertices, got {count}"):
        geodesic_through(plane_grid(0.1, 10), picks)


def test_a_pick_repeating_the_one_before_is_refused() -> None:
    with pytest.raises(ConfigError, match=r"picked vertex 2 \(id 9\) repeats the vertex before"):
        geodesic_through(plane_grid(0.1, 10), [3, 9, 9, 20])


def test_a_non_manifold_mesh_is_a_mesh_error() -> None:
    vertices = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]])
    # Three triangles share the edge 0-1.
    mesh = Mesh(vertices, np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]]))
    with pytest.raises(MeshError, match="not a manifold"):
        geodesic_through(mesh, [2, 3])
