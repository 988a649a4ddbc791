"""A part of a mesh: its faces keep their corners, unused vertices go."""

from __future__ import annotations

import numpy as np
import pytest

from prosip.errors import MeshError
from prosip.geometry.remeshing import submesh
from tests.dataset.shapes import plane_grid


def test_a_part_of_a_mesh_keeps_its_faces_corners_and_drops_the_other_vertices() -> None:
    mesh = plane_grid(cells=5)
    ids = np.array([7, 3, 3, 12])
    part = submesh(mesh, ids)
    assert len(part.faces) == 3
    np.testing.assert_array_equal(part.corners, mesh.corners[[3, 7, 12]])
    assert len(part.vertices) == len(np.unique(mesh.faces[[3, 7, 12]]))


@pytest.mark.parametrize("ids", [[], [-1], [10**6]])
def test_a_part_without_faces_of_the_mesh_is_refused(ids: list[int]) -> None:
    mesh = plane_grid(cells=5)
    with pytest.raises(MeshError, match="face ids among them"):
        submesh(mesh, ids)
