"""Settings of the ProSIP model (paper Section V), one frozen dataclass."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, get_args

from prosip.errors import SettingError
from prosip.settings import Settings, setting
from prosip.tables.columns import CURVATURE_COLUMNS

__all__ = ["FEATURE_KINDS", "N_Y", "CurvatureScale", "FeatureKind", "FeatureMap", "ModelConfig"]

FeatureKind = Literal["mean", "k1k2", "phase"]
FEATURE_KINDS: tuple[str, ...] = get_args(FeatureKind)

CurvatureScale = Literal["object", "tool"]
"""Which principal curvatures the features are made of (:data:`CURVATURE_COLUMNS`)."""

N_Y = 7
"""Size of the observation y = [d_x, d_y, d_z, q_x, q_y, q_z, phi]."""


@dataclass(frozen=True)
class FeatureMap:
    """What the basis of a model reads from a table.

    Attributes:
        kind: mean curvature, both principal curvatures, or the phase (see ModelConfig).
        curvature: the scale of the curvatures (unused by the phase).
    """

    kind: FeatureKind
    curvature: CurvatureScale

    @property
    def columns(self) -> list[str]:
        """The table columns the features are computed from."""
        return ["t"] if self.kind == "phase" else list(CURVATURE_COLUMNS[self.curvature])


@dataclass(frozen=True)
class ModelConfig(Settings):
    """How the N+1 sub-models are built, trained and conditioned.

    Attributes:
        features: the input of the basis. ``"mean"``: mean curvature (kappa1 + kappa2) / 2 (the
            paper's choice); ``"k1k2"``: [kappa1, kappa2] with the element-wise product of the
            per-feature RBFs (eq. 3); ``"phase"``: the normalised time of each trial, 0..1 (the
            classical time-indexed ProMP baseline).
        curvature: the scale of those curvatures: ``"object"``, normalised by each object's
            own minimum and maximum (the paper's), or ``"tool"``, times the sponge's
            half-width, which is the same for the same physical edge on any object.
        n_basis: RBFs per output dimension, G (so N_z = 7 G); at most 64, so that a setting
            such as 1e9 is refused before the EM allocates its (N_z, N_z) covariances.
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

    features: FeatureKind = setting(
        "mean",
        doc=(
            "basis input: mean curvature (paper), [kappa1, kappa2], or normalised time (the ProMP "
            "baseline)"
        ),
    )
    curvature: CurvatureScale = setting(
        "tool",
        doc=(
            "scale of the curvatures: normalised by each object's min and max (the paper's), or "
            "times the sponge's half-width (the same for the same physical edge on any object)"
        ),
    )
    n_basis: int = setting(8, low=1, high=64, doc="RBFs per output dimension (at most 64)")
    width_scale: float = setting(
        0.5, low=0, low_open=True, doc="RBF width in standard deviations of the feature [-]"
    )
    k0: float = setting(
        1.0, low=0, low_open=True, doc="strength of the normal-inverse-Wishart prior [-]"
    )
    mle_max_iter: int = setting(
        300, low=1, high=100000, doc="EM iterations at most in the MLE phase"
    )
    map_max_iter: int = setting(
        100, low=0, high=100000, doc="EM iterations at most in the MAP phase (0 skips it)"
    )
    tol: float = setting(
        1e-6, low=0, doc="stop when the objective gains less than this per point [nats]"
    )
    eps_p: tuple[float, ...] = setting(
        (0.0,) * N_Y,
        low=0,
        doc="path uncertainty vector of eq. 10, one entry per y [m, m, m, -, -, -, rad]",
    )
    jitter: float = setting(
        1e-10,
        low=0,
        doc="added to the diagonals of Sigma_z and Sigma_y in every M-step [units of y squared]",
    )

    def check(self) -> None:
        if len(self.eps_p) != N_Y:
            raise SettingError("eps_p", f"has {len(self.eps_p)} entries; it needs one per y: {N_Y}")

    @property
    def feature_map(self) -> FeatureMap:
        """What the basis reads."""
        return FeatureMap(self.features, self.curvature)
