"""Radial basis functions of the surface features, one set per output dimension (eqs. 2-4).

Phi(x) = blockdiag(phi_1(x)^T, ..., phi_D(x)^T) is never built: the model works with one
(n, G) basis matrix per output dimension d, whose row i is phi_d(x_i).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from prosip.errors import ModelError

__all__ = ["RBFBasis", "fit_basis"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class RBFBasis:
    """Gaussian RBFs per output dimension on an H-dimensional feature.

    psi_{d,g}(x) = prod_h exp(-(x_h - r_{d,g,h})^2 / (2 sigma_{d,g,h}^2)): the element-wise
    product of the per-feature kernels of eq. 3, which for H = 1 is eq. 4, with x held inside
    the span of the centres.

    Attributes:
        centres: (D, G, H) centres r [feature units].
        widths: (D, G, H) widths sigma [feature units].
    """

    centres: FloatArray
    widths: FloatArray

    @property
    def n_outputs(self) -> int:
        """Output dimensions D."""
        return int(self.centres.shape[0])

    @property
    def n_basis(self) -> int:
        """Basis functions per output dimension G."""
        return int(self.centres.shape[1])

    @property
    def n_features(self) -> int:
        """Feature dimensions H."""
        return int(self.centres.shape[2])

    @property
    def n_latent(self) -> int:
        """Size of the latent z, N_z = D G."""
        return self.n_outputs * self.n_basis

    def matrix(self, x: FloatArray, d: int) -> FloatArray:
        """Basis matrix of output dimension d: (n, G) from features x: (n, H).

        Features beyond the span of the centres (the training data's range) are held at its
        edge: there the Gaussians would fade, and with them the predicted pose would fall to
        zero; held, the model keeps its nearest learned behaviour.
        """
        held = np.clip(x, self.centres[d].min(axis=0), self.centres[d].max(axis=0))
        scaled = (held[:, None, :] - self.centres[d]) / self.widths[d]
        squared: FloatArray = np.einsum("ngh,ngh->ng", scaled, scaled)
        return np.exp(-0.5 * squared)

    def matrices(self, x: FloatArray) -> FloatArray:
        """All basis matrices: (D, n, G) from features x: (n, H); for paths, not training sets."""
        return np.stack([self.matrix(x, d) for d in range(self.n_outputs)])


def fit_basis(
    x: FloatArray, n_outputs: int, n_basis: int, width_scale: float, names: tuple[str, ...]
) -> RBFBasis:
    """The paper's basis for training features x: (n, H).

    Centres are spread evenly over each feature's range in x, widths are ``width_scale`` times
    the feature's standard deviation in x; every output dimension gets the same RBFs.

    Raises:
        ModelError: a feature is constant, so its RBF width would be zero.
    """
    low, high, spread = x.min(axis=0), x.max(axis=0), x.std(axis=0)
    # relative to the values, since the std of a constant column is rounding noise, not 0
    flat = high - low <= 1e-12 * np.maximum(1.0, np.abs(high))
    if flat.any():
        h = int(np.argmax(flat))
        raise ModelError(
            f"feature '{names[h]}' is constant ({low[h]:.6g}) in the training data; the RBF "
            "widths come from its variance, which must be > 0"
        )
    centres = np.linspace(low, high, n_basis)
    widths = np.broadcast_to(width_scale * spread, centres.shape)
    shape = (n_outputs, *centres.shape)
    return RBFBasis(
        centres=np.broadcast_to(centres, shape).copy(),
        widths=np.broadcast_to(widths, shape).copy(),
    )
