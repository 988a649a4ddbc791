"""The assets (rigid bodies, markers) of a tracking export: choosing the body to read, and
listing what a file holds when it has no such body."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from prosip.errors import InputFormatError

__all__ = ["describe_assets", "select_body"]

# Error messages list at most this many asset names, so that a take with hundreds of unlabelled
# markers still gives a readable message.
_LISTED = 8


def select_body(path: Path, bodies: Sequence[str], requested: str | None, assets: str) -> str:
    """The rigid body to read among ``bodies``; ``assets`` describes the file when it has none."""
    if not bodies:
        raise InputFormatError(f"no rigid body found; assets seen: {assets}", path=path)
    if requested is None:
        if len(bodies) == 1:
            return bodies[0]
        raise InputFormatError(
            f"{len(bodies)} rigid bodies found ({', '.join(bodies)}): pass rigid_body to choose",
            path=path,
        )
    if requested not in bodies:
        raise InputFormatError(
            f"no rigid body named {requested!r}; rigid bodies found: {', '.join(bodies)}",
            path=path,
        )
    return requested


def describe_assets(kinds: Sequence[str], names: Sequence[str]) -> str:
    """``"Marker: a, b, ... (18 in all)"`` per asset kind of the columns, or ``"no assets"``."""
    groups: dict[str, list[str]] = {}
    for kind, name in dict.fromkeys(zip(kinds, names, strict=True)):
        if kind:
            groups.setdefault(kind, []).append(name)
    return "; ".join(f"{kind}: {_listing(group)}" for kind, group in groups.items()) or "no assets"


def _listing(names: Sequence[str]) -> str:
    """The first ``_LISTED`` names, and how many there are in all if that is more."""
    shown = ", ".join(names[:_LISTED])
    return shown if len(names) <= _LISTED else f"{shown}, ... ({len(names)} in all)"
