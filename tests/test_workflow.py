"""The Snakemake workflow: the dry run of the default config, and a small end-to-end run."""

from __future__ import annotations

import hashlib
import json
import os
import re
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from prosip.io.fileinfo import describe_file
from prosip.io.mesh import write_mesh
from prosip.project.pathfile import format_path_spec
from prosip.synth.sink import SinkSpec, make_sink, sink_profile, sink_surface_point
from prosip.tables.columns import XI_COLUMNS, pose_columns
from tests.workflow_runs import (
    ROOT,
    SMALL,
    TARGETS,
    project_copy,
    run_env,
    snakemake,
    snakemake_command,
)

DATASET = "results/demo/dataset/features.parquet"
"""The small demo world's dataset: its trials' stage tables and features."""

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


def _job_counts(workdir: Path, *args: str) -> dict[str, int]:
    """A dry run's jobs per rule."""
    result = snakemake(workdir, "-n", "--cores", "1", *args)
    assert result.returncode == 0, result.stderr
    counts = {}
    for line in result.stdout.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit():
            counts[parts[0]] = int(parts[1])
    return counts


def test_dry_run_of_the_default_config_plans_one_job_a_series_and_two_a_path(
    tmp_path: Path,
) -> None:
    counts = _job_counts(tmp_path)
    assert counts["synth"] == 1
    # every stage of every trial of a series in one job, for the tracking exports and for their
    # noise-free references
    assert counts["demonstrations"] == counts["reference_demonstrations"] == 4
    assert counts["evaluate_model"] == 4  # one per held-out series
    assert counts["surface"] == 5
    assert counts["train"] == counts["train_promp"] == counts["train_curvature"] == 5
    # the motion stages of a path in one job, its robot stages in another
    assert counts["path_motions"] == counts["path_robot"] == 10
    assert counts["total"] == 65
    assert not (tmp_path / "data").exists()


@pytest.mark.slow
def test_workflow_turns_the_demo_world_into_a_dataset_models_and_motions(demo_run: Path) -> None:
    tmp_path = demo_run
    config = [str(demo_run / SMALL)]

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
    variants = {f"prosip-{c}-{a}" for c in ("object", "tool") for a in ("paper", "intent")}
    assert len(table) == 10 * 7
    assert set(table["method"]) - variants == {
        "prosip",
        "promp_time",
        "kernel_regression",
        "constant",
    }
    assert table["out_of_range"].between(0.0, 1.0).all()
    assert table[["pos_err_median_mm", "rot_err_median_deg", "smoothness"]].notna().all().all()
    heldout = set(table.loc[table["heldout"], "object"])
    assert heldout == {"sink_b", "sink_a_twisted", "sink_b_twisted", "rabbit"}
    assert table.loc[table["path"] == "inner_rim", "extrapolated"].all()
    # the benchmark can fail: a constant motion (the series' mean) is worse than the trained
    # ProSIP on the paths within the training range. With two trials a series the mean of
    # their own variations (0.4-0.6 mm, 1.5 deg apart) is as large as the edge's effect on a
    # single path, so the errors are pooled over the paths: measured 0.62 against 0.84 mm and
    # 1.03 against 1.69 deg (the full demo world: 0.29 against 1.02 mm, README)
    inside = table[~table["extrapolated"]].set_index(["object", "path"])
    assert inside.loc[inside["method"] == "prosip"].index.nunique() >= 4
    for error in ("pos_err_median_mm", "rot_err_median_deg"):
        prosip = inside.loc[inside["method"] == "prosip", error]
        constant = inside.loc[inside["method"] == "constant", error]
        assert constant.mean() > 1.25 * prosip.mean(), (error, prosip, constant)

    validation = pd.read_csv(tmp_path / "results/demo/report/validation.csv")
    assert len(validation) == 10
    # the extrapolation is said where users look: a column, and a shortfall in words
    rim = validation.set_index(["object", "path"]).loc[("sink_b", "inner_rim")]
    assert rim["out_of_range"] > 0.5 and "mostly the model extrapolating" in rim["shortfall"]
    assert validation["out_of_range"].between(0.0, 1.0).all()
    assert (validation["contact_fraction"] > 0.5).all()
    assert (validation[[c for c in validation if c.endswith("_ratio")]] <= 1.0).all().all()
    edge = validation[(validation["object"] == "sink_a") & (validation["path"] == "front_edge_ltr")]
    assert edge["band_cleaned_fraction"].iloc[0] >= 0.9
    # the flat pad at about 1 N cleans the rim's crest, not the sponge's whole width (measured
    # 0.28): the physics the sponge-wide fraction exists to show
    assert 0.15 < edge["sponge_band_cleaned_fraction"].iloc[0] < 0.5
    assert (validation["stray_contact_steps"] == 0).all()
    assert edge["mount_collisions"].iloc[0] == 0

    rerun = snakemake(demo_run, *config, "-n", "--cores", "1", targets=TARGETS)
    assert "Nothing to be done" in rerun.stdout + rerun.stderr


def _readme_command(start: str) -> str:
    """The README's command line that starts with ``start``."""
    lines = [line.strip() for line in (ROOT / "README.md").read_text().splitlines()]
    found = [line for line in lines if line.startswith(start)]
    assert found, f"the README has no command starting {start!r}"
    return found[0]


def _shell(command: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        command, shell=True, cwd=cwd, env=run_env(), capture_output=True, text=True, check=False
    )


