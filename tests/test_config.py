"""The workflow configuration: its schema's defaults are the library's defaults."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import jsonschema
import numpy as np
import pytest
import yaml

from prosip.dataset.filtering import FilterConfig
from prosip.dataset.projection import ProjectionConfig
from prosip.dataset.segmentation import SegmentationConfig
from prosip.model.baselines import KernelConfig
from prosip.model.config import ModelConfig
from prosip.robot.planning import PlanConfig
from prosip.sim.validation import ValidationConfig
from prosip.synth.demonstrator import DemoConfig

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())


def _defaults(section: str) -> dict[str, Any]:
    return {k: v["default"] for k, v in SCHEMA["properties"][section]["properties"].items()}


@pytest.mark.parametrize(
    ("section", "settings"),
    [
        ("filter", FilterConfig),
        ("segmentation", SegmentationConfig),
        ("projection", ProjectionConfig),
        ("robot", PlanConfig),
    ],
)
def test_schema_defaults_equal_the_stage_settings_defaults(section: str, settings: type) -> None:
    assert _defaults(section) == dataclasses.asdict(settings())


def test_schema_defaults_of_the_demo_world_equal_the_demonstrator_defaults() -> None:
    demo = DemoConfig()
    defaults = _defaults("synth")
    assert defaults["trials"] == list(demo.trials)
    assert defaults["rate_hz"] == demo.rate_hz


def test_shipped_config_is_valid_and_spells_out_the_defaults() -> None:
    config = yaml.safe_load((ROOT / "config.yaml").read_text())
    jsonschema.validate(config, SCHEMA)
    for section in ("filter", "segmentation", "projection", "robot"):
        assert config[section] == _defaults(section)


def test_schema_refuses_an_unknown_setting() -> None:
    with pytest.raises(jsonschema.ValidationError, match="cutof_hz"):
        jsonschema.validate({"filter": {"cutof_hz": 3.0}}, SCHEMA)


def test_schema_defaults_of_the_model_equal_the_model_settings_defaults() -> None:
    assert _defaults("model") == ModelConfig().to_dict()
    kernel = SCHEMA["properties"]["evaluation"]["properties"]["kernel"]["properties"]
    assert {k: v["default"] for k, v in kernel.items()} == dataclasses.asdict(KernelConfig())


def test_schema_defaults_of_the_simulation_equal_the_validation_settings_defaults() -> None:
    validation = dataclasses.asdict(ValidationConfig())
    section = SCHEMA["properties"]["simulation"]["properties"]
    for key, spec in section.items():
        if "properties" in spec:  # scene, gains: their listed fields
            for field, sub in spec["properties"].items():
                assert list(np.atleast_1d(sub["default"])) == list(
                    np.atleast_1d(validation[key][field])
                ), (key, field)
        else:
            assert spec["default"] == validation[key], key
