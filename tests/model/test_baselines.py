"""Baselines: the time-indexed ProMP and kernel regression, against ProSIP's time independence."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pandas as pd
import pytest

from prosip.errors import ConfigError, ModelError
from prosip.model.aggregation import generate
from prosip.model.baselines import (
    KernelConfig,
    fit_constant,
    fit_kernel_regression,
    fit_promp,
    predict_constant,
    predict_kernel_regression,
)
from prosip.model.config import ModelConfig
from prosip.model.data import XI_COLUMNS
from prosip.model.prosip import ProSIPModel, train
from tests.model.synthetic_demos import FAST, edge_curvatures, path_table, policy, synthetic_frame


def slow_start(u: np.ndarray) -> np.ndarray:
    """A speed profile: arc length s = u^2 at normalised time u (slow first, fast at the end)."""
    return u**2


def test_prosip_is_time_independent_while_the_time_indexed_promp_is_not() -> None:
    uniform = synthetic_frame(seed=1, trials_per_series=(4, 4), n_points=150)
    warped = synthetic_frame(seed=1, trials_per_series=(4, 4), n_points=150, warp=slow_start)
    path = path_table(60)
    spread = uniform[list(XI_COLUMNS)].std().to_numpy()

    def change(fit: Callable[[pd.DataFrame, ModelConfig], ProSIPModel]) -> np.ndarray:
        """Largest change of the generated xi between the two speeds, per component / spread."""
        before, after = (generate(fit(frame, FAST), path).xi for frame in (uniform, warped))
        relative: np.ndarray = np.abs(before - after).max(axis=0) / spread
        return relative

    prosip, promp = change(train), change(fit_promp)
    assert prosip.max() < 0.15
    assert promp.max() > 1.0
    assert promp.max() > 8.0 * prosip.max()


def test_the_promp_uses_the_phase_of_each_demonstration() -> None:
    frame = synthetic_frame(seed=2, n_points=60, warp=slow_start)
    model = fit_promp(frame, FAST)
    assert model.config.features == "phase"
    for sub in model.submodels:
        assert sub.summary.feature_names == ("phase",)
        assert (sub.summary.feature_min, sub.summary.feature_max) == ((0.0,), (1.0,))


def test_kernel_regression_follows_the_policy_up_to_the_mean_trial_offset() -> None:
    frame = synthetic_frame(seed=4, trials_per_series=(5,), n_points=200)
    path = path_table(40)
    prediction = predict_kernel_regression(fit_kernel_regression(frame, FAST.feature_map), path)
    xi = frame[list(XI_COLUMNS)].to_numpy()
    offset = np.mean(xi - policy(frame[["kappa1", "kappa2"]].mean(axis=1).to_numpy(), 0)[:, :6], 0)
    truth = policy(edge_curvatures(path["s"].to_numpy()).mean(axis=1), 0)[:, :6] + offset
    error = np.sqrt(np.mean((prediction.xi - truth) ** 2, axis=0))
    assert np.all(error < 0.3 * xi.std(axis=0))
    assert prediction.cov.shape == (40, 6, 6)
    assert np.linalg.eigvalsh(prediction.cov).min() > 0.0


def test_kernel_regression_in_small_blocks_equals_one_block() -> None:
    frame = synthetic_frame(seed=4, trials_per_series=(3,), n_points=100)
    path = path_table(30)
    whole = predict_kernel_regression(fit_kernel_regression(frame, FAST.feature_map), path)
    blocks = fit_kernel_regression(frame, FAST.feature_map, KernelConfig(max_kernel_elements=700))
    pieces = predict_kernel_regression(blocks, path)
    np.testing.assert_allclose(pieces.xi, whole.xi, rtol=1e-12)
    np.testing.assert_allclose(pieces.cov, whole.cov, rtol=1e-9, atol=1e-18)


def test_kernel_regression_far_from_the_data_takes_the_nearest_points() -> None:
    frame = synthetic_frame(seed=4, trials_per_series=(3,), n_points=100)
    far = pd.DataFrame({"kappa1": [40.0], "kappa2": [40.0], "phi": [0.7]})
    prediction = predict_kernel_regression(fit_kernel_regression(frame, FAST.feature_map), far)
    assert np.all(np.isfinite(prediction.xi)) and np.all(np.isfinite(prediction.cov))


def test_kernel_regression_rejects_a_constant_input() -> None:
    frame = synthetic_frame(seed=4, trials_per_series=(3,), n_points=50).assign(phi=0.3)
    with pytest.raises(ModelError, match="input 'phi' is constant"):
        fit_kernel_regression(frame, FAST.feature_map)


def test_the_constant_baseline_is_its_series_mean_xi_everywhere() -> None:
    frame = synthetic_frame(seed=4)
    constant = fit_constant(frame, "S2")
    rows = frame[frame["series"] == "S2"]
    np.testing.assert_allclose(constant.xi, rows[list(XI_COLUMNS)].mean(), rtol=1e-12)
    prediction = predict_constant(constant, 7)
    np.testing.assert_array_equal(prediction.xi, np.tile(constant.xi, (7, 1)))
    assert prediction.cov.shape == (7, 6, 6)
    with pytest.raises(ConfigError, match=r"series 'S9' is not in the table \(has S1, S2\)"):
        fit_constant(frame, "S9")
