"""The Snakemake workflow: the dry run of the default config, and a small end-to-end run (the
fresh runs set against it and the README's own-data commands have modules of their own)."""

from __future__ import annotations

import json
import shlex
from collections import Counter
from pathlib import Path

import pandas as pd
import pytest

from prosip.cli import parser
from prosip.io.fileinfo import describe_file
from prosip.tables.columns import XI_COLUMNS, pose_columns
from tests.workflow_runs import SMALL, TARGETS, snakemake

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


def test_every_planned_command_line_of_the_default_config_parses(tmp_path: Path) -> None:
    """What the rules' shell lines make of their params (an empty ``--models-from``, quoted
    paths) is a command prosip takes."""
    result = snakemake(tmp_path, "-n", "-p", "--cores", "1")
    assert result.returncode == 0, result.stderr
    lines = [
        line
        for line in result.stdout.splitlines()
        if line.startswith("Shell command: ") and line != "Shell command: None"  # rule all
    ]
    verbs: Counter[str] = Counter()
    for line in lines:
        argv = shlex.split(line.removeprefix("Shell command: ").partition(" > ")[0])
        assert argv[0] == "prosip", line
        args = parser().parse_args(argv[1:])  # exits (status 2) on a command it refuses
        verbs[args.verb] += 1
    assert verbs["report-page"] == 1 and verbs["batch"] >= 20, verbs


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
    # single path, so the errors are pooled over the paths. The depth d_z follows the person's
    # force through the foam, and so the surface under the whole face, which the curvature at
    # the contact point tells only in part: in position ProSIP is ahead by less (measured 1.00
    # against 1.08 mm pooled; the full demo world, README), in rotation by more than a quarter
    inside = table[~table["extrapolated"]].set_index(["object", "path"])
    assert inside.loc[inside["method"] == "prosip"].index.nunique() >= 4
    for error, factor in (("pos_err_median_mm", 1.0), ("rot_err_median_deg", 1.25)):
        prosip = inside.loc[inside["method"] == "prosip", error]
        constant = inside.loc[inside["method"] == "constant", error]
        assert constant.mean() > factor * prosip.mean(), (error, prosip, constant)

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
    # the foam pressed with the learned force (about 12 N) wraps the rim's crest, not the band
    # the sponge's whole width wraps round the edge (measured 0.56; 0.28 for the flat pad at
    # 1 N): the physics the sponge-wide fraction exists to show
    assert 0.4 < edge["sponge_band_cleaned_fraction"].iloc[0] < 0.75
    # the robot presses with the learned force and follows it
    assert edge["mean_force_n"].iloc[0] > 5.0
    assert edge["force_err_median_n"].iloc[0] < 1.0
    assert (validation["above_60n_s"] == 0.0).all()
    assert (validation["stray_contact_steps"] == 0).all()
    assert edge["mount_collisions"].iloc[0] == 0

    rerun = snakemake(demo_run, *config, "-n", "--cores", "1", targets=TARGETS)
    assert "Nothing to be done" in rerun.stdout + rerun.stderr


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
