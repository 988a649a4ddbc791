"""The one exception hierarchy of prosip.

Every message says what was wrong, where (file, row, column, vertex, path index) and what is
valid, so that a user can fix the input without reading the code.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

__all__ = [
    "ConfigError",
    "InputFormatError",
    "MeshError",
    "ModelError",
    "ProsipError",
    "ReachError",
    "require_positive",
]


class ProsipError(Exception):
    """Base class of every error prosip raises on bad input or an impossible request.

    Args:
        message: what is wrong and what would be valid.
        path: the file the fault is in, if any.
        row: the 1-based line (or table row) of the fault in that file, if known.
    """

    def __init__(self, message: str, *, path: str | Path | None = None, row: int | None = None):
        self.message = message
        self.path = None if path is None else Path(path)
        self.row = row
        super().__init__(self._format())

    def _format(self) -> str:
        where = ""
        if self.path is not None:
            where = f"{self.path}"
            if self.row is not None:
                where += f", row {self.row}"
            where += ": "
        return where + self.message


class InputFormatError(ProsipError):
    """A tracking export or table does not have the expected layout or content."""


class MeshError(ProsipError):
    """A mesh is empty, non-finite or otherwise unusable."""


class ConfigError(ProsipError):
    """A configuration or dataset description is invalid."""


class ModelError(ProsipError):
    """A model cannot be trained, conditioned or loaded."""


class ReachError(ProsipError):
    """A pose cannot be reached."""


def require_positive(
    settings: object, names: Iterable[str], *, owner: str = "", allow_zero: bool = False
) -> None:
    """Raise :class:`ConfigError` for the first attribute of ``settings`` in ``names`` that is
    not > 0 (>= 0 with ``allow_zero``): ``"<owner><name> is <value>; it must be > 0"``."""
    for name in names:
        value = getattr(settings, name)
        if not (value >= 0 if allow_zero else value > 0):
            bound = ">= 0" if allow_zero else "> 0"
            raise ConfigError(f"{owner}{name} is {value!r}; it must be {bound}")
