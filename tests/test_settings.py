"""The JSON schema a settings class makes: the same types, ranges, defaults and descriptions
as the dataclass checks, on a small tree of settings built here."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import jsonschema
import pytest

from prosip.errors import SettingError
from prosip.settings import Settings, json_schema, setting, settings_from_dict


@dataclass(frozen=True)
class Leaf(Settings):
    """A nested section."""

    gain: tuple[float, float] = setting((1.0, 2.0), low=0, low_open=True, doc="gains [N/m]")


@dataclass(frozen=True)
class Tree(Settings):
    """A tree of settings

    Its docstring's first line is the schema's title.
    """

    mode: Literal["fast", "slow"] = setting("fast", doc="how to run")
    speed: float | None = setting(None, low=0, high=1, high_open=True, doc="speed [m/s]")
    count: int = setting(3, low=1, doc="how many")
    counts: tuple[int, ...] = setting((1, 2), low=0, doc="per series")
    leaf: Leaf = setting(factory=Leaf, doc="the leaf")


SCHEMA = json_schema(Tree)


def test_the_schema_has_the_docstring_title_and_admits_no_other_keys() -> None:
    assert SCHEMA["title"] == "A tree of settings"
    assert SCHEMA["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    assert SCHEMA["additionalProperties"] is False
    assert SCHEMA["properties"]["leaf"]["additionalProperties"] is False


def test_a_literal_becomes_an_enum_and_an_optional_number_admits_null() -> None:
    properties = SCHEMA["properties"]
    assert properties["mode"] == {
        "description": "how to run",
        "default": "fast",
        "enum": ["fast", "slow"],
    }
    assert properties["speed"] == {
        "description": "speed [m/s]",
        "default": None,
        "type": ["number", "null"],
        "minimum": 0,
        "exclusiveMaximum": 1,
    }


def test_tuples_become_arrays_with_each_element_in_range_and_fixed_ones_their_length() -> None:
    gain = SCHEMA["properties"]["leaf"]["properties"]["gain"]
    assert gain["items"] == {"type": "number", "exclusiveMinimum": 0}
    assert (gain["minItems"], gain["maxItems"], gain["default"]) == (2, 2, [1.0, 2.0])
    counts = SCHEMA["properties"]["counts"]
    assert counts["items"] == {"type": "integer", "minimum": 0} and "minItems" not in counts


def test_a_nested_section_defaults_to_an_empty_mapping_of_its_own_defaults() -> None:
    assert SCHEMA["properties"]["leaf"]["default"] == {}
    assert SCHEMA["properties"]["leaf"]["type"] == "object"


@pytest.mark.parametrize(
    "values",
    [{"count": 0}, {"speed": 1.0}, {"mode": "quick"}, {"leaf": {"gain": [1.0]}}, {"colour": 1}],
)
def test_what_the_dataclass_refuses_the_schema_refuses(values: dict[str, object]) -> None:
    with pytest.raises(SettingError):
        settings_from_dict(Tree, values, "")
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(values, SCHEMA)


def test_what_the_dataclass_takes_the_schema_takes() -> None:
    values = {"mode": "slow", "speed": 0.5, "counts": [0, 4, 2], "leaf": {"gain": [3, 4.5]}}
    settings_from_dict(Tree, values, "")
    jsonschema.validate(values, SCHEMA)


def test_a_field_without_a_description_has_no_schema() -> None:
    @dataclass(frozen=True)
    class Bare(Settings):
        size: float = setting(1.0, low=0)

    with pytest.raises(TypeError, match=r"Bare\.size has no description"):
        json_schema(Bare)


def test_errors_at_the_top_of_a_tree_name_the_key_without_a_leading_dot() -> None:
    with pytest.raises(SettingError, match=r"^leaf\.gain is \[1\.0\]; it must be a list of 2"):
        settings_from_dict(Tree, {"leaf": {"gain": [1.0]}}, "")
    with pytest.raises(SettingError, match=r"^speed is 'x'; it must be a number or null$"):
        settings_from_dict(Tree, {"speed": "x"}, "")
