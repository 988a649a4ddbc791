"""Broken ``--settings`` given to the verbs: one line naming ``--settings`` and the key."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.bad_inputs.conftest import assert_refused, run
from tests.chain import Chain

FILTER = [
    ('{"filter": {"cutoff_hz": NaN}}', r"filter\.cutoff_hz is nan; it must be finite"),
    ('{"filter": {"cutoff_hz": Infinity}}', r"filter\.cutoff_hz is inf; it must be finite"),
    ('{"filter": {"cutoff_hz": true}}', r"filter\.cutoff_hz is True; it must be a number"),
    ('{"filter": {"order": 0}}', r"filter\.order is 0; it must be >= 1"),
    ('{"filter": {"target_rate_hz": 1e400}}', r"filter\.target_rate_hz is inf"),
    ('{"filter": {"max_gap_s": [0.1]}}', r"filter\.max_gap_s is \[0\.1\]; it must be a number"),
    ('{"filter": null}', r"filter is None; it must be a mapping"),
    ('{"filter": {"cutoff_hz": 12.0}} trailing', r"is not valid JSON"),
    ('"filter"', r"must be a JSON object of sections"),
]


@pytest.mark.parametrize(("settings", "fault"), FILTER, ids=[f[0] for f in FILTER])
def test_bad_filter_settings_are_refused_naming_the_key(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str], settings: str, fault: str
) -> None:
    out = tmp_path / "filtered.parquet"
    argv = ["filter", str(chain.stage("raw")), "--out", str(out), "--settings", settings]
    assert_refused(run(argv, capsys), "filter", "--settings", fault, [out])


def test_a_simulation_timestep_mujoco_cannot_hold_is_refused_before_the_run(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out, run_out = tmp_path / "sim.json", tmp_path / "run.parquet"
    argv = ["simulate", "--dataset", str(chain.description), "--object", "sink_a"]
    argv += ["--trajectory", str(chain.trajectory), "--out", str(out), "--run-out", str(run_out)]
    argv += ["--settings", '{"simulation": {"scene": {"timestep": 10}}}']
    fault = r"simulation\.scene\.timestep is 10\.0 s; it must be at most half"
    assert_refused(run(argv, capsys), "simulate", "--settings", fault, [out, run_out])


def test_a_model_setting_of_the_wrong_kind_is_refused_by_train(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "all.npz"
    argv = ["train", "--features", str(chain.features), "--series", "all", "--out", str(out)]
    argv += ["--settings", '{"model": {"curvature": "sharpness"}}']
    assert_refused(run(argv, capsys), "train", "--settings", r"model\.curvature", [out])


def test_a_basis_too_large_to_allocate_is_refused_before_training(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "all.npz"
    argv = ["train", "--features", str(chain.features), "--series", "all", "--out", str(out)]
    argv += ["--settings", '{"model": {"n_basis": 1000000000}}']
    fault = r"model\.n_basis is 1000000000; it must be in \[1, 64\]"
    assert_refused(run(argv, capsys), "train", "--settings", fault, [out])
