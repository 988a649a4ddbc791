"""The sub-model file format: a sub-model as plain data (its arrays and a JSON-able
description) and back, stored as a record of :data:`SUBMODEL_FORMAT`.

The arrays are ``mu_z`` (N_z,), ``sigma_z`` (N_z, N_z) and ``sigma_y`` (D + 1,) (D outputs: xi,
and the normal force where it was learned, then phi). The description holds the sub-model
index, the settings, the RBF basis (centres and widths, (D + 1, G, H) each, in feature units),
the training data summary (its ``outputs`` among it; a record without them predicts xi) and the
objective of every EM iteration. The file
layer (:mod:`prosip.io.record`) writes the pair as ``<stem>.npz`` with its ``<stem>.json``
sidecar and checks that they belong together.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from prosip.errors import ConfigError, ModelError
from prosip.io.record import RecordFormat, read_record, write_record
from prosip.io.sidecar import sidecar_path
from prosip.model.basis import RBFBasis
from prosip.model.config import ModelConfig
from prosip.model.data import CONTEXT_COLUMNS, FEATURE_NAMES, FORCE_OUTPUT, XI_COLUMNS
from prosip.model.em import FitHistory, Params
from prosip.model.prosip import ProSIPModel, SubModel, TrainingSummary
from prosip.settings import dict_from_settings, settings_from_dict
from prosip.tables.provenance import PROVENANCE_KEY, Provenance

__all__ = [
    "ARRAY_NAMES",
    "SUBMODEL_FORMAT",
    "files_named",
    "load_model",
    "load_submodel",
    "record_from_submodel",
    "save_submodel",
    "submodel_from_record",
]

FloatArray = NDArray[np.float64]

ARRAY_NAMES = ("mu_z", "sigma_z", "sigma_y")
"""The arrays of a sub-model, in file order."""

SUBMODEL_FORMAT = RecordFormat("prosip-submodel", 2, "prosip sub-model", ARRAY_NAMES)
"""Format tag and version of a sub-model file; the version rises when the record changes
(2: the settings name the curvature scale)."""


def save_submodel(sub: SubModel, path: str | Path, provenance: Provenance | None = None) -> Path:
    """Write ``sub`` to ``path`` (``.npz``) and its sidecar, with ``provenance`` in the
    sidecar; return ``path``.

    Raises:
        InputFormatError: ``path`` does not end in ``.npz`` or a value cannot be stored.
    """
    arrays, meta = record_from_submodel(sub)
    if provenance is not None:
        meta = {**meta, PROVENANCE_KEY: provenance.to_json()}
    return write_record(path, SUBMODEL_FORMAT, arrays, meta)


def load_submodel(path: str | Path) -> SubModel:
    """The sub-model written by :func:`save_submodel` to ``path``.

    Raises:
        InputFormatError: the files are missing, truncated, of another format or version, or
            do not belong together; ModelError: the record is malformed (naming the sidecar).
    """
    meta, arrays = read_record(path, SUBMODEL_FORMAT)
    try:
        return submodel_from_record(meta, arrays)
    except ModelError as error:
        raise error.located(sidecar_path(path)) from error


def load_model(paths: Iterable[str | Path]) -> ProSIPModel:
    """Sub-model files (any order) as one model; their indices must be 0..N.

    Raises:
        InputFormatError, ModelError: no file is given, a file is bad (see
            :func:`load_submodel`), or indices are missing or repeated (the message lists the
            files).
    """
    files = [Path(p) for p in paths]
    if not files:
        raise ModelError("no sub-model files given (a model is one .npz file a series)")
    subs = sorted((load_submodel(p) for p in files), key=lambda sub: sub.index)
    try:
        return ProSIPModel(submodels=tuple(subs))
    except ModelError as error:
        raise ModelError(f"{error.message} (files: {files_named(files)})") from error


def files_named(files: Iterable[str | Path]) -> str:
    """The files of a model as its messages list them: ``a.npz, b.npz``."""
    return ", ".join(str(p) for p in files)


def record_from_submodel(sub: SubModel) -> tuple[dict[str, FloatArray], dict[str, Any]]:
    """The arrays (:data:`ARRAY_NAMES`) and the description of a sub-model."""
    arrays = {"mu_z": sub.params.mu_z, "sigma_z": sub.params.sigma_z, "sigma_y": sub.params.sigma_y}
    summary = sub.summary
    meta = {
        "index": sub.index,
        "config": dict_from_settings(sub.config),
        "basis": {"centres": sub.basis.centres.tolist(), "widths": sub.basis.widths.tolist()},
        "training": {
            "series": summary.series,
            "n_trials": summary.n_trials,
            "n_points": summary.n_points,
            "feature_names": list(summary.feature_names),
            "feature_min": list(summary.feature_min),
            "feature_max": list(summary.feature_max),
            "context_min": list(summary.context_min),
            "context_max": list(summary.context_max),
            "process_speed": summary.process_speed,
            "outputs": list(summary.outputs),
        },
        "objective": {"mle": sub.history.mle.tolist(), "map": sub.history.map.tolist()},
    }
    return arrays, meta


def submodel_from_record(meta: Mapping[str, Any], arrays: Mapping[str, FloatArray]) -> SubModel:
    """The sub-model of :func:`record_from_submodel`'s output. A record of format version 1
    predates the curvature setting: its sub-model read the object-normalised curvatures.

    Raises:
        ModelError: the description is malformed or the array shapes do not fit the basis.
    """
    try:
        return _submodel(meta, arrays)
    except (KeyError, TypeError, ValueError, ConfigError) as error:
        raise ModelError(f"malformed sub-model record: {error}") from error


def _submodel(meta: Mapping[str, Any], arrays: Mapping[str, FloatArray]) -> SubModel:
    basis = RBFBasis(
        centres=np.asarray(meta["basis"]["centres"], dtype=np.float64),
        widths=np.asarray(meta["basis"]["widths"], dtype=np.float64),
    )
    n_latent = basis.n_latent
    training = meta["training"]
    outputs = _outputs(training.get("outputs", XI_COLUMNS))
    n_y = len(outputs) + len(CONTEXT_COLUMNS)
    expected = {"mu_z": (n_latent,), "sigma_z": (n_latent, n_latent), "sigma_y": (n_y,)}
    shapes = {name: arrays[name].shape for name in ARRAY_NAMES}
    if basis.centres.ndim != 3 or basis.widths.shape != basis.centres.shape or shapes != expected:
        raise ValueError(f"array shapes {shapes} do not fit the basis {basis.centres.shape}")
    config = settings_from_dict(ModelConfig, _config(meta), "config")
    _check_basis_settings(basis, config, training)
    _check_values(basis, arrays, outputs)
    summary = TrainingSummary(
        series=str(training["series"]),
        n_trials=int(training["n_trials"]),
        n_points=int(training["n_points"]),
        feature_names=tuple(str(n) for n in training["feature_names"]),
        feature_min=tuple(float(v) for v in training["feature_min"]),
        feature_max=tuple(float(v) for v in training["feature_max"]),
        process_speed=_process_speed(training.get("process_speed")),
        context_min=tuple(float(v) for v in training.get("context_min", ())),
        context_max=tuple(float(v) for v in training.get("context_max", ())),
        outputs=outputs,
    )
    return SubModel(
        index=int(meta["index"]),
        config=config,
        basis=basis,
        params=Params(arrays["mu_z"], arrays["sigma_z"], arrays["sigma_y"]),
        history=FitHistory(
            mle=np.asarray(meta["objective"]["mle"], dtype=np.float64),
            map=np.asarray(meta["objective"]["map"], dtype=np.float64),
        ),
        summary=summary,
    )


def _check_basis_settings(
    basis: RBFBasis, config: ModelConfig, training: Mapping[str, Any]
) -> None:
    """Refuse a basis whose size is not what the record's settings make: n_basis RBFs on each
    of the feature kind's inputs, named as the training summary names them.

    Raises:
        ValueError: naming the setting and the basis's shape.
    """
    names = FEATURE_NAMES[config.features]
    if (basis.n_basis, basis.n_features) != (config.n_basis, len(names)):
        raise ValueError(
            f"the basis has {basis.n_basis} RBFs on {basis.n_features} input(s), but the "
            f"settings say n_basis {config.n_basis} on the {len(names)} of features "
            f"{config.features!r}"
        )
    if tuple(training["feature_names"]) != names:
        raise ValueError(
            f"training.feature_names is {list(training['feature_names'])}; features "
            f"{config.features!r} are {list(names)}"
        )


# Plausible magnitudes of a trained sub-model: xi is millimetres to centimetres and quaternion
# components, so its RBF weights stay far below 1e3 and its variances below 1 (m^2 or 1); a
# hand's force is tens of N, its noise below 100 N (1e4 N^2).
_MAX_WEIGHT = 1e3
_MAX_VARIANCE = 1.0
_MAX_FORCE_VARIANCE = 1e4


def _outputs(value: Any) -> tuple[str, ...]:
    """The outputs a record names: xi, or xi and the normal force."""
    outputs = tuple(str(name) for name in value)
    if outputs not in (XI_COLUMNS, (*XI_COLUMNS, FORCE_OUTPUT)):
        raise ValueError(
            f"training.outputs is {list(outputs)}; it must be {list(XI_COLUMNS)}, or those and "
            f"{FORCE_OUTPUT!r}"
        )
    return outputs


def _check_values(
    basis: RBFBasis, arrays: Mapping[str, FloatArray], outputs: tuple[str, ...]
) -> None:
    """Refuse values no training gives: non-finite numbers, widths or variances that are not
    positive, a latent covariance that is not positive definite, implausible magnitudes.

    Raises:
        ValueError: naming the array and the first bad entry.
    """
    checks = (
        ("basis centres", basis.centres, np.isfinite(basis.centres), "finite"),
        ("basis widths", basis.widths, np.isfinite(basis.widths) & (basis.widths > 0), "> 0"),
        (
            "mu_z",
            arrays["mu_z"],
            np.abs(arrays["mu_z"]) <= _MAX_WEIGHT,
            f"finite and at most {_MAX_WEIGHT:g} in magnitude",
        ),
        (
            "sigma_y",
            arrays["sigma_y"],
            (arrays["sigma_y"] > 0) & (arrays["sigma_y"] <= _variance_bounds(outputs)),
            f"in (0, {_MAX_VARIANCE:g}] ({_MAX_FORCE_VARIANCE:g} N^2 for the force)",
        ),
        ("sigma_z", arrays["sigma_z"], np.isfinite(arrays["sigma_z"]), "finite"),
    )
    for name, values, ok, valid in checks:
        if not ok.all():
            at = np.unravel_index(int(np.argmax(~ok)), ok.shape)
            raise ValueError(
                f"{name}{list(map(int, at))} is {float(values[at])}; it must be {valid}"
            )
    sigma_z = arrays["sigma_z"]
    if not np.allclose(sigma_z, sigma_z.T, rtol=1e-8, atol=0.0):
        raise ValueError("sigma_z is not symmetric")
    try:
        np.linalg.cholesky(sigma_z)
    except np.linalg.LinAlgError as error:
        raise ValueError("sigma_z is not positive definite") from error
    if np.diag(sigma_z).max() > _MAX_WEIGHT**2:
        raise ValueError(f"sigma_z's variances exceed {_MAX_WEIGHT**2:g}: not a trained model")


def _variance_bounds(outputs: tuple[str, ...]) -> FloatArray:
    """(D + 1,) the largest plausible noise variance of each entry of y."""
    names = [*outputs, *CONTEXT_COLUMNS]
    return np.array([_MAX_FORCE_VARIANCE if n == FORCE_OUTPUT else _MAX_VARIANCE for n in names])


def _config(meta: Mapping[str, Any]) -> dict[str, Any]:
    """The settings of a record, as the current version names them."""
    config = dict(meta["config"])
    if meta.get("format_version", 1) < 2:
        config.setdefault("curvature", "object")
    return config


# People wipe at 0.1-0.3 m/s: a recorded speed above this is no hand-held wipe, and would
# become the robot's speed limit.
_MAX_PROCESS_SPEED = 2.0  # [m/s]


def _process_speed(value: Any) -> float | None:
    """The recorded demonstration speed [m/s], refused outside (0, 2] m/s."""
    if value is None:
        return None
    speed = float(value)
    if not 0.0 < speed <= _MAX_PROCESS_SPEED:
        raise ValueError(
            f"training.process_speed is {speed:g} m/s; it must be in (0, {_MAX_PROCESS_SPEED:g}] "
            "(a hand-held wipe along a surface)"
        )
    return speed
