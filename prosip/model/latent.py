"""The dimension-major layout of the latent z = [z_1 | ... | z_D], z_d: (G,).

Phi_i = blockdiag(b_{1,i}^T, ..., b_{D,i}^T) with b_{d,i} row i of the basis matrix of output
dimension d, so the products with Phi reduce to per-block operations on (D, n, G) matrices.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "add_to_diagonal_blocks",
    "block_diagonal",
    "diagonal_blocks",
    "project_cov",
    "project_mean",
]

FloatArray = NDArray[np.float64]


def add_to_diagonal_blocks(matrix: FloatArray, blocks: FloatArray) -> FloatArray:
    """A copy of matrix: (..., DG, DG) with blocks: (..., D, G, G) added on its diagonal."""
    n_outputs, size = blocks.shape[-3], blocks.shape[-1]
    lead = np.broadcast_shapes(matrix.shape[:-2], blocks.shape[:-3])
    out = np.broadcast_to(matrix, (*lead, n_outputs * size, n_outputs * size)).copy()
    view = out.reshape(*lead, n_outputs, size, n_outputs, size)
    for d in range(n_outputs):
        view[..., d, :, d, :] += blocks[..., d, :, :]
    return out


def diagonal_blocks(matrix: FloatArray, n_outputs: int) -> FloatArray:
    """The D diagonal (G, G) blocks of matrix: (..., DG, DG) -> (..., D, G, G)."""
    size = matrix.shape[-1] // n_outputs
    view = matrix.reshape(*matrix.shape[:-2], n_outputs, size, n_outputs, size)
    blocks: FloatArray = np.einsum("...agah->...agh", view)
    return blocks


def block_diagonal(matrix: FloatArray, n_outputs: int) -> FloatArray:
    """matrix: (DG, DG) with its off-diagonal (G, G) blocks set to zero."""
    return add_to_diagonal_blocks(np.zeros_like(matrix), diagonal_blocks(matrix, n_outputs))


def project_mean(bases: FloatArray, mu: FloatArray) -> FloatArray:
    """Phi_i mu for every point: bases (D, n, G), mu (DG,) -> (n, D)."""
    n_outputs, _, size = bases.shape
    mean: FloatArray = np.einsum("dng,dg->nd", bases, mu.reshape(n_outputs, size))
    return mean


def project_cov(bases: FloatArray, sigma: FloatArray) -> FloatArray:
    """Phi_i Sigma Phi_i^T for every point: bases (D, n, G), sigma (DG, DG) -> (n, D, D)."""
    n_outputs, n_points, size = bases.shape
    # one batched matmul per output row a first: BLAS, where a 4-index einsum is a slow loop
    left = np.matmul(bases, sigma.reshape(n_outputs, size, n_outputs * size))
    cov: FloatArray = np.einsum(
        "anbh,bnh->nab", left.reshape(n_outputs, n_points, n_outputs, size), bases
    )
    return cov
