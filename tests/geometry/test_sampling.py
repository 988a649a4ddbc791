"""Area-uniform samples of a mesh, and their thinning: the area is kept, the density is set by
the spacing alone, and a moved mesh gives the moved samples."""

from __future__ import annotations

import numpy as np
import pytest

from prosip.errors import MeshError
from prosip.geometry.mesh import Mesh
from prosip.geometry.rotations import transform_points
from prosip.geometry.sampling import area_samples, thinned
from tests.dataset.shapes import plane_grid, random_transforms, sphere

SPACING = 0.004


@pytest.mark.parametrize("cells", [2, 100])  # faces 71 mm and 1.4 mm long
def test_samples_keep_the_area_and_thinning_sets_their_density(cells: int) -> None:
    mesh = plane_grid(0.1, cells)  # 0.2 m x 0.2 m
    samples = area_samples(mesh, SPACING)
    assert samples.areas.sum() == pytest.approx(0.04, rel=1e-12)
    assert np.abs(samples.points[:, 2]).max() == 0.0
    thin = thinned(samples, SPACING)
    assert thin.areas.sum() == pytest.approx(0.04, rel=1e-12)
    # One sample per 20-40 mm^2 on the coarse and on the fine grid alike.
    per_sample = 0.04 / len(thin.points)
    assert 1.2 * SPACING**2 < per_sample < 2.5 * SPACING**2


def test_a_sliver_gets_samples_along_its_length_not_its_square() -> None:
    sliver = Mesh(np.array([[0.0, 0, 0], [0.2, 0, 0], [0.1, 0.001, 0]]), np.array([[0, 1, 2]]))
    samples = area_samples(sliver, SPACING)
    # a few per 4 mm of its 0.2 m, not (0.2 m / 4 mm)^2 = 2500 as a grid over its edges would
    assert 50 <= len(samples.points) <= 600


def test_thinning_a_moved_mesh_gives_the_moved_samples() -> None:
    # jittered: a regular sphere has many samples exactly one spacing apart, a tie that rounding
    # breaks either way
    rng = np.random.default_rng(8)
    regular = sphere(0.05)
    mesh = Mesh(regular.vertices + rng.normal(0.0, 1e-4, regular.vertices.shape), regular.faces)
    M = random_transforms(np.random.default_rng(3), 1, scale=0.5)[0]
    moved = Mesh(transform_points(M, mesh.vertices), mesh.faces)
    here, there = (thinned(area_samples(m, SPACING), SPACING) for m in (mesh, moved))
    np.testing.assert_allclose(transform_points(M, here.points), there.points, atol=1e-12)
    np.testing.assert_allclose(here.areas, there.areas, rtol=1e-12)


def test_a_spacing_that_makes_too_many_samples_is_refused() -> None:
    with pytest.raises(MeshError, match="is it in metres"):
        area_samples(plane_grid(100.0, 2), 0.001)
