"""Conditioning a sub-model on a path with some entries of y observed (paper V-C, eqs. 9-10).

One E-step with a selection matrix E of the observed rows of y. Since Sigma_y is diagonal,
(E Phi_i)^T (E Sigma_y E^T)^-1 (E Phi_i) = Phi_i^T W_i Phi_i with W_i = diag(observed / sigma_y):
the selection becomes a per-point weight, and the unknown entries never enter the sums.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from prosip.model.basis import RBFBasis
from prosip.model.em import Params, noise_precision
from prosip.model.latent import add_to_diagonal_blocks, project_cov, project_mean
from prosip.model.linalg import spd_inverse

__all__ = ["Conditioned", "condition", "marginal"]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


@dataclass(frozen=True)
class Conditioned:
    """A sub-model conditioned on the observed entries along a path of N_p points.

    Attributes:
        mu_z: (N_z,) posterior mean mu_z^p of the latent.
        sigma_z: (N_z, N_z) posterior covariance Sigma_z^p.
        mean: (N_p, D) mu_y,i = Phi_i mu_z^p (eq. 9).
        cov: (N_p, D, D) Sigma_y,i = eps_p eps_p^T + Phi_i Sigma_z^p Phi_i^T (eq. 10).
    """

    mu_z: FloatArray
    sigma_z: FloatArray
    mean: FloatArray
    cov: FloatArray


def condition(
    basis: RBFBasis,
    params: Params,
    x: FloatArray,
    y: FloatArray,
    observed: BoolArray,
    eps_p: FloatArray,
) -> Conditioned:
    """Condition on the observed entries of y along a path.

    Args:
        basis, params: the sub-model.
        x: (N_p, H) features of the path points.
        y: (N_p, D) observations; entries not observed are ignored (may be NaN).
        observed: (D,) or (N_p, D) which entries of y are observed (the selection E).
        eps_p: (D,) path uncertainty vector of eq. 10 [units of y].

    Raises:
        ModelError: Sigma_z or Sigma_y of the sub-model is singular.
    """
    bases = basis.matrices(x)
    mask = np.broadcast_to(observed, y.shape)
    weight = np.where(mask, noise_precision(params.sigma_y), 0.0)
    gram = np.matmul(bases.transpose(0, 2, 1) * weight.T[:, None, :], bases)
    moment = np.einsum("dng,nd->dg", bases, weight * np.where(mask, y, 0.0))
    precision_z, _ = spd_inverse(params.sigma_z, "Sigma_z")
    sigma_z, _ = spd_inverse(
        add_to_diagonal_blocks(precision_z, gram), "the posterior precision on the path"
    )
    mu_z = sigma_z @ (precision_z @ params.mu_z + moment.ravel())
    cov = project_cov(bases, sigma_z) + np.outer(eps_p, eps_p)
    return Conditioned(mu_z=mu_z, sigma_z=sigma_z, mean=project_mean(bases, mu_z), cov=cov)


def marginal(basis: RBFBasis, params: Params, x: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The unconditioned distribution of y at features x: (N_p, H).

    Returns:
        mean (N_p, D) = Phi_i mu_z and cov (N_p, D, D) = Sigma_y + Phi_i Sigma_z Phi_i^T.
    """
    bases = basis.matrices(x)
    cov = project_cov(bases, params.sigma_z) + np.diag(params.sigma_y)
    return project_mean(bases, params.mu_z), cov
