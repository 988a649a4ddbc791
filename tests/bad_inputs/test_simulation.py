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
    settings = '{"simulation": {"scene": {"timestep": 0.05, "contact_solref": [0.1, 1.0]}}}'
    result = run(_simulate(chain, chain.trajectory, tmp_path, "--settings", settings), capsys)
    fault = r"MuJoCo stopped trusting the simulation at t = .* diverged"
    assert_refused(result, "simulate", chain.trajectory, fault, _outputs(tmp_path))


def test_a_trajectory_whose_time_is_in_milliseconds_is_refused_before_simulating(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    table, meta = _trajectory(chain)
    in_ms = tmp_path / "in_ms.parquet"
    write_table(table.assign(t=table["t"] * 1000.0), in_ms, meta)
    result = run(_simulate(chain, in_ms, tmp_path), capsys)
    fault = rf"row 2: t advances .* s a row where its rate of {meta.rate_hz:g} Hz says .* unit\?"
    assert_refused(result, "simulate", in_ms, fault, _outputs(tmp_path))


def test_a_trajectory_whose_joint_jumps_half_a_radian_is_refused_naming_the_row(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    table, meta = _trajectory(chain)
    k = len(table) // 2
    jumped = table.copy()
    jumped.loc[k:, "q_3"] += 0.5
    path = tmp_path / "jumped.parquet"
    write_table(jumped, path, meta)
    result = run(_simulate(chain, path, tmp_path), capsys)
    fault = rf"row {k + 1}: joint 3 moves 0\.(49|50)\d* between two rows, more than 1.5 times"
    assert_refused(result, "simulate", path, fault, _outputs(tmp_path))


def test_a_trajectory_with_a_force_but_no_contact_normal_is_refused_before_simulating(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    table, meta = _trajectory(chain)
    pressed = tmp_path / "pressed.parquet"
    write_table(table.drop(columns=["eta_nz"], errors="ignore").assign(f_n=10.0), pressed, meta)
    result = run(_simulate(chain, pressed, tmp_path), capsys)
    fault = r"has a force \(f_n\) but no contact normal .*eta_nz"
    assert_refused(result, "simulate", pressed, fault, _outputs(tmp_path))
