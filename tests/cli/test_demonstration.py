"""``prosip demonstration``: every dataset stage of a trial in one process, the same bytes as
the stage verbs one after the other."""

from __future__ import annotations

import hashlib
from pathlib import Path

import pytest

from prosip.cli import main
from tests.chain import SERIES, TRIALS, Chain

STAGES = ("raw", "filtered", "tool", "segmented", "projected", "features")


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _demonstration(chain: Chain, source: Path, series: str, out: Path) -> list[str]:
    return [
        "demonstration", str(source), "--dataset", str(chain.description), "--series", series,
        "--trial", TRIALS[0], "--surface", str(chain.surface), "--out-dir", str(out),
    ]  # fmt: skip


def test_one_process_writes_the_tables_of_the_stage_verbs_byte_for_byte(
    chain: Chain, tmp_path: Path
) -> None:
    assert main(_demonstration(chain, chain.export(), SERIES, tmp_path)) == 0
    for stage in STAGES:
        assert _digest(tmp_path / f"{stage}.parquet") == _digest(chain.stage(stage)), stage


def test_a_raw_table_as_input_runs_the_stages_after_it(chain: Chain, tmp_path: Path) -> None:
    assert main(_demonstration(chain, chain.stage("raw"), SERIES, tmp_path)) == 0
    assert not (tmp_path / "raw.parquet").exists()
    assert _digest(tmp_path / "features.parquet") == _digest(chain.stage("features"))


def test_an_unknown_series_is_refused_before_anything_is_written(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(_demonstration(chain, chain.export(), "mopping", tmp_path / "trial")) == 1
    assert "series 'mopping' is not in the dataset" in capsys.readouterr().err
    assert not (tmp_path / "trial").exists()
