"""A part of a mesh: its faces keep their corners, unused vertices go."""

from __future__ import annotations

import numpy as np
import pytest

from prosip.errors import MeshError
from prosip.geometry.remeshing import coarsened, submesh
from tests.dataset.shapes import cylinder, plane_grid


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


def test_a_coarsened_surface_keeps_within_its_tolerance_with_fewer_faces() -> None:
    tube = cylinder()
    coarse = coarsened(tube, 0.0002)
    assert len(coarse.faces) < len(tube.faces) / 20
    # every vertex of the coarse tube within the tolerance of the circle it stands for
    radial = np.hypot(coarse.vertices[:, 1], coarse.vertices[:, 2])
    assert np.abs(radial - 0.02).max() < 0.0002
    on_tube = tube.closest_points(coarse.corners.mean(axis=1)).points
    assert np.linalg.norm(on_tube - coarse.corners.mean(axis=1), axis=1).max() <= 0.0002


def test_a_flat_plate_coarsens_to_a_few_faces_whatever_its_tessellation() -> None:
    counts = [len(coarsened(plane_grid(0.1, cells), 0.0002).faces) for cells in (10, 50)]
    assert max(counts) <= 8
