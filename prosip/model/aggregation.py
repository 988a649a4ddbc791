"""Generating a tool motion on a path: condition the sub-models, weight them by likelihood
(eq. 12), and say where the path lies beyond what they were trained on.

Two aggregation modes: the paper's weighs all N + 1 sub-models by their likelihood; ``intent``
weighs only the sub-model of the series the path file declares (how the path is meant to be
cleaned) against the combined model k = 0. The paper's mode follows whichever sub-model is
sharpest at a point, which on a path unlike the demonstrations need not be the intended style.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
import pandas as pd
from numpy.typing import NDArray
from scipy.special import softmax

from prosip.errors import ConfigError, ModelError
from prosip.model.conditioning import condition, marginal
from prosip.model.data import (
    N_XI,
    context_mask,
    path_features,
    path_observation,
    path_uncertainty,
)
from prosip.model.linalg import gaussian_logpdf
from prosip.model.prosip import ProSIPModel, SubModel
from prosip.settings import Settings, setting

__all__ = [
    "AggregationMode",
    "ConditioningConfig",
    "Motion",
    "aggregate",
    "generate",
    "unit_quaternion",
    "used_submodels",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

AggregationMode = Literal["paper", "intent"]


@dataclass(frozen=True)
class ConditioningConfig(Settings):
    """How a motion is generated on a path.

    Attributes:
        aggregation: ``"paper"``: all N + 1 sub-models, weighted by their likelihood (eq. 12);
            ``"intent"``: the sub-model of the path's declared series and the combined model,
            weighted by their likelihood between the two.
    """

    aggregation: AggregationMode = setting(
        "intent",
        doc=(
            "paper: all N + 1 sub-models weighted by likelihood (eq. 12); intent: the sub-model of"
            " the path's declared series against the combined one"
        ),
    )


@dataclass(frozen=True)
class Motion:
    """The generated tool motion along a path of N_p points, from K = N + 1 sub-models.

    Attributes:
        xi: (N_p, D) pose of the TCP in the contact frame, [d (m), q_vec], |q_vec| <= 1, and
            the normal force [N] for a model that learned it (the model's outputs).
        quat: (N_p, 4) the orientation as unit quaternion (w, x, y, z), w >= 0.
        cov: (N_p, D, D) covariance of the outputs: the moment-matched mixture of the
            sub-models'.
        weights: (N_p, K) weight w_i^k of each sub-model, summing to 1 per point (0 for a
            sub-model the aggregation does not use).
        means: (K, N_p, D) each sub-model's conditioned mean of the outputs.
        used: (K,) the sub-models the aggregation weighs.
        in_range: (N_p, K) whether the point's features lie within the range of the sub-model's
            training data; beyond it the sub-model holds them at the edge of that range.
    """

    xi: FloatArray
    quat: FloatArray
    cov: FloatArray
    weights: FloatArray
    means: FloatArray
    used: BoolArray
    in_range: BoolArray

    @property
    def extrapolated(self) -> BoolArray:
        """(N_p,) points outside the training range of every sub-model the motion uses."""
        return np.asarray(~self.in_range[:, self.used].any(axis=1))


def generate(
    model: ProSIPModel,
    path: pd.DataFrame,
    *,
    observation_noise: bool = False,
    aggregation: AggregationMode = "paper",
    series: str | None = None,
) -> Motion:
    """Condition the sub-models on the path's context phi and aggregate them (eqs. 9-12).

    Args:
        model: the trained sub-models.
        path: table with the curvatures of the model's feature map and ``phi`` per point (``s``
            for phase features).
        observation_noise: add each sub-model's Sigma_y to its eq.-10 covariance, giving the
            spread of a new demonstration rather than that of the mean motion.
        aggregation: which sub-models are weighed (see :func:`used_submodels`).
        series: the series the path is meant to be cleaned in (needed by ``"intent"``).

    Raises:
        ConfigError: the series is not one of the model's, or ``"intent"`` has none.
        ModelError: the path table is bad, or a sub-model's covariance is singular.
    """
    used = used_submodels(model, aggregation, series)
    x = path_features(path, model.config.feature_map)
    y = path_observation(path, len(model.outputs))
    parts = [_conditioned_xi(sub, x, y, observation_noise) for sub in model.submodels]
    means, covs, log_lik = (np.stack(column) for column in zip(*parts, strict=True))
    in_range = np.stack(
        [_in_range(sub, x) & _context_in_range(sub, y) for sub in model.submodels], axis=1
    )
    return aggregate(means, covs, np.where(used[:, None], log_lik, -np.inf), in_range)


def used_submodels(
    model: ProSIPModel, aggregation: AggregationMode, series: str | None
) -> BoolArray:
    """(K,) the sub-models an aggregation weighs: all for ``"paper"``; the combined model and
    the one of ``series`` for ``"intent"``.

    Raises:
        ConfigError: ``series`` is given but not a series of the model (the message lists
            them), or ``"intent"`` is asked for without one.
    """
    if series is not None and series not in model.series:
        raise ConfigError(
            f"the path is meant for series {series!r}, which the models do not have "
            f"(they have {', '.join(model.series)})"
        )
    if aggregation == "paper":
        return np.ones(len(model.submodels), dtype=bool)
    if series is None:
        raise ConfigError("the intent aggregation needs the series the path is meant for")
    return np.array([k == 0 or sub.name == series for k, sub in enumerate(model.submodels)], bool)


def aggregate(
    means: FloatArray, covs: FloatArray, log_lik: FloatArray, in_range: BoolArray
) -> Motion:
    """Eq. 12: xi_i = sum_k w_i^k mu_xi,i^k with w_i^k proportional to exp(log_lik[k, i]).

    Args:
        means: (K, N_p, D) conditioned means of the outputs (xi first).
        covs: (K, N_p, D, D) their covariances.
        log_lik: (K, N_p) log-likelihood of each sub-model's conditioned mean; -inf for every
            point of a sub-model that is not to be used.
        in_range: (N_p, K) whether each point lies within each sub-model's training range.
    """
    used = np.asarray(np.isfinite(log_lik).any(axis=1))
    weights = softmax(log_lik, axis=0)
    xi = np.einsum("kn,kna->na", weights, means)
    spread = means - xi
    cov = np.einsum("kn,knab->nab", weights, covs) + np.einsum(
        "kn,kna,knb->nab", weights, spread, spread
    )
    q_vec, quat = unit_quaternion(xi[:, 3:N_XI])
    return Motion(
        xi=np.concatenate([xi[:, :3], q_vec, xi[:, N_XI:]], axis=1),
        quat=quat,
        cov=cov,
        weights=weights.T,
        means=means,
        used=used,
        in_range=in_range,
    )


def unit_quaternion(q_vec: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Clip |q_vec| <= 1 and rebuild w = sqrt(1 - |q_vec|^2).

    Returns:
        the clipped vector parts (n, 3) and the quaternions (n, 4) as (w, x, y, z).
    """
    norm = np.linalg.norm(q_vec, axis=1, keepdims=True)
    clipped = q_vec / np.maximum(norm, 1.0)
    w = np.sqrt(np.clip(1.0 - np.sum(clipped**2, axis=1, keepdims=True), 0.0, None))
    return clipped, np.concatenate([w, clipped], axis=1)


