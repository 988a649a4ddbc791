"""ProSIP sub-model files: ``<stem>.npz`` with the parameters and ``<stem>.json`` beside it.

The ``.npz`` holds the named arrays ``mu_z`` (N_z,), ``sigma_z`` (N_z, N_z) and ``sigma_y``
(7,). The JSON sidecar holds the format tag and version, the package version, the sub-model
index, the config, the RBF basis (centres and widths, (7, G, H) each, in feature units), the
training data summary, the objective of every EM iteration, and the SHA-256 of the ``.npz``
so that a pair that does not belong together is detected. Both files are written to
temporary names and moved into place only once both are complete.
"""

from __future__ import annotations

import hashlib
import io
import json
import zipfile
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from prosip import __version__
from prosip.errors import ConfigError, ModelError
from prosip.io.atomic import atomic_path
from prosip.model.basis import RBFBasis
from prosip.model.config import N_Y, ModelConfig
from prosip.model.em import FitHistory, Params
from prosip.model.prosip import ProSIPModel, SubModel, TrainingSummary

__all__ = [
    "FORMAT",
    "FORMAT_VERSION",
    "load_model",
    "load_submodel",
    "save_model",
    "save_submodel",
    "sidecar_path",
]

FORMAT = "prosip-submodel"
FORMAT_VERSION = 1
_ARRAYS = ("mu_z", "sigma_z", "sigma_y")

FloatArray = NDArray[np.float64]


def sidecar_path(path: str | Path) -> Path:
    """The JSON sidecar of the sub-model file ``path`` (``<stem>.npz`` -> ``<stem>.json``)."""
    return Path(path).with_suffix(".json")


def save_submodel(sub: SubModel, path: str | Path) -> Path:
    """Write ``sub`` to ``path`` (must end in ``.npz``) and its sidecar; return ``path``.

    Raises:
        ModelError: ``path`` does not end in ``.npz``, or a value cannot be stored (e.g. a
            non-finite objective); then neither file is written.
    """
    path = _npz_path(path)
    try:
        with atomic_path(path) as npz_tmp, atomic_path(sidecar_path(path)) as json_tmp:
            with npz_tmp.open("wb") as stream:
                np.savez(
                    stream,
                    mu_z=sub.params.mu_z,
                    sigma_z=sub.params.sigma_z,
                    sigma_y=sub.params.sigma_y,
                )
            digest = hashlib.sha256(npz_tmp.read_bytes()).hexdigest()
            text = json.dumps(_sidecar(sub, path.name, digest), indent=1, allow_nan=False)
            json_tmp.write_text(text + "\n", encoding="utf-8")
    except ValueError as error:
        raise ModelError(f"cannot write sub-model {sub.index}: {error}", path=path) from error
    return path


def load_submodel(path: str | Path) -> SubModel:
    """Read the sub-model written by :func:`save_submodel` to ``path`` (the ``.npz``).

    Raises:
        ModelError: naming the file: not named .npz, missing, truncated, not a prosip
            sub-model, written by a newer format version, or the two files do not belong
            together.
    """
    path = _npz_path(path)
    sidecar = sidecar_path(path)
    meta = _read_sidecar(sidecar)
    try:
        digest = str(meta["arrays"]["sha256"])
    except (KeyError, TypeError) as error:
        raise ModelError(f"sidecar lacks the array checksum ({error})", path=sidecar) from error
    arrays = _read_arrays(path, digest)
    try:
        return _submodel(meta, arrays)
    except (KeyError, TypeError, ValueError, ConfigError) as error:
        raise ModelError(f"malformed sub-model record: {error}", path=sidecar) from error


def save_model(model: ProSIPModel, directory: str | Path) -> list[Path]:
    """Write every sub-model k to ``directory/<k>.npz`` (+ ``.json``); return the paths."""
    return [save_submodel(sub, Path(directory) / f"{sub.index}.npz") for sub in model.submodels]


def load_model(paths: Iterable[str | Path]) -> ProSIPModel:
    """Read sub-model files (any order) into a model; their indices must be 0..N.

    Raises:
        ModelError: a file is bad (see :func:`load_submodel`) or indices are missing/repeated.
    """
    files = [Path(p) for p in paths]
    subs = sorted((load_submodel(p) for p in files), key=lambda sub: sub.index)
    try:
        return ProSIPModel(submodels=tuple(subs))
    except ModelError as error:
        names = ", ".join(str(p) for p in files)
        raise ModelError(f"{error.message} (files: {names})") from error


def _npz_path(path: str | Path) -> Path:
    path = Path(path)
    if path.suffix != ".npz":
        raise ModelError("a sub-model file name must end in .npz", path=path)
    return path


