"""The workflow configuration: every section's schema lists every setting, with the settings
dataclass's default; the shipped config.yaml is valid and spells out the defaults."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import jsonschema
import pytest
import yaml

from prosip.cli.config import WORKFLOW_KEYS, section_classes
from prosip.settings import dict_from_settings

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
CONFIG = yaml.safe_load((ROOT / "config.yaml").read_text())
SECTIONS = section_classes()


def _defaults(schema: dict[str, Any]) -> dict[str, Any]:
    """The defaults of an object schema, nested objects as dicts of their own defaults."""
    return {
        key: _defaults(spec) if spec.get("type") == "object" else spec["default"]
        for key, spec in schema["properties"].items()
    }


@pytest.mark.parametrize("section", list(SECTIONS))
def test_the_schema_lists_every_setting_with_the_dataclass_default(section: str) -> None:
    expected = dict_from_settings(SECTIONS[section]())
    assert _defaults(SCHEMA["properties"][section]) == expected


def test_every_section_of_the_schema_is_a_settings_class_or_a_workflow_key() -> None:
    assert set(SCHEMA["properties"]) == set(SECTIONS) | set(WORKFLOW_KEYS)


def _within(given: dict[str, Any], defaults: dict[str, Any]) -> dict[str, Any]:
    """The part of ``defaults`` that ``given`` spells out (nested sections alike)."""
    return {
        key: _within(value, defaults[key]) if isinstance(value, dict) else defaults[key]
        for key, value in given.items()
    }


def test_the_shipped_config_is_valid_and_its_sections_are_the_defaults() -> None:
    jsonschema.validate(CONFIG, SCHEMA)
    for section, cls in SECTIONS.items():
        assert CONFIG[section] == _within(CONFIG[section], dict_from_settings(cls())), section


def test_the_schema_refuses_an_unknown_setting() -> None:
    with pytest.raises(jsonschema.ValidationError, match="cutof_hz"):
        jsonschema.validate({"filter": {"cutof_hz": 3.0}}, SCHEMA)
