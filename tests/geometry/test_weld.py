"""Welding a triangle soup: shared points become one vertex, zero-area faces go."""

from __future__ import annotations

import numpy as np
import pytest

from prosip.errors import MeshError
from prosip.geometry.weld import weld


def test_a_soup_of_two_triangles_sharing_an_edge_becomes_four_vertices() -> None:
    soup = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    welded = weld(soup, np.arange(6).reshape(2, 3))
    assert welded.vertices.shape == (4, 3) and welded.zero_area_faces == 0
    np.testing.assert_array_equal(welded.vertices[welded.faces], soup.reshape(2, 3, 3))


def test_a_zero_area_face_is_dropped_and_counted() -> None:
    vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 0, 0]], float)
    welded = weld(vertices, np.array([[0, 1, 2], [0, 1, 3]]))
    assert welded.faces.shape == (1, 3) and welded.vertices.shape == (3, 3)
    assert welded.zero_area_faces == 1


def test_a_mesh_of_zero_area_faces_only_is_refused() -> None:
    vertices = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0]], float)
    with pytest.raises(MeshError, match="no faces of non-zero area"):
        weld(vertices, np.array([[0, 1, 2]]))
