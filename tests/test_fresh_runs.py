"""Fresh runs of the small demo world set against the uninterrupted one (``demo_run``): killed
and resumed, and with another seed. Each makes its own run first and asks for demo_run after,
so that it runs while demo_run is made (tests/conftest.py orders the modules)."""

from __future__ import annotations

import hashlib
import os
import re
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from tests.workflow_runs import SMALL, project_copy, run_env, snakemake, snakemake_command

DATASET = "results/demo/dataset/features.parquet"
"""The small demo world's dataset: its trials' stage tables and features."""


def _run_files(project: Path) -> dict[str, str]:
    """SHA-256 of every Parquet file, model file and report table of the demo world's results
    (the hidden temporary files of a killed writer left out)."""
    results = project / "results/demo"
    patterns = ("**/*.parquet", "**/*.npz", "models*/*.json", "report/*.csv", "report/*.md")
    files = {p for pattern in patterns for p in results.glob(pattern) if not p.name.startswith(".")}
    return {
        str(p.relative_to(results)): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(files)
    }


def _steps_done(log: Path) -> tuple[int, int]:
    """Snakemake's last ``<done> of <total> steps`` in a log, (0, 1) before the first."""
    found = re.findall(r"(\d+) of (\d+) steps", log.read_text(errors="replace"))
    return (int(found[-1][0]), int(found[-1][1])) if found else (0, 1)


@pytest.mark.slow
def test_a_killed_run_on_one_core_resumes_to_the_files_of_an_uninterrupted_run(
    request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory
) -> None:
    """Two fresh runs, one on two cores (demo_run), one of its dataset (the world, the trials'
    stage tables, the training object's curvature, the features) on one core that is killed
    (SIGKILL, its jobs with it) a third of the way, unlocked and resumed on two cores with
    --rerun-incomplete: the same bytes in every table. (The jobs after the dataset would only
    run afresh after the resumption; the Slurm test runs them.)"""
    project = project_copy(tmp_path_factory.mktemp("killed"))
    command = snakemake_command(project, str(project / SMALL), "--cores", "1", targets=(DATASET,))
    log = project / "killed.log"
    with log.open("w") as stream:
        process = subprocess.Popen(
            command, stdout=stream, stderr=subprocess.STDOUT, env=run_env(), start_new_session=True
        )
        deadline = time.monotonic() + 1800
        while _steps_done(log)[0] < _steps_done(log)[1] / 3 and process.poll() is None:
            assert time.monotonic() < deadline, log.read_text()[-2000:]
            time.sleep(1.0)
        os.killpg(process.pid, signal.SIGKILL)
        process.wait()
    done, total = _steps_done(log)
    assert 0 < done < total, log.read_text()[-2000:]
    # SIGKILL leaves Snakemake's lock behind; the user unlocks as its message says
    unlocked = snakemake(project, str(project / SMALL), "--unlock", targets=(DATASET,))
    assert unlocked.returncode == 0, unlocked.stderr[-3000:]
    resumed = snakemake(project, str(project / SMALL), "--cores", "2",
                         "--rerun-incomplete", targets=(DATASET,))  # fmt: skip
    assert resumed.returncode == 0, resumed.stderr[-3000:]
    files, reference = _run_files(project), _run_files(request.getfixturevalue("demo_run"))
    assert "dataset/features.parquet" in files and files.keys() <= reference.keys()
    assert sum(name.startswith("dataset/by_trial/") for name in files) == 8  # 2 trials a series
    differ = [name for name in files if files[name] != reference[name]]
    assert differ == [], differ


@pytest.mark.slow
def test_another_seed_makes_another_demo_world(
    request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory
) -> None:
    project = project_copy(tmp_path_factory.mktemp("seed"), {"trials": [2, 2, 2, 2], "seed": 8})
    export = "data/demo/demos/front_edge_ltr/trial_00.csv"
    truth = "data/demo/truth/front_edge_ltr/trial_00.parquet"
    result = snakemake(project, str(project / SMALL), "--cores", "2", targets=(export, truth))
    assert result.returncode == 0, result.stderr[-3000:]
    assert "synth " in result.stderr and "demonstrations" not in result.stderr  # the world only
    demo_run: Path = request.getfixturevalue("demo_run")
    ours = pd.read_parquet(project / truth)
    seed_7 = pd.read_parquet(demo_run / truth)
    assert (project / export).read_bytes() != (demo_run / export).read_bytes()
    # another demonstration, not another rounding: the trials differ by millimetres
    n = min(len(ours), len(seed_7))
    gap = np.abs(
        ours[["px", "py", "pz"]].to_numpy()[:n] - seed_7[["px", "py", "pz"]].to_numpy()[:n]
    )
    assert np.nanmedian(gap) > 1e-3
