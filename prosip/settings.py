"""Settings: frozen dataclasses that hold every default, the one loader from plain values, and
the JSON schema they make.

Each stage's settings are a subclass of :class:`Settings`. Its fields carry their defaults and,
in their metadata, their valid range and their description with its unit (:func:`setting`);
construction checks types, finiteness and ranges of every field the same way, and
:meth:`Settings.check` adds the rules that tie fields together. :func:`settings_from_dict` turns
a mapping as it comes from JSON or YAML (lists for tuples, ints for floats, nested mappings for
nested settings) into such a dataclass and names the offending key in every error
(``filter.cutoff_hz is nan; it must be finite``). :func:`json_schema` writes the same types,
ranges, defaults and descriptions as a JSON schema, for editors and readers: it is made from the
dataclasses, never the other way round.
"""

from __future__ import annotations

import dataclasses
import math
import types
import typing
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal, TypeVar, Union, get_args, get_origin

from prosip.errors import SettingError

__all__ = [
    "Range",
    "Settings",
    "dict_from_settings",
    "json_schema",
    "setting",
    "settings_from_dict",
]

S = TypeVar("S", bound="Settings")


@dataclass(frozen=True)
class Range:
    """An interval of valid values; None leaves that side open-ended."""

    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False

    def holds(self, value: float) -> bool:
        """Whether ``value`` lies in the interval."""
        if self.low is not None and (value <= self.low if self.low_open else value < self.low):
            return False
        return self.high is None or (value < self.high if self.high_open else value <= self.high)

    def text(self) -> str:
        """``"> 0"``, ``">= 1"``, ``"in [0, 1)"``."""
        if self.high is None:
            return f"{'>' if self.low_open else '>='} {self.low:g}"
        if self.low is None:
            return f"{'<' if self.high_open else '<='} {self.high:g}"
        left, right = "(" if self.low_open else "[", ")" if self.high_open else "]"
        return f"in {left}{self.low:g}, {self.high:g}{right}"


def setting(
    default: Any = dataclasses.MISSING,
    *,
    factory: Any = dataclasses.MISSING,
    low: float | None = None,
    high: float | None = None,
    low_open: bool = False,
    high_open: bool = False,
    doc: str = "",
) -> Any:
    """A settings field with a default (or a ``factory``), the range of its value (of each
    element, for a tuple) and its description with its unit: e.g. ``setting(0.1, low=0,
    low_open=True, doc="cut-off [Hz]")`` for a value > 0. A field that :func:`json_schema`
    writes needs its ``doc``."""
    metadata: dict[str, Any] = {"doc": doc} if doc else {}
    if low is not None or high is not None:
        metadata["range"] = Range(low, high, low_open, high_open)
    return dataclasses.field(default=default, default_factory=factory, metadata=metadata)


@dataclass(frozen=True)
class Settings:
    """Base of every settings dataclass: checked on construction, see the module docstring."""

    def __post_init__(self) -> None:
        try:
            for field in dataclasses.fields(self):
                _check_value(field, _hints(type(self))[field.name], getattr(self, field.name))
            self.check()
        except SettingError as error:
            if error.owner:
                raise
            raise SettingError(error.key, error.problem, owner=type(self).__name__) from None

    def check(self) -> None:
        """Rules between fields; raise :class:`SettingError` naming a field."""


def settings_from_dict(cls: type[S], values: object, where: str) -> S:
    """The settings ``cls`` from a mapping of plain values; missing keys take the defaults.

    Args:
        cls: a :class:`Settings` subclass.
        values: a mapping (parsed JSON or YAML); lists stand for tuples, mappings for nested
            settings, ints are accepted for floats.
        where: the mapping's place in the configuration (``"filter"``, ``"simulation.scene"``;
            ``""`` for the whole configuration), which every error message starts with.

    Raises:
        SettingError: not a mapping, an unknown key, a value of the wrong type, non-finite or
            out of range; the message names ``<where>.<key>`` and what is valid.
    """
    if not isinstance(values, Mapping):
        raise SettingError("", f"is {values!r}; it must be a mapping of settings", owner=where)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    for key in values:
        if key not in fields:
            raise SettingError(
                str(key), f"is not a setting; valid: {', '.join(fields)}", owner=where
            )
    hints = _hints(cls)
    converted = {
        key: _converted(hints[key], value, _joined(where, str(key)))
        for key, value in values.items()
    }
    try:
        return cls(**converted)
    except SettingError as error:
        raise SettingError(error.key, error.problem, owner=where) from error


