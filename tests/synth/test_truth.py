"""The truth on a new path: the person's own sponge on it, and what of the band it cleans."""

from __future__ import annotations

import numpy as np

from prosip.synth.demonstrator import Lab, true_curvature
from prosip.synth.policy import SERIES
from prosip.synth.truth import person_band_cleaned, person_on_path, true_xi
from tests.dataset.shapes import cylinder, plane_grid


def _along_x(top: float) -> np.ndarray:
    """(n, 3) a straight path along x at y = 0, on the surface at height ``top``."""
    x = np.arange(-0.06, 0.06, 0.001)
    return np.column_stack([x, np.zeros_like(x), np.full_like(x, top)])


def test_the_person_cleans_the_sponge_band_of_a_plate_and_only_a_strip_of_a_tube() -> None:
    foam = Lab().foam
    plate = plane_grid(0.15, 60)
    tube = cylinder()
    fractions = []
    for mesh in (plate, tube):
        top = float(mesh.vertices[:, 2].max())
        path = mesh.closest_points(_along_x(top)).points
        person = person_on_path(mesh, true_curvature(mesh, 0.03), path, SERIES[0], foam)
        fractions.append(person_band_cleaned(person, mesh, path, foam))
    # flat: every column presses (measured 1.0); round (r = 20 mm): the person's 5-25 N
    # presses a strip along the crest (measured 0.52)
    assert fractions[0] > 0.97
    assert 0.1 < fractions[1] < 0.8


def test_true_xi_is_the_persons_recording_seen_through_the_dataset_stages() -> None:
    tube = cylinder()
    top = float(tube.vertices[:, 2].max())
    path = tube.closest_points(_along_x(top)).points
    curvature = true_curvature(tube, 0.03)
    xi, force = true_xi(tube, curvature, path, SERIES[0], Lab().foam)
    person = person_on_path(tube, curvature, path, SERIES[0], Lab().foam)
    assert xi.shape == (len(path), 6) and force.shape == (len(path),)
    # the recorded force, read back at the path's points
    np.testing.assert_allclose(np.median(force), np.median(person.force), rtol=0.02)
