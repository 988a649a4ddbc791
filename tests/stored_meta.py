"""A table's metadata record as stored, to write a copy of a table (broken on purpose) with the
metadata of the original, or with one key of it edited."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any


@dataclass(frozen=True)
class StoredMeta:
    """The JSON object of a table's ``prosip`` metadata, unread."""

    value: dict[str, Any]

    def to_json(self) -> dict[str, Any]:
        return dict(self.value)

    @classmethod
    def from_json(cls, value: Any, path: str | Path) -> StoredMeta:
        del path  # nothing is checked
        return cls(dict(value))

    def edited(self, **changes: Any) -> StoredMeta:
        """This record with the keys of ``changes`` set (a value of None removes the key)."""
        value = {**self.value, **changes}
        return StoredMeta({k: v for k, v in value.items() if v is not None})
