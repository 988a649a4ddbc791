"""Tracking readers (Motive CSV, QTM TSV, plain CSV) and the Motive CSV writer."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.spatial.transform import Rotation

from prosip.errors import ConfigError, InputFormatError
from prosip.geometry.rotations import continuous_quats, matrix_from_quat
from prosip.io.tracking import (
    MARKER_NOISE_M,
    TRACKING_COLUMNS,
    format_motive_csv,
    read_tracking,
    write_motive_csv,
)

# Lines of the writer's header before frame 0 (line 1, empty line, Type, Name, ID, Rotation,
# Frame): frame i is on line HEADER_LINES + 1 + i.
HEADER_LINES = 7
QTM_BODIES = ("Upper Leg IMU", "Foot IMU", "Lower Leg IMU")


@pytest.fixture
def tracking(realdata: Path) -> Path:
    """The folder of the real tracking exports."""
    return realdata / "tracking"


def make_poses(n: int, seed: int) -> pd.DataFrame:
    """A smooth random walk of n poses at 100 Hz, sign-continuous, all valid."""
    rng = np.random.default_rng(seed)
    p = np.array([0.5, -0.2, 1.0]) + np.cumsum(rng.normal(0.0, 0.002, (n, 3)), axis=0)
    steps = Rotation.from_rotvec(rng.normal(0.0, 0.05, (n, 3)))
    q = np.empty((n, 4))
    r = Rotation.from_rotvec(rng.normal(0.0, 1.0, 3))
    for i in range(n):
        r = steps[i] * r
        q[i] = r.as_quat(scalar_first=True)
    table = pd.DataFrame(np.column_stack([np.arange(n) / 100.0, p, continuous_quats(q)]))
    table.columns = list(TRACKING_COLUMNS[:-1])
    table["valid"] = True
    return table


def save(tmp_path: Path, text: str, name: str = "take.csv") -> Path:
    """``text`` written to ``tmp_path / name`` without newline translation."""
    path = tmp_path / name
    path.write_text(text, encoding="utf-8", newline="")
    return path


def motive_rows(text: str) -> list[list[str]]:
    """The cells of every line of a Motive CSV text."""
    return list(csv.reader(text.split("\r\n")[:-1]))


def edit_cell(text: str, frame: int, column: int, value: str) -> str:
    """``text`` with the cell of ``frame`` and 0-based ``column`` replaced by ``value``."""
    lines = text.split("\r\n")
    cells = lines[HEADER_LINES + frame].split(",")
    cells[column] = value
    lines[HEADER_LINES + frame] = ",".join(cells)
    return "\r\n".join(lines)


def assert_tracking_table(df: pd.DataFrame) -> None:
    """The invariants of every reader output."""
    assert list(df.columns) == list(TRACKING_COLUMNS)
    assert df["valid"].dtype == bool
    assert np.all(np.diff(df["t"].to_numpy()) > 0.0)
    valid = df[df["valid"]]
    q = valid[["qw", "qx", "qy", "qz"]].to_numpy()
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
    assert np.all(np.einsum("ij,ij->i", q[1:], q[:-1]) > 0.0)
    assert df.loc[~df["valid"], ["px", "py", "pz", "qw", "qx", "qy", "qz"]].isna().all().all()
    assert np.isfinite(valid[["px", "py", "pz"]].to_numpy()).all()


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


@pytest.mark.parametrize(("name", "frames"), [("swing", 904), ("stand", 513)])
@pytest.mark.parametrize("body", QTM_BODIES)
def test_qtm_reader_reads_each_body_by_name(
    tracking: Path, name: str, frames: int, body: str
) -> None:
    path = tracking / f"imusim_{name}_6D.tsv"
    df = read_tracking(path, rigid_body=body)
    assert len(df) == frames
    assert df.attrs["rate_hz"] == 256.0
    assert df.attrs["rigid_body"] == body
    assert df.attrs["source_format"] == "qtm-6d-tsv"
    assert df.attrs["length_units"] == "Millimeters"
    assert_tracking_table(df)
    np.testing.assert_allclose(df["t"].to_numpy(), np.arange(frames) / 256.0)
    # Line 12 is frame 0; each body has 16 fields and an empty separator.
    raw = path.read_text().splitlines()[11].split("\t")
    block = np.array(raw[17 * QTM_BODIES.index(body) :][:16], dtype=float)
    np.testing.assert_allclose(df.loc[0, ["px", "py", "pz"]].to_numpy(float), block[:3] / 1000)
    rotation = matrix_from_quat(df.loc[0, ["qw", "qx", "qy", "qz"]].to_numpy(float))
    np.testing.assert_allclose(rotation, block[7:16].reshape(3, 3).T, atol=2e-5)


def test_qtm_reader_marks_residual_minus_one_frames_of_the_swing_foot_invalid(
    tracking: Path,
) -> None:
    df = read_tracking(tracking / "imusim_swing_6D.tsv", rigid_body="Foot IMU")
    # Lines 909 to 915 hold zeros with Residual -1.00000 for the second body.
    assert np.flatnonzero(~df["valid"]).tolist() == list(range(897, 904))
    assert read_tracking(tracking / "imusim_swing_6D.tsv", rigid_body="Upper Leg IMU")[
        "valid"
    ].all()


def test_qtm_reader_refuses_a_choice_of_several_bodies_listing_them(tracking: Path) -> None:
    with pytest.raises(InputFormatError, match="3 rigid bodies found") as caught:
        read_tracking(tracking / "imusim_stand_6D.tsv")
    assert all(body in str(caught.value) for body in QTM_BODIES)


def test_reader_refuses_an_unknown_rigid_body_listing_the_ones_found(tracking: Path) -> None:
    with pytest.raises(InputFormatError, match="no rigid body named 'wand'") as caught:
        read_tracking(tracking / "grvc_parse_optitrack_csv_test.csv", rigid_body="wand")
    assert "rigid bodies found: ernesto_body" in str(caught.value)


def test_marker_only_motive_export_is_refused_listing_its_markers(tracking: Path) -> None:
    with pytest.raises(InputFormatError, match="no rigid body found") as caught:
        read_tracking(tracking / "ha5dzs_test_markers_enabled.csv")
    message = str(caught.value)
    assert "Marker: Unlabeled 1036, Unlabeled 1037" in message
    assert "(18 in all)" in message


def test_motive_export_without_assets_is_refused_saying_no_assets(tracking: Path) -> None:
    with pytest.raises(InputFormatError, match="no rigid body found; assets seen: no assets"):
        read_tracking(tracking / "ha5dzs_test_default.csv")


def test_vicon_trajectories_export_is_refused_as_marker_only(tracking: Path) -> None:
    with pytest.raises(InputFormatError, match="Vicon Nexus Trajectories") as caught:
        read_tracking(tracking / "pyomeca_markers_nexus_trajectories.csv")
    message = str(caught.value)
    assert "no rigid body found" in message
    assert "boite:gauche_ext" in message
    assert "(51 in all)" in message


def test_unsupported_file_is_refused_listing_the_supported_formats(tmp_path: Path) -> None:
    path = save(tmp_path, "time;x;y\n0;1;2\n")
    with pytest.raises(InputFormatError, match="not a supported tracking file") as caught:
        read_tracking(path)
    assert caught.value.row == 1
    assert "Motive CSV" in str(caught.value)
    assert "QTM 6-DoF TSV" in str(caught.value)
    assert "t,x,y,z,qx,qy,qz,qw" in str(caught.value)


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


def test_plain_csv_missing_a_column_is_refused_naming_it(tmp_path: Path) -> None:
    path = save(tmp_path, "t,x,y,z,qx,qy,qz\n0,0,0,0,0,0,0\n")
    with pytest.raises(InputFormatError, match="missing columns: qw") as caught:
        read_tracking(path)
    assert caught.value.row == 1


def test_non_numeric_cell_is_refused_naming_row_and_column(tmp_path: Path) -> None:
    text = format_motive_csv(make_poses(5, seed=3), rigid_body="sponge", rate_hz=100.0)
    path = save(tmp_path, edit_cell(text, frame=2, column=6, value="abc"))
    with pytest.raises(InputFormatError) as caught:
        read_tracking(path)
    assert caught.value.row == HEADER_LINES + 3
    assert "'abc' in column 7 (sponge Position X) is not a number" in str(caught.value)
    assert f"row {HEADER_LINES + 3}" in str(caught.value)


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


def test_writer_marker_columns_hold_the_expected_marker_positions(tmp_path: Path) -> None:
    poses = make_poses(4, seed=11)
    poses.loc[2, "valid"] = False
    offsets = np.array([[0.05, 0.0, 0.0], [0.0, 0.08, 0.0], [0.0, 0.0, 0.03]])
    text = format_motive_csv(poses, rigid_body="sponge", rate_hz=100.0, marker_offsets=offsets)
    rows = motive_rows(text)
    kinds = rows[2]
    assert kinds.count("Rigid Body Marker") == 12
    assert kinds.count("Marker") == 9
    assert rows[3][10] == "sponge:Marker1"
    frame = np.array(rows[HEADER_LINES + 1][2:], dtype=float)
    rotation = matrix_from_quat(poses.loc[1, ["qw", "qx", "qy", "qz"]].to_numpy(float))
    expected = poses.loc[1, ["px", "py", "pz"]].to_numpy(float) + offsets @ rotation.T
    solved = frame[8:20].reshape(3, 4)
    np.testing.assert_allclose(solved[:, :3], expected, atol=1e-6)
    np.testing.assert_allclose(solved[:, 3], 1.0)
    np.testing.assert_allclose(frame[20:].reshape(3, 3), expected, atol=1e-6)
    assert frame[7] == 0.0
    assert set(rows[HEADER_LINES + 2][2:]) == {""}
    df = read_tracking(save(tmp_path, text))
    assert np.flatnonzero(~df["valid"]).tolist() == [2]


def test_writer_marker_noise_is_seeded_and_sets_mean_marker_error() -> None:
    poses = make_poses(300, seed=12)
    offsets = np.array([[0.05, 0.0, 0.0], [0.0, 0.08, 0.0], [0.0, 0.0, 0.03]])

    def write(seed: int) -> str:
        return format_motive_csv(
            poses,
            rigid_body="sponge",
            rate_hz=100.0,
            marker_offsets=offsets,
            rng=np.random.default_rng(seed),
        )

    assert write(0) == write(0)
    assert write(0) != write(1)
    frames = np.array(motive_rows(write(0))[HEADER_LINES:], dtype=float)
    solved = frames[:, 10:22].reshape(-1, 3, 4)[:, :, :3]
    measured = frames[:, 22:].reshape(-1, 3, 3)
    deviation = np.linalg.norm(measured - solved, axis=2)
    np.testing.assert_allclose(frames[:, 9], deviation.mean(axis=1), atol=2e-6)
    # The mean of a chi distribution with 3 degrees of freedom is 1.596 sigma.
    assert deviation.mean() == pytest.approx(1.596 * MARKER_NOISE_M, rel=0.05)
    assert np.all(frames[:, 10:22].reshape(-1, 3, 4)[:, :, 3] > 0.5)


def test_writer_refuses_unknown_length_units() -> None:
    with pytest.raises(ConfigError, match="length_units 'Inches' is not one of Meters"):
        format_motive_csv(
            make_poses(2, seed=13), rigid_body="s", rate_hz=100.0, length_units="Inches"
        )


def test_plain_csv_reader_takes_scalar_last_quaternions_and_restores_sign_continuity(
    tmp_path: Path,
) -> None:
    half = np.sqrt(0.5)
    path = save(
        tmp_path,
        "t,x,y,z,qx,qy,qz,qw\n"
        f"0.00,1,2,3,0,0,{half},{half}\n"
        f"0.01,1,2,3,0,0,{-half},{-half}\n"
        "0.02,,,,,,,\n"
        "0.03,1.5,2,3,0,0,0,1\n",
        name="sponge.csv",
    )
    df = read_tracking(path)
    assert df.attrs["rigid_body"] == "sponge"
    assert df.attrs["rate_hz"] == pytest.approx(100.0)
    assert df.attrs["source_format"] == "plain-csv"
    assert_tracking_table(df)
    assert df["valid"].tolist() == [True, True, False, True]
    np.testing.assert_allclose(df.loc[1, ["qw", "qx", "qy", "qz"]], [half, 0, 0, half])
    assert df.loc[3, "px"] == 1.5


def test_motive_reader_tolerates_bad_utf8_bytes_in_the_header(tmp_path: Path) -> None:
    text = format_motive_csv(make_poses(3, seed=14), rigid_body="sponge", rate_hz=100.0)
    path = tmp_path / "take.csv"
    path.write_bytes(
        text.replace("prosip demo", "caf\u00e9").encode("utf-8").replace(b"\xc3", b"\xff")
    )
    df = read_tracking(path)
    assert len(df) == 3
