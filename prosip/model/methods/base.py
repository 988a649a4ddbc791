"""What a motion method is: trained from sub-model files or from the features table, it
generates a motion on a path table.

A :class:`Method` names itself (the motion file's suffix, the evaluation tables' ``method``),
says what it is trained from (:class:`SubModelFiles` or :class:`FeaturesTable`), which
``config.yaml`` sections its motion on a path takes, and whether the leave-one-trial-out
comparison scores it. ``fit`` trains it on a features table (the held-out comparison, and
``prosip generate`` for a method trained from that table); ``load`` takes the sub-model files
of ``prosip train``. Either gives a :class:`Generator`, whose ``generate`` makes the
:class:`GeneratedMotion` on a path. ``prosip generate`` and the comparison see only this.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol, get_type_hints

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.errors import ConfigError
from prosip.model.aggregation import ConditioningConfig
from prosip.model.config import CurvatureScale, ModelConfig
from prosip.model.evaluation import EvaluationConfig
from prosip.model.prosip import SubModel
from prosip.settings import settings_from_dict
from prosip.tables.metadata import Conditioning

__all__ = [
    "FeaturesTable",
    "GeneratedMotion",
    "Generator",
    "Method",
    "MethodSettings",
    "SubModelFiles",
    "TrainedFrom",
    "path_series",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class SubModelFiles:
    """A method trained by ``prosip train``: it is given the N + 1 sub-model files.

    Attributes:
        time_indexed: the files of ``prosip train --time-indexed`` (the phase as the feature).
        curvature: the curvature scale the files must have; None for whichever they have.
    """

    time_indexed: bool = False
    curvature: CurvatureScale | None = None

    def folder(self, configured: CurvatureScale) -> str:
        """The kind of results folder the files are in (``ResultsFolder.model``): the
        time-indexed ones in ``models_promp``, those of the configured curvature scale in
        ``models``, those of the other scale in ``models_<scale>``."""
        if self.time_indexed:
            return "models_promp"
        if self.curvature in (None, configured):
            return "models"
        return f"models_{self.curvature}"

    def describe(self) -> str:
        """The command that writes the files, for messages and the help."""
        if self.time_indexed:
            return "the sub-model files of prosip train --time-indexed"
        scale = "" if self.curvature is None else f", curvature scale {self.curvature}"
        return f"the sub-model files of prosip train{scale}"


@dataclass(frozen=True)
class FeaturesTable:
    """A method fitted on the features table (``prosip dataset``) when it generates."""

    def describe(self) -> str:
        """What it is fitted on, for messages and the help."""
        return "the features table of prosip dataset"


TrainedFrom = SubModelFiles | FeaturesTable


@dataclass(frozen=True)
class MethodSettings:
    """The settings a method may read, one field a ``config.yaml`` section; a method reads
    only the sections it names in :attr:`Method.sections`, the others keep their defaults."""

    model: ModelConfig = field(default_factory=ModelConfig)
    conditioning: ConditioningConfig = field(default_factory=ConditioningConfig)
    evaluation: EvaluationConfig = field(default_factory=EvaluationConfig)

    @classmethod
    def from_sections(cls, sections: Mapping[str, object]) -> MethodSettings:
        """The settings from plain values by section (parsed JSON); a section left out takes
        its defaults.

        Raises:
            SettingError: a section is not one of the fields, or has a bad key or value (the
                message names ``<section>.<key>``).
        """
        kinds = get_type_hints(cls)
        unknown = [name for name in sections if name not in kinds]
        if unknown:
            raise ConfigError(f"no settings section {unknown[0]!r}; valid: {', '.join(kinds)}")
        return cls(**{n: settings_from_dict(kinds[n], v, n) for n, v in sections.items()})

    def of(self, sections: Sequence[str]) -> dict[str, Any]:
        """The settings of ``sections`` by name (what a motion's provenance records)."""
        return {name: getattr(self, name) for name in sections}


@dataclass(frozen=True)
class GeneratedMotion:
    """A method's motion along a path of N_p points.

    Attributes:
        xi: (N_p, D) pose of the TCP in the contact frame, [d (m), q_vec], followed by the
            normal force [N] for a method that learned it.
        cov: (N_p, D, D) covariance of xi.
        columns: further column blocks of the motion table, (N_p, ...) each (ProSIP's weights,
            per-sub-model means and range flags); empty for a method with none.
        conditioning: how ProSIP's sub-models were conditioned (its table's metadata adds
            it to the path's); None for a method without sub-models.
        described: what made it, for the log ("sub-models all, S1 (intent aggregation)").
        warnings: what a user should know of it (most of the path extrapolated), one line each.
    """

    xi: FloatArray
    cov: FloatArray
    described: str
    columns: tuple[pd.DataFrame, ...] = ()
    conditioning: Conditioning | None = None
    warnings: tuple[str, ...] = ()


class Generator(Protocol):
    """A trained method: it generates motions on paths."""

    def generate(self, path: pd.DataFrame, *, observation_noise: bool = False) -> GeneratedMotion:
        """The motion on a path table (its curvatures, ``phi``, ``s``, ``series``).

        Args:
            path: the path table (a held-out trial's rows, for the comparison).
            observation_noise: give the covariance of a new demonstration rather than that of
                the mean motion (the held-out comparison scores it); a method whose covariance
                is that of its samples already ignores it.
        """
        ...


class Method(ABC):
    """A way of generating a tool motion on a path (one subclass a module, registered by name
    in :mod:`prosip.model.methods.registry`).

    Attributes:
        name: the registry's key: the motion file's suffix and the tables' ``method``.
        help: one line for ``prosip generate --help``.
        trained_from: what ``prosip generate`` gives it.
        sections: the ``config.yaml`` sections its motion on a path takes (``--settings``).
        held_out: whether the leave-one-trial-out comparison scores it.
    """

    name: str
    help: str
    trained_from: TrainedFrom
    sections: tuple[str, ...]
    held_out: bool

    @abstractmethod
    def fit(
        self,
        features: pd.DataFrame,
        settings: MethodSettings,
        trained: dict[str, SubModel] | None = None,
    ) -> Generator:
        """The method trained on a features table.

        Args:
            features: the feature table (see :mod:`prosip.model.data`).
            settings: the settings (the comparison's: the ``model`` and ``evaluation``
                sections, the paper's aggregation).
            trained: sub-models trained before, reused and filled (see
                :func:`prosip.model.prosip.train`); unused by a method without sub-models.

        Raises:
            ModelError: the table is bad or the training fails.
        """

    def load(self, models: Sequence[str | Path], settings: MethodSettings) -> Generator:
        """The method from the sub-model files of ``prosip train`` (a method trained from
        :class:`SubModelFiles` overrides it).

        Raises:
            ConfigError: the method is fitted on the features table instead.
        """
        raise ConfigError(
            f"method {self.name!r} is fitted on {self.trained_from.describe()}, not on "
            "sub-model files"
        )


def path_series(path: pd.DataFrame) -> str | None:
    """The series a path table is meant to be cleaned in (None if it declares none)."""
    return str(path["series"].iloc[0]) if "series" in path.columns and len(path) else None