def _sidecar(sub: SubModel, npz_name: str, digest: str) -> dict[str, Any]:
    summary = sub.summary
    return {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "prosip_version": __version__,
        "index": sub.index,
        "config": sub.config.to_dict(),
        "basis": {"centres": sub.basis.centres.tolist(), "widths": sub.basis.widths.tolist()},
        "training": {
            "series": summary.series,
            "n_trials": summary.n_trials,
            "n_points": summary.n_points,
            "feature_names": list(summary.feature_names),
            "feature_min": list(summary.feature_min),
            "feature_max": list(summary.feature_max),
        },
        "objective": {"mle": sub.history.mle.tolist(), "map": sub.history.map.tolist()},
        "arrays": {"file": npz_name, "names": list(_ARRAYS), "sha256": digest},
    }


def _read_sidecar(sidecar: Path) -> dict[str, Any]:
    """The parsed sidecar, checked to be a prosip sub-model of a readable format version."""
    if not sidecar.is_file():
        raise ModelError(
            "sub-model sidecar not found; a sub-model is <stem>.npz with <stem>.json beside it",
            path=sidecar,
        )
    try:
        meta = json.loads(sidecar.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise ModelError(
            f"not valid JSON, truncated or not a prosip model file ({error})", path=sidecar
        ) from error
    if not isinstance(meta, dict):
        raise ModelError("not a prosip sub-model file: the JSON is not an object", path=sidecar)
    found = meta.get("format")
    if found != FORMAT:
        raise ModelError(
            f"not a prosip sub-model file: format is {found!r}, expected {FORMAT!r}", path=sidecar
        )
    version = meta.get("format_version")
    if not isinstance(version, int) or version < 1:
        raise ModelError(f"format_version is {version!r}; expected an integer >= 1", path=sidecar)
    if version > FORMAT_VERSION:
        raise ModelError(
            f"written in model format version {version} (prosip {meta.get('prosip_version')}); "
            f"this prosip {__version__} reads versions up to {FORMAT_VERSION}: upgrade prosip",
            path=sidecar,
        )
    return meta


def _read_arrays(path: Path, digest: str) -> dict[str, FloatArray]:
    if not path.is_file():
        raise ModelError("sub-model file not found", path=path)
    raw = path.read_bytes()
    if hashlib.sha256(raw).hexdigest() != digest:
        raise ModelError(
            f"does not match its sidecar {sidecar_path(path).name} (SHA-256 differs): it is "
            "truncated, replaced or from another save; write the model again",
            path=path,
        )
    try:
        with np.load(io.BytesIO(raw), allow_pickle=False) as archive:
            missing = [name for name in _ARRAYS if name not in archive.files]
            if missing:
                raise ModelError(f"not a prosip sub-model archive: lacks {missing}", path=path)
            return {name: np.asarray(archive[name], dtype=np.float64) for name in _ARRAYS}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as error:
        raise ModelError(f"not a readable .npz archive ({error})", path=path) from error


def _submodel(meta: dict[str, Any], arrays: dict[str, FloatArray]) -> SubModel:
    basis = RBFBasis(
        centres=np.asarray(meta["basis"]["centres"], dtype=np.float64),
        widths=np.asarray(meta["basis"]["widths"], dtype=np.float64),
    )
    n_latent = basis.n_latent
    expected = {"mu_z": (n_latent,), "sigma_z": (n_latent, n_latent), "sigma_y": (N_Y,)}
    shapes = {name: arrays[name].shape for name in _ARRAYS}
    if basis.centres.ndim != 3 or basis.widths.shape != basis.centres.shape or shapes != expected:
        raise ValueError(f"array shapes {shapes} do not fit the basis {basis.centres.shape}")
    training = meta["training"]
    summary = TrainingSummary(
        series=str(training["series"]),
        n_trials=int(training["n_trials"]),
        n_points=int(training["n_points"]),
        feature_names=tuple(str(n) for n in training["feature_names"]),
        feature_min=tuple(float(v) for v in training["feature_min"]),
        feature_max=tuple(float(v) for v in training["feature_max"]),
    )
    return SubModel(
        index=int(meta["index"]),
        config=ModelConfig.from_dict(meta["config"]),
        basis=basis,
        params=Params(arrays["mu_z"], arrays["sigma_z"], arrays["sigma_y"]),
        history=FitHistory(
            mle=np.asarray(meta["objective"]["mle"], dtype=np.float64),
            map=np.asarray(meta["objective"]["map"], dtype=np.float64),
        ),
        summary=summary,
    )
