"""Recognising the format of a tracking export, and refusing the unsupported ones."""

from __future__ import annotations

from pathlib import Path

import pytest

from prosip.errors import InputFormatError
from prosip.io.tracking import read_tracking
from tests.io.tracking.takes import save


def test_unsupported_file_is_refused_listing_the_supported_formats(tmp_path: Path) -> None:
    path = save(tmp_path, "time;x;y\n0;1;2\n")
    with pytest.raises(InputFormatError, match="not a supported tracking file") as caught:
        read_tracking(path)
    assert caught.value.row == 1
    assert "Motive CSV" in str(caught.value)
    assert "QTM 6-DoF TSV" in str(caught.value)
    assert "t,x,y,z,qx,qy,qz,qw" in str(caught.value)


def test_vicon_trajectories_export_is_refused_as_marker_only(tracking: Path) -> None:
    with pytest.raises(InputFormatError, match="Vicon Nexus Trajectories") as caught:
        read_tracking(tracking / "pyomeca_markers_nexus_trajectories.csv")
    message = str(caught.value)
    assert "no rigid body found" in message
    assert "boite:gauche_ext" in message
    assert "(51 in all)" in message
