"""The data dictionary (docs/data_dictionary.md) is what its generator makes from the schemas:
written once, in code."""

from __future__ import annotations

import importlib.util
from pathlib import Path
from types import ModuleType

from prosip.tables.dictionary import data_dictionary
from prosip.tables.schemas import SCHEMAS

DOCS = Path(__file__).resolve().parents[2] / "docs"


def _generator() -> ModuleType:
    spec = importlib.util.spec_from_file_location("data_dictionary", DOCS / "data_dictionary.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_committed_data_dictionary_is_what_the_generator_makes() -> None:
    committed = (DOCS / "data_dictionary.md").read_text(encoding="utf-8")
    assert committed == _generator().dictionary_text(), "run: python docs/data_dictionary.py"


def test_every_kind_and_column_is_in_the_dictionary_with_its_unit() -> None:
    text = data_dictionary({})
    for schema in SCHEMAS.values():
        assert f"## `{schema.kind}` (schema version {schema.version})" in text
        for column in schema.columns:
            assert f"| `{column.name}` | {column.arrow_type} | {column.unit} |" in text
    assert "| `phi` | double | rad |" in text
