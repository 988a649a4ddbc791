"""The Slurm profile (``profiles/slurm``, README "On a Slurm cluster"): a dry run of a
dataset of 100 paths through it, its resources held against what every rule was measured to
need, and a small slice of the workflow through a real one-node Slurm cluster
(``tests/slurm_cluster.py``) to the same bytes as a local run.

``measured.tsv`` beside the profile holds what every rule was measured to need; after a change,
``benchmarks/workflow.py --needs RUN [RUN ...]`` prints it anew from finished demo-world runs.
"""

from __future__ import annotations

import hashlib
import json
import math
import re
import subprocess
import sys
from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from prosip.io.mesh import write_mesh
from prosip.project.pathfile import format_path_spec
from prosip.synth.sink import SinkSpec, make_sink, sink_profile, sink_surface_point
from tests.slurm_cluster import Cluster, one_node_cluster
from tests.workflow_runs import ROOT, SLICE, SMALL, project_copy, run_env, snakemake

PROFILE = Path("profiles/slurm")
"""The profile, relative to a project folder (as the README's command line gives it)."""
MEASURED = ROOT / PROFILE / "measured.tsv"
MEMORY_MARGIN = 1.5
"""A job's mem_mb must be at least this many times its rule's largest measured max_rss."""
TIME_MARGIN = 3.0
"""A job's runtime must be at least this many times its rule's longest measured wall time."""
LOCAL_RULES = {"all"}
"""Rules without a command: Snakemake finishes their jobs itself, nothing is submitted."""
SLURM_KEYS = ("slurm_partition", "mem_mb", "runtime", "cpus_per_task")


@dataclass(frozen=True)
class PlannedJob:
    """A job as a dry run prints it."""

    rule: str
    wildcards: dict[str, str]
    resources: dict[str, str]
    inputs: tuple[str, ...]
    benchmark: str | None


def planned_jobs(printed: str) -> list[PlannedJob]:
    """The jobs of a dry run's output (``rule <name>:`` blocks and their indented fields)."""
    jobs: list[PlannedJob] = []
    block: dict[str, str] | None = None
    name = ""

    def close() -> None:
        if block is None:
            return
        pairs = (item.split("=", 1) for item in block.get("wildcards", "").split(", ") if item)
        items = (item.split("=", 1) for item in block.get("resources", "").split(", ") if item)
        jobs.append(
            PlannedJob(
                rule=name,
                wildcards=dict(pairs),
                resources=dict(items),
                inputs=tuple(block.get("input", "").split(", ")),
                benchmark=block.get("benchmark"),
            )
        )

    for line in printed.splitlines():
        start = re.fullmatch(r"(?:local)?rule (\w+):", line)
        field = re.fullmatch(r"    (\w+): (.*)", line)
        if start:
            close()
            block, name = {}, start.group(1)
        elif field and block is not None:
            block[field.group(1)] = field.group(2)
        elif block is not None and not line.startswith("    "):
            close()
            block = None
    close()
    return jobs


def profile_resources(rule: str) -> dict[str, Any]:
    """What the profile gives a rule's jobs: its default-resources, then its set-resources."""
    profile = yaml.safe_load((ROOT / PROFILE / "config.yaml").read_text())
    return {**profile["default-resources"], **profile.get("set-resources", {}).get(rule, {})}


SPEC = SinkSpec(
    a=0.2, b=0.15, B=0.225, D=0.13, z_top=0.18, r_in=0.012, R_edge=0.018,
    n_theta=96, fine_spacing=0.004, coarse_spacing=0.015,
)  # fmt: skip
"""A coarse sink: the dry run never reads the mesh, it only has to be there."""
SERIES = ("front_edge_ltr", "front_edge_rtl")
IDENTITY = {"position": [0.0, 0.0, 0.0], "quaternion_wxyz": [1.0, 0.0, 0.0, 0.0]}


