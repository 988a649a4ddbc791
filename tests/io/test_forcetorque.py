"""The force/torque sensor export: its reader and writer."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from prosip.errors import InputFormatError
from prosip.io.forcetorque import (
    FT_COLUMNS,
    format_force_torque_csv,
    read_force_torque,
    write_force_torque_csv,
)

HEADER = "t,fx,fy,fz,tx,ty,tz"


def _samples(n: int = 3000, rate_hz: float = 1000.0, seed: int = 0) -> pd.DataFrame:
    """(n, 7) random samples of a cleaning stroke: forces of tens of N, torques of a few N m."""
    rng = np.random.default_rng(seed)
    t = 12.5 + np.arange(n) / rate_hz
    forces = rng.normal(0.0, 20.0, (n, 3))
    torques = rng.normal(0.0, 2.0, (n, 3))
    return pd.DataFrame(np.column_stack([t, forces, torques]), columns=list(FT_COLUMNS))


def _rows(frame: pd.DataFrame) -> list[str]:
    """The rows of the export of ``frame``, without its comment line and header."""
    return format_force_torque_csv(frame).splitlines()[2:]


def _save(tmp_path: Path, lines: list[str], name: str = "trial_01.ft.csv") -> Path:
    path = tmp_path / name
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def _refusal(path: Path, match: str) -> InputFormatError:
    """The error reading ``path`` raises, checked to match ``match`` and to be one line."""
    with pytest.raises(InputFormatError, match=match) as caught:
        read_force_torque(path)
    assert "\n" not in str(caught.value)
    assert caught.value.path == path
    return caught.value


def test_force_torque_export_round_trips_through_the_writer(tmp_path: Path) -> None:
    frame = _samples()
    path = tmp_path / "demos" / "series_a" / "trial_01.ft.csv"
    write_force_torque_csv(path, format_force_torque_csv(frame))
    read = read_force_torque(path)
    assert list(read.columns) == list(FT_COLUMNS)
    assert (read.dtypes == np.float64).all()
    assert len(read) == 3000
    np.testing.assert_allclose(read.to_numpy(), frame.to_numpy(), rtol=0.0, atol=1e-5)
    assert read.attrs["rate_hz"] == pytest.approx(1000.0, rel=1e-9)
    assert read.attrs["path"] == str(path)
    assert [p.name for p in path.parent.iterdir()] == ["trial_01.ft.csv"]


def test_force_torque_export_text_has_the_comment_line_header_and_fixed_decimals() -> None:
    frame = _samples(n=2)
    frame.loc[0, list(FT_COLUMNS)] = [0.0012345678, 1.0, -2.5, 3.123456, 0.0, 0.5, -0.25]
    frame["extra"] = 7.0
    text = format_force_torque_csv(frame)
    lines = text.split("\n")
    assert lines[0].startswith("# prosip force/torque export: sensor frame, t [s]")
    assert lines[1] == HEADER
    assert lines[2] == "0.001235,1.00000,-2.50000,3.12346,0.00000,0.50000,-0.25000"
    assert text.endswith("\n") and "\r" not in text
    assert len(lines) == 5  # comment, header, 2 rows, and the empty string after the last \n


def test_force_torque_frame_without_a_column_is_a_programming_error() -> None:
    with pytest.raises(ValueError, match="missing: tz"):
        format_force_torque_csv(_samples(n=2).drop(columns=["tz"]))


def test_force_torque_export_without_comment_line_and_with_a_loose_header_is_read(
    tmp_path: Path,
) -> None:
    frame = _samples(n=500, rate_hz=500.0, seed=1)
    header = "  T, Fx ,FY,fz,tx,ty,TZ  "
    path = _save(tmp_path, [header, *_rows(frame)])
    read = read_force_torque(path)
    assert len(read) == 500
    assert read.attrs["rate_hz"] == pytest.approx(500.0, rel=1e-9)
    np.testing.assert_allclose(read.to_numpy(), frame.to_numpy(), rtol=0.0, atol=1e-5)


def test_force_torque_export_with_crlf_line_endings_and_several_comments_is_read(
    tmp_path: Path,
) -> None:
    frame = _samples(n=20, seed=2)
    path = tmp_path / "trial.ft.csv"
    lines = ["# sensor: an ATI Mini45", "# recorded 2024-05-01", HEADER, *_rows(frame)]
    path.write_bytes(("\r\n".join(lines) + "\r\n").encode("utf-8"))
    read = read_force_torque(path)
    assert len(read) == 20
    assert read.loc[19, "t"] == pytest.approx(frame.loc[19, "t"], abs=1e-6)


def test_force_torque_export_with_another_header_is_refused_naming_both(tmp_path: Path) -> None:
    path = _save(tmp_path, ["# comment", "time,Fx,Fy,Fz,Mx,My,Mz", *_rows(_samples(n=20))])
    error = _refusal(path, r"the header is 'time,Fx,Fy,Fz,Mx,My,Mz'.* must be t,fx,fy,fz,tx,ty,tz")
    assert error.row == 2
    assert "row 2:" in str(error)


def test_force_torque_export_with_a_non_numeric_cell_is_refused_naming_its_line_and_column(
    tmp_path: Path,
) -> None:
    rows = _rows(_samples(n=20))
    cells = rows[6].split(",")
    cells[2] = "1.5N"
    rows[6] = ",".join(cells)
    path = _save(tmp_path, ["# comment", HEADER, *rows])
    error = _refusal(path, r"row 9: cell '1\.5N' in column 3 \(fy\) is not a number")
    assert error.row == 9  # comment, header, then rows[6] is the file's line 9


def test_force_torque_export_with_a_nan_cell_is_refused_naming_its_line_and_column(
    tmp_path: Path,
) -> None:
    rows = _rows(_samples(n=20))
    cells = rows[11].split(",")
    cells[5] = "NaN"
    rows[11] = ",".join(cells)
    path = _save(tmp_path, [HEADER, *rows])
    error = _refusal(path, r"cell 'NaN' in column 6 \(ty\) is NaN; every cell .* finite number")
    assert error.row == 13


def test_force_torque_export_with_an_infinite_cell_is_refused_naming_its_line_and_column(
    tmp_path: Path,
) -> None:
    rows = _rows(_samples(n=20))
    rows[0] = rows[0].rsplit(",", 1)[0] + ",-inf"
    path = _save(tmp_path, [HEADER, *rows])
    error = _refusal(path, r"cell '-inf' in column 7 \(tz\) is infinite")
    assert error.row == 2


def test_force_torque_export_with_a_row_cut_short_is_refused_naming_its_line(
    tmp_path: Path,
) -> None:
    rows = _rows(_samples(n=20))
    rows[3] = rows[3].rsplit(",", 2)[0]
    path = _save(tmp_path, ["# comment", HEADER, *rows])
    error = _refusal(path, r"the row has 5 cells where the header has 7")
    assert error.row == 6


def test_force_torque_export_with_fewer_than_ten_rows_is_refused(tmp_path: Path) -> None:
    path = _save(tmp_path, [HEADER, *_rows(_samples(n=9))])
    _refusal(path, r"has 9 rows after its header; .* needs at least 10")
    path = _save(tmp_path, ["# comment", HEADER], name="header_only.ft.csv")
    _refusal(path, r"has 0 rows after its header")


def test_force_torque_export_with_a_repeated_time_is_refused_naming_its_line(
    tmp_path: Path,
) -> None:
    frame = _samples(n=50)
    frame.loc[30, "t"] = frame.loc[29, "t"]
    path = _save(tmp_path, ["# comment", HEADER, *_rows(frame)])
    error = _refusal(path, r"time 12\.529000 s repeats 12\.529000 s .* strictly increasing")
    assert error.row == 33


def test_force_torque_export_with_time_going_back_is_refused_naming_its_line(
    tmp_path: Path,
) -> None:
    frame = _samples(n=50)
    frame.loc[40, "t"] = 1.0
    path = _save(tmp_path, [HEADER, *_rows(frame)])
    error = _refusal(path, r"time 1\.000000 s comes before 12\.539000 s")
    assert error.row == 42


def test_force_torque_export_with_time_in_milliseconds_is_refused(tmp_path: Path) -> None:
    frame = _samples(n=100)
    frame["t"] = frame["t"] * 1000.0
    path = _save(tmp_path, [HEADER, *_rows(frame)])
    error = _refusal(path, r"median time step is 1, .* is its time in milliseconds\? t must be")
    assert error.row is None


def test_force_torque_export_with_a_rate_outside_twenty_to_twenty_thousand_hz_is_refused(
    tmp_path: Path,
) -> None:
    path = _save(tmp_path, [HEADER, *_rows(_samples(n=30, rate_hz=10.0))])
    _refusal(path, r"the median rate 10 Hz \(time step 0\.1 s\) is outside the 20-20000 Hz")
    # 20 Hz, the lowest rate, is read
    path = _save(tmp_path, [HEADER, *_rows(_samples(n=30, rate_hz=20.0))], name="slow.ft.csv")
    assert read_force_torque(path).attrs["rate_hz"] == pytest.approx(20.0, rel=1e-9)


def test_force_torque_export_with_forces_in_millinewtons_is_refused_naming_the_largest(
    tmp_path: Path,
) -> None:
    frame = _samples(n=200)
    frame[["fx", "fy", "fz"]] = frame[["fx", "fy", "fz"]] * 1000.0  # mN
    frame.loc[123, "fz"] = -20000.0
    path = _save(tmp_path, ["# comment", HEADER, *_rows(frame)])
    largest = frame[["fx", "fy", "fz"]].abs().to_numpy().max()
    assert largest > 20000.0  # random mN forces of 20 N rms reach beyond 20 N somewhere
    row, column = np.unravel_index(frame[["fx", "fy", "fz"]].abs().to_numpy().argmax(), (200, 3))
    error = _refusal(path, r"is beyond 5000 N in absolute value: a hand-held tool's sensor")
    assert error.row == 3 + int(row)
    assert f"({('fx', 'fy', 'fz')[int(column)]})" in str(error)
    assert f"{frame[['fx', 'fy', 'fz']].to_numpy()[row, column]:.6g}" in str(error)
    assert "such as mN?" in str(error)


def test_force_torque_export_with_a_force_of_twenty_thousand_is_refused_naming_its_line(
    tmp_path: Path,
) -> None:
    frame = _samples(n=100)
    frame.loc[57, "fx"] = 20000.0
    path = _save(tmp_path, [HEADER, *_rows(frame)])
    error = _refusal(path, r"force 20000 in column 2 \(fx\) is beyond 5000 N .* such as mN\?")
    assert error.row == 59


def test_force_torque_export_with_torques_in_newton_millimetres_is_refused(
    tmp_path: Path,
) -> None:
    frame = _samples(n=100)
    frame.loc[8, "ty"] = -1500.0
    path = _save(tmp_path, [HEADER, *_rows(frame)])
    error = _refusal(path, r"torque -1500 in column 6 \(ty\) is beyond 500 N m .* such as N mm\?")
    assert error.row == 10


def test_force_torque_export_that_is_missing_or_empty_is_refused(tmp_path: Path) -> None:
    _refusal(tmp_path / "none.ft.csv", r"cannot be read \(No such file or directory\)")
    empty = tmp_path / "empty.ft.csv"
    empty.write_text("", encoding="utf-8")
    _refusal(empty, r"is empty; a force/torque export has the header t,fx,fy,fz,tx,ty,tz")
    comments = _save(tmp_path, ["# only a comment"], name="comments.ft.csv")
    _refusal(comments, r"has only comment lines")
