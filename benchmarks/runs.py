"""What a finished workflow run's files say about its time: Snakemake's benchmark file of every
job and the elapsed time of its log."""

from __future__ import annotations

import re
from pathlib import Path

import pandas as pd

__all__ = ["elapsed_seconds", "job_seconds", "newest_log"]

_ELAPSED = re.compile(r"Elapsed time: (?:(\d+) days?, )?(\d+):(\d+):(\d+(?:\.\d+)?)")


def job_seconds(results: Path) -> pd.DataFrame:
    """One row per job with a benchmark file: its rule, the file (relative to the workflow's
    folder), wall seconds ``s``, ``cpu`` seconds and peak memory ``max_rss`` [MB]."""
    rows = []
    for file in sorted((results / "benchmarks").glob("*/**/*.tsv")):
        rule = file.relative_to(results / "benchmarks").parts[0]
        table = pd.read_csv(file, sep="\t").rename(columns={"cpu_time": "cpu"})
        rows += table[["s", "cpu", "max_rss"]].assign(rule=rule, file=str(file)).to_dict("records")
    return pd.DataFrame(rows, columns=["rule", "file", "s", "cpu", "max_rss"])


def elapsed_seconds(log: Path) -> float | None:
    """The elapsed wall time a Snakemake log reports at its end, if it does."""
    matches = _ELAPSED.findall(log.read_text(errors="replace"))
    if not matches:
        return None
    days, hours, minutes, seconds = matches[-1]
    return ((int(days or 0) * 24 + int(hours)) * 60 + int(minutes)) * 60 + float(seconds)


def newest_log(workdir: Path = Path()) -> Path | None:
    """The newest Snakemake log of a workflow folder."""
    logs = sorted((workdir / ".snakemake/log").glob("*.snakemake.log"))
    return logs[-1] if logs else None
