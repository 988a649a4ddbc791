"""The features of a demonstration do not depend on where the world is placed.

A stroke along a rounded edge is run through segment -> project -> trial_features twice: as
recorded, and after a rigid motion M of the mesh and the tool poses together (which is what
moving the object, its calibration and the demonstrations together amounts to). xi, kappa,
phi and s must agree and the contact frames must move with M. The full chain from raw tracking
poses through the calibration is checked the same way, and so is re-placing the tracking
system.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
import pytest
from numpy.typing import NDArray

from prosip.dataset.features import trial_features
from prosip.dataset.filtering import FilterConfig, filter_trajectory
from prosip.dataset.projection import ProjectionConfig, project
from prosip.dataset.segmentation import SegmentationConfig, segment
from prosip.dataset.transform import tool_in_object
from prosip.geometry.rotations import invert_transform, pq_from_transform
from prosip.tables.columns import XI_COLUMNS, pose_columns
from prosip.tables.poses import poses_from_table
from tests.dataset.shapes import (
    EdgeSpec,
    edge_trial,
    random_transforms,
    raw_table,
    rounded_edge,
    tool_table,
)
from tests.scene import Scene

FloatArray = NDArray[np.float64]
HALF_WIDTH = 0.03
"""The sponge's half-width [m] the tool-scaled curvatures are measured with."""
RATE = 200.0
RAW_RATE = 400.0
SPEC = EdgeSpec()
MOTIONS = random_transforms(np.random.default_rng(2024), 4, scale=0.5)


@dataclass(frozen=True)
class Run:
    segmented: pd.DataFrame
    features: pd.DataFrame


def run(tool: pd.DataFrame, world: Scene) -> Run:
    segmented = segment(tool, world.mesh, RATE, SegmentationConfig())
    projected = project(segmented, world.mesh, ProjectionConfig())
    return Run(segmented, trial_features(projected, world.mesh, world.curvature, HALF_WIDTH))


def assert_same_features(a: Run, b: Run, M: FloatArray) -> None:
    """b is a run in the world moved by M: equal features, contact frames moved by M."""
    np.testing.assert_array_equal(a.segmented["phase"], b.segmented["phase"])
    np.testing.assert_allclose(a.segmented["distance"], b.segmented["distance"], atol=1e-9)
    fa, fb = a.features, b.features
    np.testing.assert_array_equal(fa["sample"], fb["sample"])
    np.testing.assert_allclose(fa[list(XI_COLUMNS)], fb[list(XI_COLUMNS)], rtol=0, atol=1e-6)
    for column in ("kappa1", "kappa2", "phi", "s"):
        np.testing.assert_allclose(fa[column], fb[column], rtol=0, atol=1e-6, err_msg=column)
    np.testing.assert_allclose(
        M @ poses_from_table(fa, "eta"), poses_from_table(fb, "eta"), rtol=0, atol=1e-6
    )


@pytest.fixture(scope="module")
def home() -> Scene:
    return Scene.of(rounded_edge(SPEC))


@pytest.fixture(scope="module")
def stroke() -> FloatArray:
    return edge_trial(SPEC, RATE)


def test_the_stroke_presses_once_along_the_fillet(home: Scene, stroke: FloatArray) -> None:
    out = run(tool_table(stroke, RATE), home).features
    assert set(out["phase"]) == {0} and 0.5 * len(stroke) < len(out) < 0.9 * len(stroke)
    eta = out[pose_columns("eta")[:3]].to_numpy()
    from_axis = np.linalg.norm(eta[:, 1:] - SPEC.axis, axis=1)
    np.testing.assert_allclose(from_axis, SPEC.radius, atol=1e-4)  # on the fillet
    # The path runs along the edge while drifting across it (the tilt swings): phi, measured
    # from the direction around the fillet, is the path's angle to it.
    beta = np.arctan2(eta[:, 2] - SPEC.axis[1], eta[:, 1] - SPEC.axis[0])
    drift = np.gradient(SPEC.radius * beta)
    phi = np.arctan2(np.abs(np.gradient(eta[:, 0])), np.abs(drift))
    inner = slice(10, -10)  # the tangent window is clipped at the ends
    np.testing.assert_allclose(np.rad2deg(out["phi"])[inner], np.rad2deg(phi)[inner], atol=2.0)
    assert np.rad2deg(out["phi"]).min() < 85.0
    assert out["q_z"].min() > np.sin(np.deg2rad(2.0))  # yawed
    assert out["d_z"].max() > 0.0015  # pressed


