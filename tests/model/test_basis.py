"""The RBF basis of eqs. 2-4: placement from the data, per-feature product, bad features."""

from __future__ import annotations

import numpy as np
import pytest

from prosip.errors import ModelError, ProsipError
from prosip.model.basis import fit_basis


def test_centres_spread_evenly_over_the_feature_range_and_widths_follow_its_spread(
    rng: np.random.Generator,
) -> None:
    x = rng.uniform(0.2, 0.9, (500, 1))
    basis = fit_basis(x, n_outputs=7, n_basis=6, width_scale=0.5, names=("mean curvature",))
    assert basis.centres.shape == (7, 6, 1)
    for d in range(7):
        np.testing.assert_allclose(basis.centres[d, :, 0], np.linspace(x.min(), x.max(), 6))
        np.testing.assert_allclose(basis.widths[d, :, 0], 0.5 * x.std())
    assert basis.n_latent == 42


def test_a_basis_function_is_one_at_its_centre_and_exp_minus_half_one_width_away(
    rng: np.random.Generator,
) -> None:
    basis = fit_basis(rng.uniform(0.0, 1.0, (200, 1)), 7, 5, 0.5, ("mean curvature",))
    centre, width = basis.centres[2, 3, 0], basis.widths[2, 3, 0]
    values = basis.matrix(np.array([[centre], [centre + width]]), d=2)[:, 3]
    np.testing.assert_allclose(values, [1.0, np.exp(-0.5)], rtol=1e-14)


def test_two_features_multiply_their_per_feature_kernels_elementwise(
    rng: np.random.Generator,
) -> None:
    x = rng.uniform(0.0, 1.0, (300, 2)) * [1.0, 0.5]
    basis = fit_basis(x, 7, 4, 0.5, ("kappa1", "kappa2"))
    per_feature = [
        fit_basis(x[:, [h]], 7, 4, 0.5, (f"kappa{h + 1}",)).matrix(x[:, [h]], d=0) for h in (0, 1)
    ]
    np.testing.assert_allclose(basis.matrix(x, d=0), per_feature[0] * per_feature[1], rtol=1e-13)


def test_matrices_stack_the_matrix_of_every_output_dimension(rng: np.random.Generator) -> None:
    x = rng.uniform(0.0, 1.0, (40, 1))
    basis = fit_basis(x, 7, 3, 0.5, ("mean curvature",))
    stacked = basis.matrices(x)
    assert stacked.shape == (7, 40, 3)
    for d in range(7):
        np.testing.assert_array_equal(stacked[d], basis.matrix(x, d))


def test_a_constant_feature_is_a_model_error_naming_it() -> None:
    x = np.column_stack([np.linspace(0.0, 1.0, 10), np.full(10, 0.3)])
    with pytest.raises(ModelError, match="'kappa2' is constant") as caught:
        fit_basis(x, 7, 4, 0.5, ("kappa1", "kappa2"))
    assert isinstance(caught.value, ProsipError)


def test_features_beyond_the_training_range_are_held_at_its_edge() -> None:
    basis = fit_basis(np.linspace(0.1, 0.3, 50)[:, None], 7, 8, 0.5, ("mean curvature",))
    edge = basis.matrices(np.array([[0.3]]))
    np.testing.assert_array_equal(basis.matrices(np.array([[0.45]])), edge)
    np.testing.assert_array_equal(
        basis.matrices(np.array([[0.0]])), basis.matrices(np.array([[0.1]]))
    )
    inside = basis.matrices(np.array([[0.2]]))
    assert edge.max() == pytest.approx(1.0) and inside.max() > 0.5
