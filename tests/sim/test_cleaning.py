"""The cleaned surface, measured on area-uniform samples where the pad presses, the band along a
path, and the faces near a path, on flat grids whose answers are areas of rectangles."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.typing import NDArray

from prosip.errors import ConfigError, InputFormatError
from prosip.geometry.mesh import Mesh
from prosip.sim.cleaning import (
    NEVER_CLEANED,
    cell_pressures,
    cleaning_samples,
    cleaning_steps,
    faces_near_path,
    in_band,
)

SPONGE = (0.09, 0.06)
CELLS = (6, 4)  # 15 mm square cells
H = 0.005  # grid spacing [m]
N = 60  # cells along x and y
SPACING = 0.001


def _grid(
    h: float = H, n: int = N, jitter: float = 0.0
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """An n x n grid of h-sized cells in the plane z = 0, from (0, 0), its inner vertices moved
    by up to ``jitter`` cells in x-y (a tessellation of the same square)."""
    x = np.arange(n + 1) * h
    X, Y = np.meshgrid(x, x, indexing="ij")
    vertices = np.stack([X.ravel(), Y.ravel(), np.zeros(X.size)], axis=1)
    inner = (X.ravel() > 0) & (X.ravel() < n * h) & (Y.ravel() > 0) & (Y.ravel() < n * h)
    rng = np.random.default_rng(7)
    vertices[inner, :2] += rng.uniform(-jitter, jitter, (int(inner.sum()), 2)) * h
    a = (np.arange(n)[:, None] * (n + 1) + np.arange(n)[None, :]).ravel()
    b = a + n + 1
    faces = np.stack([np.stack([a, b, b + 1], 1), np.stack([a, b + 1, a + 1], 1)], 1)
    return vertices, faces.reshape(-1, 3)


def _samples(
    h: float = H, n: int = N, jitter: float = 0.0, spacing: float = SPACING
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The grid's cleaning samples: points (S, 3) and areas (S,)."""
    vertices, faces = _grid(h, n, jitter)
    samples = cleaning_samples(Mesh(vertices, faces), np.arange(len(faces)), spacing)
    return samples.points, samples.areas


def _pose(x: float, y: float, z: float, yaw: float = 0.0) -> NDArray[np.float64]:
    """Sponge face pose: face normal +z, rotated by ``yaw`` about it."""
    T = np.eye(4)
    c, s = np.cos(yaw), np.sin(yaw)
    T[:2, :2] = [[c, -s], [s, c]]
    T[:3, 3] = [x, y, z]
    return T


def _pressing(k: int, pressure: float = 200.0) -> NDArray[np.float64]:
    """(k, 6, 4) every cell pressing at ``pressure`` [Pa]."""
    return np.full((k, *CELLS), pressure)


def _cleaned_area(
    points: NDArray[np.float64], areas: NDArray[np.float64], *args: object, **kw: object
) -> float:
    steps = cleaning_steps(points, *args, **kw)  # type: ignore[arg-type]
    return float(areas[steps != NEVER_CLEANED].sum())


def test_the_samples_cover_the_faces_area_whatever_the_tessellation() -> None:
    for h, n, jitter in ((H, N, 0.0), (0.0125, 24, 0.3), (0.03, 10, 0.3)):
        points, areas = _samples(h, n, jitter)
        assert areas.sum() == pytest.approx(0.3 * 0.3, rel=1e-9)
        assert len(points) / 0.09 > 2e6  # several samples a square millimetre


@pytest.mark.parametrize(("h", "n", "jitter"), [(H, N, 0.0), (0.0125, 24, 0.3), (0.03, 10, 0.3)])
def test_a_sponge_pressed_flat_cleans_the_area_of_its_face_on_any_tessellation(
    h: float, n: int, jitter: float
) -> None:
    points, areas = _samples(h, n, jitter)
    cleaned = _cleaned_area(
        points, areas, _pose(0.1512, 0.1437, 0.0005)[None], _pressing(1), SPONGE
    )
    # samples are at most a millimetre across: the rectangle's edge is resolved to that
    assert cleaned == pytest.approx(SPONGE[0] * SPONGE[1], rel=0.02)


