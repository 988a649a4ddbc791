"""Ridge paths: along the crest of a rounded edge that bends in plan, where the geodesic cuts the
corner, on any tessellation; the picks exact, and bad picks refused as the geodesic refuses
them."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
from numpy.typing import NDArray

from prosip.errors import ConfigError
from prosip.geometry.geodesic import geodesic_through
from prosip.geometry.mesh import Mesh
from prosip.geometry.polyline import arc_length
from prosip.geometry.remeshing import decimated
from prosip.geometry.ridge import ridge_through
from tests.dataset.shapes import plane_grid

FloatArray = NDArray[np.float64]

PLAN = 0.25
"""Plan radius of the counter top's front face [m]."""
FILLET = 0.010
"""Radius of the rounded edge between its top and its front face [m]."""
CORNER = 0.005
"""Radius of its three other long edges [m]."""
WIDTH, HEIGHT = 0.05, 0.03
"""Its depth from the front face and its thickness [m]."""
SECTOR = np.deg2rad(40.0)
"""The counter top runs round +-40 degrees of plan."""
STEP = 0.0025
"""Vertex spacing on the flat faces and along the front face [m]; 16 rows round the fillet."""
RADIUS = 0.015
"""Curvature fit radius [m]: the default 0.5 half-widths of a 60 mm wide sponge."""

CREST = np.array([PLAN - FILLET + FILLET / np.sqrt(2), -FILLET + FILLET / np.sqrt(2)])
"""(plan radius, height) of the edge's crest [m]: the circle half-way round the fillet."""

PICKS = np.deg2rad([-25.0, 0.0, 25.0])
"""Where on the crest the three picks are (plan angle): 0.11 m apart."""


def _pieces() -> list[tuple[Callable[[FloatArray], FloatArray], float, int]]:
    """The cross-section as pieces ``(point at s in [0, 1), length [m], rows)``, a loop over the
    top, round the fillet, down the front, under the bottom and up the back; in (offset from
    the front face, height) [m]."""

    def line(a: tuple[float, float], b: tuple[float, float]) -> Callable[[FloatArray], FloatArray]:
        return lambda s: np.asarray(a) + s[:, None] * (np.asarray(b) - np.asarray(a))

    def arc(
        centre: tuple[float, float], r: float, start: float
    ) -> Callable[[FloatArray], FloatArray]:
        # a quarter circle, clockwise
        return lambda s: (
            np.asarray(centre)
            + r * np.column_stack([np.cos(start - s * np.pi / 2), np.sin(start - s * np.pi / 2)])
        )

    r, c, w, h, q = FILLET, CORNER, WIDTH, HEIGHT, np.pi / 2
    shapes = [
        (line((-w + c, 0.0), (-r, 0.0)), w - c - r),
        (arc((-r, -r), r, q), q * r),
        (line((0.0, -r), (0.0, -h + c)), h - c - r),
        (arc((-c, -h + c), c, 0.0), q * c),
        (line((-c, -h), (-w + c, -h)), w - 2 * c),
        (arc((-w + c, -h + c), c, -q), q * c),
        (line((-w, -h + c), (-w, -c)), h - 2 * c),
        (arc((-w + c, -c), c, np.pi), q * c),
    ]
    return [
        (f, length, 16 if k == 1 else max(2, round(length / STEP)))
        for k, (f, length) in enumerate(shapes)
    ]


