"""Properties of the generated motions over hypothesis-drawn placements and speeds.

A ProSIP is trained once per module on the synthetic demonstrations of
:mod:`tests.model.synthetic_demos` and conditioned on a path on a coarse copy of the
training sink, zigzagging across its front-edge fillet (whose radius changes along the edge).

(a) Moving the path's object by a rigid transform M (the mesh, and the picked path with it)
    leaves the path's features, and so xi and its variances, unchanged, and moves the tool
    poses in the object frame by M: ``T_object_tool' = M @ T_object_tool``.
(b) A model trained on the same demonstrations sampled at another speed (a time warp of
    every trial) gives the same conditioned mean: the model is indexed by the features, not by
    time. The time-indexed ProMP baseline, trained on the same two sets, does not.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.typing import NDArray

from prosip.dataset.annotation import path_table
from prosip.dataset.projection import ProjectionConfig
from prosip.geometry.mesh import Mesh
from prosip.geometry.rotations import transform_points
from prosip.model.aggregation import Motion, generate
from prosip.model.prosip import ProSIPModel, train
from prosip.synth.sink import SINK_A, make_sink, sink_profile, sink_surface_point
from prosip.tables.columns import XI_COLUMNS
from prosip.tables.poses import poses_from_table
from prosip.tables.xi import motion_table
from tests.model.synthetic_demos import FAST, synthetic_frame
from tests.model.synthetic_demos import path_table as edge_path
from tests.properties import DETERMINISTIC, rigid_transforms
from tests.scene import Scene, front_of

FloatArray = NDArray[np.float64]
Warp = Callable[[FloatArray], FloatArray]

SINK = dataclasses.replace(SINK_A, n_theta=160, fine_spacing=0.002, coarse_spacing=0.015)
"""The training sink, meshed coarsely (26k faces; its front, :func:`front_of`, 5.6k)."""

HALF_WIDTH = 0.03
"""The sponge's half-width [m] the tool-scaled curvatures are measured with."""

SEED = 5
"""Of the synthetic demonstrations."""


def front_edge_points(n: int = 600) -> FloatArray:
    """(n, 3) a zigzag across the sink's front-edge fillet in O [m]: five crossings, between
    15 % and 85 % of the fillet, over 30 deg of the edge, so that the path runs at about 0.8 rad
    to the principal direction, where the demonstrations' phi lies, and kappa varies."""
    u = np.linspace(0.0, 1.0, n)
    triangle = 1.0 - np.abs((5.0 * u) % 2.0 - 1.0)
    v0, v1 = sink_profile(SINK).parts["front_edge"]
    across = 0.15 + 0.7 * triangle
    theta = -np.pi / 2 + np.deg2rad(15.0) * (2 * u - 1)
    return sink_surface_point(SINK, theta, v0 + across * (v1 - v0))


def path_on(scene: Scene, points: FloatArray) -> pd.DataFrame:
    """The path table of ``points`` on the scene's object, as ``prosip annotate`` makes it."""
    window = ProjectionConfig().tangent_window
    return path_table(scene.mesh, scene.curvature, points, 0.002, window, HALF_WIDTH)


def variances(motion: Motion) -> FloatArray:
    """(N_p, 6) the diagonal of the motion's covariance of xi."""
    return np.diagonal(motion.cov, axis1=1, axis2=2)


@pytest.fixture(scope="module")
def model() -> ProSIPModel:
    """A ProSIP of two series of three trials, trained in a fraction of a second."""
    return train(synthetic_frame(seed=SEED), FAST)


@pytest.fixture(scope="module")
def home() -> Scene:
    """The front of the coarse training sink in its own object frame."""
    return Scene.of(front_of(Mesh(*make_sink(SINK))))


@pytest.fixture(scope="module")
def path(home: Scene) -> pd.DataFrame:
    """The path table along the front edge, in the home frame."""
    return path_on(home, front_edge_points())


@pytest.fixture(scope="module")
def motion(model: ProSIPModel, path: pd.DataFrame) -> Motion:
    """The motion generated on the path in the home frame."""
    return generate(model, path)


def test_the_path_varies_the_features_within_the_models_training_range(
    path: pd.DataFrame, motion: Motion
) -> None:
    # Otherwise the invariances below would hold for a constant motion. The sponge meets the
    # same edge wherever across it the zigzag runs, so the curvature varies with the fillet's
    # radius along the edge: by 0.07 of the object's range (measured).
    assert len(path) > 60
    mean_curvature = path[["kappa1", "kappa2"]].mean(axis=1)
    assert np.ptp(mean_curvature) > 0.05 and np.ptp(path["phi"]) > 0.5
    assert motion.in_range.any(axis=1).mean() > 0.7
    assert np.ptp(motion.xi, axis=0).min() > 5e-4


