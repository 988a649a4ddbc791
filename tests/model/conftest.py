"""Fixtures of the model tests."""

from __future__ import annotations

import numpy as np
import pytest


@pytest.fixture
def rng() -> np.random.Generator:
    """The seeded generator of a test."""
    return np.random.default_rng(20240611)
