"""The sections of ``config.yaml`` and the settings class each one is read into."""

from __future__ import annotations

from prosip.settings import Settings

__all__ = ["WORKFLOW_KEYS", "section_classes"]

WORKFLOW_KEYS = ("dataset", "demo", "models")
"""Top-level keys that are no stage's settings: what the workflow runs on."""


def section_classes() -> dict[str, type[Settings]]:
    """The settings class of every section, in the order of ``config.yaml`` (imported when
    asked for: the simulation's settings bring in MuJoCo)."""
    from prosip.dataset.annotation import PathsConfig
    from prosip.dataset.filtering import FilterConfig
    from prosip.dataset.projection import ProjectionConfig
    from prosip.dataset.segmentation import SegmentationConfig
    from prosip.geometry.curvature import SurfaceConfig
    from prosip.model.aggregation import ConditioningConfig
    from prosip.model.config import ModelConfig
    from prosip.model.evaluation import EvaluationConfig
    from prosip.robot.planning import PlanConfig
    from prosip.sim.validation import ValidationConfig
    from prosip.synth.world import SynthConfig

    return {
        "synth": SynthConfig,
        "filter": FilterConfig,
        "segmentation": SegmentationConfig,
        "projection": ProjectionConfig,
        "surface": SurfaceConfig,
        "paths": PathsConfig,
        "model": ModelConfig,
        "conditioning": ConditioningConfig,
        "evaluation": EvaluationConfig,
        "robot": PlanConfig,
        "simulation": ValidationConfig,
    }
