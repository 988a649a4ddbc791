"""The cleaned-surface metric and the faces near a path, on flat grids whose answers follow
from the grid's indices."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.typing import NDArray

from prosip.errors import ConfigError, InputFormatError
from prosip.sim.cleaning import NEVER_CLEANED, cleaned_faces, cleaning_steps, faces_near_path

SPONGE = (0.09, 0.06)
H = 0.005  # grid spacing [m]
N = 60  # cells along x and y


def _grid() -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """An N x N grid of H-sized cells in the plane z = 0, from (0, 0); cell (i, j) is split
    into faces 2 (i N + j) and 2 (i N + j) + 1."""
    x = np.arange(N + 1) * H
    X, Y = np.meshgrid(x, x, indexing="ij")
    vertices = np.stack([X.ravel(), Y.ravel(), np.zeros(X.size)], axis=1)
    a = (np.arange(N)[:, None] * (N + 1) + np.arange(N)[None, :]).ravel()
    b = a + N + 1
    faces = np.stack([np.stack([a, b, b + 1], 1), np.stack([a, b + 1, a + 1], 1)], 1)
    return vertices, faces.reshape(-1, 3)


def _pose(x: float, y: float, z: float, yaw: float = 0.0) -> NDArray[np.float64]:
    """Sponge face pose: face normal +z, rotated by ``yaw`` about it."""
    T = np.eye(4)
    c, s = np.cos(yaw), np.sin(yaw)
    T[:2, :2] = [[c, -s], [s, c]]
    T[:3, 3] = [x, y, z]
    return T


def _faces_of_cells_inside(lo: tuple[float, float], hi: tuple[float, float]) -> set[int]:
    """Both faces of every cell lying entirely in the box [lo, hi] (x, y); with the box's edges
    off the grid lines, no face of a cell cut by an edge has all three corners inside (each
    face uses three of the cell's four corners, and two of them are outside)."""
    cells = np.arange(N)
    i = cells[(cells * H >= lo[0]) & ((cells + 1) * H <= hi[0])]
    j = cells[(cells * H >= lo[1]) & ((cells + 1) * H <= hi[1])]
    ids = (i[:, None] * N + j[None, :]).ravel()
    return {int(f) for f in np.concatenate([2 * ids, 2 * ids + 1])}


def test_a_sponge_pressed_flat_cleans_exactly_the_faces_under_its_rectangle() -> None:
    vertices, faces = _grid()
    centre = (0.1512, 0.1437)  # edges off the grid lines
    cleaned = cleaned_faces(vertices, faces, _pose(*centre, 0.0005)[None], [True], SPONGE)
    half = (SPONGE[0] / 2, SPONGE[1] / 2)
    expected = _faces_of_cells_inside(
        (centre[0] - half[0], centre[1] - half[1]), (centre[0] + half[0], centre[1] + half[1])
    )
    assert len(expected) == 2 * 17 * 11
    assert set(cleaned.tolist()) == expected


def test_the_rectangle_turns_with_the_sponge() -> None:
    vertices, faces = _grid()
    centre = (0.1512, 0.1437)
    cleaned = cleaned_faces(
        vertices, faces, _pose(*centre, 0.0, yaw=np.pi / 2)[None], [True], SPONGE
    )
    # turned a quarter, the sponge's length lies along y
    half = (SPONGE[1] / 2, SPONGE[0] / 2)
    expected = _faces_of_cells_inside(
        (centre[0] - half[0], centre[1] - half[1]), (centre[0] + half[0], centre[1] + half[1])
    )
    assert set(cleaned.tolist()) == expected


def test_nothing_is_cleaned_beyond_the_plane_tolerance_or_out_of_contact() -> None:
    vertices, faces = _grid()
    lifted = _pose(0.15, 0.15, 0.0021)[None]
    assert len(cleaned_faces(vertices, faces, lifted, [True], SPONGE, tolerance=0.002)) == 0
    assert len(cleaned_faces(vertices, faces, lifted, [True], SPONGE, tolerance=0.0025)) > 0
    pressed = _pose(0.15, 0.15, 0.0)[None]
    assert len(cleaned_faces(vertices, faces, pressed, [False], SPONGE)) == 0


def test_a_stroke_cleans_the_union_of_what_each_step_cleans() -> None:
    rng = np.random.default_rng(3)
    vertices, faces = _grid()
    # 400 random poses: more (step, face) pairs than one chunk of the vectorised test
    n = 400
    poses = np.stack(
        [
            _pose(x, y, z, yaw)
            for x, y, z, yaw in zip(
                rng.uniform(0.05, 0.25, n),
                rng.uniform(0.05, 0.25, n),
                rng.uniform(-0.003, 0.003, n),
                rng.uniform(-np.pi, np.pi, n),
                strict=True,
            )
        ]
    )
    contact = rng.random(n) < 0.7
    together = cleaned_faces(vertices, faces, poses, contact, SPONGE)
    one_by_one = set()
    for T, touching in zip(poses, contact, strict=True):
        one_by_one |= set(cleaned_faces(vertices, faces, T[None], [touching], SPONGE).tolist())
    assert len(together) > 1000
    assert set(together.tolist()) == one_by_one


def test_each_face_is_first_cleaned_at_the_first_step_that_alone_cleans_it() -> None:
    vertices, faces = _grid()
    # a stroke along x, lifted off at steps 0 and 5 (the steps count them all the same)
    poses = np.stack([_pose(0.06 + 0.01 * k, 0.1437, 0.0) for k in range(12)])
    contact = np.ones(12, dtype=bool)
    contact[[0, 5]] = False
    steps = cleaning_steps(vertices, faces, poses, contact, SPONGE)
    expected = np.full(len(faces), NEVER_CLEANED)
    for k in range(11, -1, -1):  # backwards: the earliest step wins
        expected[cleaned_faces(vertices, faces, poses[k][None], [contact[k]], SPONGE)] = k
    assert steps.tolist() == expected.tolist()
    assert set(np.unique(steps)) - {NEVER_CLEANED} <= set(np.flatnonzero(contact))
    cleaned = cleaned_faces(vertices, faces, poses, contact, SPONGE)
    assert cleaned.tolist() == np.flatnonzero(steps != NEVER_CLEANED).tolist()


def test_without_contact_no_face_is_ever_cleaned() -> None:
    vertices, faces = _grid()
    steps = cleaning_steps(vertices, faces, _pose(0.15, 0.15, 0.0)[None], [False], SPONGE)
    assert steps.shape == (len(faces),) and np.all(steps == NEVER_CLEANED)


def test_faces_near_a_straight_path_are_those_within_the_distance_of_its_line() -> None:
    vertices, faces = _grid()
    y0, distance = 0.1523, 0.005
    path = np.array([[-0.1, y0, 0.0], [0.2, y0, 0.0], [0.5, y0, 0.0]])  # longer than the grid
    near = faces_near_path(vertices, faces, path, distance)
    y = vertices[faces, 1]
    # a face reaches the line if it straddles it, else through its nearest corner
    straddles = (y.min(axis=1) <= y0) & (y.max(axis=1) >= y0)
    expected = np.flatnonzero(straddles | (np.abs(y - y0).min(axis=1) <= distance))
    assert len(expected) > 0
    assert near.tolist() == expected.tolist()


def test_bad_inputs_are_refused_with_what_is_valid() -> None:
    vertices, faces = _grid()
    with pytest.raises(InputFormatError, match=r"\(k, 4, 4\)"):
        cleaned_faces(vertices, faces, np.eye(4), [True], SPONGE)
    with pytest.raises(ConfigError, match="two lengths > 0"):
        cleaned_faces(vertices, faces, np.eye(4)[None], [True], (0.09, 0.0))
    with pytest.raises(InputFormatError, match=r"\(n, 3\)"):
        faces_near_path(vertices, faces, np.zeros((0, 3)), 0.005)
    with pytest.raises(ConfigError, match="must be > 0"):
        faces_near_path(vertices, faces, np.zeros((1, 3)), 0.0)


def test_a_path_with_a_non_finite_point_is_refused_at_that_point() -> None:
    vertices, faces = _grid()
    path = np.zeros((4, 3))
    path[2, 1] = np.nan
    with pytest.raises(InputFormatError, match="point 2 is"):
        faces_near_path(vertices, faces, path, 0.005)
