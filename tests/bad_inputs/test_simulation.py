"""Trajectories and settings that leave ``prosip simulate`` without a result: refused, with
neither output written."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from prosip.io.tables import read_table, read_table_with_meta, write_table
from prosip.robot.trajectory import PATH
from prosip.tables.metadata import TrajectoryMeta
from prosip.tables.schemas import TableKind
from tests.bad_inputs.conftest import assert_refused, run
from tests.chain import Chain


def _simulate(chain: Chain, trajectory: Path, out: Path, *settings: str) -> list[str]:
    argv = ["simulate", "--dataset", str(chain.description), "--object", "sink_a"]
    argv += ["--trajectory", str(trajectory), "--out", str(out / "sim.json")]
    return [*argv, "--run-out", str(out / "run.parquet"), *settings]


def _trajectory(chain: Chain) -> tuple[pd.DataFrame, TrajectoryMeta]:
    return read_table_with_meta(chain.trajectory, TableKind.TRAJECTORY, TrajectoryMeta.from_json)


def _outputs(out: Path) -> list[Path]:
    return [out / "sim.json", out / "run.parquet"]


@pytest.mark.parametrize("rows", [1, 3])
def test_a_trajectory_of_a_few_samples_is_refused_without_output(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str], rows: int
) -> None:
    table, meta = _trajectory(chain)
    short = tmp_path / "short.parquet"
    write_table(table.iloc[:rows], short, meta)
    result = run(_simulate(chain, short, tmp_path), capsys)
    assert_refused(
        result, "simulate", short, rf"none of its {rows} samples is on the path", _outputs(tmp_path)
    )


def test_a_trajectory_that_never_reaches_the_path_is_refused(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    table, meta = _trajectory(chain)
    approach = tmp_path / "approach.parquet"
    write_table(table[table["segment"] < PATH], approach, meta)
    result = run(_simulate(chain, approach, tmp_path), capsys)
    assert_refused(result, "simulate", approach, r"samples is on the path", _outputs(tmp_path))


def test_three_samples_on_the_path_are_simulated_with_both_outputs(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    table, meta = _trajectory(chain)
    few = tmp_path / "few.parquet"
    write_table(table[table["segment"] == PATH].iloc[:3].reset_index(drop=True), few, meta)
    result = run(_simulate(chain, few, tmp_path), capsys)
    assert result.code == 0, result.lines
    steps = read_table(tmp_path / "run.parquet")
    assert len(steps) >= 1 and (tmp_path / "sim.json").is_file()


def test_a_simulation_mujoco_calls_unstable_is_a_failure_not_a_result(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    settings = '{"simulation": {"scene": {"sponge_stiffness": 1e12, "axis_stiffness": 1e14}}}'
    result = run(_simulate(chain, chain.trajectory, tmp_path, "--settings", settings), capsys)
    fault = r"MuJoCo stopped trusting the simulation at t = .* diverged"
    assert_refused(result, "simulate", chain.trajectory, fault, _outputs(tmp_path))
