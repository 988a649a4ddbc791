"""The Snakemake workflow: the dry run of the default config, and a small end-to-end run."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

from prosip.tables.columns import XI_COLUMNS, pose_columns

ROOT = Path(__file__).resolve().parents[1]
REQUIRED = [
    "series",
    "trial",
    "sample",
    "s",
    *XI_COLUMNS,
    "kappa1",
    "kappa2",
    "phi",
    *pose_columns("eta"),
    "object",
]


def _snakemake(
    workdir: Path, *args: str, targets: tuple[str, ...] = ()
) -> subprocess.CompletedProcess[str]:
    """Run the workflow in ``workdir``; ``args`` may end with more ``--configfile`` files."""
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    command = [
        sys.executable,
        "-m",
        "snakemake",
        *targets,
        "--snakefile",
        str(ROOT / "Snakefile"),
        "--directory",
        str(workdir),
        "--configfile",
        str(ROOT / "config.yaml"),
        *args,
    ]
    return subprocess.run(command, capture_output=True, text=True, env=env, check=False)


def test_dry_run_of_the_default_config_plans_every_stage_for_45_trials(tmp_path: Path) -> None:
    result = _snakemake(tmp_path, "-n", "--cores", "1")
    assert result.returncode == 0, result.stderr
    counts = {}
    for line in result.stdout.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit():
            counts[parts[0]] = int(parts[1])
    assert counts["synth"] == 1
    assert counts["read_tracking"] == 45
    for stage in ("filter", "transform", "segment", "project", "features"):
        assert counts[stage] == 90  # the tracking exports and the noise-free reference
    assert counts["surface"] == 5
    assert counts["train"] == counts["train_promp"] == 5
    for stage in (
        "annotate",
        "condition",
        "condition_promp",
        "predict_kernel",
        "evaluate",
        "plan",
        "simulate",
    ):
        assert counts[stage] == 8
    assert not (tmp_path / "data").exists()


TARGETS = (
    "results/demo/dataset/reference_check.json",
    "results/demo/report/dataset.png",
    "results/demo/report/generalization.csv",
    "results/demo/report/validation.csv",
)


@pytest.mark.slow
def test_workflow_turns_the_demo_world_into_a_dataset_models_and_motions(tmp_path: Path) -> None:
    # Two trials a series: enough to train; the leave-one-out report needs three (not run here).
    small = tmp_path / "small.yaml"
    small.write_text(yaml.safe_dump({"synth": {"trials": [2, 2, 2, 2]}}))
    config = [str(small)]  # a second config file, after the default one
    result = _snakemake(tmp_path, *config, "--cores", "2", targets=TARGETS)
    assert result.returncode == 0, result.stderr[-3000:]

    features = pd.read_parquet(tmp_path / "results/demo/dataset/features.parquet")
    assert set(REQUIRED) <= set(features.columns)
    assert features["series"].nunique() == 4
    assert features.groupby(["series", "trial"]).ngroups == 8
    spans = features.groupby(["series", "trial"])["s"].agg(["min", "max"])
    assert (spans["min"] == 0.0).all() and (spans["max"] == 1.0).all()
    objects = {p.stem for p in (tmp_path / "data/demo/objects").glob("*.ply")}
    assert objects == {"sink_a", "sink_b", "sink_a_twisted", "sink_b_twisted", "rabbit"}

    check = json.loads((tmp_path / "results/demo/dataset/reference_check.json").read_text())
    assert check["contact_mm_median"] < 1.0
    assert check["xi_position_mm_median"] < 1.0
    assert check["xi_rotation_deg_median"] < 1.0
    assert check["switch_start_max_samples"] <= 3 and check["switch_end_max_samples"] <= 3

    table = pd.read_csv(tmp_path / "results/demo/report/generalization.csv")
    assert len(table) == 8 * 3
    assert set(table["method"]) == {"prosip", "promp_time", "kernel_regression"}
    assert table[["pos_err_median_mm", "rot_err_median_deg", "smoothness"]].notna().all().all()
    heldout = set(table.loc[table["heldout"], "object"])
    assert heldout == {"sink_b", "sink_a_twisted", "sink_b_twisted", "rabbit"}

    validation = pd.read_csv(tmp_path / "results/demo/report/validation.csv")
    assert len(validation) == 8
    assert (validation["contact_fraction"] > 0.5).all()
    assert (validation[[c for c in validation if c.endswith("_ratio")]] <= 1.0).all().all()
    edge = validation[(validation["object"] == "sink_a") & (validation["path"] == "front_edge_ltr")]
    assert edge["band_cleaned_fraction"].iloc[0] >= 0.9
    assert edge["mount_collisions"].iloc[0] == 0

    rerun = _snakemake(tmp_path, *config, "-n", "--cores", "1", targets=TARGETS)
    assert "Nothing to be done" in rerun.stdout + rerun.stderr
