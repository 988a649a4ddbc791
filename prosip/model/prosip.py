"""The ProSIP: N sub-models, one per demonstration series, and the combined sub-model k = 0."""

from __future__ import annotations

import hashlib
from dataclasses import dataclass

import numpy as np
import pandas as pd

from prosip.errors import ConfigError, ModelError
from prosip.model.basis import RBFBasis, fit_basis
from prosip.model.config import ModelConfig
from prosip.model.data import XI_COLUMNS, TrainingData, training_data
from prosip.model.em import FitHistory, Params, fit, trial_stats

__all__ = [
    "ALL_SERIES",
    "ProSIPModel",
    "SubModel",
    "TrainingSummary",
    "submodel_data",
    "train",
    "train_submodel",
]

ALL_SERIES = "all"
"""Name of the combined sub-model k = 0, trained on every trial."""


@dataclass(frozen=True)
class TrainingSummary:
    """What a sub-model was trained on.

    Attributes:
        series: the series name, or ``ALL_SERIES`` for k = 0.
        n_trials: number of trials J.
        n_points: number of data points n.
        feature_names: (H,) names of the features.
        feature_min: (H,) smallest value of each feature in the data.
        feature_max: (H,) largest value of each feature in the data.
        context_min: (C,) smallest value of each context entry of y (phi) in the data; empty
            for a record that predates it.
        context_max: (C,) largest value of each context entry.
        process_speed: the demonstrations' median speed along the surface [m/s], the robot's
            default speed limit (None if it was not recorded).
        outputs: (D,) what the sub-model predicts: xi, and the normal force ``f_n`` where the
            demonstrations carry it.
    """

    series: str
    n_trials: int
    n_points: int
    feature_names: tuple[str, ...]
    feature_min: tuple[float, ...]
    feature_max: tuple[float, ...]
    process_speed: float | None = None
    context_min: tuple[float, ...] = ()
    context_max: tuple[float, ...] = ()
    outputs: tuple[str, ...] = XI_COLUMNS


@dataclass(frozen=True)
class SubModel:
    """One trained linear-Gaussian sub-model k (eq. 1).

    Attributes:
        index: k; 0 is the combined sub-model.
        config: the settings it was trained with.
        basis: its RBFs (fitted to its own data).
        params: mu_z (N_z,), Sigma_z (N_z, N_z), diagonal Sigma_y (D + 1,).
        history: objective per EM iteration of the MLE and the MAP phase.
        summary: its training data.
    """

    index: int
    config: ModelConfig
    basis: RBFBasis
    params: Params
    history: FitHistory
    summary: TrainingSummary

    @property
    def name(self) -> str:
        """The series the sub-model encodes, ``ALL_SERIES`` for k = 0."""
        return self.summary.series


_SHARED_SETTINGS = ("features", "curvature", "n_basis")
"""The settings every sub-model of a model shares: the basis is read on the same inputs, at the
same curvature scale, with as many RBFs, so that their predictions may be aggregated."""


@dataclass(frozen=True)
class ProSIPModel:
    """The N + 1 sub-models; ``submodels[k]`` has index k."""

    submodels: tuple[SubModel, ...]

    def __post_init__(self) -> None:
        indices = [sub.index for sub in self.submodels]
        if indices != list(range(len(self.submodels))) or not self.submodels:
            raise ModelError(f"sub-model indices are {indices}; need 0, 1, ..., N in order")
        for setting in _SHARED_SETTINGS:
            values = {str(getattr(sub.config, setting)) for sub in self.submodels}
            if len(values) != 1:
                listed = ", ".join(sorted(values))
                raise ModelError(
                    f"sub-models were trained with different {setting} ({listed}): train them "
                    "all with one configuration"
                )
        outputs = {sub.summary.outputs for sub in self.submodels}
        if len(outputs) != 1:
            names = " and ".join(", ".join(o) for o in sorted(outputs))
            raise ModelError(
                f"sub-models predict different outputs ({names}): train them all on one dataset"
            )

    @property
    def outputs(self) -> tuple[str, ...]:
        """What every sub-model predicts (xi, and the normal force where it was learned)."""
        return self.submodels[0].summary.outputs

    @property
    def config(self) -> ModelConfig:
        """The settings of the combined sub-model (all share the feature kind)."""
        return self.submodels[0].config

    @property
    def series(self) -> tuple[str, ...]:
        """Names of the series of sub-models 1..N."""
        return tuple(sub.name for sub in self.submodels[1:])


