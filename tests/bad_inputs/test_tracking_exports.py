"""Broken Motive exports given to ``prosip read-tracking`` (and a paused take to ``filter``)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from prosip.io.tables import read_table
from prosip.tables.schemas import TableKind
from tests.bad_inputs.conftest import assert_refused, run
from tests.chain import Chain, ok

Lines = list[str]
FIRST = 7
"""Index of frame 0's line in the export's lines."""


def _cells(lines: Lines, frame: int) -> list[str]:
    return lines[FIRST + frame].split(",")


def _set(lines: Lines, frame: int, column: int, value: str) -> Lines:
    cells = _cells(lines, frame)
    cells[column] = value
    return [*lines[: FIRST + frame], ",".join(cells), *lines[FIRST + frame + 1 :]]


def _scaled_column(lines: Lines, column: int, factor: float) -> Lines:
    out = lines[:FIRST]
    for line in lines[FIRST:]:
        cells = line.split(",")
        if line and cells[column]:  # an occluded frame's cells stay empty
            cells[column] = f"{float(cells[column]) * factor:.6f}"
        out.append(",".join(cells))
    return out


def _scaled_positions(lines: Lines, factor: float, frame: int | None = None) -> Lines:
    """The rigid body's position cells (columns 6-8) times ``factor``: of one frame, or all."""
    for column in (6, 7, 8):
        if frame is None:
            lines = _scaled_column(lines, column, factor)
        else:
            value = float(_cells(lines, frame)[column]) * factor
            lines = _set(lines, frame, column, f"{value:.6f}")
    return lines


def _header(lines: Lines, old: str, new: str) -> Lines:
    return [lines[0].replace(old, new), *lines[1:]]


def _duplicated_row(lines: Lines) -> Lines:
    return [*lines[: FIRST + 10], lines[FIRST + 9], *lines[FIRST + 10 :]]


def _swapped_rows(lines: Lines) -> Lines:
    a, b = FIRST + 20, FIRST + 21
    return [*lines[:a], lines[b], lines[a], *lines[b + 1 :]]


def _zero_quaternion(lines: Lines) -> Lines:
    cells = _cells(lines, 30)
    cells[2:6] = ["0.000000"] * 4
    return [*lines[: FIRST + 30], ",".join(cells), *lines[FIRST + 31 :]]


def _ragged(lines: Lines) -> Lines:
    return [*lines[: FIRST + 5], ",".join(_cells(lines, 5)[:4]), *lines[FIRST + 6 :]]


