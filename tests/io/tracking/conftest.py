"""Fixtures of the tracking tests: the real exports."""

from __future__ import annotations

from pathlib import Path

import pytest


@pytest.fixture
def tracking(realdata: Path) -> Path:
    """The folder of the real tracking exports."""
    return realdata / "tracking"
