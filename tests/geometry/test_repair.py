"""Mesh repair: welding keeps the file's ids meaningful, strays and degenerate faces go, what
cannot be repaired is named."""

from __future__ import annotations

import numpy as np
import pytest

from prosip.errors import MeshError
from prosip.geometry.repair import inspect_mesh, repair_mesh, weld


def grid(n: int = 6) -> tuple[np.ndarray, np.ndarray]:
    """A flat n x n vertex grid of 2 (n - 1)^2 triangles, 1 cm apart."""
    xs, ys = np.meshgrid(np.arange(n) * 0.01, np.arange(n) * 0.01)
    vertices = np.column_stack([xs.ravel(), ys.ravel(), np.zeros(n * n)])
    k = np.arange(n * n).reshape(n, n)[:-1, :-1].ravel()
    faces = np.concatenate(
        [np.column_stack([k, k + 1, k + n]), np.column_stack([k + 1, k + n + 1, k + n])]
    )
    return vertices, faces


def test_welding_merges_repeated_positions_in_order_of_first_appearance() -> None:
    vertices, faces = grid()
    soup = vertices[faces].reshape(-1, 3)
    welded, welded_faces, vertex_of = weld(soup, np.arange(len(soup)).reshape(-1, 3))
    assert len(welded) == len(vertices)
    np.testing.assert_array_equal(welded[welded_faces], soup.reshape(-1, 3, 3))
    np.testing.assert_array_equal(welded[vertex_of], soup)
    assert vertex_of[0] == 0 and np.all(np.diff(np.unique(vertex_of, return_index=True)[1]) > 0)


def test_a_stray_triangle_on_an_edge_of_the_surface_is_removed() -> None:
    vertices, faces = grid()
    stray = np.vstack([vertices, [[0.005, 0.005, 0.01]]])
    # a loose triangle on the inner edge between vertices 7 and 8: three faces on that edge
    with_stray = np.vstack([faces, [[7, 8, len(vertices)]]])
    report = inspect_mesh(stray, with_stray)
    assert len(report.non_manifold_edges) == 1 and list(report.stray_faces) == [len(faces)]
    repaired = repair_mesh(stray, with_stray)
    np.testing.assert_array_equal(repaired.faces, faces)
    assert repaired.vertex_of[-1] == -1 and len(repaired.vertices) == len(vertices)


def test_duplicate_and_degenerate_faces_are_dropped_and_unused_vertices_mapped_away() -> None:
    vertices, faces = grid()
    extra = np.vstack([vertices, [[0.5, 0.5, 0.5]]])  # a vertex no face uses
    messy = np.vstack([faces, faces[3][::-1], [[0, 0, 1]], [[0, 1, 2]]])  # dup, repeated, collinear
    repaired = repair_mesh(extra, messy)
    report = repaired.report
    assert list(report.duplicate_faces) == [len(faces)]
    assert list(report.degenerate_faces) == [len(faces) + 1, len(faces) + 2]
    assert list(report.unreferenced_vertices) == [len(vertices)]
    np.testing.assert_array_equal(repaired.faces, faces)
    assert repaired.vertex_of[len(vertices)] == -1
    assert any("unreferenced vertices" in line for line in report.lines())


def test_non_manifold_edges_within_the_surface_are_refused_naming_their_vertices() -> None:
    vertices, faces = grid()
    # a fin as large as the grid, standing on its inner row of vertices 12..17
    fin, fin_faces = grid()
    fin = fin[:, [0, 2, 1]] + [0.0, 0.02, 0.0]
    joined = np.vstack([vertices, fin[6:]])
    fin_faces = np.where(fin_faces < 6, fin_faces + 12, fin_faces - 6 + len(vertices))
    with pytest.raises(MeshError, match=r"5 non-manifold edges .* at vertices \(12, 13\)"):
        repair_mesh(joined, np.vstack([faces, fin_faces]))
