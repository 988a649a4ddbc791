"""The workflow configuration as one typed tree: the committed schema is what the settings
dataclasses make, and the shipped config.yaml spells out their defaults."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import jsonschema
import pytest
import yaml

from prosip.cli import main
from prosip.cli.config import SCHEMA_FILE, WorkflowConfig, schema_text, section_classes
from prosip.settings import dict_from_settings, settings_from_dict
from tests.bad_inputs.conftest import assert_refused, run

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = yaml.safe_load((ROOT / SCHEMA_FILE).read_text())
CONFIG = yaml.safe_load((ROOT / "config.yaml").read_text())

DELIBERATE: dict[str, Any] = {}
"""Where config.yaml's values differ from the dataclass defaults on purpose (none today)."""


def test_the_committed_schema_is_what_prosip_config_schema_makes() -> None:
    committed = (ROOT / SCHEMA_FILE).read_text(encoding="utf-8")
    assert committed == schema_text(), f"run: prosip config-schema --out {SCHEMA_FILE}"


def test_prosip_config_schema_writes_the_schema_to_a_file_or_stdout(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "schema.yaml"
    assert main(["config-schema", "--out", str(out)]) == 0
    assert out.read_text(encoding="utf-8") == schema_text()
    assert main(["config-schema"]) == 0
    assert capsys.readouterr().out == schema_text()


def test_prosip_config_schema_refuses_an_output_it_cannot_write_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "a_file").write_text("not a folder", encoding="utf-8")
    out = tmp_path / "a_file" / "schema.yaml"
    result = run(["config-schema", "--out", str(out)], capsys)
    assert_refused(result, "config-schema", out, r"cannot be written: ", [out])


def test_the_shipped_config_holds_the_dataclass_defaults() -> None:
    read = settings_from_dict(WorkflowConfig, CONFIG, "")
    assert read == dataclasses.replace(WorkflowConfig(), **DELIBERATE)


def test_the_shipped_config_has_the_keys_of_the_tree_in_its_order() -> None:
    assert list(CONFIG) == [field.name for field in dataclasses.fields(WorkflowConfig)]
    assert list(section_classes()) == [key for key in CONFIG if isinstance(CONFIG[key], dict)]


def _defaults(schema: dict[str, Any]) -> dict[str, Any]:
    """The defaults of an object schema, nested objects as dicts of their own defaults."""
    return {
        key: _defaults(spec) if spec.get("type") == "object" else spec["default"]
        for key, spec in schema["properties"].items()
    }


def _descriptions(schema: dict[str, Any], where: str = "") -> dict[str, str]:
    """Every property's description by its key path."""
    found = {}
    for key, spec in schema["properties"].items():
        found[f"{where}{key}"] = spec.get("description", "")
        if spec.get("type") == "object":
            found |= _descriptions(spec, f"{where}{key}.")
    return found


def test_every_setting_of_the_schema_has_a_description_and_the_dataclass_default() -> None:
    assert _defaults(SCHEMA) == dict_from_settings(WorkflowConfig())
    assert [key for key, text in _descriptions(SCHEMA).items() if not text] == []


def test_the_shipped_config_is_valid_against_the_schema() -> None:
    jsonschema.validate(CONFIG, SCHEMA)


def test_the_schema_refuses_an_unknown_setting() -> None:
    with pytest.raises(jsonschema.ValidationError, match="cutof_hz"):
        jsonschema.validate({"filter": {"cutof_hz": 3.0}}, SCHEMA)
