"""Broken workflow configurations: ``snakemake -n`` refuses them in one line naming the file
and the key, before any rule runs."""

from __future__ import annotations

import contextlib
import os
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
import yaml

from prosip.cli.config import check_workflow_config
from prosip.dataset.filtering import FilterConfig
from prosip.errors import ConfigError
from prosip.robot.planning import PlanConfig
from prosip.settings import dict_from_settings
from prosip.sim.validation import ValidationConfig

ROOT = Path(__file__).resolve().parents[2]
CONFIG = ROOT / "config.yaml"

Edit = Callable[[str], str]


def _replace(old: str, new: str) -> Edit:
    def edit(text: str) -> str:
        assert old in text, old
        return text.replace(old, new, 1)

    return edit


VARIANTS: list[tuple[str, Edit, str]] = [
    ("nan_cutoff", _replace("cutoff_hz: 12.0", "cutoff_hz: .nan"),
     r"at filter/cutoff_hz: nan is not a finite number"),
    ("cut_in_half", lambda text: "".join(text.splitlines(keepends=True)[: text.count("\n") // 2]),
     r"lacks .* of config\.yaml"),
    ("unknown_key", _replace("  order: 3\n", "  order: 3\n  colour: red\n"),
     r"filter\.colour is not a setting; valid: max_gap_s, cutoff_hz"),
    ("unknown_section", lambda text: text + "\nmopping: {speed: 1}\n",
     r"mopping is not a setting; valid: dataset, demo, models"),
    ("text_for_a_number", _replace("cutoff_hz: 12.0", "cutoff_hz: fast"),
     r"filter\.cutoff_hz is 'fast'; it must be a number"),
    ("text_for_a_folder", _replace("models: null", "models: 3"),
     r"models is 3; it must be a string or null"),
    ("unknown_choice", _replace("aggregation: intent", "aggregation: vote"),
     r"conditioning\.aggregation is 'vote'; it must be one of 'paper', 'intent'"),
    ("short_list", _replace("translation_stiffness: [2000.0, 2000.0, 300.0]",
                            "translation_stiffness: [2000.0, 300.0]"),
     r"simulation\.gains\.translation_stiffness is \[2000\.0, 300\.0\]; it must be a list of 3"),
    ("negative_rate", _replace("target_rate_hz: 200.0", "target_rate_hz: -200.0"),
     r"filter\.target_rate_hz is -200\.0; it must be in \(0, 10000\]"),
    ("negative_element", _replace("trials: [12, 11, 11, 11]", "trials: [12, 11, -1, 11]"),
     r"synth\.trials is \(12, 11, -1, 11\); each value must be >= 1"),
    ("cutoff_above_nyquist", _replace("cutoff_hz: 12.0", "cutoff_hz: 150.0"),
     r"filter\.cutoff_hz is 150\.0 Hz; it must lie below half the target rate"),
    ("timestep_mujoco_cannot_hold", _replace("timestep: 0.002", "timestep: 0.5"),
     r"simulation\.scene\.timestep is 0\.5 s; it must be at most half"),
    ("binary_garbage", lambda text: "\x00\x01\x02 not yaml: [", r"invalid YAML|not a text file"),
]  # fmt: skip


def _merged(broken: Path) -> dict[str, Any]:
    """config.yaml overridden by ``broken`` section by section, as Snakemake merges them."""
    merged: dict[str, Any] = yaml.safe_load(CONFIG.read_text())
    with contextlib.suppress(yaml.YAMLError):
        merged.update(yaml.safe_load(broken.read_text()) or {})
    return merged


@pytest.mark.parametrize(("edit", "fault"), [v[1:] for v in VARIANTS], ids=[v[0] for v in VARIANTS])
def test_a_broken_configuration_file_is_refused_in_one_line_naming_it_and_the_key(
    tmp_path: Path, edit: Edit, fault: str
) -> None:
    broken = tmp_path / "mine.yaml"
    broken.write_text(edit(CONFIG.read_text(encoding="utf-8")), encoding="utf-8")
    with pytest.raises(ConfigError, match=fault) as caught:
        check_workflow_config(_merged(broken), CONFIG, [broken])
    assert str(caught.value).startswith(f"{broken}: ")
    assert "\n" not in str(caught.value)


def test_an_override_file_after_a_whole_one_may_be_partial(tmp_path: Path) -> None:
    override = tmp_path / "small.yaml"
    override.write_text("synth: {trials: [2, 2, 2, 2]}\n", encoding="utf-8")
    merged = yaml.safe_load(CONFIG.read_text())
    merged["synth"]["trials"] = [2, 2, 2, 2]
    assert check_workflow_config(merged, CONFIG, [CONFIG, override])["synth"]["trials"] == [2] * 4
    with pytest.raises(ConfigError, match=r"small\.yaml: lacks dataset, demo, models"):
        check_workflow_config(merged, CONFIG, [override])


def test_a_bad_command_line_setting_is_named_as_from_the_command_line() -> None:
    merged = yaml.safe_load(CONFIG.read_text())
    merged["filter"]["order"] = 0
    with pytest.raises(
        ConfigError, match=r"^--config: filter\.order is 0; it must be in \[1, 10\]$"
    ):
        check_workflow_config(merged, CONFIG, [], {"filter": {"order": 0}})


def test_a_setting_no_file_gives_takes_the_dataclass_default() -> None:
    given = yaml.safe_load(CONFIG.read_text())
    del given["filter"]["order"], given["robot"]
    checked = check_workflow_config(given, CONFIG, [])
    assert checked["filter"]["order"] == FilterConfig().order
    assert checked["robot"] == dict_from_settings(PlanConfig())
    # config.yaml itself leaves out settings few change: they are filled in too.
    assert "progress_every" not in given["simulation"]
    assert checked["simulation"]["progress_every"] == ValidationConfig().progress_every


def test_the_checked_configuration_keeps_the_order_of_the_files_then_adds_the_defaults() -> None:
    given = yaml.safe_load(CONFIG.read_text())
    checked = check_workflow_config(given, CONFIG, [])
    simulation = list(checked["simulation"])
    assert simulation[: len(given["simulation"])] == list(given["simulation"])
    assert simulation[len(given["simulation"]) :] == ["progress_every"]
    assert checked == check_workflow_config(checked, CONFIG, [])


def _dry_run(workdir: Path, *args: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    command = [sys.executable, "-m", "snakemake", "-n", "--cores", "1", "--snakefile",
               str(workdir / "Snakefile"), "--directory", str(workdir), *args]  # fmt: skip
    return subprocess.run(command, capture_output=True, text=True, env=env, check=False)


@pytest.mark.parametrize(("name", "fault"), [("nan_cutoff", "nan is not a finite number"),
                                              ("cut_in_half", "lacks")])  # fmt: skip
def test_snakemake_refuses_a_broken_configfile_in_one_line_before_any_rule(
    tmp_path: Path, name: str, fault: str
) -> None:
    for file in ("Snakefile", "config.yaml"):
        shutil.copy(ROOT / file, tmp_path / file)
    shutil.copytree(ROOT / "workflow", tmp_path / "workflow")
    edit = next(v[1] for v in VARIANTS if v[0] == name)
    broken = tmp_path / "mine.yaml"
    broken.write_text(edit(CONFIG.read_text(encoding="utf-8")), encoding="utf-8")
    result = _dry_run(tmp_path, "--configfile", str(broken))
    assert result.returncode == 1
    lines = [line for line in result.stderr.splitlines() if line.startswith("prosip workflow")]
    assert lines == [lines[0]] and lines[0].startswith(f"prosip workflow: error: {broken}: ")
    assert fault in lines[0] and "Traceback" not in result.stderr
    assert len(result.stderr.splitlines()) < 5, result.stderr
    # Fixed, the same dry run plans the workflow.
    shutil.copy(CONFIG, broken)
    assert _dry_run(tmp_path, "--configfile", str(broken)).returncode == 0
