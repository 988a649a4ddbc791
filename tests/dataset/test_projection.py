"""The contact path on the surface and the contact frames along it."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import trimesh
from numpy.typing import NDArray

from prosip.dataset.contact import FaceGaps, FacePattern, face_pattern
from prosip.dataset.projection import (
    ProjectionConfig,
    arc_length,
    contact_frames,
    contact_points,
    path_tangents,
    project,
)
from prosip.errors import InputFormatError
from prosip.geometry.mesh import Mesh
from prosip.tables.columns import pose_columns
from prosip.tables.poses import poses_from_table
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
RATE = 200.0
CONFIG = ProjectionConfig()
RADIUS = 0.02


@pytest.fixture(scope="module")
def plane() -> Mesh:
    return plane_grid(half_size=0.12, cells=60)


@pytest.fixture(scope="module")
def tube() -> Mesh:
    return cylinder(RADIUS, length=0.2)


def columns(table: pd.DataFrame, prefix: str) -> FloatArray:
    return table[[f"{prefix}_px", f"{prefix}_py", f"{prefix}_pz"]].to_numpy()


def test_over_a_plane_the_frame_points_into_the_surface_along_the_motion(plane: Mesh) -> None:
    feet, poses = plane_stroke()
    out = project(in_contact(poses, RATE), plane, CONFIG)
    R = poses_from_table(out, "eta")[:, :3, :3]
    np.testing.assert_allclose(R[:, :, 2] - [0.0, 0.0, -1.0], 0.0, atol=1e-12)
    np.testing.assert_allclose(R[:, :, 0] - HEADING, 0.0, atol=1e-9)
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-12)
    eta = columns(out, "eta")
    np.testing.assert_allclose(eta[:, 2], 0.0, atol=1e-12)
    sideways = np.cross(UP, HEADING)
    np.testing.assert_allclose((eta - feet) @ sideways, 0.0, atol=1e-9)


def test_over_a_plane_the_contact_point_is_the_tcp_foot_point(plane: Mesh) -> None:
    feet, poses = plane_stroke()
    out = project(in_contact(poses, RATE), plane, CONFIG)
    np.testing.assert_allclose(columns(out, "eta"), feet, rtol=0, atol=1e-6)


def stroke_along_cylinder(polar: float, across: float, yaw: float) -> tuple[FloatArray, FloatArray]:
    """Axial positions and poses of a TCP pressed 2 mm in, sliding 100 mm along the axis."""
    axial = np.linspace(-0.05, 0.05, 200)
    return axial, on_cylinder(RADIUS, polar, axial, 0.002, across, yaw)


CYLINDER_CASES = [(30.0, 0.003, 0.0), (-70.0, -0.004, 0.5), (150.0, 0.005, -1.0)]


@pytest.mark.parametrize(("polar_deg", "across", "yaw"), CYLINDER_CASES)
def test_over_a_cylinder_the_contact_is_where_the_face_is_tangent(
    tube: Mesh, polar_deg: float, across: float, yaw: float
) -> None:
    _, poses = stroke_along_cylinder(np.deg2rad(polar_deg), across, yaw)
    out = project(in_contact(poses, RATE), tube, CONFIG)
    eta = columns(out, "eta")
    polar = np.arctan2(eta[:, 1], eta[:, 2])
    arc_error = RADIUS * np.abs(np.angle(np.exp(1j * (polar - np.deg2rad(polar_deg)))))
    assert arc_error.max() < 0.0005
    radial = eta * [0.0, 1.0, 1.0] / np.linalg.norm(eta[:, 1:], axis=1, keepdims=True)
    R = poses_from_table(out, "eta")[:, :3, :3]
    np.testing.assert_allclose(np.einsum("ij,ij->i", R[:, :, 2], -radial), 1.0, atol=1e-8)
    np.testing.assert_allclose(np.abs(R[:, 0, 0]), 1.0, atol=1e-8)  # x along the axis


def test_over_a_cylinder_the_contact_is_at_the_tcp_axial_position(tube: Mesh) -> None:
    axial, poses = stroke_along_cylinder(np.deg2rad(30.0), 0.003, 0.0)
    out = project(in_contact(poses, RATE), tube, CONFIG)
    np.testing.assert_allclose(columns(out, "eta")[:, 0], axial, rtol=0, atol=1e-6)


def test_the_reprojected_path_lies_on_the_mesh(tube: Mesh) -> None:
    _, poses = stroke_along_cylinder(np.deg2rad(-70.0), -0.004, 0.5)
    out = project(in_contact(poses, RATE), tube, CONFIG)
    _, distance, _ = trimesh.proximity.closest_point(  # type: ignore[no-untyped-call]
        trimesh.Trimesh(tube.vertices, tube.faces, process=False), columns(out, "eta")
    )
    assert distance.max() < 1e-6
    bary = out[["bary_0", "bary_1", "bary_2"]].to_numpy()
    rebuilt = np.einsum("nk,nkj->nj", bary, tube.corners[out["face"].to_numpy()])
    np.testing.assert_allclose(rebuilt, columns(out, "eta"), rtol=0, atol=1e-12)


def test_path_tangents_hold_while_the_point_stands_still() -> None:
    x = np.concatenate([np.linspace(0.0, 0.02, 21), np.full(15, 0.02), np.linspace(0.02, 0.04, 21)])
    points = np.column_stack([x, np.zeros_like(x), np.zeros_like(x)])
    np.testing.assert_allclose(path_tangents(points, 0.006) - [1.0, 0.0, 0.0], 0.0, atol=1e-12)


def test_path_tangents_at_a_corner_where_the_point_pauses_bisect_it() -> None:
    leg = np.linspace(0.0, 0.02, 21)
    zero = np.zeros_like(leg)
    points = np.vstack(
        [
            np.column_stack([leg - 0.02, zero, zero]),
            np.zeros((10, 3)),
            np.column_stack([zero, leg, zero]),
        ]
    )
    tangents = path_tangents(points, 0.006)
    pause = np.all(points == 0.0, axis=1)
    np.testing.assert_allclose(tangents[pause] - [0.5**0.5, 0.5**0.5, 0.0], 0.0, atol=1e-12)
    np.testing.assert_allclose(tangents[0], [1.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(tangents[-1], [0.0, 1.0, 0.0], atol=1e-12)


def test_path_tangents_need_a_path_at_least_one_window_long() -> None:
    points = np.column_stack([np.linspace(0.0, 0.005, 10), np.zeros(10), np.zeros(10)])
    with pytest.raises(InputFormatError, match="shorter than the tangent window"):
        path_tangents(points, 0.006)


def test_arc_length_accumulates_segment_lengths() -> None:
    points = np.array([[0.0, 0.0, 0.0], [3.0, 4.0, 0.0], [3.0, 4.0, 12.0], [3.0, 4.0, 12.0]])
    np.testing.assert_allclose(arc_length(points), [0.0, 5.0, 17.0, 17.0], atol=0)


def test_contact_frames_are_right_handed_with_x_the_tangent_in_the_plane() -> None:
    gen = np.random.default_rng(6)
    normals = gen.normal(size=(50, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    tangents = gen.normal(size=(50, 3))
    R = contact_frames(normals, tangents)
    np.testing.assert_allclose(
        R @ np.swapaxes(R, 1, 2), np.broadcast_to(np.eye(3), R.shape), atol=1e-12
    )
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-12)
    np.testing.assert_allclose(R[:, :, 2], -normals, atol=1e-15)
    in_plane = tangents - np.einsum("ij,ij->i", tangents, normals)[:, None] * normals
    in_plane /= np.linalg.norm(in_plane, axis=1, keepdims=True)
    np.testing.assert_allclose(R[:, :, 0], in_plane, atol=1e-12)


def gaps_of(pattern: FacePattern, h: FloatArray) -> FaceGaps:
    """Gaps (1, m) of the pattern's points; the hit points play no part in the contact point."""
    return FaceGaps(h[None, :], np.zeros((1, len(h), 3)))