def lab_dataset(root: Path, n_trials: int, n_paths: int) -> tuple[list[Any], list[Any]]:
    """A dataset folder of one sink (an OBJ in millimetres), ``n_trials`` plain-CSV tracking
    exports per series of :data:`SERIES` and ``n_paths`` path files along its front edge, each
    at another plan angle. Returns its (series, trial) and (object, path) pairs."""
    vertices, faces = make_sink(SPEC)
    write_mesh(root / "objects/basin.obj", vertices * 1000.0, faces)
    trials = []
    for series in SERIES:
        for k in range(n_trials):
            export = root / "demos" / series / f"trial_{k:02d}.csv"
            export.parent.mkdir(parents=True, exist_ok=True)
            rows = [f"{i / 100:.2f},0.0,-0.2,{0.2 - i / 1000:.3f},0,0,0,1" for i in range(20)]
            export.write_text("\n".join(["t,x,y,z,qx,qy,qz,qw", *rows, ""]))
            trials.append([series, export.stem])
    start, end = sink_profile(SPEC).parts["front_edge"]
    paths = []
    for k, theta in enumerate(np.linspace(220.0, 320.0, n_paths)):
        plan = np.deg2rad(theta + np.array([0.0, 4.0, 8.0]))
        points = sink_surface_point(SPEC, plan, np.full(3, start + 0.4 * (end - start)))
        path = root / "paths/basin" / f"plan_{k:03d}.yaml"
        path.parent.mkdir(parents=True, exist_ok=True)
        series = SERIES[k % len(SERIES)]
        path.write_text(format_path_spec(series, points=(points * 1000.0).round(3)))
        paths.append(["basin", path.stem])
    description = {
        "name": root.name,
        "rigid_body": "sponge",
        "training_object": "basin",
        "tool": {"sponge_size": [0.09, 0.06, 0.03], "T_body_tool": IDENTITY},
        "sessions": {"session_1": {"T_object_tracking": IDENTITY}},
        "objects": {"basin": {"file": "objects/basin.obj", "units": "mm"}},
        "series": {s: {"object": "basin", "session": "session_1"} for s in SERIES},
        "robot": {"objects": {"basin": IDENTITY}},
    }
    (root / "dataset.yaml").write_text(yaml.safe_dump(description, sort_keys=False))
    return trials, paths


def _fanned_out(jobs: list[PlannedJob], keys: tuple[str, ...]) -> dict[str, list[list[str]]]:
    """Per rule whose jobs carry the wildcards ``keys``: their values, sorted."""
    fanned: dict[str, list[list[str]]] = {}
    for job in jobs:
        if set(keys) <= job.wildcards.keys():
            fanned.setdefault(job.rule, []).append([job.wildcards[k] for k in keys])
    return {rule: sorted(values) for rule, values in fanned.items()}


def test_a_dry_run_through_the_profile_fans_out_per_series_and_path_with_its_resources(
    tmp_path: Path,
) -> None:
    project = project_copy(tmp_path / "project")
    trials, paths = lab_dataset(project / "data/lab", n_trials=3, n_paths=100)
    result = snakemake(project, "-n", "--profile", str(PROFILE), "--config", "dataset=data/lab")
    assert result.returncode == 0, result.stderr[-3000:]
    jobs = planned_jobs(result.stdout)
    assert not any(job.rule == "synth" for job in jobs)  # a dataset folder, not the demo world

    # per series: one job runs every stage of its trials, and it alone reads their exports
    per_series = _fanned_out(jobs, ("series",))
    assert per_series["demonstrations"] == [[s] for s in SERIES]
    readers = [job for job in jobs if any(i.startswith("data/lab/demos/") for i in job.inputs)]
    assert {job.rule for job in readers} == {"demonstrations"}
    read = sorted(i for job in readers for i in job.inputs if i.startswith("data/lab/demos/"))
    assert read == sorted(f"data/lab/demos/{s}/{t}.csv" for s, t in trials)
    # per path: its motions in one job, the robot's plan, simulation and recording in another
    per_path = _fanned_out(jobs, ("object", "path"))
    assert per_path.keys() == {"path_motions", "path_robot"}
    for rule, values in per_path.items():
        assert values == sorted(paths), rule
    # one sub-model per series and the combined one, trained as separate jobs
    trained = sorted(job.wildcards["model"] for job in jobs if job.rule == "train")
    assert trained == sorted(["all", *SERIES])

    # every job that is submitted carries the profile's resources for its rule
    submitted = [job for job in jobs if job.rule not in LOCAL_RULES]
    assert len(submitted) > 2 * 100
    for job in submitted:
        expected = {k: str(v) for k, v in profile_resources(job.rule).items()}
        carried = {k: job.resources.get(k) for k in expected}
        assert carried == expected, job.rule
    simulate = next(job for job in jobs if job.rule == "path_robot")
    assert int(simulate.resources["mem_mb"]) > int(profile_resources("")["mem_mb"])


