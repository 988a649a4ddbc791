"""The simulated person reacts to the physical edge under the sponge, and keeps reacting over
every sharpness the demo objects have: a constant motion cannot match it."""

from __future__ import annotations

import dataclasses

import numpy as np

from prosip.geometry.pressing import Foam, pressing_force, surface_offsets
from prosip.synth.demonstrator import Lab, sponge_on_path, true_curvature
from prosip.synth.policy import (
    FORCE_RANGE,
    SERIES,
    edge_response,
    edge_sharpness,
    policy_force,
    policy_xi,
)
from prosip.tables.xi import transform_from_xi
from tests.dataset.shapes import cylinder

ALONG = np.array([[0.0, 1.0]])  # the maximum principal direction across the path (phi = 90 deg)


def test_the_response_grows_over_every_sharpness_of_the_demo_objects() -> None:
    c = np.linspace(0.0, 4.0, 401)
    slope = np.diff(edge_response(c)) / np.diff(c)
    assert np.all(slope > 0.25) and edge_response(np.zeros(1))[0] == 0.0


def test_a_sharper_edge_is_pressed_lighter_pushed_further_and_turned_more() -> None:
    style = SERIES[0]
    blunt, sharp = (policy_xi(np.array([c]), ALONG, style)[0] for c in (1.1, 2.3))
    flat, blunt_force, sharp_force = policy_force(np.array([0.0, 1.1, 2.3]))
    assert flat == 20.0 and flat > blunt_force + 4.0 > sharp_force + 5.0  # [N]
    assert sharp[1] > blunt[1] + 0.001  # further across the edge [m]
    assert 2 * np.arcsin(sharp[5]) > 2 * np.arcsin(blunt[5]) + np.deg2rad(2.0)


def test_crossing_an_edge_obliquely_turns_the_sponge_further() -> None:
    oblique = np.array([[np.cos(np.pi / 4), np.sin(np.pi / 4)]])
    across = policy_xi(np.array([2.0]), ALONG, SERIES[0])[0]
    slanted = policy_xi(np.array([2.0]), oblique, SERIES[0])[0]
    assert np.rad2deg(2 * np.arcsin(slanted[5]) - 2 * np.arcsin(across[5])) > 4.0


def test_sharpness_is_the_curvature_times_the_sponge_half_width() -> None:
    np.testing.assert_allclose(edge_sharpness(np.array([50.0, -20.0]), 0.03), [1.5, 0.0])


def test_the_person_feels_the_physical_edge_not_the_objects_normalisation() -> None:
    """The same tube gives the same motion whatever else the object has: a sharp crease
    elsewhere changes the object's curvature range (the paper's normalisation) but not xi."""
    tube = cylinder()
    curvature = true_curvature(tube, 0.03)
    creased = dataclasses.replace(
        curvature, k_max=np.where(np.arange(len(tube.vertices)) == 0, 1e4, curvature.k_max)
    )
    assert creased.bounds[1] > 10 * curvature.bounds[1]
    line = tube.vertices[(np.abs(tube.vertices[:, 1]) < 1e-9) & (tube.vertices[:, 2] > 0.0)]
    surface = tube.closest_points(line[np.argsort(line[:, 0])][20:80])  # along the axis, on top
    foam = Lab().foam
    _, plain, force = sponge_on_path(tube, curvature, surface, SERIES[0], foam)
    _, with_crease, _ = sponge_on_path(tube, creased, surface, SERIES[0], foam)
    np.testing.assert_array_equal(plain, with_crease)
    narrow_foam = Foam((0.09, 0.04, 0.03), foam.modulus)
    _, _, narrower = sponge_on_path(tube, curvature, surface, SERIES[0], narrow_foam)
    assert np.all(narrower > force + 1.0)  # a narrower sponge feels a blunter edge [N]


def test_the_sponge_sinks_as_deep_as_its_foam_needs_for_the_persons_force() -> None:
    """Pressing depth and force are one physics: the foam under the face at the pose the
    person chose pushes back with the force they meant, within the person's range."""
    tube = cylinder()
    curvature = true_curvature(tube, 0.03)
    line = tube.vertices[(np.abs(tube.vertices[:, 1]) < 1e-9) & (tube.vertices[:, 2] > 0.0)]
    surface = tube.closest_points(line[np.argsort(line[:, 0])][20:80])
    foam = Lab().foam
    T_oc, xi, force = sponge_on_path(tube, curvature, surface, SERIES[0], foam)
    pressed = pressing_force(surface_offsets(tube, T_oc @ transform_from_xi(xi), foam), foam)
    np.testing.assert_allclose(pressed, force, rtol=1e-6)
    assert FORCE_RANGE[0] <= force.min() and force.max() <= FORCE_RANGE[1]
    assert np.all(xi[:, 2] > 0.001)  # over a tube the face sinks millimetres, not microns
