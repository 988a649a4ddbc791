"""The constant motion (baseline (c) of :mod:`prosip.model.baselines`): the mean xi of the
series the path declares, over all its demonstrations, everywhere on the path, with the spread
of those samples as its covariance. It knows the intended style and nothing of the geometry:
the floor every method must beat."""

from __future__ import annotations

from dataclasses import dataclass

import pandas as pd

from prosip.errors import ModelError
from prosip.model.baselines import CONSTANT_FEATURES, constant_motion, predict_constant
from prosip.model.data import TrainingData, training_data
from prosip.model.methods.base import (
    FeaturesTable,
    GeneratedMotion,
    Generator,
    Method,
    MethodSettings,
    path_series,
)
from prosip.model.prosip import SubModel

__all__ = ["Constant", "SeriesMeans"]


@dataclass(frozen=True)
class SeriesMeans:
    """The demonstrations, by series: a :class:`Generator`."""

    data: TrainingData

    def generate(self, path: pd.DataFrame, *, observation_noise: bool = False) -> GeneratedMotion:
        """The path's series' mean xi and sample covariance at every point (the spread of
        the samples, with their noise, either way).

        Raises:
            ModelError: the path declares no series; ConfigError: the demonstrations have none
                of its name (the message lists theirs).
        """
        series = path_series(path)
        if series is None:
            raise ModelError("the path table declares no series (column 'series')")
        prediction = predict_constant(constant_motion(self.data, series), len(path))
        return GeneratedMotion(
            xi=prediction.xi, cov=prediction.cov, described=f"the mean xi of series {series}"
        )


class Constant(Method):
    """The constant motion of the path's series."""

    name = "constant"
    help = "the mean xi of the path's series over its demonstrations, everywhere on the path"
    trained_from = FeaturesTable()
    sections = ()
    held_out = True

    def fit(
        self,
        features: pd.DataFrame,
        settings: MethodSettings,
        trained: dict[str, SubModel] | None = None,
    ) -> Generator:
        return SeriesMeans(training_data(features, CONSTANT_FEATURES))