@dataclass(frozen=True)
class Measured:
    """A rule's largest needs over the benchmark files of finished runs."""

    jobs: int
    max_s: float
    max_rss_mb: float


def read_measured(path: Path = MEASURED) -> dict[str, Measured]:
    """``measured.tsv``: a header ``rule jobs max_s max_rss_mb`` and one row per rule."""
    lines = [line.split("\t") for line in path.read_text().splitlines() if line[:1] != "#"]
    assert lines[0] == ["rule", "jobs", "max_s", "max_rss_mb"], lines[0]
    return {r: Measured(int(n), float(s), float(m)) for r, n, s, m in lines[1:]}


def _default_dry_run(folder: Path) -> tuple[list[PlannedJob], list[str]]:
    """The jobs of a dry run through the profile of the default config (the whole demo world,
    every rule); and the workflow's rules."""
    project = project_copy(folder)
    planned = snakemake(project, "-n", "--profile", str(PROFILE))
    assert planned.returncode == 0, planned.stderr[-3000:]
    jobs = planned_jobs(planned.stdout)
    listed = snakemake(project, "--list-rules", "--profile", str(PROFILE))
    assert listed.returncode == 0, listed.stderr[-3000:]
    rules = [line.strip() for line in listed.stdout.splitlines() if line.strip()]
    return jobs, rules


def test_every_rule_asks_for_more_than_its_benchmarks_measured(tmp_path: Path) -> None:
    """A rule added without a row in measured.tsv, or whose measured needs the profile (its
    set-resources, else its default-resources) does not cover with the margins, fails here."""
    jobs, rules = _default_dry_run(tmp_path / "project")
    measured = read_measured()
    submitted = [rule for rule in rules if rule not in LOCAL_RULES]
    unmeasured = sorted(set(submitted) - measured.keys())
    assert not unmeasured, (
        f"rules {unmeasured} have no row in {MEASURED.relative_to(ROOT)}: run the workflow, then "
        f"`benchmarks/workflow.py --needs <project>` prints their rows"
    )
    assert sorted(measured.keys() - set(submitted)) == [], "rows for rules the workflow lacks"
    profile = yaml.safe_load((ROOT / PROFILE / "config.yaml").read_text())
    unknown = sorted(profile.get("set-resources", {}).keys() - set(rules))
    assert not unknown, f"set-resources for rules the workflow does not have: {unknown}"

    short = []
    for job in jobs:
        if job.rule in LOCAL_RULES:
            continue
        need = measured[job.rule]
        memory, minutes = float(job.resources["mem_mb"]), float(job.resources["runtime"])
        if memory < MEMORY_MARGIN * need.max_rss_mb or 60 * minutes < TIME_MARGIN * need.max_s:
            short.append(
                f"{job.rule}: mem_mb={memory:g}, runtime={minutes:g} min for a measured "
                f"{need.max_rss_mb:g} MB, {need.max_s:g} s (needs mem_mb >= "
                f"{MEMORY_MARGIN * need.max_rss_mb:.0f}, runtime >= "
                f"{math.ceil(TIME_MARGIN * need.max_s / 60)}): add it to set-resources"
            )
    assert not short, "\n".join(sorted(set(short)))
    assert {job.rule for job in jobs} >= set(submitted)  # the dry run checked every rule
    # benchmarks/workflow.py (and so measured.tsv) knows a job's rule by its benchmark folder
    misfiled = {
        j.rule: j.benchmark for j in jobs if j.benchmark and j.benchmark.split("/")[3] != j.rule
    }
    assert not misfiled, misfiled
    assert all(job.resources.get("cpus_per_task") == "1" for job in jobs)


# ---- a slice of the workflow through a real one-node Slurm cluster


TIMING_KEYS = ("compile_s", "step_us", "realtime_factor")
"""A validation file's measurements of the machine, not of the motion."""


@pytest.fixture(scope="module")
def slurm_cluster() -> Iterator[Cluster]:
    with one_node_cluster() as cluster:
        yield cluster


