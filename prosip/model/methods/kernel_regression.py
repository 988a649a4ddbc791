"""Kernel regression (baseline (b) of :mod:`prosip.model.baselines`): Nadaraya-Watson on the
whole training set, fitted on the features table when it generates; its motion table has xi
and its variances only."""

from __future__ import annotations

from dataclasses import dataclass

import pandas as pd

from prosip.model.baselines import (
    KernelRegression,
    fit_kernel_regression,
    predict_kernel_regression,
)
from prosip.model.methods.base import (
    FeaturesTable,
    GeneratedMotion,
    Generator,
    Method,
    MethodSettings,
)
from prosip.model.prosip import SubModel

__all__ = ["KernelRegressionMethod", "KernelRegressor"]


@dataclass(frozen=True)
class KernelRegressor:
    """The kernel-regression database: a :class:`Generator`."""

    model: KernelRegression

    def generate(self, path: pd.DataFrame, *, observation_noise: bool = False) -> GeneratedMotion:
        """The kernel-weighted mean and covariance of the training xi at each path point (the
        covariance is that of the samples, with their noise, either way).

        Raises:
            ModelError: the path table lacks the features or ``phi``.
        """
        prediction = predict_kernel_regression(self.model, path)
        return GeneratedMotion(
            xi=prediction.xi,
            cov=prediction.cov,
            described=f"kernel regression on {len(self.model.inputs)} training points",
        )


class KernelRegressionMethod(Method):
    """Kernel regression on the features of ``model`` with the kernel of
    ``evaluation.kernel``."""

    name = "kernel_regression"
    help = "kernel regression on the whole features table (model features, evaluation.kernel)"
    trained_from = FeaturesTable()
    sections = ("model", "evaluation")
    held_out = True

    def fit(
        self,
        features: pd.DataFrame,
        settings: MethodSettings,
        trained: dict[str, SubModel] | None = None,
    ) -> Generator:
        kernel = settings.evaluation.kernel
        return KernelRegressor(fit_kernel_regression(features, settings.model.feature_map, kernel))
