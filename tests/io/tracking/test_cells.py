"""Reading the cells of an export: a non-number names its row and column."""

from __future__ import annotations

from pathlib import Path

import pytest

from prosip.errors import InputFormatError
from prosip.io.tracking import read_tracking
from prosip.io.tracking.motive import format_motive_csv
from tests.io.tracking.takes import HEADER_LINES, edit_cell, make_poses, save


def test_non_numeric_cell_is_refused_naming_row_and_column(tmp_path: Path) -> None:
    text = format_motive_csv(make_poses(5, seed=3), rigid_body="sponge", rate_hz=100.0)
    path = save(tmp_path, edit_cell(text, frame=2, column=6, value="abc"))
    with pytest.raises(InputFormatError) as caught:
        read_tracking(path)
    assert caught.value.row == HEADER_LINES + 3
    assert "'abc' in column 7 (sponge Position X) is not a finite number" in str(caught.value)
    assert f"row {HEADER_LINES + 3}" in str(caught.value)