def counter_top(jitter: float, seed: int = 0) -> Mesh:
    """The sector of a counter top whose rounded front edge is an arc in plan, outward oriented.

    Vertex rows run round the cross-section and along the plan; ``jitter`` moves every vertex
    along the surface by up to that fraction of its row spacing either way (seeded), so that no
    row runs along the crest. Every vertex is on the exact surface.
    """
    rng = np.random.default_rng(seed)
    theta = np.linspace(-SECTOR, SECTOR, round(2 * SECTOR * PLAN / STEP) + 1)
    nu = len(theta)
    section = []
    for f, _, rows in _pieces():
        s = (np.arange(rows) + jitter * rng.uniform(-1, 1, (nu, rows))) / rows
        s[:, 0] = 0.0  # the first row of a piece stays on it
        section.append(f(s.ravel()).reshape(nu, rows, 2))
    profile = np.concatenate(section, axis=1)  # (nu, m, 2)
    m = profile.shape[1]
    turn = theta[:, None] + jitter * rng.uniform(-1, 1, (nu, m)) * (theta[1] - theta[0])
    turn[[0, -1]] = theta[[0, -1], None]
    rho = PLAN + profile[..., 0]
    vertices = np.stack([rho * np.cos(turn), rho * np.sin(turn), profile[..., 1]], axis=-1)
    i, j = (g.ravel() for g in np.meshgrid(np.arange(nu - 1), np.arange(m), indexing="ij"))
    a, b, c, d = i * m + j, (i + 1) * m + j, (i + 1) * m + (j + 1) % m, i * m + (j + 1) % m
    faces = np.concatenate([np.column_stack([a, c, b]), np.column_stack([a, d, c])])
    return Mesh(vertices.reshape(-1, 3), faces)


def off_crest(points: FloatArray) -> FloatArray:
    """(n,) distance of points (n, 3) from the crest circle [m]."""
    rho = np.hypot(points[:, 0], points[:, 1])
    return np.hypot(rho - CREST[0], points[:, 2] - CREST[1])


def crest_picks(mesh: Mesh) -> list[int]:
    """Of the vertices within 3 mm of the crest at the plan angles :data:`PICKS`, the closest to
    the crest."""
    crest = np.column_stack(
        [CREST[0] * np.cos(PICKS), CREST[0] * np.sin(PICKS), np.full(len(PICKS), CREST[1])]
    )
    off = off_crest(mesh.vertices)
    picks = []
    for p in crest:
        near = np.flatnonzero(np.linalg.norm(mesh.vertices - p, axis=1) < 0.003)
        picks.append(int(near[np.argmin(off[near])]))
    return picks


def plan_angle(points: FloatArray) -> FloatArray:
    """(n,) the plan angle of points (n, 3) [rad]."""
    return np.arctan2(points[:, 1], points[:, 0])


