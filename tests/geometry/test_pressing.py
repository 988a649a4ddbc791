"""A foam sponge pressed onto a surface: the known answers of a bed of independent columns on a
plane and on a cylinder, and the depth that makes a force."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from prosip.geometry.mesh import Mesh
from prosip.geometry.pressing import (
    Foam,
    depth_for_force,
    pressing_force,
    pressure_centre,
    surface_offsets,
)

FOAM = Foam((0.09, 0.06, 0.03), 40e3)


def _plane(size: float = 0.4) -> Mesh:
    """A square in z = 0, normal +z."""
    box = trimesh.creation.box((size, size, 0.01))
    box.apply_translation((0.0, 0.0, -0.005))
    return Mesh(box.vertices, box.faces)


def _cylinder(radius: float, sections: int) -> Mesh:
    """A cylinder along x through the origin."""
    tube = trimesh.creation.cylinder(radius, 0.5, sections=sections)
    tube.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, (0, 1, 0)))
    return Mesh(tube.vertices, tube.faces)


def _face_down_at(height: float) -> np.ndarray:
    """The sponge's face at ``height`` above the origin, its z (out of the face) pointing down."""
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])
    T[2, 3] = height
    return T[None]


def test_a_face_pressed_flat_pushes_back_with_the_foams_modulus_times_its_strain() -> None:
    plane = _plane()
    offsets = surface_offsets(plane, _face_down_at(0.002), FOAM)
    np.testing.assert_allclose(offsets, 0.002, atol=1e-9)  # every column 2 mm above the plane
    depth = 0.005
    expected = 40e3 * 0.09 * 0.06 * (depth - 0.002) / 0.03  # E A strain: 21.6 N
    assert pressing_force(offsets, FOAM, depth)[0] == pytest.approx(expected, rel=1e-9)
    assert FOAM.flat_stiffness == pytest.approx(7200.0)  # [N/m]
    assert depth_for_force(offsets, FOAM, [expected])[0] == pytest.approx(depth, abs=1e-9)


def test_over_a_round_edge_only_a_strip_presses_as_the_columns_on_a_cylinder_do() -> None:
    """A face tangent to a cylinder of radius r, pressed d deep, compresses the columns within
    sqrt(2 r d) of the line of contact by d - y^2 / (2 r): (4/3) (E/h) L sqrt(2 r) d^(3/2)."""
    radius, depth = 0.013, 0.004
    tube = _cylinder(radius, 720)
    offsets = surface_offsets(tube, _face_down_at(radius), FOAM)
    force = pressing_force(offsets, FOAM, depth)[0]
    expected = 4 / 3 * FOAM.modulus / FOAM.thickness * 0.09 * np.sqrt(2 * radius) * depth**1.5
    assert force == pytest.approx(expected, rel=0.03)  # the 5 mm columns sample the strip
    assert force < 0.5 * FOAM.flat_stiffness * depth  # lighter than pressing a flat face


def test_the_force_over_an_edge_does_not_depend_on_how_finely_it_is_meshed() -> None:
    radius, force = 0.013, 12.0
    depths = [
        depth_for_force(
            surface_offsets(_cylinder(radius, sections), _face_down_at(radius), FOAM), FOAM, force
        )[0]
        for sections in (64, 720)
    ]
    assert depths[0] == pytest.approx(depths[1], rel=0.02)  # measured 0.4 %


def test_the_pressure_acts_nearer_the_side_the_surface_pushes_in_more() -> None:
    plane = _plane()
    T = _face_down_at(0.0)
    tilt = np.deg2rad(2.0)  # one end of the face along x dips into the plane
    c, s = np.cos(tilt), np.sin(tilt)
    T[0, :3, :3] = T[0, :3, :3] @ np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    offsets = surface_offsets(plane, T, FOAM)
    deepest = FOAM.cells[int(np.argmin(offsets[0]))]
    centre = pressure_centre(offsets, FOAM)[0]
    # linear compression from 0 at the face's middle: the centre lies 2/3 of the way out
    assert centre[0] == pytest.approx(np.sign(deepest[0]) * 0.03, abs=0.002)
    assert abs(centre[1]) < 1e-6


def test_a_sponge_over_nothing_presses_nothing_and_has_no_depth() -> None:
    plane = _plane(0.1)
    T = _face_down_at(0.01)
    T[0, 0, 3] = 1.0  # a metre beside the plane
    offsets = surface_offsets(plane, T, FOAM)
    assert np.isinf(offsets).all()
    assert pressing_force(offsets, FOAM, 0.05)[0] == 0.0
    assert np.isnan(depth_for_force(offsets, FOAM, [10.0])[0])