@pytest.mark.parametrize("M", MOTIONS, ids=[f"motion{k}" for k in range(len(MOTIONS))])
def test_curvature_of_a_smooth_mesh_is_invariant_to_a_rigid_motion(
    home: Scene, M: FloatArray
) -> None:
    moved = home.moved(M).curvature
    np.testing.assert_allclose(moved.k_max, home.curvature.k_max, rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(moved.k_min, home.curvature.k_min, rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(moved.bounds, home.curvature.bounds, rtol=1e-9)


@pytest.mark.parametrize("M", MOTIONS, ids=[f"motion{k}" for k in range(len(MOTIONS))])
def test_features_are_invariant_to_a_rigid_motion_of_object_and_demonstration(
    home: Scene, stroke: FloatArray, M: FloatArray
) -> None:
    here = run(tool_table(stroke, RATE), home)
    there = run(tool_table(M @ stroke, RATE), home.moved(M))
    assert_same_features(here, there, M)


# The full chain: raw rigid-body poses in a tracking frame, the calibration T_object_tracking
# and the tool geometry T_body_tool.
T_OBJECT_TRACKING, T_BODY_TOOL = random_transforms(np.random.default_rng(77), 2, scale=0.8)
T_BODY_TOOL[:3, 3] *= 0.1 / np.linalg.norm(T_BODY_TOOL[:3, 3])  # TCP 10 cm from the markers


def recording(T_object_tool: FloatArray, T_object_tracking: FloatArray) -> pd.DataFrame:
    """The raw export of the rigid body that puts the TCP at ``T_object_tool``, with a gap."""
    body = invert_transform(T_object_tracking) @ T_object_tool @ invert_transform(T_BODY_TOOL)
    p, q = pq_from_transform(body)
    valid = np.ones(len(body), dtype=bool)
    valid[300:310] = False
    return raw_table(np.arange(len(body)) / RAW_RATE, p, q, valid)


def through_the_chain(raw: pd.DataFrame, T_object_tracking: FloatArray, world: Scene) -> Run:
    filtered = filter_trajectory(raw, RAW_RATE, FilterConfig(target_rate_hz=RATE))
    return run(tool_in_object(filtered, T_object_tracking, T_BODY_TOOL), world)


@pytest.fixture(scope="module")
def raw_stroke() -> FloatArray:
    return edge_trial(SPEC, RAW_RATE)


def test_the_chain_gives_the_same_features_when_the_whole_world_moves(
    home: Scene, raw_stroke: FloatArray
) -> None:
    M = MOTIONS[1]
    raw = recording(raw_stroke, T_OBJECT_TRACKING)
    here = through_the_chain(raw, T_OBJECT_TRACKING, home)
    there = through_the_chain(raw, M @ T_OBJECT_TRACKING, home.moved(M))
    assert_same_features(here, there, M)


def test_the_chain_gives_the_same_features_when_the_tracking_system_is_placed_elsewhere(
    home: Scene, raw_stroke: FloatArray
) -> None:
    N = random_transforms(np.random.default_rng(5), 1, scale=2.0)[0]  # new tracking frame
    here = through_the_chain(recording(raw_stroke, T_OBJECT_TRACKING), T_OBJECT_TRACKING, home)
    elsewhere = T_OBJECT_TRACKING @ invert_transform(N)
    there = through_the_chain(recording(raw_stroke, elsewhere), elsewhere, home)
    assert_same_features(here, there, np.eye(4))
