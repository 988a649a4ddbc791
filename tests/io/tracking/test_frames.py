"""The checks every reader applies to its frames: increasing time, a visible body."""

from __future__ import annotations

from pathlib import Path

import pytest

from prosip.errors import InputFormatError
from prosip.io.tracking import read_tracking
from prosip.io.tracking.motive import format_motive_csv
from tests.io.tracking.takes import HEADER_LINES, make_poses, save


def test_non_monotonic_time_is_refused_naming_the_row(tmp_path: Path) -> None:
    poses = make_poses(5, seed=4)
    poses["t"] = [0.0, 0.01, 0.02, 0.015, 0.04]
    path = save(tmp_path, format_motive_csv(poses, rigid_body="sponge", rate_hz=100.0))
    with pytest.raises(InputFormatError, match="strictly increasing") as caught:
        read_tracking(path)
    assert caught.value.row == HEADER_LINES + 4
    assert "time 0.015000 s does not come after 0.020000 s" in str(caught.value)


def test_all_occluded_rigid_body_is_refused(tmp_path: Path) -> None:
    poses = make_poses(4, seed=5)
    poses["valid"] = False
    path = save(tmp_path, format_motive_csv(poses, rigid_body="sponge", rate_hz=100.0))
    with pytest.raises(InputFormatError, match="all 4 frames of rigid body 'sponge' are occluded"):
        read_tracking(path)