def _job_stats(output: str) -> Counter[str]:
    """The counts of Snakemake's first ``Job stats`` table."""
    table = output.split("Job stats:", 1)[1].split("\n\n", 1)[0]
    rows = (line.split() for line in table.splitlines()[3:])
    return Counter({r[0]: int(r[1]) for r in rows if len(r) == 2 and r[0] != "total"})


def _result_files(project: Path) -> dict[str, str]:
    """SHA-256 of every file of the demo world and its results but the logs and benchmarks; a
    validation file without its timings, a Rerun recording by its name only: its bytes vary
    from run to run while its contents do not (:func:`_same_recording` compares those); a
    picture of one by its name only: the viewer renders it from those contents."""
    digests = {}
    for folder in ("data/demo", "results/demo"):
        for path in sorted((project / folder).rglob("*")):
            name = str(path.relative_to(project))
            if not path.is_file() or re.search(r"/(logs|benchmarks)/", name):
                continue
            rendered = path.suffix == ".rrd" or (path.suffix == ".png" and "/recordings/" in name)
            content = b"" if rendered else path.read_bytes()
            if re.search(r"/validation/.*\.json$", name):
                metrics = {k: v for k, v in json.loads(content).items() if k not in TIMING_KEYS}
                content = json.dumps(metrics, sort_keys=True).encode()
            digests[name] = hashlib.sha256(content).hexdigest()
    return digests


def _same_recording(a: Path, b: Path) -> bool:
    """Whether two Rerun recordings hold the same chunks (``rerun rrd compare``, which leaves
    out the log time)."""
    rerun = Path(sys.executable).with_name("rerun")
    result = subprocess.run([rerun, "rrd", "compare", a, b], capture_output=True, check=False)
    return result.returncode == 0


@pytest.mark.slow
def test_a_slice_of_the_workflow_runs_through_slurm_to_the_bytes_of_a_local_run(
    slurm_cluster: Cluster, tmp_path: Path, request: pytest.FixtureRequest
) -> None:
    cluster = slurm_cluster
    project = project_copy(tmp_path / "slurm")
    planned = snakemake(project, str(project / SMALL), "-n", targets=(SLICE,))
    assert planned.returncode == 0, planned.stderr[-3000:]
    expected = _job_stats(planned.stdout + planned.stderr)
    largest = max(int(profile_resources(rule)["mem_mb"]) for rule in expected)
    if largest > cluster.memory_mb:
        pytest.skip(f"the node has {cluster.memory_mb} MB, a job of the slice asks {largest}")

    quick = ["--slurm-init-seconds-before-status-checks", "1"]  # SLURM.md: a quick small test
    profile = ["--profile", str(PROFILE), *quick]
    done = snakemake(
        project, str(project / SMALL), *profile, targets=(SLICE,), env=run_env(cluster.env)
    )
    assert done.returncode == 0, f"{done.stderr[-4000:]}\n{cluster.logs()}"

    # every job of the slice went through Slurm, with its rule's resources from the profile
    jobs = [job for job in cluster.jobs() if job.rule is not None]
    submitted = re.findall(r"submitted with SLURM jobid (\d+)", done.stdout + done.stderr)
    assert sorted(int(i) for i in submitted) == sorted(job.job_id for job in jobs)
    assert Counter(job.rule for job in jobs) == expected, done.stderr[-3000:]
    for job in jobs:
        assert job.rule is not None
        assert (job.state, job.nodes) == ("COMPLETED", cluster.node), job
        wanted = profile_resources(job.rule)
        assert job.memory_mb == wanted["mem_mb"], job
        assert job.time_limit_min == wanted["runtime"], job
        assert job.cpus == wanted["cpus_per_task"], job

    # and wrote the bytes the local run on two cores wrote (which went further: to every path),
    # asked for only now: the other worker makes it meanwhile
    demo_run: Path = request.getfixturevalue("demo_run")
    files, reference = _result_files(project), _result_files(demo_run)
    assert SLICE in files and len(files) > 50 and files.keys() <= reference.keys()
    differ = [name for name in files if files[name] != reference[name]]
    recordings = [name for name in files if name.endswith(".rrd")]
    differ += [n for n in recordings if not _same_recording(project / n, demo_run / n)]
    assert recordings and differ == [], differ
