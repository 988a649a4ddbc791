"""Fixtures shared by the test suite."""

from __future__ import annotations

from pathlib import Path

import pytest

from prosip.synth.demonstrator import DemoConfig
from prosip.synth.world import World, build_world

PROJECT_ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def realdata() -> Path:
    """The shared folder of real third-party files, ``../shared/realdata`` from the project root.

    Tests that need it are skipped when it is absent, so that a fresh clone still passes.
    """
    folder = PROJECT_ROOT.parent / "shared" / "realdata"
    if not folder.is_dir():
        pytest.skip(f"real data folder {folder} (../shared/realdata beside the project) is absent")
    return folder


@pytest.fixture(scope="session")
def small_world() -> World:
    """The demo world with one trial per series (seeded), built once per test session."""
    return build_world(DemoConfig(trials=(1, 1, 1, 1)), seed=3)
