"""Conditioning on a path (eqs. 9-10): the selection of observed entries and its covariance."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.typing import NDArray
from scipy.linalg import block_diag

from prosip.errors import ModelError
from prosip.model.basis import RBFBasis
from prosip.model.conditioning import condition, marginal
from prosip.model.data import context_mask
from prosip.model.em import Params
from tests.model.synthetic_demos import random_params, uniform_basis

FloatArray = NDArray[np.float64]
Model = tuple[RBFBasis, Params]
Path = tuple[FloatArray, FloatArray]
N_PATH = 25


def dense_phis(basis: RBFBasis, x: FloatArray) -> FloatArray:
    """Phi(x_i) of eq. 2 for every point as dense (N_p, D, N_z) matrices."""
    return np.array([block_diag(*rows[:, None, :]) for rows in basis.matrices(x).swapaxes(0, 1)])


def selection_posterior(
    basis: RBFBasis, params: Params, x: FloatArray, y: FloatArray, rows: list[list[int]]
) -> tuple[FloatArray, FloatArray]:
    """mu_z^p, Sigma_z^p with an explicit selection matrix E_i of the observed ``rows[i]``."""
    precision_z = np.linalg.inv(params.sigma_z)
    precision, rhs = precision_z.copy(), precision_z @ params.mu_z
    for phi, y_i, observed in zip(dense_phis(basis, x), y, rows, strict=True):
        selection = np.eye(7)[observed]
        noise = np.linalg.inv(selection @ np.diag(params.sigma_y) @ selection.T)
        precision += (selection @ phi).T @ noise @ (selection @ phi)
        rhs += (selection @ phi).T @ noise @ y_i[observed]
    cov = np.linalg.inv(precision)
    return cov @ rhs, cov


@pytest.fixture
def model(rng: np.random.Generator) -> Model:
    """A random sub-model with G = 4."""
    basis = uniform_basis(n_basis=4, width=0.25)
    return basis, random_params(rng, basis, scale=0.3)


@pytest.fixture
def path(rng: np.random.Generator) -> Path:
    """Path features (N_p, 1) and observations (N_p, 7) with xi unknown (NaN)."""
    x = np.linspace(0.1, 0.9, N_PATH)[:, None]
    y = np.full((N_PATH, 7), np.nan)
    y[:, 6] = rng.uniform(0.0, np.pi / 2, N_PATH)
    return x, y


def test_conditioning_on_the_context_equals_an_explicit_selection_matrix(
    model: Model, path: Path
) -> None:
    basis, params = model
    x, y = path
    result = condition(basis, params, x, y, context_mask(), np.zeros(7))
    mu_z, sigma_z = selection_posterior(basis, params, x, y, [[6]] * N_PATH)
    np.testing.assert_allclose(result.mu_z, mu_z, rtol=0, atol=1e-10 * np.abs(mu_z).max())
    np.testing.assert_allclose(result.sigma_z, sigma_z, rtol=0, atol=1e-10 * np.abs(sigma_z).max())


def test_a_per_point_selection_equals_explicit_selection_matrices(
    model: Model, path: Path, rng: np.random.Generator
) -> None:
    basis, params = model
    x, _ = path
    y = rng.normal(0.0, 0.3, (N_PATH, 7))
    observed = rng.uniform(size=(N_PATH, 7)) < 0.4
    observed[:, 6] = True
    result = condition(basis, params, x, y, observed, np.zeros(7))
    rows = [[int(i) for i in np.flatnonzero(mask)] for mask in observed]
    mu_z, sigma_z = selection_posterior(basis, params, x, y, rows)
    np.testing.assert_allclose(result.mu_z, mu_z, rtol=0, atol=1e-10 * np.abs(mu_z).max())
    np.testing.assert_allclose(result.sigma_z, sigma_z, rtol=0, atol=1e-10 * np.abs(sigma_z).max())


def test_zero_filling_the_unknown_xi_gives_a_different_answer_biased_to_zero(
    model: Model, path: Path
) -> None:
    basis, params = model
    x, y = path
    selected = condition(basis, params, x, y, context_mask(), np.zeros(7))
    zero_filled = condition(basis, params, x, np.nan_to_num(y), np.ones(7, bool), np.zeros(7))
    xi, xi_zero = selected.mean[:, :6], zero_filled.mean[:, :6]
    assert np.abs(xi - xi_zero).max() > 0.3 * np.abs(xi).max()
    assert np.linalg.norm(xi_zero) < 0.5 * np.linalg.norm(xi)


def test_the_prediction_is_eqs_9_and_10(model: Model, path: Path) -> None:
    basis, params = model
    x, y = path
    eps_p = np.array([0.001, 0.002, 0.0, 0.01, 0.0, 0.02, 0.05])
    result = condition(basis, params, x, y, context_mask(), eps_p)
    phis = dense_phis(basis, x)
    np.testing.assert_allclose(result.mean, phis @ result.mu_z, rtol=1e-12, atol=1e-15)
    expected = np.outer(eps_p, eps_p) + phis @ result.sigma_z @ phis.swapaxes(1, 2)
    np.testing.assert_allclose(result.cov, expected, rtol=1e-10, atol=1e-15)


def test_the_conditioned_covariance_never_exceeds_the_prior(model: Model, path: Path) -> None:
    basis, params = model
    x, y = path
    result = condition(basis, params, x, y, context_mask(), np.zeros(7))
    shrink = np.linalg.eigvalsh(params.sigma_z - result.sigma_z)
    assert shrink.min() >= -1e-12 * np.abs(params.sigma_z).max()
    prior_cov = marginal(basis, params, x)[1] - np.diag(params.sigma_y)
    per_point = np.linalg.eigvalsh(prior_cov - result.cov)
    assert per_point.min() >= -1e-12 * np.abs(prior_cov).max()
    assert np.trace(result.sigma_z) < np.trace(params.sigma_z)


def test_the_marginal_is_the_unconditioned_distribution_of_y(model: Model, path: Path) -> None:
    basis, params = model
    x, _ = path
    mean, cov = marginal(basis, params, x)
    phis = dense_phis(basis, x)
    np.testing.assert_allclose(mean, phis @ params.mu_z, rtol=1e-12)
    expected = phis @ params.sigma_z @ phis.swapaxes(1, 2) + np.diag(params.sigma_y)
    np.testing.assert_allclose(cov, expected, rtol=1e-10)


def test_conditioning_a_singular_sub_model_is_a_model_error(model: Model, path: Path) -> None:
    basis, params = model
    x, y = path
    singular = Params(params.mu_z, np.zeros_like(params.sigma_z), params.sigma_y)
    with pytest.raises(ModelError, match="Sigma_z is singular"):
        condition(basis, singular, x, y, context_mask(), np.zeros(7))