def dict_from_settings(settings: Settings) -> dict[str, Any]:
    """The settings as plain JSON-able values (tuples as lists, nested settings as dicts)."""
    return _plain(dataclasses.asdict(settings))


def _joined(where: str, key: str) -> str:
    """``where.key``, or ``key`` at the top."""
    return f"{where}.{key}" if where else key


def _plain(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, tuple | list):
        return [_plain(v) for v in value]
    return value


_HINTS: dict[type, dict[str, Any]] = {}


def _hints(cls: type) -> dict[str, Any]:
    """The resolved field types of a settings class (the modules use postponed annotations)."""
    if cls not in _HINTS:
        _HINTS[cls] = typing.get_type_hints(cls)
    return _HINTS[cls]


def _is_settings(hint: Any) -> bool:
    return isinstance(hint, type) and issubclass(hint, Settings)


def _optional(hint: Any) -> Any | None:
    """X of ``X | None``, else None."""
    if get_origin(hint) in (Union, types.UnionType):
        args = [a for a in get_args(hint) if a is not type(None)]
        if len(args) == 1 and len(get_args(hint)) == 2:
            return args[0]
    return None


def _tuple_items(hint: Any) -> tuple[Any, int | None] | None:
    """(element type, fixed length or None) of a tuple hint, else None."""
    if get_origin(hint) is not tuple:
        return None
    args = get_args(hint)
    if len(args) == 2 and args[1] is Ellipsis:
        return args[0], None
    return args[0], len(args)


def _describe(hint: Any) -> str:
    """What a value of ``hint`` must be, for messages."""
    inner = _optional(hint)
    if inner is not None:
        return f"{_describe(inner)} or null"
    items = _tuple_items(hint)
    if items is not None:
        element, length = items
        count = "" if length is None else f"{length} "
        return f"a list of {count}{_describe(element).removeprefix('a ').removeprefix('an ')}s"
    if get_origin(hint) is Literal:
        return "one of " + ", ".join(repr(a) for a in get_args(hint))
    return {
        bool: "true or false",
        int: "an integer",
        float: "a number",
        str: "a string",
    }.get(hint, "a mapping of settings" if _is_settings(hint) else str(hint))


def _converted(hint: Any, value: Any, where: str) -> Any:
    """``value`` as the type ``hint`` asks for; SettingError naming ``where`` if it cannot be."""
    inner = _optional(hint)
    if inner is not None:
        if value is None:
            return None
        if _is_settings(inner) or _tuple_items(inner) is not None or _fits(inner, value):
            return _converted(inner, value, where)
        raise _type_error(where, value, hint)
    if _is_settings(hint):
        return settings_from_dict(hint, value, where)
    items = _tuple_items(hint)
    if items is not None and isinstance(value, list | tuple):
        element, length = items
        if length is not None and len(value) != length:
            raise _type_error(where, value, hint)
        return tuple(_converted(element, v, f"{where}[{i}]") for i, v in enumerate(value))
    if _fits(hint, value):
        return float(value) if hint is float else value
    raise _type_error(where, value, hint)


def _fits(hint: Any, value: Any) -> bool:
    """Whether a plain ``value`` is of the scalar type ``hint`` (bool is not a number here)."""
    if get_origin(hint) is Literal:
        return any(value == a and type(value) is type(a) for a in get_args(hint))
    if hint is float:
        return isinstance(value, int | float) and not isinstance(value, bool)
    if hint is int:
        return isinstance(value, int) and not isinstance(value, bool)
    return isinstance(hint, type) and isinstance(value, hint)


def _type_error(where: str, value: Any, hint: Any) -> SettingError:
    owner, _, key = where.rpartition(".")
    return SettingError(key, f"is {value!r}; it must be {_describe(hint)}", owner=owner)


def _check_value(field: dataclasses.Field[Any], hint: Any, value: Any) -> None:
    """Type, finiteness and range of one field's value; SettingError naming the field."""
    inner = _optional(hint)
    if inner is not None:
        if value is not None:
            _check_value(field, inner, value)
        return
    items = _tuple_items(hint)
    if items is not None:
        element, length = items
        ok = isinstance(value, tuple) and (length is None or len(value) == length)
        if not ok or not all(_fits(element, v) for v in value):
            raise SettingError(field.name, f"is {value!r}; it must be {_describe(hint)}")
        for v in value:
            _check_scalar(field, element, v, value)
        return
    if _is_settings(hint):
        if not isinstance(value, hint):
            raise SettingError(field.name, f"is {value!r}; it must be a {hint.__name__}")
        return
    if not _fits(hint, value):
        raise SettingError(field.name, f"is {value!r}; it must be {_describe(hint)}")
    _check_scalar(field, hint, value, value)