# (a) A rigid motion of the path's object.
#
# The path's features come from the moved mesh's curvature (libigl, float64) at closest points
# (picked by Open3D in float32 but decided again in float64 near edges): they agree to 1e-9 at
# worst (measured: 2e-13). xi changes by less than 1 per unit feature (measured: 0.28), so xi
# and the sub-model weights to 1e-9 [m, -], the variances to 1e-8 relative, and the tool poses,
# composed from the contact frames that move with M, to 1e-9 [m, -] (measured: 1e-13).
ATOL = 1e-9


@settings(DETERMINISTIC, max_examples=8)
@given(M=rigid_transforms())
def test_motions_are_invariant_to_a_rigid_motion_of_the_paths_object(
    model: ProSIPModel, home: Scene, path: pd.DataFrame, motion: Motion, M: FloatArray
) -> None:
    moved_path = path_on(home.moved(M), transform_points(M, front_edge_points()))
    moved = generate(model, moved_path)
    np.testing.assert_allclose(moved.xi, motion.xi, rtol=0, atol=ATOL)
    np.testing.assert_allclose(variances(moved), variances(motion), rtol=1e-8, atol=0)
    np.testing.assert_allclose(moved.weights, motion.weights, rtol=0, atol=ATOL)
    here = motion_table(path, motion.xi, motion.cov)
    there = motion_table(moved_path, moved.xi, moved.cov)
    np.testing.assert_allclose(
        poses_from_table(there, "tool"), M @ poses_from_table(here, "tool"), rtol=0, atol=ATOL
    )
    var_columns = [f"var_{c}" for c in XI_COLUMNS]
    np.testing.assert_allclose(there[var_columns], here[var_columns], rtol=1e-8, atol=0)


# (b) The speed of the training demonstrations.
#
# A warp u -> u - a (sin(2 pi (u + c)) - sin(2 pi c)) / (2 pi) makes the person move between
# 1 - a and 1 + a times the mean speed along the edge; synthetic_frame then takes each trial's
# samples at the warped positions of the same dense, noisy draw, so the warp only duplicates or
# thins the same samples along the edge. The learned xi(kappa) is then the same up to which
# noisy samples it was fitted to (and the RBF widths, which follow the spread of the features
# in the data). That part is measured by shifting every sample by 1-3 dense steps at the SAME
# speed: the mean moves by up to 0.17 of its own standard deviation (the sqrt of the motion's
# variance); every warp tried (a in 0.05..0.95) moves it by up to 0.24. Tolerance: a third of
# the standard deviation, at every point and component. The ProMP indexed by time moves by 0.67
# (a = 0.6) and 0.97 (a = 0.9) standard deviations: the comparison catches it.
SPEED_SD_FRACTION = 1 / 3


def warp_of(a: float, c: float) -> Warp:
    """u -> u - a (sin(2 pi (u + c)) - sin(2 pi c)) / (2 pi): monotone for a < 1, 0 -> 0 and
    1 -> 1; its speed varies between 1 - a and 1 + a times the mean."""

    def warp(u: FloatArray) -> FloatArray:
        wave = np.sin(2 * np.pi * (u + c)) - np.sin(2 * np.pi * c)
        return np.clip(u - a * wave / (2 * np.pi), 0.0, 1.0)  # clip: rounding at the ends

    return warp


def shift_in_sd(model: ProSIPModel, other: ProSIPModel, path: pd.DataFrame) -> float:
    """The largest change of the aggregated mean xi on ``path`` from ``model`` to ``other``,
    in standard deviations of ``model``'s motion, over points and components."""
    here, there = generate(model, path), generate(other, path)
    return float(np.max(np.abs(there.xi - here.xi) / np.sqrt(variances(here))))


@pytest.fixture(scope="module")
def training_edge() -> pd.DataFrame:
    """A path along the training edge itself (its features, noise-free phi)."""
    return edge_path(50)


@settings(DETERMINISTIC, max_examples=10)
@given(a=st.floats(min_value=0.05, max_value=0.95), c=st.floats(min_value=0.0, max_value=1.0))
def test_motions_are_invariant_to_the_speed_of_the_training_demonstrations(
    model: ProSIPModel, training_edge: pd.DataFrame, a: float, c: float
) -> None:
    warped = train(synthetic_frame(seed=SEED, warp=warp_of(a, c)), FAST)
    assert shift_in_sd(model, warped, training_edge) < SPEED_SD_FRACTION


@pytest.mark.parametrize("a", [0.6, 0.9])
def test_the_speed_comparison_catches_a_model_indexed_by_time(
    training_edge: pd.DataFrame, a: float
) -> None:
    promp = dataclasses.replace(FAST, features="phase")
    uniform, warped = (
        train(synthetic_frame(seed=SEED, warp=warp), promp) for warp in (None, warp_of(a, 0.0))
    )
    assert shift_in_sd(uniform, warped, training_edge) > SPEED_SD_FRACTION
