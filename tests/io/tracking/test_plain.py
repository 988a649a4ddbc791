"""The plain CSV reader."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from prosip.errors import InputFormatError
from prosip.io.tracking import read_tracking
from tests.io.tracking.takes import assert_tracking_table, save


def test_plain_csv_missing_a_column_is_refused_naming_it(tmp_path: Path) -> None:
    path = save(tmp_path, "t,x,y,z,qx,qy,qz\n0,0,0,0,0,0,0\n")
    with pytest.raises(InputFormatError, match="missing columns: qw") as caught:
        read_tracking(path)
    assert caught.value.row == 1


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


@pytest.mark.parametrize(("step", "rate"), [(4.1667, "0.239998"), (1e-5, "100000")])
def test_plain_csv_whose_times_are_not_seconds_is_refused_naming_the_rate(
    tmp_path: Path, step: float, rate: str
) -> None:
    rows = [f"{i * step:.6g},0.1,0.2,0.3,0,0,0,1" for i in range(5)]
    path = save(tmp_path, "\n".join(["t,x,y,z,qx,qy,qz,qw", *rows]) + "\n", "take.csv")
    with pytest.raises(InputFormatError, match=f"a frame rate of {rate}.* Hz .*outside the 10-"):
        read_tracking(path)
    # the same take in seconds at 240 Hz is read
    rows = [f"{i / 240:.6g},0.1,0.2,0.3,0,0,0,1" for i in range(5)]
    path = save(tmp_path, "\n".join(["t,x,y,z,qx,qy,qz,qw", *rows]) + "\n", "seconds.csv")
    assert read_tracking(path).attrs["rate_hz"] == pytest.approx(240.0, rel=1e-3)
