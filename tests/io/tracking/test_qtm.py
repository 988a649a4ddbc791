"""The Qualisys QTM 6-DoF TSV reader, on real exports."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from prosip.errors import InputFormatError
from prosip.geometry.rotations import matrix_from_quat
from prosip.io.tracking import read_tracking
from tests.io.tracking.takes import assert_tracking_table

QTM_BODIES = ("Upper Leg IMU", "Foot IMU", "Lower Leg IMU")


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


def test_qtm_reader_refuses_two_bodies_of_the_chosen_name(tracking: Path, tmp_path: Path) -> None:
    text = (tracking / "imusim_stand_6D.tsv").read_text()
    named = text.replace("\tLower Leg IMU", "\tFoot IMU", 1)
    assert named != text
    path = tmp_path / "two_feet_6D.tsv"
    path.write_text(named)
    with pytest.raises(
        InputFormatError, match=r"2 rigid bodies are named 'Foot IMU' \(bodies 2, 3"
    ):
        read_tracking(path, rigid_body="Foot IMU")
    # the other body's name is unambiguous
    assert len(read_tracking(path, rigid_body="Upper Leg IMU")) == 513