def _conditioned_xi(
    sub: SubModel, x: FloatArray, y: FloatArray, observation_noise: bool
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Sub-model's outputs' mean (N_p, D), covariance (N_p, D, D) and eq.-12 log-likelihood
    (N_p,)."""
    # Only a context the sub-model was trained on is conditioned on: one far outside it (a path
    # across an edge, where every demonstration ran along it) pulls the latent weights to
    # values that move the tool by decimetres; there the prediction rests on the features.
    n_outputs = len(sub.summary.outputs)
    observed = context_mask(n_outputs)[None, :] & _context_in_range(sub, y)[:, None]
    eps_p = path_uncertainty(sub.config.eps_p, sub.summary.outputs)
    try:
        conditioned = condition(sub.basis, sub.params, x, y, observed, eps_p)
        mean, cov = marginal(sub.basis, sub.params, x)
        log_lik = gaussian_logpdf(conditioned.mean, mean, cov, "the marginal covariance")
    except ModelError as error:
        raise ModelError(f"sub-model {sub.index} ('{sub.name}'): {error.message}") from error
    cov_y = conditioned.cov + np.diag(sub.params.sigma_y) * observation_noise
    return conditioned.mean[:, :n_outputs], cov_y[:, :n_outputs, :n_outputs], log_lik


def _context_in_range(sub: SubModel, y: FloatArray) -> BoolArray:
    """(N_p,) whether the path's context entries of y (N_p, D + 1) lie within the range the
    sub-model was trained on (every point, for a record that predates the range)."""
    if not sub.summary.context_min:
        return np.ones(len(y), dtype=bool)
    context = y[:, len(sub.summary.outputs) :]
    low, high = np.asarray(sub.summary.context_min), np.asarray(sub.summary.context_max)
    return np.asarray(((context >= low) & (context <= high)).all(axis=1))


def _in_range(sub: SubModel, x: FloatArray) -> BoolArray:
    """(N_p,) whether features x (N_p, H) lie within the sub-model's training data's range."""
    low = np.asarray(sub.summary.feature_min)
    high = np.asarray(sub.summary.feature_max)
    return np.asarray(((x >= low) & (x <= high)).all(axis=1))