def _own_dataset(root: Path) -> None:
    """data/mylab: one sink as an OBJ in millimetres, no demonstrations, a path by points."""
    spec = SinkSpec(
        a=0.2,
        b=0.15,
        B=0.225,
        D=0.13,
        z_top=0.18,
        r_in=0.012,
        R_edge=0.018,
        n_theta=160,
        fine_spacing=0.003,
        coarse_spacing=0.01,
    )
    vertices, faces = make_sink(spec)
    write_mesh(root / "objects/basin.obj", vertices * 1000.0, faces)
    start, end = sink_profile(spec).parts["front_edge"]
    theta = np.deg2rad([260.0, 270.0, 280.0])
    points = sink_surface_point(spec, theta, np.full(3, start + 0.35 * (end - start)))
    path = root / "paths/basin/front.yaml"
    path.parent.mkdir(parents=True)
    path.write_text(format_path_spec("front_edge_ltr", points=(points * 1000.0).round(3)))
    description = {
        "name": "mylab",
        "tool": {"sponge_size": [0.09, 0.06, 0.03]},
        "objects": {"basin": {"file": "objects/basin.obj", "units": "mm"}},
    }
    (root / "dataset.yaml").write_text(yaml.safe_dump(description, sort_keys=False))


@pytest.mark.slow
def test_the_readmes_own_data_commands_clean_a_users_object_with_the_demo_models(
    demo_run: Path,
) -> None:
    mylab = demo_run / "data/mylab"
    _own_dataset(mylab)
    placed = _shell(_readme_command("prosip place --dataset data/mylab --object"), demo_run)
    assert placed.returncode == 0, placed.stderr
    assert "reaches every point" in placed.stderr
    description = yaml.safe_load((mylab / "dataset.yaml").read_text())
    description |= yaml.safe_load(placed.stdout)  # the README: add it to dataset.yaml
    (mylab / "dataset.yaml").write_text(yaml.safe_dump(description, sort_keys=False))
    run = _shell(
        _readme_command("snakemake --cores all --config dataset=data/mylab models="), demo_run
    )
    assert run.returncode == 0, run.stderr[-3000:]
    results = demo_run / "results/mylab"
    motion = pd.read_parquet(results / "motions/basin/front.parquet")
    assert len(motion) > 10 and not motion["extrapolated"].all()
    assert (results / "trajectories/basin/front.parquet").is_file()
    validation = pd.read_csv(results / "report/validation.csv")
    assert list(validation["path"]) == ["front"]
    assert validation["contact_fraction"].iloc[0] > 0.5
    assert not (demo_run / "results/mylab/dataset").exists()  # nothing was trained on mylab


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
    demo_run: Path, tmp_path_factory: pytest.TempPathFactory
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
    files, reference = _run_files(project), _run_files(demo_run)
    assert "dataset/features.parquet" in files and files.keys() <= reference.keys()
    assert sum(name.startswith("dataset/by_trial/") for name in files) == 8  # 2 trials a series
    differ = [name for name in files if files[name] != reference[name]]
    assert differ == [], differ


@pytest.mark.slow
def test_another_seed_makes_another_demo_world(
    demo_run: Path, tmp_path_factory: pytest.TempPathFactory
) -> None:
    project = project_copy(tmp_path_factory.mktemp("seed"), {"trials": [2, 2, 2, 2], "seed": 8})
    export = "data/demo/demos/front_edge_ltr/trial_00.csv"
    truth = "data/demo/truth/front_edge_ltr/trial_00.parquet"
    result = snakemake(project, str(project / SMALL), "--cores", "2", targets=(export, truth))
    assert result.returncode == 0, result.stderr[-3000:]
    assert "synth " in result.stderr and "demonstrations" not in result.stderr  # the world only
    ours = pd.read_parquet(project / truth)
    seed_7 = pd.read_parquet(demo_run / truth)
    assert (project / export).read_bytes() != (demo_run / export).read_bytes()
    # another demonstration, not another rounding: the trials differ by millimetres
    n = min(len(ours), len(seed_7))
    gap = np.abs(
        ours[["px", "py", "pz"]].to_numpy()[:n] - seed_7[["px", "py", "pz"]].to_numpy()[:n]
    )
    assert np.nanmedian(gap) > 1e-3


@pytest.mark.slow
def test_every_table_record_and_model_file_of_a_finished_run_carries_schema_and_provenance(
    demo_run: Path,
) -> None:
    results = demo_run / "results/demo"
    tables = sorted(p for p in results.rglob("*.parquet") if not p.name.startswith("."))
    models = sorted(results.glob("models*/*.npz")) + sorted(results.glob("objects/*/*.npz"))
    assert len(tables) > 100 and len(models) > 10
    reports = sorted(p for p in results.rglob("*.csv") if "benchmarks" not in p.parts)
    # hidden: a folder's list of its files (.prosip-files.json), a killed writer's temporary
    records = sorted(p for p in results.rglob("*.json") if not p.name.startswith("."))
    records = [p for p in records if not p.name.endswith("-metadata.json")]  # sidecars
    assert len(reports) > 10 and len(records) > 8
    for path in (*tables, *models, *reports, *records):
        info = describe_file(path)
        assert info.provenance is not None and len(info.provenance.settings_sha256) == 64, path
        if path.suffix in (".parquet", ".csv"):
            assert info.what.endswith(" table") and info.version is not None, path
            assert info.fields and all(field.description for field in info.fields), path
    for markdown in results.rglob("*.md"):
        assert "`prosip info " in markdown.read_text().splitlines()[-1], markdown
