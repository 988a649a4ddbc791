"""Broken ``--settings`` given to the verbs: one line naming ``--settings`` and the key."""

from __future__ import annotations

from pathlib import Path

import pytest

from prosip.dataset.annotation import PathsConfig
from prosip.dataset.filtering import FilterConfig
from prosip.dataset.projection import ProjectionConfig
from prosip.errors import SettingError
from prosip.model.config import ModelConfig
from prosip.robot.ik import IKConfig
from prosip.robot.planning import PlanConfig
from prosip.robot.timing import TimingConfig
from prosip.settings import Settings, settings_from_dict
from prosip.sim.scene import SceneConfig
from prosip.synth.world import SynthConfig
from tests.bad_inputs.conftest import assert_refused, run
from tests.chain import Chain

FILTER = [
    ('{"filter": {"cutoff_hz": NaN}}', r"filter\.cutoff_hz is nan; it must be finite"),
    ('{"filter": {"cutoff_hz": Infinity}}', r"filter\.cutoff_hz is inf; it must be finite"),
    ('{"filter": {"cutoff_hz": true}}', r"filter\.cutoff_hz is True; it must be a number"),
    ('{"filter": {"order": 0}}', r"filter\.order is 0; it must be in \[1, 10\]"),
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


# Settings that size what a verb allocates or loops over: each has a bound, so a value a
# thousand times too large (or a spacing a thousand times too fine) is refused by name before
# anything is allocated, not met as a MemoryError or a run that never ends.
ALLOCATING = [
    ("robot", PlanConfig, {"rate_hz": 1e9}, r"robot\.rate_hz is 1000000000\.0; it must be in"),
    ("robot", PlanConfig, {"spacing": 1e-9}, r"robot\.spacing is 1e-09; it must be in"),
    ("timing", TimingConfig, {"tcp_speed": 0.1, "grid_subdivisions": 10**6}, r"grid_subdivisions"),
    ("timing", TimingConfig, {"tcp_speed": 0.1, "check_oversampling": 10**6}, r"oversampling"),
    ("ik", IKConfig, {"restarts": 10**6}, r"ik\.restarts is 1000000; it must be in"),
    ("ik", IKConfig, {"max_iterations": 10**9}, r"ik\.max_iterations"),
    ("scene", SceneConfig, {"timestep": 1e-9}, r"scene\.timestep is 1e-09; it must be >="),
    ("model", ModelConfig, {"mle_max_iter": 10**9}, r"model\.mle_max_iter"),
    ("projection", ProjectionConfig, {"spacing": 1e-9}, r"projection\.spacing"),
    ("paths", PathsConfig, {"spacing": 1e-9}, r"paths\.spacing is 1e-09; it must be >="),
    ("filter", FilterConfig, {"target_rate_hz": 1e9}, r"filter\.target_rate_hz"),
    ("synth", SynthConfig, {"rate_hz": 1e9}, r"synth\.rate_hz"),
]


@pytest.mark.parametrize(
    ("section", "cls", "values", "fault"), ALLOCATING, ids=[str(a[2]) for a in ALLOCATING]
)
def test_a_setting_that_sizes_an_allocation_is_bounded_and_refused_by_name(
    section: str, cls: type[Settings], values: dict[str, float], fault: str
) -> None:
    with pytest.raises(SettingError, match=fault):
        settings_from_dict(cls, values, section)


def test_a_control_rate_too_high_to_allocate_is_refused_before_the_ik(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "trajectory.parquet"
    argv = ["plan", "--dataset", str(chain.description), "--motion", str(chain.motion)]
    argv += ["--out", str(out), "--settings", '{"robot": {"rate_hz": 1e9}}']
    fault = r"robot\.rate_hz is 1000000000\.0; it must be in \[10, 10000\]"
    assert_refused(run(argv, capsys), "plan", "--settings", fault, [out])
