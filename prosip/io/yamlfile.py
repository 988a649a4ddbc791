"""YAML files checked against JSON schemas shipped with the package."""

from __future__ import annotations

from collections.abc import Callable
from importlib import resources
from pathlib import Path
from typing import Any

import jsonschema
import yaml

from prosip.errors import ConfigError

__all__ = ["package_schema", "read_yaml", "validate"]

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
    try:
        jsonschema.validate(raw, schema)
    except jsonschema.ValidationError as err:
        where = "/".join(map(str, err.absolute_path)) or "top level"
        raise ConfigError(f"at {where}: {message(err)}", path=path) from err


def read_yaml(
    path: Path,
    what: str,
    schema: dict[str, Any],
    message: Message = lambda err: err.message,
) -> Any:
    """Read a YAML file and check it against ``schema`` (see :func:`validate`).

    Raises:
        ConfigError: the file is missing (``what`` says what it is), not YAML, or invalid.
    """
    try:
        raw = yaml.safe_load(path.read_text(encoding="utf-8"))
    except FileNotFoundError as err:
        raise ConfigError(f"{what} not found", path=path) from err
    except yaml.YAMLError as err:
        raise ConfigError(f"invalid YAML: {err}", path=path) from err
    validate(raw, schema, path, message)
    return raw
