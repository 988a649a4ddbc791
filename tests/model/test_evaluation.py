"""Leave-one-trial-out scores of every method the registry marks as scored held out."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from prosip.errors import ModelError
from prosip.model.aggregation import generate
from prosip.model.baselines import (
    fit_constant,
    fit_kernel_regression,
    fit_promp,
    predict_constant,
    predict_kernel_regression,
)
from prosip.model.data import XI_COLUMNS
from prosip.model.evaluation import EvaluationConfig, per_series, score
from prosip.model.held_out import leave_one_trial_out
from prosip.model.methods import METHODS
from prosip.model.prosip import train
from tests.model.synthetic_demos import FAST, synthetic_frame

SPEEDS = (
    lambda u: u,
    lambda u: u**2,
    lambda u: np.sqrt(u),
    lambda u: 0.5 - 0.5 * np.cos(np.pi * u),
)


@pytest.fixture(scope="module")
def varied_speeds() -> pd.DataFrame:
    """Two series of four trials, each trial demonstrated with a different speed profile."""
    tables = [
        synthetic_frame(seed=10 + j, trials_per_series=(1, 1), n_points=90, warp=speed).assign(
            trial=f"T{j + 1}"
        )
        for j, speed in enumerate(SPEEDS)
    ]
    return pd.concat(tables, ignore_index=True)


@pytest.fixture(scope="module")
def table(varied_speeds: pd.DataFrame) -> pd.DataFrame:
    """The held-out scores on the varied-speed trials."""
    return leave_one_trial_out(varied_speeds, FAST, EvaluationConfig(point_stride=3))


def held_row(table: pd.DataFrame, series: str, trial: str) -> pd.Series:
    """Rows of the table that hold out the given trial."""
    return (table["series"] == series) & (table["trial"] == trial)


def test_every_trial_is_scored_for_every_held_out_method_in_registry_order(
    table: pd.DataFrame,
) -> None:
    held_out = ["prosip", "promp_time", "kernel_regression", "constant"]
    assert [name for name, method in METHODS.items() if method.held_out] == held_out
    assert len(table) == 4 * 8
    assert list(table["method"].iloc[:4]) == held_out
    assert (table["n_points"] == 30).all()
    scores = table[["log_lik", "rmse_xi", "rmse_d", "rmse_q"]].to_numpy()
    assert np.isfinite(scores).all()
    assert (table[["rmse_xi", "rmse_d", "rmse_q"]] > 0).all().all()


def test_a_row_scores_the_models_trained_without_its_trial(
    varied_speeds: pd.DataFrame, table: pd.DataFrame
) -> None:
    held = (varied_speeds["series"] == "S2") & (varied_speeds["trial"] == "T3")
    rest, test = varied_speeds[~held], varied_speeds[held].iloc[::3]
    truth = test[list(XI_COLUMNS)].to_numpy()
    motions = {
        "prosip": generate(train(rest, FAST), test, observation_noise=True),
        "promp_time": generate(fit_promp(rest, FAST), test, observation_noise=True),
    }
    for method, motion in motions.items():
        row = table[(table["method"] == method) & held_row(table, "S2", "T3")].iloc[0]
        expected = score(truth, motion.xi, motion.cov)
        # the sub-models taken are the same (the table has no force: rmse_f_n is NaN in both)
        assert row[list(expected)].to_dict() == pytest.approx(expected, rel=0, nan_ok=True)
    predictions = {
        "kernel_regression": predict_kernel_regression(
            fit_kernel_regression(rest, FAST.feature_map), test
        ),
        "constant": predict_constant(fit_constant(rest, "S2"), len(test)),
    }
    for method, prediction in predictions.items():
        row = table[(table["method"] == method) & held_row(table, "S2", "T3")].iloc[0]
        expected = score(truth, prediction.xi, prediction.cov)
        assert row[list(expected)].to_dict() == pytest.approx(expected, rel=1e-12, nan_ok=True)


def test_per_series_pools_points_not_trials() -> None:
    rows = pd.DataFrame(
        {
            "method": ["prosip", "prosip"],
            "series": ["S1", "S1"],
            "trial": ["T1", "T2"],
            "n_points": [10, 30],
            "log_lik": [1.0, 3.0],
            "rmse_xi": [1.0, 2.0],
            "rmse_d": [0.0, 2.0],
            "rmse_q": [2.0, 0.0],
        }
    )
    pooled = per_series(rows).iloc[0]
    assert (pooled["n_trials"], pooled["n_points"]) == (2, 40)
    assert pooled["log_lik"] == pytest.approx(2.5)
    assert pooled["rmse_xi"] == pytest.approx(np.sqrt((10 * 1 + 30 * 4) / 40))
    assert pooled["rmse_d"] == pytest.approx(np.sqrt(30 * 4 / 40))


def test_score_is_the_gaussian_log_density_and_the_rms_errors() -> None:
    truth = np.zeros((2, 6))
    xi = np.array([[0.1, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0.2]])
    result = score(truth, xi, np.broadcast_to(np.eye(6), (2, 6, 6)))
    assert result["rmse_d"] == pytest.approx(np.sqrt(0.01 / 6))
    assert result["rmse_q"] == pytest.approx(np.sqrt(0.04 / 6))
    assert result["log_lik"] == pytest.approx(-3 * np.log(2 * np.pi) - 0.25 * (0.01 + 0.04))


def test_series_with_fewer_than_three_trials_are_a_model_error() -> None:
    with pytest.raises(ModelError, match=r"series 'S1' \(2\), 'S2' \(2\) have fewer than 3"):
        leave_one_trial_out(
            synthetic_frame(seed=1, trials_per_series=(2, 2)),
            FAST,
            EvaluationConfig(point_stride=1),
        )
