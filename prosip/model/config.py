"""Settings of the ProSIP model (paper Section V), one frozen dataclass."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any, Literal, get_args

from prosip.errors import ConfigError

__all__ = ["FEATURE_KINDS", "N_Y", "FeatureKind", "ModelConfig"]

FeatureKind = Literal["mean", "k1k2", "phase"]
FEATURE_KINDS: tuple[str, ...] = get_args(FeatureKind)

N_Y = 7
"""Size of the observation y = [d_x, d_y, d_z, q_x, q_y, q_z, phi]."""


@dataclass(frozen=True)
class ModelConfig:
    """How the N+1 sub-models are built, trained and conditioned.

    Attributes:
        features: the input of the basis. ``"mean"``: mean curvature (kappa1 + kappa2) / 2 (the
            paper's choice); ``"k1k2"``: [kappa1, kappa2] with the element-wise product of the
            per-feature RBFs (eq. 3); ``"phase"``: the normalised time of each trial, 0..1 (the
            classical time-indexed ProMP baseline).
        n_basis: RBFs per output dimension, G (so N_z = 7 G).
        width_scale: RBF width sigma = width_scale * standard deviation of the feature in the
            sub-model's data. Below 1 because 8 RBFs as wide as the feature's spread overlap so
            much that their Gram matrix has a condition number near 1e10.
        k0: strength of the normal-inverse-Wishart prior of the MAP phase (> 0).
        mle_max_iter: EM iterations at most in the MLE phase.
        map_max_iter: EM iterations at most in the MAP phase (0 skips it).
        tol: a phase stops when the objective grows by less than ``tol`` nats per data point.
        eps_p: (7,) path uncertainty vector epsilon^p of eq. 10, in the units of y [m, -, rad].
        jitter: added to the diagonals of Sigma_z and Sigma_y in every M-step, so that they
            stay positive definite when a direction of z or a dimension of y is not excited.
    """

    features: FeatureKind = "mean"
    n_basis: int = 8
    width_scale: float = 0.5
    k0: float = 1.0
    mle_max_iter: int = 300
    map_max_iter: int = 100
    tol: float = 1e-6
    eps_p: tuple[float, ...] = field(default=(0.0,) * N_Y)
    jitter: float = 1e-10

    def __post_init__(self) -> None:
        if self.features not in FEATURE_KINDS:
            raise ConfigError(f"features is {self.features!r}; valid: {', '.join(FEATURE_KINDS)}")
        if self.n_basis < 1:
            raise ConfigError(f"n_basis is {self.n_basis}; it must be >= 1")
        if not self.width_scale > 0:
            raise ConfigError(f"width_scale is {self.width_scale}; it must be > 0")
        if not self.k0 > 0:
            raise ConfigError(f"k0 is {self.k0}; the MAP phase needs k0 > 0")
        if self.mle_max_iter < 1 or self.map_max_iter < 0:
            raise ConfigError(
                f"mle_max_iter={self.mle_max_iter}, map_max_iter={self.map_max_iter}; "
                "need mle_max_iter >= 1 and map_max_iter >= 0"
            )
        if not self.tol >= 0 or not self.jitter >= 0:
            raise ConfigError(f"tol={self.tol}, jitter={self.jitter}; both must be >= 0")
        if len(self.eps_p) != N_Y:
            raise ConfigError(f"eps_p has {len(self.eps_p)} entries; it needs one per y: {N_Y}")

    def to_dict(self) -> dict[str, Any]:
        """The settings as plain JSON-able values."""
        values = dataclasses.asdict(self)
        values["eps_p"] = list(self.eps_p)
        return values

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> ModelConfig:
        """Settings from :meth:`to_dict` output; unknown keys are an error, missing ones default."""
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(values) - known)
        if unknown:
            raise ConfigError(f"unknown model settings {unknown}; valid: {sorted(known)}")
        values = dict(values)
        if "eps_p" in values:
            values["eps_p"] = tuple(float(v) for v in values["eps_p"])
        return cls(**values)
