"""Outputs kept apart from a verb's inputs and from each other (prosip.io.atomic.check_apart)."""

from __future__ import annotations

from pathlib import Path

import pytest

from prosip.errors import OutputError
from prosip.io.atomic import check_apart


@pytest.fixture
def table(tmp_path: Path) -> Path:
    file = tmp_path / "data" / "raw.parquet"
    file.parent.mkdir()
    file.write_bytes(b"raw")
    return file


def test_an_output_reached_through_a_symbolic_link_to_an_input_is_refused(
    table: Path, tmp_path: Path
) -> None:
    link = tmp_path / "link.parquet"
    link.symlink_to(table)
    with pytest.raises(OutputError, match=r"--out names the file given as input \(.*raw"):
        check_apart({"--out": link}, {"input": table})


def test_a_folder_output_replaced_whole_holding_an_input_is_refused_a_file_beside_it_not(
    table: Path,
) -> None:
    with pytest.raises(OutputError, match="--by-trial holds the file given as inputs"):
        check_apart({"--by-trial": table.parent}, {"inputs [0]": table}, folders={"--by-trial"})
    check_apart({"--out": table.parent / "features.parquet"}, {"--dataset": table.parent})


def test_outputs_that_coincide_or_nest_are_refused(tmp_path: Path) -> None:
    out = tmp_path / "results"
    with pytest.raises(OutputError, match="--run-out and --out name the same output"):
        check_apart({"--out": out / "a.json", "--run-out": out / "x/../a.json"}, {})
    with pytest.raises(OutputError, match="--out and --by-trial name the same output"):
        check_apart({"--by-trial": out, "--out": out / "features.parquet"}, {}, {"--by-trial"})
    check_apart({"--out": out / "a.json", "--run-out": out / "a.parquet"}, {})
