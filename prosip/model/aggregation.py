"""Generating a tool motion on a path: condition every sub-model, weight by likelihood (eq. 12)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import NDArray
from scipy.special import softmax

from prosip.errors import ModelError
from prosip.model.conditioning import condition, marginal
from prosip.model.data import N_XI, context_mask, path_features, path_observation
from prosip.model.linalg import gaussian_logpdf
from prosip.model.prosip import ProSIPModel, SubModel

__all__ = ["Motion", "aggregate", "generate", "unit_quaternion"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Motion:
    """The generated tool motion along a path of N_p points, from K = N + 1 sub-models.

    Attributes:
        xi: (N_p, 6) pose of the TCP in the contact frame, [d (m), q_vec], |q_vec| <= 1.
        quat: (N_p, 4) the orientation as unit quaternion (w, x, y, z), w >= 0.
        cov: (N_p, 6, 6) covariance of xi: the moment-matched mixture of the sub-models'.
        weights: (N_p, K) weight w_i^k of each sub-model, summing to 1 per point.
        means: (K, N_p, 6) each sub-model's conditioned mean of xi.
    """

    xi: FloatArray
    quat: FloatArray
    cov: FloatArray
    weights: FloatArray
    means: FloatArray


def generate(model: ProSIPModel, path: pd.DataFrame, *, observation_noise: bool = False) -> Motion:
    """Condition all sub-models on the path's context phi and aggregate them (eqs. 9-12).

    Args:
        model: the trained sub-models.
        path: table with ``kappa1, kappa2, phi`` per point (``s`` for phase features).
        observation_noise: add each sub-model's Sigma_y to its eq.-10 covariance, giving the
            spread of a new demonstration rather than that of the mean motion.

    Raises:
        ModelError: the path table is bad, or a sub-model's covariance is singular.
    """
    x = path_features(path, model.config.features)
    y = path_observation(path)
    parts = [_conditioned_xi(sub, x, y, observation_noise) for sub in model.submodels]
    means, covs, log_lik = (np.stack(column) for column in zip(*parts, strict=True))
    return aggregate(means, covs, log_lik)


def aggregate(means: FloatArray, covs: FloatArray, log_lik: FloatArray) -> Motion:
    """Eq. 12: xi_i = sum_k w_i^k mu_xi,i^k with w_i^k proportional to exp(log_lik[k, i]).

    Args:
        means: (K, N_p, 6) conditioned means of xi.
        covs: (K, N_p, 6, 6) their covariances.
        log_lik: (K, N_p) log-likelihood of each sub-model's conditioned mean.
    """
    weights = softmax(log_lik, axis=0)
    xi = np.einsum("kn,kna->na", weights, means)
    spread = means - xi
    cov = np.einsum("kn,knab->nab", weights, covs) + np.einsum(
        "kn,kna,knb->nab", weights, spread, spread
    )
    q_vec, quat = unit_quaternion(xi[:, 3:])
    return Motion(
        xi=np.concatenate([xi[:, :3], q_vec], axis=1),
        quat=quat,
        cov=cov,
        weights=weights.T,
        means=means,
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
    """Sub-model's xi mean (N_p, 6), covariance (N_p, 6, 6) and eq.-12 log-likelihood (N_p,)."""
    try:
        conditioned = condition(
            sub.basis, sub.params, x, y, context_mask(), np.asarray(sub.config.eps_p)
        )
        mean, cov = marginal(sub.basis, sub.params, x)
        log_lik = gaussian_logpdf(conditioned.mean, mean, cov, "the marginal covariance")
    except ModelError as error:
        raise ModelError(f"sub-model {sub.index} ('{sub.name}'): {error.message}") from error
    cov_y = conditioned.cov + np.diag(sub.params.sigma_y) * observation_noise
    return conditioned.mean[:, :N_XI], cov_y[:, :N_XI, :N_XI], log_lik
