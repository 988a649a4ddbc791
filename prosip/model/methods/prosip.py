"""ProSIP (paper V): the N + 1 sub-models conditioned on the path and aggregated (eq. 12).

``prosip`` takes the aggregation of ``conditioning.aggregation`` and whatever curvature scale
its sub-models have; a variant ``prosip-<curvature>-<aggregation>`` fixes both by its name, so
that the generalization table can compare every pair with the configured one. Its motion table
reports, besides xi, the weight ``w_<k>``, the conditioned mean ``mean_<k>_<xi>`` and the
range flag ``in_range_<k>`` of every sub-model k, and ``extrapolated``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from prosip.errors import ModelError
from prosip.model.aggregation import AggregationMode, Motion, generate
from prosip.model.config import CurvatureScale, ModelConfig
from prosip.model.methods.base import (
    GeneratedMotion,
    Generator,
    Method,
    MethodSettings,
    SubModelFiles,
    path_series,
)
from prosip.model.prosip import ProSIPModel, SubModel, train
from prosip.model.record import files_named, load_model
from prosip.tables.metadata import Conditioning

__all__ = ["ConditionedModel", "Prosip", "ProsipVariant"]

_WARNED_ABOVE = 0.5
"""The fraction of a path outside every used sub-model's range above which a motion warns."""


@dataclass(frozen=True)
class ConditionedModel:
    """Trained sub-models and how they are aggregated: a :class:`Generator`."""

    model: ProSIPModel
    aggregation: AggregationMode

    def generate(self, path: pd.DataFrame, *, observation_noise: bool = False) -> GeneratedMotion:
        """Eqs. 9-12 on the path, for the series it declares.

        Raises:
            ConfigError: the path's series is not one of the sub-models'.
            ModelError: the path table is bad, or a covariance is singular.
        """
        motion = generate(
            self.model,
            path,
            observation_noise=observation_noise,
            aggregation=self.aggregation,
            series=path_series(path),
        )
        used = [sub.name for sub, use in zip(self.model.submodels, motion.used, strict=True) if use]
        outside = float(motion.extrapolated.mean()) if len(path) else 0.0
        warned = outside > _WARNED_ABOVE
        return GeneratedMotion(
            xi=motion.xi,
            cov=motion.cov,
            described=f"sub-models {', '.join(used)} ({self.aggregation} aggregation)",
            columns=_columns(motion, self.model.outputs),
            conditioning=self._conditioning(motion, used, outside),
            warnings=(_extrapolation_warning(outside, used),) if warned else (),
        )

    def _conditioning(self, motion: Motion, used: list[str], outside: float) -> Conditioning:
        """The series, how they were aggregated, the ranges."""
        return Conditioning(
            series=self.model.series,
            aggregation=self.aggregation,
            used=tuple(used),
            features=self.model.config.features,
            curvature=self.model.config.curvature,
            in_range_fraction=tuple(float(f) for f in motion.in_range.mean(axis=0)),
            extrapolated_fraction=outside,
        )


class Prosip(Method):
    """ProSIP with the configured aggregation, on sub-models of either curvature scale."""

    name = "prosip"
    help = "ProSIP (paper V): the sub-models conditioned on the path, conditioning.aggregation"
    trained_from = SubModelFiles()
    sections: tuple[str, ...] = ("conditioning",)
    held_out = True

    def fit(
        self,
        features: pd.DataFrame,
        settings: MethodSettings,
        trained: dict[str, SubModel] | None = None,
    ) -> Generator:
        model = train(features, self.training_config(settings.model), trained)
        return ConditionedModel(model, self.aggregation_of(settings))

    def load(self, models: Sequence[str | Path], settings: MethodSettings) -> Generator:
        """The sub-model files, refused unless they are of this method's kind.

        Raises:
            InputFormatError, ModelError: a file is bad, or the files are of another method
                (the message lists them).
        """
        model = load_model(models)
        fault = self.refusal(model)
        if fault:
            raise ModelError(f"{fault} (files: {files_named(models)})")
        return ConditionedModel(model, self.aggregation_of(settings))

    def training_config(self, config: ModelConfig) -> ModelConfig:
        """The settings its sub-models are trained with from the ``model`` section."""
        return config

    def aggregation_of(self, settings: MethodSettings) -> AggregationMode:
        """How its sub-models are aggregated."""
        return settings.conditioning.aggregation

    def refusal(self, model: ProSIPModel) -> str:
        """Why the loaded sub-models are not this method's ("" when they are)."""
        if model.config.features == "phase":
            return (
                "these are the time-indexed ProMP's sub-models (prosip train --time-indexed); "
                "generate their motion with --method promp_time"
            )
        return ""


class ProsipVariant(Prosip):
    """ProSIP with the curvature scale and the aggregation its name fixes: a motion of the
    generalization table's comparison (``prosip-<curvature>-<aggregation>``)."""

    sections = ()
    held_out = False  # one training a held-out trial more for each: too costly to compare

    def __init__(self, curvature: CurvatureScale, aggregation: AggregationMode) -> None:
        self.curvature = curvature
        self.aggregation = aggregation
        self.name = f"prosip-{curvature}-{aggregation}"
        self.help = (
            f"ProSIP, sub-models of the {curvature} curvature scale, {aggregation} aggregation"
        )
        self.trained_from = SubModelFiles(curvature=curvature)

    def training_config(self, config: ModelConfig) -> ModelConfig:
        return dataclasses.replace(config, curvature=self.curvature)

    def aggregation_of(self, settings: MethodSettings) -> AggregationMode:
        return self.aggregation

    def refusal(self, model: ProSIPModel) -> str:
        return super().refusal(model) or self._scale_refusal(model)

    def _scale_refusal(self, model: ProSIPModel) -> str:
        scales = sorted({sub.config.curvature for sub in model.submodels})
        if scales == [self.curvature]:
            return ""
        return (
            f"method {self.name!r} needs sub-models of the {self.curvature} curvature scale, "
            f"these are of the {' and '.join(scales)} scale (prosip train --curvature "
            f"{self.curvature} makes them)"
        )


def _columns(motion: Motion, outputs: tuple[str, ...]) -> tuple[pd.DataFrame, ...]:
    """The motion table's columns of every sub-model k: ``w_<k>``, ``mean_<k>_<output>``,
    ``in_range_<k>``, and ``extrapolated``."""
    k = range(len(motion.used))
    n_points = len(motion.xi)
    means = motion.means.transpose(1, 0, 2).reshape(n_points, -1)
    return (
        pd.DataFrame(motion.weights, columns=[f"w_{i}" for i in k]),
        pd.DataFrame(means, columns=[f"mean_{i}_{c}" for i in k for c in outputs]),
        pd.DataFrame(motion.in_range, columns=[f"in_range_{i}" for i in k]),
        pd.DataFrame({"extrapolated": motion.extrapolated}),
    )


def _extrapolation_warning(outside: float, used: list[str]) -> str:
    return (
        f"{outside:.0%} of the path lies outside the training range of every sub-model used "
        f"({', '.join(used)}): there the motion is the models held at the edge of what they "
        "were trained on, an extrapolation (column 'extrapolated')"
    )
