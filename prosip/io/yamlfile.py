"""YAML files checked against JSON schemas shipped with the package."""

from __future__ import annotations

import math
from collections.abc import Callable
from importlib import resources
from pathlib import Path
from typing import Any

import jsonschema
import yaml

from prosip.errors import ConfigError

__all__ = [
    "check_finite",
    "non_finite",
    "package_schema",
    "read_yaml",
    "schema_fault",
    "validate",
]

Message = Callable[[jsonschema.ValidationError], str]


def package_schema(package: str, name: str) -> dict[str, Any]:
    """The schema ``<package>/schemas/<name>.schema.yaml``."""
    text = resources.files(package).joinpath(f"schemas/{name}.schema.yaml").read_text()
    loaded: dict[str, Any] = yaml.safe_load(text)
    return loaded


def validate(
    raw: Any,
    schema: dict[str, Any],
    path: Path | None,
    message: Message = lambda err: err.message,
) -> None:
    """Check ``raw`` against ``schema``.

    Raises:
        ConfigError: a violation, with its location in the file and ``message(err)``.
    """
    fault = schema_fault(raw, schema)
    if fault is not None:
        keys, err = fault
        raise ConfigError(f"at {'/'.join(keys) or 'top level'}: {message(err)}", path=path)


def schema_fault(
    raw: Any, schema: dict[str, Any]
) -> tuple[list[str], jsonschema.ValidationError] | None:
    """The most relevant violation of ``schema`` by ``raw`` and its key path, or None."""
    validator = jsonschema.validators.validator_for(schema)(schema)
    err = jsonschema.exceptions.best_match(validator.iter_errors(raw))
    return None if err is None else ([str(k) for k in err.absolute_path], err)


def read_yaml(
    path: Path,
    what: str,
    schema: dict[str, Any],
    message: Message = lambda err: err.message,
) -> Any:
    """Read a YAML file and check it against ``schema`` (see :func:`validate`) and that every
    number in it is finite (YAML's ``.nan`` and ``.inf`` are numbers to a JSON schema).

    Raises:
        ConfigError: the file is missing (``what`` says what it is) or a folder, not UTF-8
            text, not YAML, invalid, or holds a non-finite number.
    """
    try:
        raw = yaml.safe_load(path.read_text(encoding="utf-8"))
    except FileNotFoundError as err:
        raise ConfigError(f"{what} not found", path=path) from err
    except IsADirectoryError as err:
        raise ConfigError(f"is a folder, not a {what}", path=path) from err
    except UnicodeDecodeError as err:
        raise ConfigError(f"not a text file ({err.reason} at byte {err.start})", path=path) from err
    except yaml.YAMLError as err:
        raise ConfigError(f"invalid YAML: {' '.join(str(err).split())}", path=path) from err
    validate(raw, schema, path, message)
    check_finite(raw, path)
    return raw


def check_finite(raw: Any, path: Path | None) -> None:
    """Refuse the first non-finite number in parsed YAML or JSON, naming its place.

    Raises:
        ConfigError: ``at <where>: nan is not a finite number``.
    """
    found = non_finite(raw)
    if found is not None:
        keys, value = found
        raise ConfigError(
            f"at {'/'.join(keys) or 'top level'}: {value} is not a finite number", path=path
        )


def non_finite(raw: Any, keys: tuple[str, ...] = ()) -> tuple[list[str], float] | None:
    """The key path and value of the first non-finite number in parsed YAML or JSON."""
    if isinstance(raw, float) and not math.isfinite(raw):
        return list(keys), raw
    items = (
        raw.items() if isinstance(raw, dict) else enumerate(raw) if isinstance(raw, list) else ()
    )
    for key, value in items:
        found = non_finite(value, (*keys, str(key)))
        if found is not None:
            return found
    return None
