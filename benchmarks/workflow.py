"""Where a finished workflow run spent its time: per rule the jobs, their wall and CPU seconds,
their peak memory and their share of the critical path; then the run's totals.

- wall and CPU seconds and peak memory (``max_rss``) come from every job's Snakemake benchmark
  file (``results/<ds>/benchmarks/<rule>/...tsv``);
- the critical path is the longest chain of jobs, each waiting for the one before (its input
  is the other's output), weighed by their wall seconds: no number of cores runs the workflow
  faster. The jobs and their files come from a dry run of the whole workflow in the run's folder
  (``snakemake -n --forceall``), which runs nothing;
- the elapsed time is the one the Snakemake log reports (default: the newest).

With ``--compare OTHER`` (another run's workflow folder), the same per rule for both runs and
their ratio: the spread between two runs of the same workflow, or before and after a change.

With ``--needs RUN [RUN ...]`` (finished runs' workflow folders), instead, the Slurm profile's
``measured.tsv``: per rule the most jobs of one run, the longest wall time and the largest
max_rss of any job (tests/test_slurm.py holds the profile's resources to it), for the rules
of the workflow (the same jobs locally and through the profile).

Nothing is asserted: the script only prints. Run from the workflow's folder after a run::

    .venv/bin/python benchmarks/workflow.py [--results results/demo] [--compare ../other]
    .venv/bin/python benchmarks/workflow.py --needs . ../other > measured.tsv
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd
from runs import elapsed_seconds, job_seconds, newest_log
from table import print_table

PROFILE = Path("profiles/slurm")
"""The Slurm profile, relative to the workflow's folder."""


@dataclass
class Job:
    """One job of a dry run: its rule, files and benchmark file."""

    rule: str
    inputs: list[str] = field(default_factory=list)
    outputs: list[str] = field(default_factory=list)
    benchmark: str | None = None


def dry_run_jobs(workdir: Path) -> list[Job]:
    """The jobs of the whole workflow in ``workdir``, from ``snakemake -n --forceall``."""
    command = [sys.executable, "-m", "snakemake", "-n", "--forceall", "--cores", "1"]
    result = subprocess.run(command, cwd=workdir, capture_output=True, text=True, check=False)
    if result.returncode != 0:
        raise SystemExit(f"the dry run in {workdir} failed:\n{result.stderr[-2000:]}")
    jobs: list[Job] = []
    for line in (result.stdout + result.stderr).splitlines():
        if line.startswith(("rule ", "localrule ")) and line.endswith(":"):
            jobs.append(Job(line.split()[1].rstrip(":")))
        elif jobs and line.startswith("    ") and ": " in line:
            key, _, value = line.strip().partition(": ")
            files = [v.strip() for v in value.split(",") if v.strip()]
            if key == "input":
                jobs[-1].inputs = files
            elif key == "output":
                jobs[-1].outputs = files
            elif key == "benchmark":
                jobs[-1].benchmark = files[0]
    return jobs


def critical_path(jobs: list[Job], seconds: dict[str, float]) -> list[Job]:
    """The longest chain of dependent jobs, by the wall seconds of their benchmark files."""
    producer = {out: k for k, job in enumerate(jobs) for out in job.outputs}
    before = [sorted({producer[f] for f in job.inputs if f in producer}) for job in jobs]
    best: dict[int, tuple[float, int | None]] = {}

    def finish(k: int) -> float:
        if k not in best:
            own = seconds.get(jobs[k].benchmark or "", 0.0)
            chains = [(finish(j), j) for j in before[k]]
            longest = max(chains, default=(0.0, None))
            best[k] = (longest[0] + own, longest[1])
        return best[k][0]

    sys.setrecursionlimit(max(10_000, 4 * len(jobs)))
    end = max(range(len(jobs)), key=finish, default=None)
    path: list[Job] = []
    while end is not None:
        path.append(jobs[end])
        end = best[end][1]
    return path[::-1]


def per_rule(workdir: Path, results: str) -> tuple[pd.DataFrame, dict[str, float]]:
    """Per rule: jobs, wall s, CPU s, peak MB and seconds on the critical path; and totals."""
    jobs = job_seconds(workdir / results)
    if jobs.empty:
        raise SystemExit(f"{workdir / results}/benchmarks has no benchmark file: run first")
    files = jobs["file"].map(lambda f: str(Path(f).relative_to(workdir)))
    seconds = dict(zip(files, jobs["s"], strict=True))
    path = critical_path(dry_run_jobs(workdir), seconds)
    # by benchmark folder, as the table: one folder holds the jobs of the per-series rules
    folders = [Path(j.benchmark).parts[3] if j.benchmark else j.rule for j in path]
    on_path = pd.Series([seconds.get(j.benchmark or "", 0.0) for j in path], folders)
    table = jobs.groupby("rule").agg(
        jobs=("s", "size"), s=("s", "sum"), cpu=("cpu", "sum"), max_rss=("max_rss", "max")
    )
    table["critical"] = on_path.groupby(level=0).sum().reindex(table.index).fillna(0.0)
    log = newest_log(workdir)
    totals = {
        "job s": float(jobs["s"].sum()),
        "cpu s": float(jobs["cpu"].sum()),
        "critical path s": float(on_path.sum()),
        "peak job MB": float(jobs["max_rss"].max()),
        "elapsed s": (elapsed_seconds(log) if log else None) or float("nan"),
    }
    return table.sort_values("cpu", ascending=False), totals


