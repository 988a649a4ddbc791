"""EM training of one linear-Gaussian sub-model (paper V-B, after Gomez-Gonzalez et al. 2020).

Model: y_i = Phi(x_i) z_j + eps, z_j ~ N(mu_z, Sigma_z), eps ~ N(0, diag(sigma_y)) for the
points i of trial j. Because Phi is block-diagonal and Sigma_y diagonal, every sum over the
points of a trial that the E-step, M-step and likelihood need reduces to the per-trial,
per-output-dimension statistics of :class:`TrialStats`, computed once before the iterations.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.special import multigammaln

from prosip.errors import ModelError
from prosip.model.basis import RBFBasis
from prosip.model.config import ModelConfig
from prosip.model.latent import add_to_diagonal_blocks, block_diagonal, diagonal_blocks
from prosip.model.linalg import spd_inverse, symmetrise

__all__ = [
    "FitHistory",
    "NIWPrior",
    "Params",
    "Posterior",
    "TrialStats",
    "e_step",
    "fit",
    "initial_params",
    "log_likelihood",
    "log_prior",
    "m_step",
    "niw_prior",
    "noise_precision",
    "run_em",
    "trial_stats",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

_LOG_2PI = float(np.log(2.0 * np.pi))


@dataclass(frozen=True)
class TrialStats:
    """Sufficient statistics of the trials, with b_{d,i} = phi_d(x_i) and D output dimensions.

    Attributes:
        gram: (J, D, G, G) sum_i b_{d,i} b_{d,i}^T over the points of each trial.
        by: (J, D, G) sum_i b_{d,i} y_{i,d}.
        yy: (J, D) sum_i y_{i,d}^2.
        counts: (J,) points n_j of each trial.
    """

    gram: FloatArray
    by: FloatArray
    yy: FloatArray
    counts: IntArray

    @property
    def n_points(self) -> int:
        """Total number of points n."""
        return int(self.counts.sum())


@dataclass(frozen=True)
class Params:
    """Parameters of a sub-model.

    Attributes:
        mu_z: (N_z,) mean of the latent z.
        sigma_z: (N_z, N_z) covariance of z.
        sigma_y: (D,) diagonal of the observation noise covariance Sigma_y [units of y squared].
    """

    mu_z: FloatArray
    sigma_z: FloatArray
    sigma_y: FloatArray


@dataclass(frozen=True)
class Posterior:
    """Posterior of each trial's latent z_j given its points (E-step).

    Attributes:
        mean: (J, N_z) m_j.
        cov: (J, N_z, N_z) S_j = P_j^-1.
        logdet_precision: (J,) log |P_j|.
    """

    mean: FloatArray
    cov: FloatArray
    logdet_precision: FloatArray


@dataclass(frozen=True)
class NIWPrior:
    """Normal-inverse-Wishart prior NIW(mu_z, Sigma_z | k0, m0, v0, S0) of eq. 6.

    Attributes:
        k0: strength of the prior on mu_z.
        m0: (N_z,) prior mean of mu_z.
        v0: degrees of freedom of the inverse Wishart.
        s0: (N_z, N_z) scale matrix of the inverse Wishart.
    """

    k0: float
    m0: FloatArray
    v0: float
    s0: FloatArray


@dataclass(frozen=True)
class FitHistory:
    """The objective at the start and after every EM iteration [nats].

    Attributes:
        mle: (T_mle + 1,) marginal log-likelihood log p(S^k) of the MLE phase.
        map: (T_map + 1,) log-likelihood plus log prior of the MAP phase.
    """

    mle: FloatArray
    map: FloatArray


def trial_stats(basis: RBFBasis, x: FloatArray, y: FloatArray, starts: IntArray) -> TrialStats:
    """Per-trial statistics from features x: (n, H), observations y: (n, D), trial starts: (J,).

    The rows of each trial are contiguous and ``starts`` gives the first row of each.
    """
    ends = np.append(starts[1:], len(y))
    n_trials, size = len(starts), basis.n_basis
    gram = np.empty((n_trials, basis.n_outputs, size, size))
    by = np.empty((n_trials, basis.n_outputs, size))
    for d in range(basis.n_outputs):
        b = basis.matrix(x, d)
        by[:, d] = np.add.reduceat(b * y[:, d, None], starts, axis=0)
        for j in range(n_trials):
            rows = b[starts[j] : ends[j]]
            gram[j, d] = rows.T @ rows
    return TrialStats(
        gram=gram,
        by=by,
        yy=np.add.reduceat(y**2, starts, axis=0),
        counts=(ends - starts).astype(np.intp),
    )


def initial_params(n_outputs: int, n_basis: int) -> Params:
    """mu_z = 0, Sigma_z = I, Sigma_y = I: the first E-step is then a ridge fit of every trial."""
    n_latent = n_outputs * n_basis
    return Params(np.zeros(n_latent), np.eye(n_latent), np.ones(n_outputs))


def e_step(stats: TrialStats, params: Params) -> Posterior:
    """Posterior of every trial: P_j = Sigma_z^-1 + sum_i Phi_i^T Sigma_y^-1 Phi_i, S_j = P_j^-1,
    m_j = S_j (Sigma_z^-1 mu_z + sum_i Phi_i^T Sigma_y^-1 y_i).

    Raises:
        ModelError: Sigma_z, Sigma_y or a P_j is singular.
    """
    precision_z, _ = spd_inverse(params.sigma_z, "Sigma_z")
    noise_precision_y = noise_precision(params.sigma_y)
    precision = add_to_diagonal_blocks(precision_z, stats.gram * noise_precision_y[:, None, None])
    cov, logdet = spd_inverse(precision, "the posterior precision P_j of a trial")
    rhs = precision_z @ params.mu_z + (stats.by * noise_precision_y[:, None]).reshape(len(cov), -1)
    return Posterior(mean=np.einsum("jab,jb->ja", cov, rhs), cov=cov, logdet_precision=logdet)


def m_step(
    stats: TrialStats, posterior: Posterior, prior: NIWPrior | None, jitter: float
) -> Params:
    """Closed-form maximiser of the expected complete log-likelihood (plus log prior if given).

    Without a prior this is the MLE: mu_z = mean of m_j, Sigma_z = scatter / J.
    """
    mu_z, sigma_z = _latent_update(posterior, prior)
    return Params(
        mu_z=mu_z,
        sigma_z=sigma_z + jitter * np.eye(len(mu_z)),
        sigma_y=_noise_variance(stats, posterior) + jitter,
    )


def log_likelihood(stats: TrialStats, params: Params, posterior: Posterior) -> float:
    """Exact marginal log-likelihood sum_j log N(vec Y_j | Phi_j mu_z, Phi_j Sigma_z Phi_j^T +
    I (x) Sigma_y) [nats], by the determinant lemma and Woodbury; ``posterior`` must be
    ``e_step(stats, params)``.
    """
    n_trials, n_outputs, size = stats.by.shape
    mu = params.mu_z.reshape(n_outputs, size)
    gram_mu = np.einsum("jdgh,dh->jdg", stats.gram, mu)
    residual = (
        stats.yy
        - 2.0 * np.einsum("jdg,dg->jd", stats.by, mu)
        + np.einsum("jdg,dg->jd", gram_mu, mu)
    )
    b = ((stats.by - gram_mu) / params.sigma_y[:, None]).reshape(n_trials, -1)
    quadratic = (residual / params.sigma_y).sum(axis=1) - np.einsum(
        "ja,jab,jb->j", b, posterior.cov, b
    )
    _, logdet_z = np.linalg.slogdet(params.sigma_z)
    logdet = posterior.logdet_precision + logdet_z + stats.counts * np.log(params.sigma_y).sum()
    return float(-0.5 * np.sum(stats.counts * n_outputs * _LOG_2PI + logdet + quadratic))


def log_prior(prior: NIWPrior, params: Params) -> float:
    """log NIW(mu_z, Sigma_z | k0, m0, v0, S0) = log N(mu_z | m0, Sigma_z / k0) +
    log IW(Sigma_z | v0, S0) [nats]."""
    n_latent = len(params.mu_z)
    precision, logdet = spd_inverse(params.sigma_z, "Sigma_z")
    shift = params.mu_z - prior.m0
    log_normal = -0.5 * (
        n_latent * (_LOG_2PI - np.log(prior.k0)) + logdet + prior.k0 * shift @ precision @ shift
    )
    _, logdet_s0 = np.linalg.slogdet(prior.s0)
    log_inverse_wishart = (
        0.5 * prior.v0 * (logdet_s0 - n_latent * np.log(2.0))
        - multigammaln(0.5 * prior.v0, n_latent)
        - 0.5 * (prior.v0 + n_latent + 1) * logdet
        - 0.5 * np.trace(prior.s0 @ precision)
    )
    return float(log_normal + log_inverse_wishart)


def niw_prior(mle: Params, n_outputs: int, k0: float) -> NIWPrior:
    """The paper's prior from the MLE: m0 = mu_z*, v0 = N_z + 1,
    S0 = (v0 + N_z + 1) blockdiag(Sigma_z*) with one block per output dimension."""
    n_latent = len(mle.mu_z)
    v0 = float(n_latent + 1)
    s0 = (v0 + n_latent + 1) * block_diagonal(mle.sigma_z, n_outputs)
    return NIWPrior(k0=k0, m0=mle.mu_z, v0=v0, s0=s0)


def run_em(
    stats: TrialStats,
    params: Params,
    prior: NIWPrior | None,
    max_iter: int,
    tol: float,
    jitter: float,
) -> tuple[Params, FloatArray]:
    """Iterate E- and M-steps from ``params``.

    Stops after ``max_iter`` iterations or when the objective (log-likelihood, plus log prior
    if given) grows by less than ``tol`` nats per point. Returns the last parameters and the
    objective (T + 1,) at the start and after each iteration.
    """
    posterior = e_step(stats, params)
    history = [_objective(stats, params, posterior, prior)]
    for _ in range(max_iter):
        params = m_step(stats, posterior, prior, jitter)
        posterior = e_step(stats, params)
        history.append(_objective(stats, params, posterior, prior))
        if history[-1] - history[-2] < tol * stats.n_points:
            break
    return params, np.array(history)


def fit(stats: TrialStats, config: ModelConfig) -> tuple[Params, FitHistory]:
    """The paper's schedule: MLE to convergence, then MAP with the NIW prior built from it.

    Raises:
        ModelError: a covariance became singular.
    """
    _, n_outputs, n_basis = stats.by.shape
    start = initial_params(n_outputs, n_basis)
    mle, mle_history = run_em(stats, start, None, config.mle_max_iter, config.tol, config.jitter)
    prior = niw_prior(mle, n_outputs, config.k0)
    result, map_history = run_em(stats, mle, prior, config.map_max_iter, config.tol, config.jitter)
    return result, FitHistory(mle=mle_history, map=map_history)


def _objective(
    stats: TrialStats, params: Params, posterior: Posterior, prior: NIWPrior | None
) -> float:
    value = log_likelihood(stats, params, posterior)
    return value if prior is None else value + log_prior(prior, params)


def _latent_update(posterior: Posterior, prior: NIWPrior | None) -> tuple[FloatArray, FloatArray]:
    n_trials, n_latent = posterior.mean.shape
    if prior is None:
        mu_z = posterior.mean.mean(axis=0)
    else:
        mu_z = (posterior.mean.sum(axis=0) + prior.k0 * prior.m0) / (n_trials + prior.k0)
    deviation = posterior.mean - mu_z
    scatter = posterior.cov.sum(axis=0) + deviation.T @ deviation
    if prior is None:
        return mu_z, symmetrise(scatter / n_trials)
    shift = mu_z - prior.m0
    total = prior.s0 + scatter + prior.k0 * np.outer(shift, shift)
    return mu_z, symmetrise(total / (prior.v0 + n_trials + n_latent + 2))


def _noise_variance(stats: TrialStats, posterior: Posterior) -> FloatArray:
    """diag((1/n) sum_j sum_i [r_ji r_ji^T + Phi_i S_j Phi_i^T]), r_ji = y_i - Phi_i m_j: (D,)."""
    n_trials, n_outputs, size = stats.by.shape
    mean = posterior.mean.reshape(n_trials, n_outputs, size)
    cov_blocks = diagonal_blocks(posterior.cov, n_outputs)
    residual = (
        stats.yy
        - 2.0 * np.einsum("jdg,jdg->jd", mean, stats.by)
        + np.einsum("jdg,jdgh,jdh->jd", mean, stats.gram, mean)
        + np.einsum("jdgh,jdhg->jd", stats.gram, cov_blocks)
    )
    variance: FloatArray = residual.sum(axis=0) / stats.n_points
    return variance


def noise_precision(sigma_y: FloatArray) -> FloatArray:
    """Sigma_y^-1 as its diagonal: (D,) from the noise variances sigma_y: (D,).

    Raises:
        ModelError: a variance is not positive, so Sigma_y is singular.
    """
    bad = ~(sigma_y > 0)
    if bad.any():
        d = int(np.argmax(bad))
        raise ModelError(
            f"Sigma_y is singular: the noise variance of y[{d}] (order d_x, d_y, d_z, q_x, q_y, "
            f"q_z, phi) is {sigma_y[d]:.3g}; that output must vary around the fit, or set "
            "jitter > 0"
        )
    return 1.0 / sigma_y
