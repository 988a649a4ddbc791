"""Baselines fitted on the same trials, predicting xi on a path like ProSIP does.

(a) The classical time-indexed ProMP: the same basis and EM code with the phase (normalised
    time of each demonstration) as the feature, so it is ProSIP with ``features="phase"``,
    including the N + 1 sub-models and their likelihood weighting; only the feature differs.
(b) Kernel regression on the whole training set: Nadaraya-Watson with a Gaussian kernel on
    the standardised [features, phi]. Its cost is the real one of database methods (KMP, GPR):
    it keeps all n training points and every prediction weighs all of them, O(N_p n) time,
    with the kernel evaluated in blocks of bounded size so that memory stays O(n). Exact GPR
    would need O(n^2) work per conjugate-gradient iteration (4e10 kernel values for the
    paper's 202 306 points), inducing points would change the method; Nadaraya-Watson is the
    exact zero-order kernel regression and also gives a local predictive covariance.
(c) The constant motion: the mean xi of the series the path declares, over all its
    demonstrations, everywhere on the path. It knows the intended style and nothing of the
    geometry: a benchmark on which it scores as well as ProSIP measures nothing.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.errors import ConfigError, ModelError
from prosip.model.config import FeatureMap, ModelConfig
from prosip.model.data import (
    CONTEXT_COLUMNS,
    TrainingData,
    path_features,
    path_observation,
    training_data,
)
from prosip.model.prosip import ProSIPModel, SubModel, train
from prosip.settings import Settings, setting

__all__ = [
    "CONSTANT_FEATURES",
    "ConstantMotion",
    "KernelConfig",
    "KernelRegression",
    "Prediction",
    "constant_motion",
    "fit_constant",
    "fit_kernel_regression",
    "fit_promp",
    "predict_constant",
    "predict_kernel_regression",
    "promp_config",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class KernelConfig(Settings):
    """Settings of the kernel-regression baseline.

    Attributes:
        bandwidth: width of the Gaussian kernel in standard deviations of each input.
        noise: variance added to the diagonal of the predictive covariance [m^2, -].
        max_kernel_elements: kernel values evaluated at once (8 bytes each); bounds memory.
    """

    bandwidth: float = setting(
        0.3,
        low=0,
        low_open=True,
        doc="Gaussian kernel width in standard deviations of each input [-]",
    )
    noise: float = setting(
        1e-8, low=0, doc="variance added to the diagonal of the predictive covariance [m^2, -]"
    )
    max_kernel_elements: int = setting(
        2**23, low=1, doc="kernel values evaluated at once (8 bytes each); bounds the memory"
    )


@dataclass(frozen=True)
class KernelRegression:
    """The kernel-regression database.

    Attributes:
        inputs: (n, H + 1) standardised training inputs [features, phi].
        outputs: (n, D) training outputs: xi [m, -], and the normal force [N] where learned.
        offset: (H + 1,) input means used for the standardisation.
        scale: (H + 1,) input standard deviations used for the standardisation.
        features: the feature map of the inputs.
        config: kernel settings.
    """

    inputs: FloatArray
    outputs: FloatArray
    offset: FloatArray
    scale: FloatArray
    features: FeatureMap
    config: KernelConfig


@dataclass(frozen=True)
class Prediction:
    """Predicted outputs along a path of N_p points: xi, and the normal force where learned.

    Attributes:
        xi: (N_p, D) mean [m, -, N].
        cov: (N_p, D, D) predictive covariance.
    """

    xi: FloatArray
    cov: FloatArray


@dataclass(frozen=True)
class ConstantMotion:
    """One pose for every point: a series' mean xi (and force, where learned) and the spread
    of its samples about it.

    Attributes:
        series: the series.
        xi: (D,) mean outputs [m, -, N].
        cov: (D, D) covariance of the series' samples.
    """

    series: str
    xi: FloatArray
    cov: FloatArray


CONSTANT_FEATURES = FeatureMap("phase", "object")
"""The constant reads no feature; the phase asks the least of the table (its time ``t``)."""


def fit_constant(frame: pd.DataFrame, series: str) -> ConstantMotion:
    """The mean xi of one series' samples.

    Raises:
        ConfigError: the table has no such series (the message lists its series).
        ModelError: the table lacks xi columns or holds non-finite xi.
    """
    return constant_motion(training_data(frame, CONSTANT_FEATURES), series)


def constant_motion(data: TrainingData, series: str) -> ConstantMotion:
    """The mean xi of one series' samples in ``data``.

    Raises:
        ConfigError: the data has no such series (the message lists its series).
    """
    if series not in data.series:
        raise ConfigError(f"series {series!r} is not in the table (has {', '.join(data.series)})")
    xi = data.select(data.series.index(series)).y[:, : len(data.outputs)]
    return ConstantMotion(series, xi.mean(axis=0), np.atleast_2d(np.cov(xi, rowvar=False)))


def predict_constant(model: ConstantMotion, n_points: int) -> Prediction:
    """The constant motion on a path of ``n_points`` points."""
    return Prediction(xi=np.tile(model.xi, (n_points, 1)), cov=np.tile(model.cov, (n_points, 1, 1)))


def promp_config(config: ModelConfig | None = None) -> ModelConfig:
    """The settings of the time-indexed ProMP: ProSIP's, with the phase as the only feature."""
    return dataclasses.replace(config or ModelConfig(), features="phase")


