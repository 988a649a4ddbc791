"""The OptiTrack Motive CSV reader (real 1.21 and 1.23 exports) and writer."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from prosip.errors import ConfigError, InputFormatError
from prosip.io.tracking import read_tracking
from prosip.io.tracking.motive import (
    MotiveMarkers,
    _six_decimals,
    format_motive_csv,
    write_motive_csv,
)
from tests.io.tracking.takes import (
    HEADER_LINES,
    assert_tracking_table,
    make_poses,
    motive_rows,
    save,
)


def test_motive_123_reader_reads_grvc_rigid_body(tracking: Path) -> None:
    df = read_tracking(tracking / "grvc_parse_optitrack_csv_test.csv")
    assert len(df) == 499
    assert df.attrs["rate_hz"] == 120.0
    assert df.attrs["rigid_body"] == "ernesto_body"
    assert df.attrs["source_format"] == "motive-1.23"
    assert df.attrs["length_units"] == "Meters"
    assert_tracking_table(df)
    # Frame 0 of the file: 0,0.000000,-0.008570,-0.649345,-0.001615,-0.760444,3.717927,...
    first = df.iloc[0]
    assert first[["px", "py", "pz"]].tolist() == pytest.approx([3.717927, 0.045963, -2.209530])
    assert first[["qw", "qx", "qy", "qz"]].tolist() == pytest.approx(
        [-0.760444, -0.008570, -0.649345, -0.001615], abs=2e-6
    )
    assert df["t"].iloc[1] == pytest.approx(0.008333)
    assert df["t"].iloc[-1] == pytest.approx(4.15)


def test_motive_123_reader_marks_the_grvc_frame_with_an_empty_block_invalid(
    tracking: Path,
) -> None:
    df = read_tracking(tracking / "grvc_parse_optitrack_csv_test.csv", rigid_body="ernesto_body")
    # Line 12 of the file is "4,0.033333,,,,,,,,,..." (frame 4).
    assert np.flatnonzero(~df["valid"]).tolist() == [4]
    assert df["t"].iloc[4] == pytest.approx(0.033333)
    assert np.isnan(df["px"].iloc[4])


def test_motive_121_reader_reads_cmu_rigid_body(tracking: Path) -> None:
    df = read_tracking(tracking / "cmu_hmv_s16_sample_optitrack_take.csv")
    assert len(df) == 250
    assert df.attrs["rate_hz"] == 120.0
    assert df.attrs["rigid_body"] == "Rigid Body 1"
    assert df.attrs["source_format"] == "motive-1.21"
    assert_tracking_table(df)
    assert df["valid"].all()
    # Frame 0: 0,0.000000,0.000035,0.000016,-0.000030,-1.000000,0.060002,0.019150,0.076611,...
    first = df.iloc[0]
    assert first[["px", "py", "pz"]].tolist() == pytest.approx([0.060002, 0.019150, 0.076611])
    assert first[["qw", "qx", "qy", "qz"]].tolist() == pytest.approx(
        [-1.0, 0.000035, 0.000016, -0.000030], abs=2e-6
    )
    assert df["t"].iloc[-1] == pytest.approx(249 / 120, abs=1e-6)


def test_marker_only_motive_export_is_refused_listing_its_markers(tracking: Path) -> None:
    with pytest.raises(InputFormatError, match="no rigid body found") as caught:
        read_tracking(tracking / "ha5dzs_test_markers_enabled.csv")
    message = str(caught.value)
    assert "Marker: Unlabeled 1036, Unlabeled 1037" in message
    assert "(18 in all)" in message


def test_motive_export_without_assets_is_refused_saying_no_assets(tracking: Path) -> None:
    with pytest.raises(InputFormatError, match="no rigid body found; assets seen: no assets"):
        read_tracking(tracking / "ha5dzs_test_default.csv")


def test_motive_header_without_frame_row_is_refused_as_not_motive(tmp_path: Path) -> None:
    path = save(tmp_path, "Format Version,1.23,Rotation Type,Quaternion\r\n\r\n0,0.0,1.0\r\n")
    with pytest.raises(InputFormatError, match="not a Motive CSV header: no row starts with"):
        read_tracking(path)


def test_motive_header_without_type_and_name_rows_is_refused_as_not_motive(
    tmp_path: Path,
) -> None:
    text = format_motive_csv(make_poses(3, seed=1), rigid_body="sponge", rate_hz=100.0)
    lines = text.split("\r\n")
    path = save(tmp_path, "\r\n".join([*lines[:2], lines[4], *lines[5:]]))
    with pytest.raises(InputFormatError, match="not a Motive CSV header: expected the rows") as e:
        read_tracking(path)
    assert e.value.row == 5


def test_missing_rotation_column_is_refused_naming_it(tmp_path: Path) -> None:
    text = format_motive_csv(make_poses(3, seed=2), rigid_body="sponge", rate_hz=100.0)
    # Dropping cell 5 (Rotation W) from every line after line 1 removes that column.
    first, *rows = motive_rows(text)
    rows = [first, *(row[:5] + row[6:] for row in rows)]
    path = save(tmp_path, "".join(",".join(row) + "\r\n" for row in rows))
    with pytest.raises(
        InputFormatError, match="missing columns of rigid body 'sponge': Rotation W"
    ):
        read_tracking(path)


def test_euler_rotation_type_is_refused(tmp_path: Path) -> None:
    text = format_motive_csv(make_poses(3, seed=6), rigid_body="sponge", rate_hz=100.0)
    path = save(tmp_path, text.replace("Rotation Type,Quaternion", "Rotation Type,XYZ"))
    with pytest.raises(InputFormatError, match="Rotation Type 'XYZ' is not supported") as caught:
        read_tracking(path)
    assert caught.value.row == 1


def test_millimetre_export_is_converted_to_metres(tmp_path: Path) -> None:
    poses = make_poses(6, seed=7)
    text = format_motive_csv(poses, rigid_body="sponge", rate_hz=100.0, length_units="Millimeters")
    assert "Length Units,Millimeters" in text
    frame0 = motive_rows(text)[HEADER_LINES]
    assert float(frame0[6]) == pytest.approx(1000.0 * poses["px"].iloc[0], abs=1e-6)
    df = read_tracking(save(tmp_path, text))
    assert df.attrs["length_units"] == "Millimeters"
    np.testing.assert_allclose(df[["px", "py", "pz"]], poses[["px", "py", "pz"]], atol=1e-9)


def test_round_trip_restores_poses_and_occlusions(tmp_path: Path) -> None:
    poses = make_poses(200, seed=8)
    poses.loc[[0, 50, 51, 52, 199], "valid"] = False
    poses.loc[120, "qx"] = np.nan
    occluded = np.array([0, 50, 51, 52, 120, 199])
    text = format_motive_csv(poses, rigid_body="sponge", rate_hz=100.0)
    path = write_motive_csv(tmp_path / "out" / "take.csv", text)
    df = read_tracking(path)
    assert_tracking_table(df)
    assert df.attrs["rate_hz"] == 100.0
    assert df.attrs["rigid_body"] == "sponge"
    assert np.flatnonzero(~df["valid"]).tolist() == occluded.tolist()
    np.testing.assert_allclose(df["t"], poses["t"], atol=5e-7)
    kept = df["valid"].to_numpy()
    columns = ["px", "py", "pz", "qw", "qx", "qy", "qz"]
    np.testing.assert_allclose(df.loc[kept, columns], poses.loc[kept, columns], atol=2e-6)


def test_writer_uses_crlf_and_the_header_layout_of_a_real_motive_123_export(
    tmp_path: Path,
) -> None:
    text = format_motive_csv(make_poses(3, seed=9), rigid_body="sponge", rate_hz=120.0)
    assert text.endswith("\r\n")
    assert "\n" not in text.replace("\r\n", "")
    lines = text.split("\r\n")
    assert lines[0].startswith("Format Version,1.23,Take Name,prosip demo,Take Notes,,")
    assert "Export Frame Rate,120.000000" in lines[0]
    assert lines[1] == ""
    assert lines[2] == ",Type" + ",Rigid Body" * 8
    assert lines[3] == ",Name" + ",sponge" * 8
    assert lines[4].startswith(",ID,")
    assert (
        lines[5]
        == ",,Rotation,Rotation,Rotation,Rotation,Position,Position,Position,Mean Marker Error"
    )
    assert lines[6] == "Frame,Time (Seconds),X,Y,Z,W,X,Y,Z,"
    assert lines[HEADER_LINES].startswith("0,0.000000,")
    assert write_motive_csv(tmp_path / "take.csv", text).read_bytes().count(b"\r\n") == 10


def test_writer_header_rows_match_the_grvc_export(tracking: Path) -> None:
    real = motive_rows((tracking / "grvc_parse_optitrack_csv_test.csv").read_bytes().decode())
    ours = motive_rows(
        format_motive_csv(make_poses(3, seed=10), rigid_body="ernesto_body", rate_hz=120.0)
    )
    for line in (2, 3, 5, 6):
        assert ours[line] == real[line][:10]


def test_writer_refuses_unknown_length_units() -> None:
    with pytest.raises(ConfigError, match="length_units 'Inches' is not one of Meters"):
        format_motive_csv(
            make_poses(2, seed=13), rigid_body="s", rate_hz=100.0, length_units="Inches"
        )


def test_motive_reader_tolerates_bad_utf8_bytes_in_the_header(tmp_path: Path) -> None:
    text = format_motive_csv(make_poses(3, seed=14), rigid_body="sponge", rate_hz=100.0)
    path = tmp_path / "take.csv"
    path.write_bytes(
        text.replace("prosip demo", "caf\u00e9").encode("utf-8").replace(b"\xc3", b"\xff")
    )
    df = read_tracking(path)
    assert len(df) == 3


def test_writer_without_markers_writes_a_zero_mean_marker_error_and_no_marker_blocks() -> None:
    poses = make_poses(3, seed=17)
    poses.loc[1, "valid"] = False
    rows = motive_rows(format_motive_csv(poses, rigid_body="sponge", rate_hz=100.0))
    assert len(rows[2]) == 10
    assert [row[9] for row in rows[HEADER_LINES:]] == ["0.000000", "", "0.000000"]


def test_writer_refuses_markers_of_another_frame_count() -> None:
    n, m = 4, 2
    markers = MotiveMarkers(
        expected=np.zeros((n, m, 3)),
        measured=np.zeros((n, m, 3)),
        quality=np.ones((n, m)),
        mean_error=np.zeros(n),
    )
    with pytest.raises(ConfigError, match=r"cover the 3 frames .* got expected \(4, 2, 3\)"):
        format_motive_csv(make_poses(3, seed=18), rigid_body="s", rate_hz=100.0, markers=markers)


def test_writer_cells_are_those_of_pandas_to_csv_with_six_decimals() -> None:
    # rounding edges: to a negative zero, half-way, below a unit of the last place, huge, NaN
    values = np.array([-4e-10, 5e-7, 2.5e-7, 1e-6 / 3, 0.1 + 0.2, -1.25, 1.5e12, np.nan, np.inf])
    # beside another column: a row of one empty cell is written as ""
    written = pd.DataFrame({"x": values, "y": 1.0}).to_csv(
        header=False, index=False, float_format="%.6f", lineterminator="\n"
    )
    assert _six_decimals(values) == [row.split(",")[0] for row in written.split("\n")[:-1]]
    assert _six_decimals(values)[:2] == ["-0.000000", "0.000000"]


def test_two_rigid_bodies_of_one_name_are_refused_naming_the_columns(tmp_path: Path) -> None:
    text = format_motive_csv(make_poses(3, seed=3), rigid_body="sponge", rate_hz=100.0)
    # A second body named 'sponge' (ID 2): its eight columns after the first one's.
    first, *rows = motive_rows(text)
    rows = [row + (["2"] * 8 if row[1:2] == ["ID"] else row[2:10]) if len(row) > 2 else row
            for row in rows]  # fmt: skip
    path = save(tmp_path, "".join(",".join(row) + "\r\n" for row in [first, *rows]))
    with pytest.raises(
        InputFormatError,
        match=r"two rigid bodies are named 'sponge' \(their Rotation X in columns 3 and 11\)",
    ):
        read_tracking(path, rigid_body="sponge")
