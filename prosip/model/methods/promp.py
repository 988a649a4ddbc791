"""The time-indexed ProMP (baseline (a) of :mod:`prosip.model.baselines`): ProSIP's sub-models
with the phase, the normalised time of each demonstration, as the only feature; on a path the
phase is its arc length ``s``. Conditioned and aggregated like ProSIP, it writes the same
motion table."""

from __future__ import annotations

from prosip.model.baselines import promp_config
from prosip.model.config import ModelConfig
from prosip.model.methods.base import SubModelFiles
from prosip.model.methods.prosip import Prosip
from prosip.model.prosip import ProSIPModel

__all__ = ["TimeIndexedProMP"]


class TimeIndexedProMP(Prosip):
    """The sub-models of ``prosip train --time-indexed``, aggregated as
    ``conditioning.aggregation``."""

    name = "promp_time"
    help = "time-indexed ProMP: ProSIP with the phase as the feature, conditioning.aggregation"
    trained_from = SubModelFiles(time_indexed=True)
    sections = ("conditioning",)
    held_out = True

    def training_config(self, config: ModelConfig) -> ModelConfig:
        return promp_config(config)

    def refusal(self, model: ProSIPModel) -> str:
        if model.config.features == "phase":
            return ""
        return (
            f"these are sub-models of the {model.config.features!r} features, not the "
            "time-indexed ProMP's (prosip train --time-indexed makes them)"
        )