def _check_scalar(field: dataclasses.Field[Any], hint: Any, value: Any, shown: Any) -> None:
    if hint is not float and hint is not int:
        return
    if not math.isfinite(value):
        raise SettingError(field.name, f"is {shown!r}; it must be finite")
    bounds: Range | None = field.metadata.get("range")
    if bounds is not None and not bounds.holds(value):
        subject = "each value" if shown is not value else "it"
        raise SettingError(field.name, f"is {shown!r}; {subject} must be {bounds.text()}")


def json_schema(cls: type[Settings]) -> dict[str, Any]:
    """The JSON schema (draft 2020-12) of the mappings :func:`settings_from_dict` reads into
    ``cls``, its title the first line of ``cls``'s docstring.

    Every field becomes a property with its description, type (``enum`` for a Literal, an
    array of fixed length for a fixed tuple, ``null`` allowed for an optional value), range and
    default; a nested settings class becomes an object whose default is ``{}`` (its own fields'
    defaults), and no object admits other keys. The rules of :meth:`Settings.check` are not
    in it.

    Raises:
        TypeError: a field has no description (``setting(..., doc=...)``) or a type that plain
            values cannot hold.
    """
    title = (cls.__doc__ or cls.__name__).strip().splitlines()[0]
    return {"$schema": _DRAFT, "title": title, **_object_schema(cls)}


_DRAFT = "https://json-schema.org/draft/2020-12/schema"


def _object_schema(cls: type[Settings]) -> dict[str, Any]:
    hints = _hints(cls)
    fields = dataclasses.fields(cls)
    schema: dict[str, Any] = {
        "type": "object",
        "additionalProperties": False,
        "properties": {f.name: _field_schema(cls, f, hints[f.name]) for f in fields},
    }
    required = [f.name for f in fields if _default(f) is dataclasses.MISSING]
    return schema | ({"required": required} if required else {})


def _field_schema(cls: type, field: dataclasses.Field[Any], hint: Any) -> dict[str, Any]:
    """Description, default, type and range of one field."""
    doc = field.metadata.get("doc")
    if not doc:
        raise TypeError(f"{cls.__name__}.{field.name} has no description: setting(doc=...)")
    default = _default(field)
    shown = {} if default is dataclasses.MISSING else {"default": _schema_default(hint, default)}
    return {"description": doc, **shown, **_value_schema(hint, field.metadata.get("range"))}


def _schema_default(hint: Any, default: Any) -> Any:
    """A default as plain values; ``{}`` for nested settings (their fields carry their own)."""
    return {} if _is_settings(hint) else _plain(default)


def _default(field: dataclasses.Field[Any]) -> Any:
    """The field's default (its factory's value), or MISSING."""
    if field.default_factory is not dataclasses.MISSING:
        return field.default_factory()
    return field.default


def _value_schema(hint: Any, bounds: Range | None) -> dict[str, Any]:
    """The schema of a value of type ``hint`` (within ``bounds``, each element for a tuple)."""
    inner = _optional(hint)
    if inner is not None:
        schema = _value_schema(inner, bounds)
        if "enum" in schema:
            return schema | {"enum": [*schema["enum"], None]}
        return schema | {"type": [schema["type"], "null"]}
    if _is_settings(hint):
        return _object_schema(hint)
    items = _tuple_items(hint)
    if items is not None:
        element, length = items
        fixed = {} if length is None else {"minItems": length, "maxItems": length}
        return {"type": "array", "items": _value_schema(element, bounds), **fixed}
    if get_origin(hint) is Literal:
        return {"enum": list(get_args(hint))}
    if hint not in _JSON_TYPES:
        raise TypeError(f"no JSON schema type holds values of type {hint}")
    return {"type": _JSON_TYPES[hint], **_range_schema(bounds)}


_JSON_TYPES = {bool: "boolean", int: "integer", float: "number", str: "string"}


def _range_schema(bounds: Range | None) -> dict[str, float]:
    """``minimum`` / ``exclusiveMinimum`` and ``maximum`` / ``exclusiveMaximum`` of a range."""
    if bounds is None:
        return {}
    schema = {}
    if bounds.low is not None:
        schema["exclusiveMinimum" if bounds.low_open else "minimum"] = bounds.low
    if bounds.high is not None:
        schema["exclusiveMaximum" if bounds.high_open else "maximum"] = bounds.high
    return schema