@pytest.fixture(scope="module")
def counter_tops() -> dict[str, Mesh]:
    """The counter top with a row of vertices on the crest, with none (jittered), and the
    jittered one decimated by Open3D to a quarter of its faces (edges of 3.5 mm along the
    crest instead of 1.6), made once for the module."""
    jittered = counter_top(jitter=0.3, seed=3)
    return {
        "rows": counter_top(jitter=0.0),
        "jittered": jittered,
        "decimated": decimated(jittered, len(jittered.faces) // 4),
    }


# mesh: the largest distance from the crest of the picks, of the geodesic, of the ridge path [mm]
KNOWN = {
    "rows": (1e-9, 5.0, 0.05),
    "jittered": (0.3, 5.0, 0.5),
    "decimated": (0.3, 5.0, 0.5),
}


@pytest.mark.parametrize("name", list(KNOWN))
def test_the_ridge_path_keeps_to_the_crest_where_the_geodesic_cuts_the_corner(
    counter_tops: dict[str, Mesh], name: str
) -> None:
    mesh = counter_tops[name]
    picks = crest_picks(mesh)
    pick_off, geodesic_off, ridge_off = KNOWN[name]
    assert off_crest(mesh.vertices[picks]).max() * 1e3 < pick_off  # measured 0, 0.17, 0.23 mm
    # measured 5.52 (rows), 5.68 (jittered) and 5.70 mm (decimated): the geodesic leaves the
    # crest for the flat top
    assert off_crest(geodesic_through(mesh, picks)).max() * 1e3 > geodesic_off
    path = ridge_through(mesh, picks, RADIUS)
    assert off_crest(path).max() * 1e3 < ridge_off  # measured 0.002, 0.28 and 0.23 mm
    # and it runs the way the crest does, as long as the crest arc between the picks (to 5e-4)
    turn = np.ptp(plan_angle(mesh.vertices[picks]))
    assert arc_length(path)[-1] == pytest.approx(CREST[0] * turn, rel=0.003)


@pytest.mark.parametrize("name", list(KNOWN))
def test_the_ridge_path_passes_through_each_pick_exactly_in_order(
    counter_tops: dict[str, Mesh], name: str
) -> None:
    mesh = counter_tops[name]
    picks = crest_picks(mesh)
    path = ridge_through(mesh, picks, RADIUS)
    rows = [np.flatnonzero((path == mesh.vertices[v]).all(axis=1)) for v in picks]
    assert [len(r) for r in rows] == [1, 1, 1]
    assert rows[0][0] == 0 < rows[1][0] < rows[2][0] == len(path) - 1
    # each join between the segments once, and every point on the surface
    assert np.linalg.norm(np.diff(path, axis=0), axis=1).min() > 0
    on = mesh.closest_points(path)
    assert np.linalg.norm(on.points - path, axis=1).max() < 1e-9


def test_from_a_pick_on_no_edge_the_ridge_path_is_the_geodesic(
    counter_tops: dict[str, Mesh],
) -> None:
    mesh = counter_tops["rows"]
    first, middle, last = crest_picks(mesh)
    # a vertex on the flat top, 30 mm in from the crest at the first pick's plan angle
    inward = mesh.vertices[first] * (1 - 0.03 / CREST[0])
    inward[2] = 0.0
    flat = int(np.argmin(np.linalg.norm(mesh.vertices - inward, axis=1)))
    path = ridge_through(mesh, [flat, middle, last], RADIUS)
    geodesic = geodesic_through(mesh, [flat, middle])
    np.testing.assert_array_equal(path[: len(geodesic)], geodesic)
    assert off_crest(path[len(geodesic) :]).max() < 5e-5
    np.testing.assert_array_equal(
        ridge_through(plane_grid(0.1, 50), [160, 2273], RADIUS),
        geodesic_through(plane_grid(0.1, 50), [160, 2273]),
    )


def _two_grids() -> Mesh:
    """Two flat grids side by side, not joined: 121 vertices each."""
    grid = plane_grid(0.1, 10)
    n = len(grid.vertices)
    return Mesh(
        np.vstack([grid.vertices, grid.vertices + np.array([0.5, 0.0, 0.0])]),
        np.vstack([grid.faces, grid.faces + n]),
    )


@pytest.mark.parametrize(
    ("picks", "needle"),
    [
        ([], "at least two picked vertices, got 0"),
        ([5], "at least two picked vertices, got 1"),
        ([0, 242], r"picked vertex 1 \(id 242\) is out of range: .* 0\.\.241"),
        ([-1, 5], r"picked vertex 0 \(id -1\) is out of range"),
        ([3, 9, 9, 20], r"picked vertex 2 \(id 9\) repeats the vertex before it"),
        ([2, 7, 130], r"picked vertices 1 \(id 7\) and 2 \(id 130\) lie on different"),
    ],
    ids=["none", "one", "out-of-range", "negative", "repeated", "different-components"],
)
def test_bad_picks_are_refused_with_the_geodesics_message(picks: list[int], needle: str) -> None:
    mesh = _two_grids()
    with pytest.raises(ConfigError, match=needle) as geodesic:
        geodesic_through(mesh, picks)
    with pytest.raises(ConfigError) as ridge:
        ridge_through(mesh, picks, RADIUS)
    assert str(ridge.value) == str(geodesic.value)


def test_a_fit_radius_that_is_not_positive_is_refused() -> None:
    with pytest.raises(ConfigError, match=r"fit radius of a ridge path must be positive: 0\.0"):
        ridge_through(plane_grid(0.1, 10), [3, 9], 0.0)