def test_the_rectangle_turns_with_the_sponge() -> None:
    points, _ = _samples()
    T = _pose(0.1512, 0.1437, 0.0, yaw=np.pi / 2)[None]
    steps = cleaning_steps(points, T, _pressing(1), SPONGE)
    cleaned = points[steps != NEVER_CLEANED]
    # turned a quarter, the sponge's length lies along y
    assert np.ptp(cleaned[:, 0]) == pytest.approx(SPONGE[1], abs=0.002)
    assert np.ptp(cleaned[:, 1]) == pytest.approx(SPONGE[0], abs=0.002)


def test_only_the_cells_that_press_clean() -> None:
    points, areas = _samples()
    pressure = np.zeros((1, *CELLS))
    pressure[0, 2, 1] = 200.0  # one 15 mm cell, x in [-15, 0] mm, y in [-15, 0] mm of the centre
    T = _pose(0.1512, 0.1437, 0.0)[None]
    steps = cleaning_steps(points, T, pressure, SPONGE)
    cleaned = points[steps != NEVER_CLEANED]
    assert float(areas[steps != NEVER_CLEANED].sum()) == pytest.approx(0.015**2, rel=0.1)
    assert cleaned[:, 0].min() >= 0.1512 - 0.0155 and cleaned[:, 0].max() <= 0.1512 + 0.0005
    assert cleaned[:, 1].min() >= 0.1437 - 0.0155 and cleaned[:, 1].max() <= 0.1437 + 0.0005
    # below the least pressure nothing is cleaned, at it everything under the cell is
    assert _cleaned_area(points, areas, T, pressure, SPONGE, min_pressure=201.0) == 0.0


def test_nothing_is_cleaned_beyond_the_plane_tolerance_or_without_pressure() -> None:
    points, areas = _samples()
    lifted = _pose(0.15, 0.15, 0.0021)[None]
    assert _cleaned_area(points, areas, lifted, _pressing(1), SPONGE, tolerance=0.002) == 0
    assert _cleaned_area(points, areas, lifted, _pressing(1), SPONGE, tolerance=0.0025) > 0
    pressed = _pose(0.15, 0.15, 0.0)[None]
    assert _cleaned_area(points, areas, pressed, _pressing(1, 0.0), SPONGE) == 0


def test_a_stroke_cleans_the_union_of_what_each_step_cleans() -> None:
    rng = np.random.default_rng(3)
    points, _ = _samples(spacing=0.004)  # coarse: the one-by-one reference runs 300 times
    # 300 random poses: more (step, sample) pairs than one chunk of the vectorised test
    n = 300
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
    pressure = np.where(rng.random((n, *CELLS)) < 0.7, 100.0, 0.0)
    together = cleaning_steps(points, poses, pressure, SPONGE) != NEVER_CLEANED
    one_by_one = np.zeros(len(points), dtype=bool)
    for T, p in zip(poses, pressure, strict=True):
        one_by_one |= cleaning_steps(points, T[None], p[None], SPONGE) != NEVER_CLEANED
    assert together.sum() > 5000
    np.testing.assert_array_equal(together, one_by_one)


def test_each_sample_is_first_cleaned_at_the_first_step_that_alone_cleans_it() -> None:
    points, _ = _samples()
    # a stroke along x, lifted off at steps 0 and 5
    poses = np.stack([_pose(0.06 + 0.01 * k, 0.1437, 0.0) for k in range(12)])
    pressure = _pressing(12)
    pressure[[0, 5]] = 0.0
    steps = cleaning_steps(points, poses, pressure, SPONGE)
    expected = np.full(len(points), NEVER_CLEANED)
    for k in range(11, -1, -1):  # backwards: the earliest step wins
        alone = cleaning_steps(points, poses[k][None], pressure[k][None], SPONGE)
        expected[alone != NEVER_CLEANED] = k
    np.testing.assert_array_equal(steps, expected)
    assert set(np.unique(steps)) - {NEVER_CLEANED} <= set(range(12)) - {0, 5}


