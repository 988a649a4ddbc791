"""Workflow runs for the tests: a project folder holding the workflow's files, Snakemake run in
it, and the small demo world's run (two trials a series) that the end-to-end tests, the
killed-and-resumed run and the Slurm run compare against (the ``demo_run`` fixture)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import yaml

__all__ = [
    "ROOT",
    "SMALL",
    "TARGETS",
    "project_copy",
    "run_env",
    "small_demo_run",
    "snakemake",
    "snakemake_command",
]

ROOT = Path(__file__).resolve().parents[1]
SMALL = "small.yaml"
"""The small demo world's config file in a project copy: two trials a series, enough to train
(the leave-one-trial-out report needs three and is not run)."""
SLICE = "results/demo/validation/rabbit/back.json"
"""One path through the whole chain: the small demo world to its dataset, the sub-models, and the
rabbit's path annotated, conditioned, planned and simulated (the shortest simulation)."""
TARGETS = (
    "results/demo/dataset/reference_check.json",
    "results/demo/report/dataset.png",
    "results/demo/report/generalization.csv",
    "results/demo/report/validation.csv",
)


def run_env(extra: dict[str, str] | None = None) -> dict[str, str]:
    """The environment of a workflow run: the venv's ``prosip`` first on PATH."""
    path = f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"
    return {**os.environ, **(extra or {}), "PATH": path}


def project_copy(folder: Path, synth: dict[str, object] | None = None) -> Path:
    """``folder`` with the workflow's files (Snakefile, config.yaml, workflow/, profiles/) and
    :data:`SMALL`: the demo world's ``synth`` settings, by default two trials a series."""
    folder.mkdir(parents=True, exist_ok=True)
    for name in ("Snakefile", "config.yaml"):
        shutil.copy(ROOT / name, folder / name)
    for name in ("workflow", "profiles"):
        shutil.copytree(ROOT / name, folder / name)
    (folder / SMALL).write_text(yaml.safe_dump({"synth": synth or {"trials": [2, 2, 2, 2]}}))
    return folder


def snakemake_command(workdir: Path, *args: str, targets: tuple[str, ...] = ()) -> list[str]:
    """Snakemake on the workflow in ``workdir`` with the project's Snakefile and config.yaml;
    ``args`` may start with more config files."""
    snakefile, config = str(ROOT / "Snakefile"), str(ROOT / "config.yaml")
    return [sys.executable, "-m", "snakemake", *targets, "--snakefile", snakefile,
            "--directory", str(workdir), "--configfile", config, *args]  # fmt: skip


def snakemake(
    workdir: Path,
    *args: str,
    targets: tuple[str, ...] = (),
    env: dict[str, str] | None = None,
) -> subprocess.CompletedProcess[str]:
    """:func:`snakemake_command` run in ``workdir`` (the current folder, as the README runs it)."""
    return subprocess.run(
        snakemake_command(workdir, *args, targets=targets),
        cwd=workdir,
        capture_output=True,
        text=True,
        env=env or run_env(),
        check=False,
    )


def small_demo_run(folder: Path) -> Path:
    """A project copy in ``folder`` in which the small demo world went through the workflow to
    :data:`TARGETS` on two cores."""
    project = project_copy(folder)
    result = snakemake(project, str(project / SMALL), "--cores", "2", targets=TARGETS)
    assert result.returncode == 0, result.stderr[-3000:]
    return project
