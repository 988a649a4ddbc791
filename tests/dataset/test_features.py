"""The dataset features: xi (TCP in the contact frame), kappa1, kappa2 and phi."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from numpy.typing import NDArray

from prosip.dataset.features import context_angle, trial_features
from prosip.dataset.projection import ProjectionConfig, project
from prosip.geometry.curvature import (
    Curvature,
    SurfaceConfig,
    normalise_curvature,
    principal_curvatures,
)
from prosip.geometry.mesh import Mesh
from prosip.tables.columns import CURVATURE_COLUMNS, FEATURE_COLUMNS, XI_COLUMNS, pose_columns
from prosip.tables.xi import xi_from_transforms
from tests.dataset.shapes import (
    HEADING,
    UP,
    cylinder,
    face_pose,
    in_contact,
    on_cylinder,
    plane_grid,
    plane_stroke,
)

FloatArray = NDArray[np.float64]
HALF_WIDTH = 0.03
"""The sponge's half-width [m] the tool-scaled curvatures are measured with."""
RATE = 200.0
RADIUS = 0.02
DEPTH, YAW = 0.003, np.deg2rad(20.0)
XI_FLAT = np.array([0.0, 0.0, DEPTH, 0.0, 0.0, np.sin(YAW / 2)])


@pytest.fixture(scope="module")
def plane() -> Mesh:
    return plane_grid(half_size=0.12, cells=60)


@pytest.fixture(scope="module")
def tube() -> tuple[Mesh, Curvature]:
    mesh = cylinder(RADIUS, length=0.2)
    return mesh, principal_curvatures(mesh, SurfaceConfig(), HALF_WIDTH)


def features(poses: FloatArray, mesh: Mesh, curvature: Curvature) -> pd.DataFrame:
    projected = project(in_contact(poses, RATE), mesh, ProjectionConfig())
    return trial_features(projected, mesh, curvature, HALF_WIDTH)


def xi(table: pd.DataFrame) -> FloatArray:
    return table[list(XI_COLUMNS)].to_numpy()


def known_curvature(mesh: Mesh, direction_deg: float) -> Curvature:
    """k_max = 50, k_min = 0 [1/m] everywhere but two far corners (80 and -20), d_max fixed."""
    k_max, k_min = np.full(len(mesh.vertices), 50.0), np.zeros(len(mesh.vertices))
    k_max[0], k_min[-1] = 80.0, -20.0
    a = np.deg2rad(direction_deg)
    d_max = np.tile([np.cos(a), np.sin(a), 0.0], (len(mesh.vertices), 1))
    return Curvature(k_max, k_min, d_max, np.cross(UP, d_max))


def test_a_flat_sponge_pressed_and_yawed_has_xi_depth_and_half_yaw() -> None:
    feet, poses = plane_stroke(n=20, depth=DEPTH, yaw=YAW)
    contact = face_pose(feet, UP, HEADING)
    np.testing.assert_allclose(
        xi_from_transforms(contact, poses), np.tile(XI_FLAT, (20, 1)), atol=1e-15
    )


def test_over_a_plane_the_depth_and_yaw_of_a_pressed_sponge_come_out_exactly(plane: Mesh) -> None:
    _, poses = plane_stroke(depth=DEPTH, yaw=YAW)
    out = features(poses, plane, known_curvature(plane, 30.0))
    np.testing.assert_allclose(xi(out)[:, 1:], np.tile(XI_FLAT[1:], (len(out), 1)), atol=1e-6)


def test_over_a_plane_a_pressed_yawed_sponge_has_the_exact_xi(plane: Mesh) -> None:
    _, poses = plane_stroke(depth=DEPTH, yaw=YAW)
    out = features(poses, plane, known_curvature(plane, 30.0))
    np.testing.assert_allclose(xi(out), np.tile(XI_FLAT, (len(out), 1)), atol=1e-6)


def test_kappa_is_normalised_by_the_object_bounds_and_phi_is_the_line_angle(plane: Mesh) -> None:
    _, poses = plane_stroke()
    out = features(poses, plane, known_curvature(plane, 30.0))
    np.testing.assert_allclose(out["kappa1"], (50.0 + 20.0) / 100.0, atol=1e-12)
    np.testing.assert_allclose(out["kappa2"], (0.0 + 20.0) / 100.0, atol=1e-12)
    heading = np.rad2deg(np.arctan2(HEADING[1], HEADING[0]))
    np.testing.assert_allclose(np.rad2deg(out["phi"]), 30.0 - heading, atol=1e-6)


def test_moving_along_a_cylinder_is_across_the_maximum_curvature(
    tube: tuple[Mesh, Curvature],
) -> None:
    poses = on_cylinder(RADIUS, np.deg2rad(20.0), np.linspace(-0.05, 0.05, 200), 0.002, 0.0, 0.3)
    out = features(poses, *tube)
    np.testing.assert_allclose(np.rad2deg(out["phi"]), 90.0, atol=2.0)
    bounds = tube[1].bounds
    np.testing.assert_allclose(
        out["kappa1"], normalise_curvature(np.array(1 / RADIUS), bounds), rtol=0.02
    )
    np.testing.assert_allclose(out["kappa2"], normalise_curvature(np.array(0.0), bounds), atol=0.01)


def test_moving_around_a_cylinder_is_along_the_maximum_curvature(
    tube: tuple[Mesh, Curvature],
) -> None:
    polar = np.deg2rad(np.linspace(-60.0, 60.0, 200))
    poses = on_cylinder(RADIUS, polar, 0.01, 0.002, 0.0, 0.3, around=True)
    out = features(poses, *tube)
    np.testing.assert_allclose(np.rad2deg(out["phi"]), 0.0, atol=2.0)


def test_context_angle_is_an_angle_between_lines() -> None:
    t = np.array([[1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]])
    d = np.array([[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [-0.5, 0.75**0.5, 0.0], [1.0, 0.0, 0.0]])
    expected = np.deg2rad([0.0, 90.0, 60.0, 45.0])
    np.testing.assert_allclose(context_angle(t, d), expected, atol=1e-7)


def test_trial_features_columns(plane: Mesh) -> None:
    _, poses = plane_stroke()
    out = features(poses, plane, known_curvature(plane, 30.0))
    expected = [
        "sample",
        "part",
        "phase",
        "t",
        "s",
        *XI_COLUMNS,
        *FEATURE_COLUMNS,
        *CURVATURE_COLUMNS["tool"],
        *pose_columns("eta"),
    ]
    assert list(out.columns) == expected
    assert len(out) == len(poses)


def test_the_tool_scale_is_the_curvature_times_the_sponge_half_width(
    tube: tuple[Mesh, Curvature],
) -> None:
    poses = on_cylinder(RADIUS, np.deg2rad(20.0), np.linspace(-0.05, 0.05, 200), 0.002, 0.0, 0.3)
    out = features(poses, *tube)
    np.testing.assert_allclose(out["kappa1_tool"], HALF_WIDTH / RADIUS, rtol=0.02)
    np.testing.assert_allclose(out["kappa2_tool"], 0.0, atol=0.01)
