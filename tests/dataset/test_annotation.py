"""New surface paths as tables with the dataset's frames and features."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy.spatial import cKDTree

from prosip.dataset.annotation import path_table
from prosip.dataset.projection import ProjectionConfig
from prosip.errors import ConfigError
from prosip.geometry.curvature import Curvature, SurfaceConfig, principal_curvatures
from prosip.geometry.mesh import Mesh
from prosip.synth.world import TRAINING_OBJECT, World
from tests.dataset.shapes import plane_grid

HALF_WIDTH = 0.03
"""The sponge's half-width [m] the tool-scaled curvatures are measured with."""

WINDOW = ProjectionConfig().tangent_window


def test_features_on_a_path_retracing_a_demonstration_match_the_dataset(
    small_world: World, small_reference: pd.DataFrame
) -> None:
    mesh = Mesh(*small_world.objects[TRAINING_OBJECT])
    curvature = principal_curvatures(mesh, SurfaceConfig(), HALF_WIDTH)
    trial = small_reference[small_reference["series"] == small_reference["series"].iloc[0]]
    contact = trial[["eta_px", "eta_py", "eta_pz"]].to_numpy()
    table = path_table(mesh, curvature, contact, 0.001, WINDOW, HALF_WIDTH)
    _, nearest = cKDTree(contact).query(table[["eta_px", "eta_py", "eta_pz"]].to_numpy())
    inner = slice(10, -10)  # the tangent window is clipped at the ends
    for column, tolerance in (("kappa1", 0.01), ("kappa2", 0.01), ("phi", np.deg2rad(3.0))):
        difference = np.abs(table[column].to_numpy() - trial[column].to_numpy()[nearest])[inner]
        assert np.median(difference) < tolerance / 3, column
        assert np.percentile(difference, 95) < tolerance, column


def test_path_table_points_are_evenly_spaced_on_the_surface_with_s_from_0_to_1() -> None:
    mesh = plane_grid()
    line = np.column_stack([np.linspace(-0.05, 0.05, 7), np.zeros(7), np.zeros(7)])
    curvature = principal_curvatures(mesh, SurfaceConfig(), HALF_WIDTH)
    # A plane has no curvature range to normalise by: give it one, so features are defined.
    ramp = np.linspace(0.0, 1.0, len(curvature.k_max))
    curvature = Curvature(ramp, curvature.k_min, curvature.d_max, curvature.d_min)
    table = path_table(mesh, curvature, line, 0.002, WINDOW, HALF_WIDTH)
    steps = np.diff(table["eta_px"].to_numpy())
    np.testing.assert_allclose(steps, 0.002, atol=1e-12)
    assert table["s"].iloc[0] == 0.0 and table["s"].iloc[-1] == 1.0
    np.testing.assert_allclose(table["eta_pz"], 0.0, atol=1e-12)
    # C's x is the path direction, its z points into the object (down).
    np.testing.assert_allclose(
        table[["eta_qw", "eta_qx", "eta_qy", "eta_qz"]].iloc[5].abs(), [0, 1, 0, 0], atol=1e-9
    )


def test_a_path_shorter_than_the_tangent_window_is_refused() -> None:
    mesh = plane_grid()
    short = np.array([[0.0, 0.0, 0.0], [0.002, 0.0, 0.0]])
    with pytest.raises(ConfigError, match="shorter than the tangent window"):
        path_table(
            mesh,
            principal_curvatures(mesh, SurfaceConfig(), HALF_WIDTH),
            short,
            0.001,
            WINDOW,
            HALF_WIDTH,
        )
