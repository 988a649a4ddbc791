"""Choosing the rigid body to read."""

from __future__ import annotations

from pathlib import Path

import pytest

from prosip.errors import InputFormatError
from prosip.io.tracking import read_tracking


def test_reader_refuses_an_unknown_rigid_body_listing_the_ones_found(tracking: Path) -> None:
    with pytest.raises(InputFormatError, match="no rigid body named 'wand'") as caught:
        read_tracking(tracking / "grvc_parse_optitrack_csv_test.csv", rigid_body="wand")
    assert "rigid bodies found: ernesto_body" in str(caught.value)
