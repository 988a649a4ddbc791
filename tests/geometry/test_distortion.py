"""Torsion of meshes about a coordinate axis, and the paper's twisted sinks."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from numpy.typing import NDArray

from prosip.errors import MeshError
from prosip.geometry.distortion import Axis, torsion, twisted


def box_grid(n: int = 5) -> NDArray[np.float64]:
    """(n^3, 3) grid points filling the box [0, 2] x [-1, 1] x [1, 4]."""
    axes = np.linspace(0.0, 2.0, n), np.linspace(-1.0, 1.0, n), np.linspace(1.0, 4.0, n)
    return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)


def subdivided_box() -> trimesh.Trimesh:
    """A closed box mesh 0.4 x 0.3 x 0.2 m, subdivided so that it can bend."""
    box = trimesh.creation.box(extents=(0.4, 0.3, 0.2))
    vertices, faces = box.vertices, box.faces
    for _ in range(4):
        vertices, faces = trimesh.remesh.subdivide(vertices, faces)
    return trimesh.Trimesh(vertices, faces, process=False)


def plan_angle(points: NDArray[np.float64], centre: NDArray[np.float64]) -> NDArray[np.float64]:
    """Angle [rad] of each point about the vertical line through ``centre``."""
    return np.arctan2(points[:, 1] - centre[1], points[:, 0] - centre[0])


@pytest.mark.parametrize("axis", ["x", "y", "z"])
def test_zero_angle_is_the_identity(axis: Axis) -> None:
    points = box_grid()
    np.testing.assert_array_equal(torsion(points, axis, 0.0), points)


def test_points_on_the_axis_and_the_minimum_slice_stay() -> None:
    points = np.vstack([box_grid(), [[1.0, 0.0, 2.5]]])
    out = torsion(points, "z", 1.3)
    np.testing.assert_allclose(out[-1], [1.0, 0.0, 2.5], atol=1e-15)
    bottom = points[:, 2] == 1.0
    np.testing.assert_array_equal(out[bottom], points[bottom])


def test_maximum_slice_turns_by_the_total_angle_right_handed() -> None:
    points = box_grid()
    centre = np.array([1.0, 0.0, 2.5])
    out = torsion(points, "z", 0.7)
    top = (points[:, 2] == 4.0) & ~np.all(points[:, :2] == centre[:2], axis=1)
    turn = np.angle(np.exp(1j * (plan_angle(out[top], centre) - plan_angle(points[top], centre))))
    np.testing.assert_allclose(turn, 0.7, atol=1e-12)
    np.testing.assert_array_equal(out[:, 2], points[:, 2])


def test_right_hand_rule_about_every_axis() -> None:
    points = np.array([[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]])
    quarter = 0.5 * np.pi
    np.testing.assert_allclose(torsion(points, "z", quarter, [0.0, 0.0, 0.0])[1], [-1, 1, 1])
    np.testing.assert_allclose(torsion(points, "x", quarter, [0.0, 0.0, 0.0])[1], [1, -1, 1])
    np.testing.assert_allclose(torsion(points, "y", quarter, [0.0, 0.0, 0.0])[1], [1, 1, -1])


def test_distances_within_a_slice_are_kept() -> None:
    points = box_grid()
    out = torsion(points, "x", 2.0)
    for x in np.unique(points[:, 0]):
        slice_ = points[:, 0] == x
        before = np.linalg.norm(points[slice_, None] - points[None, slice_], axis=-1)
        after = np.linalg.norm(out[slice_, None] - out[None, slice_], axis=-1)
        np.testing.assert_allclose(after, before, atol=1e-12)


def test_twisted_box_top_is_turned_45_degrees_against_its_bottom() -> None:
    box = subdivided_box()
    out = torsion(box.vertices, "z", np.pi / 4)
    centre = 0.5 * (box.bounds[0] + box.bounds[1])
    corner = is_corner(box)
    # The four top corners and the four bottom ones, each in the same (x, y) order.
    top, bottom = (
        corner_ids[np.lexsort(box.vertices[corner_ids, :2].T)]
        for corner_ids in (
            np.flatnonzero(corner & np.isclose(box.vertices[:, 2], box.bounds[1, 2])),
            np.flatnonzero(corner & np.isclose(box.vertices[:, 2], box.bounds[0, 2])),
        )
    )
    assert len(top) == len(bottom) == 4
    turn = np.angle(np.exp(1j * (plan_angle(out[top], centre) - plan_angle(out[bottom], centre))))
    np.testing.assert_allclose(turn, np.pi / 4, atol=1e-12)


def is_corner(box: trimesh.Trimesh) -> NDArray[np.bool_]:
    """Which vertices of an axis-aligned box mesh are corners of its x-y outline."""
    on_x = np.isclose(box.vertices[:, 0], box.bounds[:, 0, None]).any(axis=0)
    on_y = np.isclose(box.vertices[:, 1], box.bounds[:, 1, None]).any(axis=0)
    return on_x & on_y


def test_twisted_is_torsion_about_z_then_x_and_keeps_ids_and_volume() -> None:
    box = subdivided_box()
    out = twisted(box.vertices)
    expected = torsion(torsion(box.vertices, "z", np.pi / 4), "x", np.pi / 4)
    np.testing.assert_array_equal(out, expected)
    assert out.shape == box.vertices.shape
    bent = trimesh.Trimesh(out, box.faces, process=False)
    assert bent.is_watertight and bent.is_winding_consistent
    # Rotating slices rigidly keeps the volume; only the straight edges deviate.
    assert bent.volume == pytest.approx(box.volume, rel=1e-2)
    assert not np.allclose(out, box.vertices)


def test_custom_centre_moves_the_axis() -> None:
    points = box_grid()
    centre = np.array([0.0, -1.0, 0.0])
    out = torsion(points, "z", 0.4, centre)
    on_axis = (points[:, 0] == 0.0) & (points[:, 1] == -1.0)
    np.testing.assert_allclose(out[on_axis], points[on_axis], atol=1e-15)


def test_flat_mesh_cannot_be_twisted_along_its_normal() -> None:
    flat = box_grid()
    flat[:, 2] = 0.0
    with pytest.raises(MeshError, match="no extent along it"):
        torsion(flat, "z", 1.0)


def test_non_finite_vertex_is_named() -> None:
    points = box_grid()
    points[3, 1] = np.nan
    with pytest.raises(MeshError, match="vertex 3 is not finite"):
        twisted(points)
