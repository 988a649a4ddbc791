"""EM of one sub-model: the vectorised steps against per-point formulas, the exact likelihood,
the NIW prior, monotonicity of the objective and recovery of a known model."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from numpy.typing import NDArray
from scipy import stats as scipy_stats
from scipy.linalg import block_diag

from prosip.errors import ModelError
from prosip.model.basis import RBFBasis
from prosip.model.config import ModelConfig
from prosip.model.em import (
    NIWPrior,
    Params,
    Posterior,
    e_step,
    fit,
    log_likelihood,
    log_prior,
    m_step,
    niw_prior,
    trial_stats,
)
from tests.model.synthetic_demos import draw_trials, random_params, uniform_basis

FloatArray = NDArray[np.float64]
Small = tuple[RBFBasis, Params, FloatArray, FloatArray, list[int]]


def dense_phi(basis: RBFBasis, x_i: FloatArray) -> FloatArray:
    """Phi(x_i) of eq. 2 as a dense (D, N_z) matrix."""
    return block_diag(*basis.matrices(x_i[None, :])[:, 0, None, :])


def naive_posterior(
    basis: RBFBasis, params: Params, x: FloatArray, y: FloatArray, starts: list[int]
) -> tuple[FloatArray, FloatArray]:
    """m_j (J, N_z) and S_j (J, N_z, N_z) by summing Phi_i^T Sigma_y^-1 Phi_i point by point."""
    precision_z = np.linalg.inv(params.sigma_z)
    noise = np.diag(1.0 / params.sigma_y)
    means, covs = [], []
    for lo, hi in zip(starts, [*starts[1:], len(y)], strict=True):
        precision, rhs = precision_z.copy(), precision_z @ params.mu_z
        for i in range(lo, hi):
            phi = dense_phi(basis, x[i])
            precision += phi.T @ noise @ phi
            rhs += phi.T @ noise @ y[i]
        cov = np.linalg.inv(precision)
        means.append(cov @ rhs)
        covs.append(cov)
    return np.array(means), np.array(covs)


def trial_of(i: int, starts: list[int]) -> int:
    """Index of the trial that row i belongs to."""
    return int(np.searchsorted(starts, i, side="right")) - 1


def naive_noise_variance(
    basis: RBFBasis, x: FloatArray, y: FloatArray, starts: list[int], posterior: Posterior
) -> FloatArray:
    """diag((1/n) sum_ji [r r^T + Phi S_j Phi^T]) point by point: (D,)."""
    total = np.zeros(y.shape[1])
    for i in range(len(y)):
        j, phi = trial_of(i, starts), dense_phi(basis, x[i])
        residual = y[i] - phi @ posterior.mean[j]
        total += residual**2 + np.diag(phi @ posterior.cov[j] @ phi.T)
    return total / len(y)


def expected_log_posterior(
    basis: RBFBasis,
    x: FloatArray,
    y: FloatArray,
    starts: list[int],
    posterior: Posterior,
    params: Params,
    prior: NIWPrior | None,
) -> float:
    """The EM auxiliary E_z[log p(Y, Z | params)] (+ log prior), point by point [nats]."""
    precision = np.linalg.inv(params.sigma_z)
    _, logdet = np.linalg.slogdet(2.0 * np.pi * params.sigma_z)
    value = 0.0
    for m, s in zip(posterior.mean, posterior.cov, strict=True):
        deviation = m - params.mu_z
        value -= 0.5 * (logdet + np.trace(precision @ (s + np.outer(deviation, deviation))))
    for i in range(len(y)):
        j, phi = trial_of(i, starts), dense_phi(basis, x[i])
        squared = (y[i] - phi @ posterior.mean[j]) ** 2 + np.diag(phi @ posterior.cov[j] @ phi.T)
        value -= 0.5 * np.sum(np.log(2.0 * np.pi * params.sigma_y) + squared / params.sigma_y)
    return value if prior is None else value + log_prior(prior, params)


@pytest.fixture
def small(rng: np.random.Generator) -> Small:
    """A known model with G = 3 and three trials of 6, 9 and 4 points."""
    basis = uniform_basis(n_basis=3, width=0.3)
    params = random_params(rng, basis)
    x = rng.uniform(0.0, 1.0, (19, 1))
    y = rng.normal(0.0, 0.01, (19, 7))
    return basis, params, x, y, [0, 6, 15]


def test_vectorised_e_step_equals_a_naive_per_point_loop(small: Small) -> None:
    basis, params, x, y, starts = small
    posterior = e_step(trial_stats(basis, x, y, np.array(starts)), params)
    means, covs = naive_posterior(basis, params, x, y, starts)
    np.testing.assert_allclose(posterior.mean, means, rtol=0, atol=1e-10 * np.abs(means).max())
    np.testing.assert_allclose(posterior.cov, covs, rtol=0, atol=1e-10 * np.abs(covs).max())
    _, logdet = np.linalg.slogdet(np.linalg.inv(covs))
    np.testing.assert_allclose(posterior.logdet_precision, logdet, rtol=1e-12)


def test_noise_update_equals_the_per_point_formula(small: Small) -> None:
    basis, params, x, y, starts = small
    stats = trial_stats(basis, x, y, np.array(starts))
    posterior = e_step(stats, params)
    updated = m_step(stats, posterior, None, jitter=0.0)
    expected = naive_noise_variance(basis, x, y, starts, posterior)
    np.testing.assert_allclose(updated.sigma_y, expected, rtol=1e-10)


def test_exact_marginal_log_likelihood_equals_a_dense_multivariate_normal(small: Small) -> None:
    basis, params, x, y, starts = small
    stats = trial_stats(basis, x, y, np.array(starts))
    value = log_likelihood(stats, params, e_step(stats, params))
    dense = 0.0
    for lo, hi in zip(starts, [*starts[1:], len(y)], strict=True):
        phi = np.vstack([dense_phi(basis, x[i]) for i in range(lo, hi)])
        cov = phi @ params.sigma_z @ phi.T + np.kron(np.eye(hi - lo), np.diag(params.sigma_y))
        dense += scipy_stats.multivariate_normal(phi @ params.mu_z, cov).logpdf(y[lo:hi].ravel())
    assert value == pytest.approx(dense, rel=1e-10)


def test_log_prior_equals_the_normal_inverse_wishart_density(small: Small) -> None:
    basis, params, *_ = small
    prior = niw_prior(params, basis.n_outputs, k0=2.5)
    moved = Params(params.mu_z + 0.003, 1.3 * params.sigma_z, params.sigma_y)
    normal = scipy_stats.multivariate_normal(prior.m0, moved.sigma_z / prior.k0)
    wishart = scipy_stats.invwishart(df=prior.v0, scale=prior.s0)
    expected = normal.logpdf(moved.mu_z) + wishart.logpdf(moved.sigma_z)
    assert log_prior(prior, moved) == pytest.approx(expected, rel=1e-10)


def test_the_prior_is_the_papers_from_the_mle(small: Small) -> None:
    basis, params, *_ = small
    prior = niw_prior(params, basis.n_outputs, k0=1.0)
    n_latent, size = basis.n_latent, basis.n_basis
    assert prior.v0 == n_latent + 1
    np.testing.assert_array_equal(prior.m0, params.mu_z)
    for a in range(7):
        for b in range(7):
            block = prior.s0[a * size : (a + 1) * size, b * size : (b + 1) * size]
            expected = params.sigma_z[a * size : (a + 1) * size, b * size : (b + 1) * size]
            np.testing.assert_allclose(block, (2 * n_latent + 2) * expected * (a == b))


@pytest.mark.parametrize("with_prior", [False, True], ids=["mle", "map"])
def test_the_m_step_maximises_the_expected_complete_log_posterior(
    small: Small, rng: np.random.Generator, with_prior: bool
) -> None:
    basis, params, x, y, starts = small
    stats = trial_stats(basis, x, y, np.array(starts))
    posterior = e_step(stats, params)
    moved = Params(params.mu_z + 0.002, 0.7 * params.sigma_z, 2.0 * params.sigma_y)
    prior = niw_prior(moved, basis.n_outputs, k0=3.0) if with_prior else None
    best = m_step(stats, posterior, prior, jitter=0.0)
    top = expected_log_posterior(basis, x, y, starts, posterior, best, prior)
    for _ in range(5):
        tilt = np.eye(basis.n_latent) + 0.05 * rng.normal(size=(basis.n_latent,) * 2)
        other = Params(
            best.mu_z + 1e-3 * rng.normal(size=basis.n_latent),
            tilt @ best.sigma_z @ tilt.T,
            best.sigma_y * rng.uniform(0.8, 1.25, 7),
        )
        assert expected_log_posterior(basis, x, y, starts, posterior, other, prior) < top


def test_the_objective_never_decreases_in_the_mle_and_the_map_phase(
    rng: np.random.Generator,
) -> None:
    basis = uniform_basis(n_basis=4, width=0.25)
    x, y, starts = draw_trials(rng, basis, random_params(rng, basis), n_trials=8, n_points=40)
    config = ModelConfig(n_basis=4, mle_max_iter=60, map_max_iter=30, tol=0.0, k0=2.0)
    _, history = fit(trial_stats(basis, x, y, starts), config)
    # the MLE runs all 60 iterations; the MAP converges to rounding level, where tol = 0 stops
    assert len(history.mle) == 61
    assert len(history.map) > 4
    for objective in (history.mle, history.map):
        assert np.diff(objective).min() >= -1e-9 * np.abs(objective).max()
        assert objective[-1] > objective[0]


def test_a_known_linear_gaussian_model_is_recovered_as_trials_grow(
    rng: np.random.Generator,
) -> None:
    basis = uniform_basis(n_basis=4, width=0.25)
    truth = random_params(rng, basis)
    grid = basis.matrices(np.linspace(0.05, 0.95, 10)[:, None])
    true_mean = np.einsum("dng,dg->nd", grid, truth.mu_z.reshape(7, 4))
    true_var = np.einsum("ang,agah,anh->na", grid, truth.sigma_z.reshape(7, 4, 7, 4), grid)
    config = ModelConfig(n_basis=4)
    errors = []
    for n_trials in (10, 40, 160):
        x, y, starts = draw_trials(rng, basis, truth, n_trials, n_points=100)
        fitted, _ = fit(trial_stats(basis, x, y, starts), config)
        error = np.einsum("dng,dg->nd", grid, fitted.mu_z.reshape(7, 4)) - true_mean
        assert np.abs(error / np.sqrt(true_var / n_trials)).max() < 4.5
        errors.append(np.sqrt(np.mean(error**2)))
        noise_error = np.abs(fitted.sigma_y / truth.sigma_y - 1.0).max()
    assert errors[2] < errors[0] / 2
    assert noise_error < 0.1


def test_a_trials_posterior_covariance_shrinks_as_points_are_added(
    rng: np.random.Generator,
) -> None:
    basis = uniform_basis(n_basis=4, width=0.25)
    params = random_params(rng, basis)
    x, y, _ = draw_trials(rng, basis, params, n_trials=1, n_points=80)
    covs = [
        e_step(trial_stats(basis, x[:n], y[:n], np.array([0])), params).cov[0]
        for n in (5, 10, 20, 40, 80)
    ]
    for before, after in itertools.pairwise(covs):
        assert np.linalg.eigvalsh(before - after).min() >= -1e-12 * np.abs(before).max()
        assert np.trace(after) < np.trace(before)


def test_a_singular_sigma_z_is_a_model_error(small: Small) -> None:
    basis, params, x, y, starts = small
    rank_one = np.outer(params.mu_z, params.mu_z)
    with pytest.raises(ModelError, match="Sigma_z is singular"):
        e_step(
            trial_stats(basis, x, y, np.array(starts)),
            Params(params.mu_z, rank_one, params.sigma_y),
        )


def test_a_zero_noise_variance_is_a_model_error_naming_the_output(small: Small) -> None:
    basis, params, x, y, starts = small
    sigma_y = params.sigma_y.copy()
    sigma_y[3] = 0.0
    with pytest.raises(ModelError, match=r"Sigma_y is singular.*y\[3\].*q_x"):
        e_step(
            trial_stats(basis, x, y, np.array(starts)), Params(params.mu_z, params.sigma_z, sigma_y)
        )
