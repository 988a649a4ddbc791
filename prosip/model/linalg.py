"""Batched linear algebra on symmetric positive definite matrices, failing as ModelError."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from prosip.errors import ModelError

__all__ = ["gaussian_logpdf", "spd_cholesky", "spd_inverse", "symmetrise"]

FloatArray = NDArray[np.float64]


def symmetrise(a: FloatArray) -> FloatArray:
    """(a + a^T) / 2 over the last two axes: (..., n, n)."""
    return 0.5 * (a + np.swapaxes(a, -1, -2))


def spd_cholesky(a: FloatArray, what: str) -> FloatArray:
    """Lower Cholesky factors of a: (..., n, n).

    Raises:
        ModelError: some matrix of the batch is not positive definite (singular), named ``what``.
    """
    try:
        lower = np.asarray(np.linalg.cholesky(a), dtype=np.float64)
    except np.linalg.LinAlgError as error:
        raise ModelError(
            f"{what} is singular or not positive definite (Cholesky failed); give more varied "
            "data, fewer basis functions or a larger jitter"
        ) from error
    return lower


def spd_inverse(a: FloatArray, what: str) -> tuple[FloatArray, FloatArray]:
    """Inverses and log-determinants of a: (..., n, n) -> ((..., n, n), (...)).

    Raises:
        ModelError: some matrix of the batch is singular, named ``what``.
    """
    lower = spd_cholesky(a, what)
    lower_inv = np.linalg.inv(lower)
    inverse = symmetrise(np.swapaxes(lower_inv, -1, -2) @ lower_inv)
    logdet = 2.0 * np.log(np.diagonal(lower, axis1=-2, axis2=-1)).sum(axis=-1)
    return inverse, logdet


def gaussian_logpdf(x: FloatArray, mean: FloatArray, cov: FloatArray, what: str) -> FloatArray:
    """log N(x_i | mean_i, cov_i) per row: x, mean: (n, D), cov: (n, D, D) -> (n,)."""
    lower = spd_cholesky(cov, what)
    white = np.linalg.solve(lower, (x - mean)[..., None])[..., 0]
    logdet = 2.0 * np.log(np.diagonal(lower, axis1=-2, axis2=-1)).sum(axis=-1)
    log_density: FloatArray = -0.5 * (
        x.shape[-1] * np.log(2.0 * np.pi) + logdet + (white**2).sum(-1)
    )
    return log_density
