"""Held-out evaluation: its settings, the scores of one prediction and their pooling.

:func:`prosip.model.held_out.leave_one_trial_out` trains each method on all other trials and
predicts xi from the held-out trial's features and context only, as on a new path. Scores per
held-out trial:
- ``log_lik``: mean over its points of log N(xi_i | predicted mean, predicted covariance)
  [nats/point], with the covariance of a new observation (ProSIP and ProMP add each
  sub-model's Sigma_y; kernel regression's local covariance and the constant's spread of its
  series' samples hold the noise already);
- ``rmse_xi``, ``rmse_d`` [m], ``rmse_q``: root mean square error of all of xi, of d, of q_vec;
- ``rmse_f_n`` [N]: of the normal force, for models that learned it (NaN otherwise).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.model.baselines import KernelConfig
from prosip.model.linalg import gaussian_logpdf
from prosip.settings import Settings, setting

__all__ = ["EvaluationConfig", "per_series", "score"]

FloatArray = NDArray[np.float64]

_RMSE = ["rmse_xi", "rmse_d", "rmse_q", "rmse_f_n"]
_N_XI = 6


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


def per_series(table: pd.DataFrame) -> pd.DataFrame:
    """Pool :func:`prosip.model.held_out.leave_one_trial_out` rows per method and series.

    Returns:
        method, series, n_trials, n_points, log_lik (mean per point), rmse_* (over all points).
    """
    if "rmse_f_n" not in table:  # rows from before the force was scored
        table = table.assign(rmse_f_n=np.nan)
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
    """Scores of a prediction xi: (n, D), cov: (n, D, D) of the true outputs: (n, D): xi
    (D = 6), or xi and the normal force (D = 7). The likelihood and the xi errors are of xi
    alone, so that a model with the force scores as one without."""
    error = truth - xi
    pose = slice(0, _N_XI)
    likelihood = gaussian_logpdf(
        truth[:, pose], xi[:, pose], cov[:, pose, pose], "a predictive covariance"
    )
    force = np.sqrt(np.mean(error[:, _N_XI] ** 2)) if xi.shape[1] > _N_XI else np.nan
    return {
        "log_lik": float(likelihood.mean()),
        "rmse_xi": float(np.sqrt(np.mean(error[:, pose] ** 2))),
        "rmse_d": float(np.sqrt(np.mean(error[:, :3] ** 2))),
        "rmse_q": float(np.sqrt(np.mean(error[:, 3:_N_XI] ** 2))),
        "rmse_f_n": float(force),
    }
