"""YAML input files checked against the package's JSON schemas."""

from __future__ import annotations

from collections.abc import Callable
from importlib import resources
from pathlib import Path
from typing import Any

import jsonschema
import yaml

from prosip.errors import ConfigError

__all__ = ["read_yaml", "schema", "validate"]


def schema(name: str) -> dict[str, Any]:
    """The schema ``prosip/io/schemas/<name>.schema.yaml``."""
    text = resources.files("prosip.io").joinpath(f"schemas/{name}.schema.yaml").read_text()
    loaded: dict[str, Any] = yaml.safe_load(text)
    return loaded


def validate(
    raw: Any,
    name: str,
    path: Path | None,
    message: Callable[[jsonschema.ValidationError], str] = lambda err: err.message,
) -> None:
    """Check ``raw`` against schema ``name``.

    Raises:
        ConfigError: a violation, with its location in the file and ``message(err)``.
    """
    try:
        jsonschema.validate(raw, schema(name))
    except jsonschema.ValidationError as err:
        where = "/".join(map(str, err.absolute_path)) or "top level"
        raise ConfigError(f"at {where}: {message(err)}", path=path) from err


def read_yaml(
    path: Path,
    what: str,
    name: str,
    message: Callable[[jsonschema.ValidationError], str] = lambda err: err.message,
) -> Any:
    """Read a YAML file and check it against schema ``name`` (see :func:`validate`).

    Raises:
        ConfigError: the file is missing (``what`` says what it is), not YAML, or invalid.
    """
    try:
        raw = yaml.safe_load(path.read_text(encoding="utf-8"))
    except FileNotFoundError as err:
        raise ConfigError(f"{what} not found", path=path) from err
    except yaml.YAMLError as err:
        raise ConfigError(f"invalid YAML: {err}", path=path) from err
    validate(raw, name, path, message)
    return raw