def train(
    frame: pd.DataFrame,
    config: ModelConfig | None = None,
    trained: dict[str, SubModel] | None = None,
) -> ProSIPModel:
    """Train sub-model 0 on all trials and sub-model k on series k (series sorted by name).

    Args:
        frame: the feature table, one row per sample (see :mod:`prosip.model.data`).
        config: settings; defaults to ``ModelConfig()``.
        trained: sub-models trained before, by :func:`_training_key`, filled as it goes: a
            sub-model of the same index, name, settings and data, to the byte, is taken from
            it instead of being trained again (EM is deterministic, so it is the same). Leaving
            one trial out keeps the other series' data as it is.

    Raises:
        ModelError: bad table (missing columns, NaN, a series with < 2 trials, a constant
            feature) or a covariance that became singular; the message names the sub-model.
    """
    config = config or ModelConfig()
    data = training_data(frame, config.feature_map)
    memo = {} if trained is None else trained

    def submodel(part: TrainingData, index: int, name: str) -> SubModel:
        key = _training_key(part, index, name, config)
        if key not in memo:
            memo[key] = train_submodel(part, index, name, config)
        return memo[key]

    combined = submodel(data, 0, ALL_SERIES)
    per_series = [submodel(data.select(k), k + 1, name) for k, name in enumerate(data.series)]
    return ProSIPModel(submodels=(combined, *per_series))


def _training_key(data: TrainingData, index: int, name: str, config: ModelConfig) -> str:
    """SHA-256 of everything a sub-model is trained from: its index, name and settings, and
    its data's arrays (values, shapes and types) and names."""
    digest = hashlib.sha256(repr((index, name, config, data.trials, data.feature_names)).encode())
    for array in (data.x, data.y, data.starts):
        digest.update(repr((array.dtype.str, array.shape)).encode())
        digest.update(np.ascontiguousarray(array).tobytes())
    return digest.hexdigest()


def submodel_data(data: TrainingData, series: str) -> tuple[int, TrainingData]:
    """The index k and the training data of the sub-model of ``series`` (:data:`ALL_SERIES`
    for the combined model k = 0).

    Raises:
        ConfigError: the data has no such series; the message lists the known ones.
    """
    if series == ALL_SERIES:
        return 0, data
    if series not in data.series:
        raise ConfigError(
            f"series {series!r} is not in the table (has {', '.join(data.series)}; "
            f"or {ALL_SERIES!r} for the combined model)"
        )
    k = data.series.index(series)
    return k + 1, data.select(k)


def train_submodel(
    data: TrainingData,
    index: int,
    name: str,
    config: ModelConfig,
    process_speed: float | None = None,
) -> SubModel:
    """Fit the basis to the data's features, then run the MLE-then-MAP EM schedule;
    ``process_speed`` [m/s] is recorded in the summary.

    Raises:
        ModelError: as :func:`train`, prefixed with the sub-model's index and name.
    """
    try:
        n_y = data.y.shape[1]
        basis = fit_basis(data.x, n_y, config.n_basis, config.width_scale, data.feature_names)
        stats = trial_stats(basis, data.x, data.y, data.starts)
        params, history = fit(stats, config)
    except ModelError as error:
        raise ModelError(f"sub-model {index} ('{name}'): {error.message}") from error
    n_outputs = len(data.outputs)
    summary = TrainingSummary(
        series=name,
        n_trials=data.n_trials,
        n_points=data.n_points,
        feature_names=data.feature_names,
        feature_min=tuple(float(v) for v in np.min(data.x, axis=0)),
        feature_max=tuple(float(v) for v in np.max(data.x, axis=0)),
        process_speed=process_speed,
        context_min=tuple(float(v) for v in np.min(data.y[:, n_outputs:], axis=0)),
        context_max=tuple(float(v) for v in np.max(data.y[:, n_outputs:], axis=0)),
        outputs=data.outputs,
    )
    return SubModel(index, config, basis, params, history, summary)
