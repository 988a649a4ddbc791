"""Sub-model files: a sub-model's record (:mod:`prosip.model.record`) stored as ``<stem>.npz``
with its ``<stem>.npz-metadata.json`` sidecar (:mod:`prosip.io.record`)."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

from prosip.errors import ModelError
from prosip.io.record import RecordFormat, read_record, write_record
from prosip.io.sidecar import sidecar_path
from prosip.model.prosip import ProSIPModel, SubModel
from prosip.model.record import ARRAY_NAMES, record_from_submodel, submodel_from_record
from prosip.tables.provenance import PROVENANCE_KEY, Provenance

__all__ = ["SUBMODEL_FORMAT", "load_model", "load_submodel", "save_submodel"]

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
        InputFormatError, ModelError: a file is bad (see :func:`load_submodel`), or indices
            are missing or repeated.
    """
    files = [Path(p) for p in paths]
    subs = sorted((load_submodel(p) for p in files), key=lambda sub: sub.index)
    try:
        return ProSIPModel(submodels=tuple(subs))
    except ModelError as error:
        names = ", ".join(str(p) for p in files)
        raise ModelError(f"{error.message} (files: {names})") from error