def test_contact_points_find_the_bottom_of_a_quadratic_gap() -> None:
    pattern = face_pattern(CONFIG.radius, CONFIG.spacing)
    x, y = pattern.xy.T
    # An edge of radius 20 mm under the face, its crest 3 mm off the TCP along x, 4 mm along y.
    rotation = np.array([[0.8, -0.6], [0.6, 0.8]])
    u, _ = rotation.T @ (pattern.xy - [0.003, 0.004]).T
    lam, flat = 1 / RADIUS, 2.0
    xy = contact_points(gaps_of(pattern, -0.002 + u**2 * lam / 2), pattern, CONFIG.band)
    crest = np.array([0.003, 0.004])
    across = rotation[:, 0]
    # Regularised along the curved direction (lam^2 / (lam^2 + flat^2)), zero along the crest.
    expected = (crest @ across) * lam**2 / (lam**2 + flat**2) * across
    np.testing.assert_allclose(xy, [expected], rtol=0, atol=1e-9)
    bowl = contact_points(
        gaps_of(pattern, (x - 0.002) ** 2 * 100 + (y + 0.001) ** 2 * 100), pattern, CONFIG.band
    )
    np.testing.assert_allclose(
        bowl, [[0.002 * 200**2 / (200**2 + 4), -0.001 * 200**2 / (200**2 + 4)]], atol=1e-9
    )


