"""Typed values out of a JSON object a file stores (a table's metadata record): each required
key read as one type, a missing key or a value of another type refused in one line naming the
file and the key."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from prosip.errors import InputFormatError

__all__ = ["JsonFields"]


@dataclass(frozen=True)
class JsonFields:
    """The JSON object ``value`` read from ``path``, whose values are read by key.

    A number is returned as stored (an ``int`` or a ``float``), so that writing it again gives
    the same JSON text.

    Attributes:
        value: the object, as parsed.
        path: the file it was read from (for messages).
        what: what the object is, for messages (``prosip metadata``).
    """

    value: Mapping[str, Any]
    path: str | Path
    what: str = "prosip metadata"

    @classmethod
    def of(cls, value: Any, path: str | Path, what: str = "prosip metadata") -> JsonFields:
        """The fields of ``value``.

        Raises:
            InputFormatError: naming ``path``: ``value`` is not a JSON object.
        """
        if not isinstance(value, Mapping):
            raise InputFormatError(f"its {what} is not a JSON object", path=path)
        return cls(value, path, what)

    def has(self, key: str) -> bool:
        """Whether the object holds ``key``."""
        return key in self.value

    def text(self, key: str) -> str:
        """The string under ``key``."""
        return self._checked(key, _is_text, "a string")

    def number(self, key: str) -> float:
        """The number (not a boolean) under ``key``."""
        return self._checked(key, _is_number, "a number")

    def integer(self, key: str) -> int:
        """The integer (not a boolean) under ``key``."""
        return self._checked(key, _is_integer, "an integer")

    def texts(self, key: str) -> tuple[str, ...]:
        """The list of strings under ``key``."""
        return tuple(self._list(key, _is_text, "strings"))

    def numbers(self, key: str) -> tuple[float, ...]:
        """The list of numbers under ``key``."""
        return tuple(self._list(key, _is_number, "numbers"))

    def integers(self, key: str) -> tuple[int, ...]:
        """The list of integers under ``key``."""
        return tuple(self._list(key, _is_integer, "integers"))

    def points(self, key: str) -> tuple[tuple[float, float, float], ...]:
        """The list of (x, y, z) number triples under ``key``."""
        value = self._list(key, _is_triple, "[x, y, z] number triples")
        return tuple((float(x), float(y), float(z)) for x, y, z in value)

    def number_map(self, key: str) -> dict[str, float]:
        """The object of numbers under ``key`` (its keys in stored order)."""
        value = self._checked(key, _is_object, "an object of numbers")
        if not all(_is_number(item) for item in value.values()):
            self._refuse(key, value, "an object of numbers")
        return dict(value)

    def _list(self, key: str, check: Callable[[Any], bool], what: str) -> list[Any]:
        value = self._checked(key, _is_list, f"a list of {what}")
        if not all(check(item) for item in value):
            self._refuse(key, value, f"a list of {what}")
        return list(value)

    def _checked(self, key: str, check: Callable[[Any], bool], what: str) -> Any:
        if key not in self.value:
            raise InputFormatError(f"its {self.what} lacks the key {key!r}", path=self.path)
        value = self.value[key]
        if not check(value):
            self._refuse(key, value, what)
        return value

    def _refuse(self, key: str, value: Any, what: str) -> None:
        shown = repr(value) if len(repr(value)) <= 60 else f"{repr(value)[:57]}..."
        raise InputFormatError(
            f"its {self.what} {key!r} is {shown}; it must be {what}", path=self.path
        )


def _is_text(value: Any) -> bool:
    return isinstance(value, str)


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _is_integer(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_triple(value: Any) -> bool:
    return isinstance(value, list) and len(value) == 3 and all(_is_number(v) for v in value)


def _is_list(value: Any) -> bool:
    return isinstance(value, list)


def _is_object(value: Any) -> bool:
    return isinstance(value, dict)
