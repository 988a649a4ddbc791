"""Aggregation of the N + 1 conditioned sub-models (eq. 12) into one tool motion."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats as scipy_stats

from prosip.errors import ConfigError, ModelError
from prosip.model.aggregation import aggregate, generate
from prosip.model.conditioning import condition, marginal
from prosip.model.data import context_mask, path_features, path_observation
from prosip.model.prosip import ProSIPModel, train
from tests.model.synthetic_demos import FAST, path_table, synthetic_frame


@pytest.fixture(scope="module")
def model() -> ProSIPModel:
    """ProSIP trained on two series of three trials."""
    return train(synthetic_frame(seed=3), FAST)


def test_weights_sum_to_one_and_follow_the_likelihoods_of_eq_12(model: ProSIPModel) -> None:
    path = path_table(20)
    motion = generate(model, path)
    x, y = path_features(path, FAST.feature_map), path_observation(path)
    log_lik = np.empty((20, len(model.submodels)))
    for k, sub in enumerate(model.submodels):
        conditioned = condition(sub.basis, sub.params, x, y, context_mask(), np.zeros(7))
        mean, cov = marginal(sub.basis, sub.params, x)
        for i in range(20):
            normal = scipy_stats.multivariate_normal(mean[i], cov[i])
            log_lik[i, k] = normal.logpdf(conditioned.mean[i])
    expected = np.exp(log_lik - log_lik.max(axis=1, keepdims=True))
    expected /= expected.sum(axis=1, keepdims=True)
    assert motion.weights.shape == (20, 3)
    np.testing.assert_allclose(motion.weights.sum(axis=1), 1.0, rtol=1e-14)
    np.testing.assert_allclose(motion.weights, expected, rtol=1e-9, atol=1e-300)


def test_generate_reports_every_sub_models_conditioned_mean(model: ProSIPModel) -> None:
    path = path_table(15)
    motion = generate(model, path)
    x, y = path_features(path, FAST.feature_map), path_observation(path)
    for k, sub in enumerate(model.submodels):
        conditioned = condition(sub.basis, sub.params, x, y, context_mask(), np.zeros(7))
        np.testing.assert_allclose(motion.means[k], conditioned.mean[:, :6], rtol=1e-12)


def test_observation_noise_adds_the_weighted_sigma_y(model: ProSIPModel) -> None:
    path = path_table(10)
    plain, noisy = generate(model, path), generate(model, path, observation_noise=True)
    noise = np.stack([sub.params.sigma_y[:6] for sub in model.submodels])
    expected = np.einsum("nk,ka->na", plain.weights, noise)
    np.testing.assert_allclose(np.diagonal(noisy.cov - plain.cov, axis1=1, axis2=2), expected)
    np.testing.assert_array_equal(noisy.xi, plain.xi)


def test_the_aggregate_is_the_likelihood_weighted_mixture(rng: np.random.Generator) -> None:
    means = rng.normal(0.0, 0.1, (3, 8, 6))
    roots = rng.normal(0.0, 0.05, (3, 8, 6, 6))
    covs = roots @ roots.swapaxes(-1, -2)
    log_lik = rng.normal(0.0, 2.0, (3, 8))
    motion = aggregate(means, covs, log_lik, np.ones((8, 3), bool))
    weights = np.exp(log_lik) / np.exp(log_lik).sum(axis=0)
    np.testing.assert_allclose(motion.weights, weights.T, rtol=1e-12)
    xi = np.einsum("kn,kna->na", weights, means)
    np.testing.assert_allclose(motion.xi, xi, rtol=1e-12)
    for i in range(8):
        spread = [np.outer(means[k, i] - xi[i], means[k, i] - xi[i]) for k in range(3)]
        expected = sum(weights[k, i] * (covs[k, i] + spread[k]) for k in range(3))
        np.testing.assert_allclose(motion.cov[i], expected, rtol=1e-12)


def test_a_far_more_likely_sub_model_takes_all_the_weight_without_underflow() -> None:
    means = np.stack([np.full((2, 6), 0.1), np.full((2, 6), -0.1)])
    covs = np.broadcast_to(np.eye(6), (2, 2, 6, 6))
    log_lik = np.array([[-1e4, -2e4], [-1e4 - 800.0, -2e4 + 800.0]])
    motion = aggregate(means, covs, log_lik, np.ones((2, 2), bool))
    np.testing.assert_allclose(motion.weights, [[1.0, 0.0], [0.0, 1.0]], atol=1e-300)
    np.testing.assert_allclose(motion.xi[:, 0], [0.1, -0.1])


def test_the_quaternion_part_stays_a_unit_quaternion(rng: np.random.Generator) -> None:
    means = rng.normal(0.0, 0.1, (2, 50, 6))
    means[:, :25, 3:] *= 30.0
    covs = np.broadcast_to(np.eye(6), (2, 50, 6, 6))
    motion = aggregate(means, covs, np.zeros((2, 50)), np.ones((50, 2), bool))
    np.testing.assert_allclose(np.linalg.norm(motion.quat, axis=1), 1.0, rtol=1e-12)
    assert np.all(motion.quat[:, 0] >= 0.0)
    np.testing.assert_array_equal(motion.quat[:, 1:], motion.xi[:, 3:])
    q_vec = means[:, :, 3:].mean(axis=0)
    inside = np.linalg.norm(q_vec, axis=1) <= 1.0
    assert 0 < inside.sum() < 50
    np.testing.assert_allclose(motion.xi[inside, 3:], q_vec[inside], rtol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(motion.xi[~inside, 3:], axis=1), 1.0, rtol=1e-12)


def test_a_path_without_phi_or_with_nan_curvature_is_a_model_error(model: ProSIPModel) -> None:
    path = path_table(5)
    with pytest.raises(ModelError, match=r"path table lacks column\(s\) \['phi'\]"):
        generate(model, path.drop(columns="phi"))
    path.loc[3, "kappa2"] = np.nan
    with pytest.raises(ModelError, match=r"'kappa2' of the path table .* first at row 3"):
        generate(model, path)


def test_the_intent_aggregation_weighs_the_declared_series_against_the_combined_model(
    model: ProSIPModel,
) -> None:
    path = path_table(12)
    motion = generate(model, path, aggregation="intent", series="S2")
    assert list(motion.used) == [True, False, True]
    assert np.all(motion.weights[:, 1] == 0.0)
    np.testing.assert_allclose(motion.weights.sum(axis=1), 1.0, rtol=1e-14)
    # between the two it still follows the likelihoods, as the paper's does between all three
    paper = generate(model, path)
    pair = paper.weights[:, [0, 2]] / paper.weights[:, [0, 2]].sum(axis=1, keepdims=True)
    np.testing.assert_allclose(motion.weights[:, [0, 2]], pair, rtol=1e-9, atol=1e-300)


@pytest.mark.parametrize("aggregation", ["paper", "intent"])
def test_a_series_the_models_do_not_have_is_refused_naming_theirs(
    model: ProSIPModel, aggregation: str
) -> None:
    with pytest.raises(
        ConfigError, match=r"'no_such_style', which the models do not have .*S1, S2"
    ):
        generate(model, path_table(5), aggregation=aggregation, series="no_such_style")  # type: ignore[arg-type]


def test_the_intent_aggregation_needs_a_series(model: ProSIPModel) -> None:
    with pytest.raises(ConfigError, match="needs the series"):
        generate(model, path_table(5), aggregation="intent")


def test_points_beyond_a_sub_models_training_range_are_flagged(model: ProSIPModel) -> None:
    path = path_table(20)
    low = min(sub.summary.feature_min[0] for sub in model.submodels)
    path.loc[:4, ["kappa1", "kappa2"]] = low - 0.5
    motion = generate(model, path)
    assert not motion.in_range[:5].any() and motion.extrapolated[:5].all()
    inside = path_features(path, FAST.feature_map)[5:, 0]
    for k, sub in enumerate(model.submodels):
        expected = (inside >= sub.summary.feature_min[0]) & (inside <= sub.summary.feature_max[0])
        np.testing.assert_array_equal(motion.in_range[5:, k], expected)
    assert not motion.extrapolated[5:].all() or not motion.in_range[5:].any()