def test_contact_points_stay_under_the_tcp_on_a_flat_surface() -> None:
    pattern = face_pattern(CONFIG.radius, CONFIG.spacing)
    tilt = 0.0001 * pattern.xy[:, 0]  # a plane, tilted slightly (the band takes one side)
    xy = contact_points(gaps_of(pattern, np.full(len(pattern.xy), -0.003)), pattern, CONFIG.band)
    np.testing.assert_allclose(xy, 0.0, atol=1e-12)
    xy = contact_points(gaps_of(pattern, -0.003 + tilt), pattern, CONFIG.band)
    assert np.abs(xy).max() < 1e-4


@pytest.mark.filterwarnings("ignore:invalid value encountered in subtract:RuntimeWarning")
def test_contact_points_reject_a_pose_without_any_hit() -> None:
    pattern = face_pattern(CONFIG.radius, CONFIG.spacing)
    h = np.full((2, len(pattern.xy)), np.inf)
    h[0, 0] = 0.0
    with pytest.raises(InputFormatError, match="sample 1"):
        contact_points(FaceGaps(h, np.zeros((*h.shape, 3))), pattern, CONFIG.band)


def test_project_returns_the_contact_rows_with_their_frames_and_path_parameter(plane: Mesh) -> None:
    _, poses = plane_stroke(n=300)
    table = in_contact(poses, RATE)
    table.loc[:49, "phase"] = -1
    table.loc[150:169, "phase"] = -1
    table.loc[170:, "phase"] = 1
    out = project(table, plane, CONFIG)
    assert list(out.columns) == [
        "sample",
        "part",
        "phase",
        "t",
        *pose_columns("tool"),
        *pose_columns("eta"),
        "s",
        "face",
        "bary_0",
        "bary_1",
        "bary_2",
    ]
    np.testing.assert_array_equal(out["sample"], np.flatnonzero(table["phase"] >= 0))
    for _, phase in out.groupby("phase"):
        s = phase["s"].to_numpy()
        assert s[0] == 0.0 and s[-1] == 1.0
        assert np.all(np.diff(s) >= 0)
    np.testing.assert_allclose(
        out[pose_columns("tool")], table.loc[out["sample"], pose_columns("tool")]
    )


def test_project_needs_an_interaction_phase(plane: Mesh) -> None:
    _, poses = plane_stroke()
    with pytest.raises(InputFormatError, match="no interaction phase"):
        project(in_contact(poses, RATE, phase=-1), plane, CONFIG)


def test_project_rejects_a_press_without_sliding(plane: Mesh) -> None:
    poses = face_pose(np.zeros((100, 3)), UP, HEADING, np.linspace(0.0, 0.003, 100))
    with pytest.raises(InputFormatError, match="shorter than the tangent window"):
        project(in_contact(poses, RATE), plane, CONFIG)