def needs(runs: list[Path], results: str) -> pd.DataFrame:
    """Per rule over finished runs: ``jobs`` (the most in one run), ``max_s``, ``max_rss_mb``."""
    jobs = pd.concat([job_seconds(run / results).assign(run=k) for k, run in enumerate(runs)])
    if jobs.empty:
        raise SystemExit(f"no benchmark file under {results}/benchmarks of {runs}: run first")
    grouped = jobs.groupby("rule")
    return pd.DataFrame(
        {
            "jobs": jobs.groupby(["rule", "run"]).size().groupby(level=0).max(),
            "max_s": grouped["s"].max(),
            "max_rss_mb": grouped["max_rss"].max(),
        }
    )


def workflow_rules(workdir: Path) -> set[str]:
    """The rules of the workflow in ``workdir`` through the Slurm profile (``snakemake
    --list-rules``)."""
    command = [sys.executable, "-m", "snakemake", "--list-rules", "--profile", str(PROFILE)]
    result = subprocess.run(command, cwd=workdir, capture_output=True, text=True, check=False)
    if result.returncode != 0:
        raise SystemExit(f"snakemake --list-rules failed in {workdir}:\n{result.stderr[-2000:]}")
    return {line.strip() for line in result.stdout.splitlines() if line.strip()}


def print_needs(runs: list[Path], results: str, workdir: Path) -> None:
    """:func:`needs` as ``measured.tsv``: two comment lines, a header and a row per rule of the
    workflow in ``workdir`` through the Slurm profile (a run of an older workflow may measure a
    rule it no longer has)."""
    table = needs(runs, results)
    table = table[table.index.isin(workflow_rules(workdir))]
    print("# The largest wall time [s] and max_rss [MB] of each rule's jobs in the benchmark files")
    print(f"# of {len(runs)} finished demo-world run(s): benchmarks/workflow.py --needs RUN ...")
    print("rule\tjobs\tmax_s\tmax_rss_mb")
    for rule, row in table.iterrows():
        print(f"{rule}\t{int(row.jobs)}\t{row.max_s:g}\t{row.max_rss_mb:g}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workdir", default=".", help="the workflow's folder of a finished run")
    parser.add_argument("--results", default="results/demo", help="its results, relative to it")
    parser.add_argument("--compare", help="another run's workflow folder (same --results)")
    parser.add_argument("--needs", nargs="+", type=Path, help="print measured.tsv of these runs")
    args = parser.parse_args()
    if args.needs:
        print_needs(args.needs, args.results, Path(args.workdir))
        return
    table, totals = per_rule(Path(args.workdir), args.results)
    if args.compare is None:
        header = ["rule", "jobs", "wall s", "cpu s", "peak MB", "critical s"]
        cells = [
            [str(rule), str(int(r.jobs)), f"{r.s:.1f}", f"{r.cpu:.1f}", f"{r.max_rss:.0f}",
             f"{r.critical:.1f}"]
            for rule, r in table.iterrows()
        ]  # fmt: skip
        lines = {key: f"{value:.1f}" for key, value in totals.items()}
    else:
        other, other_totals = per_rule(Path(args.compare), args.results)
        both = table.join(other, how="outer", suffixes=("", "_b")).fillna(0.0)
        header = ["rule", "wall s", "wall s (b)", "b / a", "cpu s", "cpu s (b)", "b / a"]
        cells = [
            [str(rule), f"{r.s:.1f}", f"{r.s_b:.1f}", _ratio(r.s_b, r.s), f"{r.cpu:.1f}",
             f"{r.cpu_b:.1f}", _ratio(r.cpu_b, r.cpu)]
            for rule, r in both.sort_values("cpu", ascending=False).iterrows()
        ]  # fmt: skip
        lines = {f"{k} (a / b)": f"{v:.1f} / {other_totals[k]:.1f}" for k, v in totals.items()}
    print_table(header, cells, set(range(1, len(header))), blocks=False)
    print()
    for key, line in lines.items():
        print(f"{key:32s} {line}")


def _ratio(b: float, a: float) -> str:
    return f"{b / a:.2f}" if a > 0 else "-"


if __name__ == "__main__":
    main()