# (name, mutation, fault): every variant names the export and says what is wrong.
VARIANTS: list[tuple[str, Callable[[Lines], Lines], str]] = [
    ("cut_in_half", lambda lines: lines[: len(lines) // 2], r"declares \d+ exported frames"),
    ("cell_of_1e300_mm", lambda lines: _set(lines, 100, 6, "1e300"), r"row 108: .*beyond 50 m"),
    ("millimetres_labelled_metres", lambda lines: _header(lines, "Millimeters", "Meters"),
     r"beyond 50 m.*another unit"),
    ("metres_labelled_millimetres", lambda lines: _scaled_positions(lines, 1e-3),
     r"every position lies within 5 mm of the tracking origin.*Millimeters.*another unit"),
    ("one_row_in_metres", lambda lines: _scaled_positions(lines, 1e-3, frame=60),
     r"row 68: the position jumps .* m/s.*1000 times.*another length unit than the file's "
     r"Millimeters"),
    ("time_in_milliseconds", lambda lines: _scaled_column(lines, 1, 1000.0),
     r"time column advances .* another unit"),
    ("duplicated_frame", _duplicated_row, r"row 18: .*strictly increasing"),
    ("frames_out_of_order", _swapped_rows, r"row 29: .*strictly increasing"),
    ("zero_quaternion", _zero_quaternion, r"row 38: quaternion norm is 0"),
    ("inf_cell", lambda lines: _set(lines, 40, 7, "inf"),
     r"row 48: cell 'inf'.*not a finite number"),
    ("text_cell", lambda lines: _set(lines, 50, 7, "abc"),
     r"row 58: cell 'abc'.*not a finite number"),
    ("ragged_row", _ragged, r"row 13: the row has 4 fields"),
    ("unknown_length_unit", lambda lines: _header(lines, "Millimeters", "Inches"),
     r"Length Units 'Inches' is not one of Meters"),
    ("no_frames", lambda lines: lines[:FIRST], r"row 8: no frames after the header"),
    ("rate_of_zero",
     lambda lines: _header(lines, "Export Frame Rate,240.000000", "Export Frame Rate,0"),
     r"Export Frame Rate '0' is not a positive number"),
]  # fmt: skip


@pytest.mark.parametrize(
    ("mutate", "fault"), [v[1:] for v in VARIANTS], ids=[v[0] for v in VARIANTS]
)
def test_a_broken_export_is_refused_naming_the_file_and_the_fault(
    chain: Chain,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    mutate: Callable[[Lines], Lines],
    fault: str,
) -> None:
    lines = chain.export().read_bytes().decode("utf-8").split("\r\n")
    broken = tmp_path / "take.csv"
    broken.write_text("\r\n".join(mutate(lines)), encoding="utf-8", newline="")
    out = tmp_path / "raw.parquet"
    assert_refused(run(["read-tracking", str(broken), "--out", str(out)], capsys),
                   "read-tracking", broken, fault, [out])  # fmt: skip
    # Fixed (the original export), the same command goes on.
    broken.write_text("\r\n".join(lines), encoding="utf-8", newline="")
    ok("read-tracking", str(broken), "--out", str(out))
    assert out.is_file()


def test_a_wrong_rigid_body_name_lists_the_bodies_the_export_holds(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "raw.parquet"
    result = run(
        ["read-tracking", str(chain.export()), "--rigid-body", "mop", "--out", str(out)], capsys
    )
    assert_refused(result, "read-tracking", chain.export(), r"mop.*sponge", [out])


def test_a_paused_take_is_split_at_the_jump_in_time_not_bridged(
    chain: Chain, tmp_path: Path
) -> None:
    lines = chain.export().read_bytes().decode("utf-8").split("\r\n")
    n = len(lines) - FIRST
    paused = lines[: FIRST + n // 2]
    for line in lines[FIRST + n // 2 :]:
        if line:
            cells = line.split(",")
            cells[1] = f"{float(cells[1]) + 1000.0:.6f}"
            line = ",".join(cells)
        paused.append(line)
    take = tmp_path / "paused.csv"
    take.write_text("\r\n".join(paused), encoding="utf-8", newline="")
    ok("read-tracking", str(take), "--out", str(tmp_path / "raw.parquet"))
    ok("filter", str(tmp_path / "raw.parquet"), "--out", str(tmp_path / "filtered.parquet"))
    filtered = read_table(tmp_path / "filtered.parquet", TableKind.FILTERED)
    t, part = filtered["t"].to_numpy(), filtered["part"].to_numpy()
    assert np.unique(part).tolist() == [0, 1]
    # no sample inside the pause: the step within each part is the filter's period
    assert np.diff(t[part == 0]).max() < 0.01 and np.diff(t[part == 1]).max() < 0.01
    assert t[part == 1].min() - t[part == 0].max() > 999.0


@pytest.mark.parametrize("content", [b"", b"\x00\xff\xfe garbage \x89PNG\r\n", b"Frame,Time\n"])
def test_an_empty_or_garbage_export_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], content: bytes
) -> None:
    take = tmp_path / "take.csv"
    take.write_bytes(content)
    out = tmp_path / "raw.parquet"
    result = run(["read-tracking", str(take), "--out", str(out)], capsys)
    assert_refused(result, "read-tracking", take, r"not a supported tracking file", [out])
