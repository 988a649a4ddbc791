"""Held-out evaluation: leave one trial out, predict it from its path, score the prediction.

Each method is trained on all other trials and predicts xi from the held-out trial's features
and context only, as on a new path. Scores per held-out trial:
- ``log_lik``: mean over its points of log N(xi_i | predicted mean, predicted covariance)
  [nats/point], with the covariance of a new observation (ProSIP and ProMP add each
  sub-model's Sigma_y; kernel regression's local covariance holds the noise already);
- ``rmse_xi``, ``rmse_d`` [m], ``rmse_q``: root mean square error of all of xi, of d, of q_vec.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import NDArray
from tqdm import tqdm

from prosip.errors import ModelError
from prosip.model.aggregation import generate
from prosip.model.baselines import (
    KernelConfig,
    fit_kernel_regression,
    fit_promp,
    predict_kernel_regression,
)
from prosip.model.config import ModelConfig
from prosip.model.data import XI_COLUMNS
from prosip.model.linalg import gaussian_logpdf
from prosip.model.prosip import SubModel, train
from prosip.settings import Settings, setting

__all__ = ["METHODS", "EvaluationConfig", "leave_one_trial_out", "per_series", "score"]

FloatArray = NDArray[np.float64]

METHODS: tuple[str, ...] = ("prosip", "promp_time", "kernel_regression")
_RMSE = ["rmse_xi", "rmse_d", "rmse_q"]


@dataclass(frozen=True)
class EvaluationConfig(Settings):
    """Settings of the leave-one-trial-out comparison.

    Attributes:
        point_stride: score every ``point_stride``-th point of the held-out trial; the models
            still train on all points. Kernel regression costs O(n) per scored point.
        kernel: the kernel-regression baseline.
    """

    point_stride: int = setting(10, low=1, doc="score every k-th point of a held-out trial")
    kernel: KernelConfig = setting(factory=KernelConfig, doc="the kernel-regression baseline")


def leave_one_trial_out(
    frame: pd.DataFrame,
    config: ModelConfig | None = None,
    evaluation: EvaluationConfig | None = None,
    *,
    series: str | None = None,
    progress: bool = False,
) -> pd.DataFrame:
    """Hold out every trial in turn (of ``series`` only, if given: the series' parts run in
    parallel and give the rows of the whole) and score the three methods on it.

    Args:
        frame: the feature table (see :mod:`prosip.model.data`).
        config: ProSIP settings (the ProMP uses them with the phase feature).
        evaluation: the point stride and the kernel-regression settings.
        series: hold out the trials of this series only (the others still train).
        progress: show a progress bar over the held-out trials (on stderr).

    Returns:
        one row per method and held-out trial: method, series, trial, n_points, log_lik,
        rmse_xi, rmse_d, rmse_q.

    Raises:
        ModelError: a series has fewer than 3 trials (2 must remain to train on), or the
            table is bad.
    """
    config = config or ModelConfig()
    evaluation = evaluation or EvaluationConfig()
    trials = frame[["series", "trial"]].astype(str).drop_duplicates()
    _require_three_trials(trials)
    if series is not None:
        if series not in set(trials["series"]):
            known = ", ".join(dict.fromkeys(trials["series"]))
            raise ModelError(f"no series {series!r} in the feature table (it has {known})")
        trials = trials[trials["series"] == series]
    rows = []
    trained: dict[str, SubModel] = {}  # the other series' sub-models, trained once
    held_out = tqdm(trials.itertuples(index=False), total=len(trials), disable=not progress)
    for series, trial in held_out:
        held = (frame["series"].astype(str) == series) & (frame["trial"].astype(str) == trial)
        rest, test = frame[~held], frame[held].iloc[:: evaluation.point_stride]
        truth = test[list(XI_COLUMNS)].to_numpy(dtype=float)
        prosip = generate(train(rest, config, trained), test, observation_noise=True)
        promp = generate(fit_promp(rest, config, trained), test, observation_noise=True)
        kernel_model = fit_kernel_regression(rest, config.feature_map, evaluation.kernel)
        regression = predict_kernel_regression(kernel_model, test)
        predictions = [
            (prosip.xi, prosip.cov),
            (promp.xi, promp.cov),
            (regression.xi, regression.cov),
        ]
        for method, (xi, cov) in zip(METHODS, predictions, strict=True):
            rows.append(
                {"method": method, "series": series, "trial": trial, "n_points": len(test)}
                | score(truth, xi, cov)
            )
    return pd.DataFrame(rows)


def per_series(table: pd.DataFrame) -> pd.DataFrame:
    """Pool :func:`leave_one_trial_out` rows per method and series.

    Returns:
        method, series, n_trials, n_points, log_lik (mean per point), rmse_* (over all points).
    """
    weighted = table.assign(
        log_lik=table["log_lik"] * table["n_points"],
        **{c: table[c] ** 2 * table["n_points"] for c in _RMSE},
    )
    pooled = weighted.groupby(["method", "series"], sort=False).agg(
        n_trials=("trial", "size"),
        n_points=("n_points", "sum"),
        log_lik=("log_lik", "sum"),
        **{c: (c, "sum") for c in _RMSE},
    )
    pooled["log_lik"] /= pooled["n_points"]
    for column in _RMSE:
        pooled[column] = np.sqrt(pooled[column] / pooled["n_points"])
    return pooled.reset_index()


def score(truth: FloatArray, xi: FloatArray, cov: FloatArray) -> dict[str, float]:
    """Scores of a prediction xi: (n, 6), cov: (n, 6, 6) of the true xi: (n, 6)."""
    error = truth - xi
    return {
        "log_lik": float(gaussian_logpdf(truth, xi, cov, "a predictive covariance").mean()),
        "rmse_xi": float(np.sqrt(np.mean(error**2))),
        "rmse_d": float(np.sqrt(np.mean(error[:, :3] ** 2))),
        "rmse_q": float(np.sqrt(np.mean(error[:, 3:] ** 2))),
    }


def _require_three_trials(trials: pd.DataFrame) -> None:
    counts = trials.groupby("series").size()
    few = counts[counts < 3]
    if len(few):
        listed = ", ".join(f"'{s}' ({n})" for s, n in few.items())
        raise ModelError(
            f"series {listed} have fewer than 3 trials; leaving one out must keep 2 to train on"
        )