def fit_promp(
    frame: pd.DataFrame,
    config: ModelConfig | None = None,
    trained: dict[str, SubModel] | None = None,
) -> ProSIPModel:
    """The time-indexed ProMP: ProSIP's sub-models with the phase as the only feature
    (``trained`` as for :func:`prosip.model.prosip.train`).

    Predict with :func:`prosip.model.aggregation.generate`; on a path the phase is its arc
    length ``s``.
    """
    return train(frame, promp_config(config), trained)


def fit_kernel_regression(
    frame: pd.DataFrame, features: FeatureMap, config: KernelConfig | None = None
) -> KernelRegression:
    """Store the standardised training set.

    Raises:
        ModelError: bad table (as :func:`prosip.model.prosip.train`) or a constant input.
    """
    data = training_data(frame, features)
    n_outputs = len(data.outputs)
    raw = np.concatenate([data.x, data.y[:, n_outputs:]], axis=1)
    offset, scale = raw.mean(axis=0), raw.std(axis=0)
    flat = scale <= 1e-12 * np.maximum(1.0, np.abs(offset))
    if flat.any():
        name = (*data.feature_names, *CONTEXT_COLUMNS)[int(np.argmax(flat))]
        raise ModelError(
            f"kernel-regression input '{name}' is constant in the training data; the kernel "
            "needs inputs that vary"
        )
    return KernelRegression(
        inputs=(raw - offset) / scale,
        outputs=data.y[:, :n_outputs],
        offset=offset,
        scale=scale,
        features=features,
        config=config or KernelConfig(),
    )


def predict_kernel_regression(model: KernelRegression, path: pd.DataFrame) -> Prediction:
    """Kernel-weighted mean and covariance of the training outputs at each path point.

    The weights are normalised in log space, so a point far from all training data takes the
    nearest training points instead of dividing zero by zero.
    """
    n_outputs = model.outputs.shape[1]
    raw = np.concatenate(
        [path_features(path, model.features), path_observation(path, n_outputs)[:, n_outputs:]],
        axis=1,
    )
    queries = (raw - model.offset) / model.scale
    centre = model.outputs.mean(axis=0)
    outputs = model.outputs - centre
    pairs = np.triu_indices(n_outputs)
    products = outputs[:, pairs[0]] * outputs[:, pairs[1]]
    norms = np.sum(model.inputs**2, axis=1)
    block = max(1, model.config.max_kernel_elements // len(model.inputs))
    means, seconds = [], []
    for start in range(0, len(queries), block):
        weights = _kernel_weights(model, norms, queries[start : start + block])
        means.append(weights @ outputs)
        seconds.append(weights @ products)
    mean = np.concatenate(means)
    second = np.zeros((len(mean), n_outputs, n_outputs))
    second[:, pairs[0], pairs[1]] = np.concatenate(seconds)
    second[:, pairs[1], pairs[0]] = second[:, pairs[0], pairs[1]]
    cov = second - mean[:, :, None] * mean[:, None, :] + model.config.noise * np.eye(n_outputs)
    return Prediction(xi=mean + centre, cov=cov)


def _kernel_weights(model: KernelRegression, norms: FloatArray, queries: FloatArray) -> FloatArray:
    """(m, n) normalised Gaussian kernel weights of the n training points for queries (m, H + 1);
    norms: (n,) squared norms of the training inputs."""
    # in place on one (m, n) array: the kernel of a block is the largest array of the
    # evaluation, and temporaries of its size doubled the time
    weights: FloatArray = queries @ model.inputs.T
    weights *= -2.0
    weights += norms[None, :]
    weights += np.sum(queries**2, axis=1)[:, None]
    np.maximum(weights, 0.0, out=weights)
    weights *= -0.5 / model.config.bandwidth**2
    weights -= weights.max(axis=1, keepdims=True)
    np.exp(weights, out=weights)
    weights /= weights.sum(axis=1, keepdims=True)
    return weights