def test_the_pressure_of_a_cell_is_its_contacts_force_over_its_area() -> None:
    T = np.stack([_pose(0.1, 0.2, 0.0, yaw=np.pi / 2), _pose(0.0, 0.0, 0.0)])
    # in the turned pad, local (x, y) = (world y - 0.2, -(world x - 0.1))
    points = np.array(
        [[0.1 + 0.01, 0.2 + 0.04, 0.0], [0.1 - 0.01, 0.2 - 0.04, 0.0], [0.0, 0.0, 0.0]]
    )
    pressure = cell_pressures(T, [0, 0, 1], points, [0.45, 0.9, 0.225], SPONGE, CELLS)
    cell = 0.015**2
    assert pressure.shape == (2, *CELLS)
    # local (0.04, -0.01): cell (5, 1); local (-0.04, 0.01): cell (0, 2); the centre: (3, 2)
    assert pressure[0, 5, 1] == pytest.approx(0.45 / cell)
    assert pressure[0, 0, 2] == pytest.approx(0.9 / cell)
    assert pressure[1, 3, 2] == pytest.approx(0.225 / cell)
    assert pressure.sum() * cell == pytest.approx(0.45 + 0.9 + 0.225)


def test_the_band_of_a_straight_path_is_its_length_times_its_width() -> None:
    points, areas = _samples()
    path = np.array([[0.05, 0.1523, 0.0], [0.15, 0.1523, 0.0], [0.25, 0.1523, 0.0]])
    band = in_band(points, path, 0.03)
    # between the ends only: the half-discs beyond them are left out
    assert float(areas[band].sum()) == pytest.approx(0.2 * 0.06, rel=0.01)
    assert points[band, 0].min() >= 0.05 - 1e-9 and points[band, 0].max() <= 0.25 + 1e-9
    assert np.abs(points[band, 1] - 0.1523).max() <= 0.03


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
    points, _ = _samples()
    with pytest.raises(InputFormatError, match=r"\(k, 4, 4\)"):
        cleaning_steps(points, np.eye(4), _pressing(1), SPONGE)
    with pytest.raises(ConfigError, match="two lengths > 0"):
        cleaning_steps(points, np.eye(4)[None], _pressing(1), (0.09, 0.0))
    with pytest.raises(InputFormatError, match=r"\(n, 3\)"):
        faces_near_path(vertices, faces, np.zeros((0, 3)), 0.005)
    with pytest.raises(ConfigError, match="must be > 0"):
        faces_near_path(vertices, faces, np.zeros((1, 3)), 0.0)
    with pytest.raises(InputFormatError, match="non-zero length"):
        in_band(points, np.zeros((2, 3)), 0.03)


def test_a_path_with_a_non_finite_point_is_refused_at_that_point() -> None:
    vertices, faces = _grid()
    path = np.zeros((4, 3))
    path[2, 1] = np.nan
    with pytest.raises(InputFormatError, match="point 2 is"):
        faces_near_path(vertices, faces, path, 0.005)


def test_steps_tested_as_one_while_the_face_moves_less_than_the_resolution_clean_the_same() -> None:
    points, areas = _samples()
    # a slow, turning stroke: 0.05 mm and 0.05 degrees a step, as the simulated pad moves
    k = 1200
    x = 0.09 + 0.00005 * np.arange(k)
    poses = np.stack([_pose(xi, 0.15, 0.0, yaw=np.deg2rad(0.05 * i)) for i, xi in enumerate(x)])
    pressure = _pressing(k)
    pressure[::7, 0, 0] = 0.0  # a corner cell that flickers
    exact = cleaning_steps(points, poses, pressure, SPONGE, resolution=0.0)
    grouped = cleaning_steps(points, poses, pressure, SPONGE, resolution=0.0005)
    cleaned = exact != NEVER_CLEANED
    assert float(areas[cleaned].sum()) > 0.01
    assert float(areas[grouped != NEVER_CLEANED].sum()) == pytest.approx(
        float(areas[cleaned].sum()), rel=0.005
    )
    # the first steps agree within a group (the face moves 0.5 mm in about 8 steps) but at the
    # face's edge, where a verdict within the resolution may wait for the edge to come back
    both = cleaned & (grouped != NEVER_CLEANED)
    assert np.mean(np.abs(grouped[both] - exact[both]) <= 10) > 0.99
