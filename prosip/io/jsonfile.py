"""Small JSON files (validation metrics, reports): read with one clear error, written atomically
with their provenance."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from prosip.errors import InputFormatError
from prosip.io.atomic import write_atomic
from prosip.tables.provenance import PROVENANCE_KEY, Provenance

__all__ = ["read_json", "write_json"]


def read_json(path: str | Path) -> Any:
    """The content of a JSON file.

    Raises:
        InputFormatError: the file is missing, not UTF-8 or not JSON.
    """
    path = Path(path)
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError as error:
        raise InputFormatError("file not found", path=path) from error
    except (UnicodeDecodeError, json.JSONDecodeError) as error:
        raise InputFormatError(f"not a JSON file ({error})", path=path) from error


def write_json(
    path: str | Path, value: Any, indent: int = 1, provenance: Provenance | None = None
) -> Path:
    """Write ``value`` as JSON (``indent`` spaces, a final newline) atomically; return ``path``.
    A ``provenance`` goes under the key ``prosip.provenance`` of the object ``value``.

    Raises:
        InputFormatError: ``value`` holds a non-finite number or is not JSON-able.
    """
    if provenance is not None:
        value = {**value, PROVENANCE_KEY: provenance.to_json()}
    try:
        text = json.dumps(value, indent=indent, allow_nan=False)
    except (TypeError, ValueError) as error:
        raise InputFormatError(f"cannot write as JSON: {error}", path=path) from error
    return write_atomic(path, lambda tmp: tmp.write_text(text + "\n", encoding="utf-8"))
