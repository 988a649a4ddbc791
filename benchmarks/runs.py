"""What a finished workflow run's files say about its time: Snakemake's benchmark file of every
job and the elapsed time of its log."""

from __future__ import annotations

import re
from pathlib import Path

import pandas as pd

__all__ = ["batch_commands", "elapsed_seconds", "job_seconds", "newest_log"]

_ELAPSED = re.compile(r"Elapsed time: (?:(\d+) days?, )?(\d+):(\d+):(\d+(?:\.\d+)?)")
_COMMAND = re.compile(r"prosip batch: (\d+) of \d+: prosip (\S+)")
_SPENT = re.compile(r"prosip batch: (\d+) of \d+: ([\d.]+) s wall, ([\d.]+) s CPU")


def job_seconds(results: Path) -> pd.DataFrame:
    """One row per job with a benchmark file: its rule, the file (relative to the workflow's
    folder), wall seconds ``s``, ``cpu`` seconds and peak memory ``max_rss`` [MB]."""
    rows = []
    for file in sorted((results / "benchmarks").glob("*/**/*.tsv")):
        rule = file.relative_to(results / "benchmarks").parts[0]
        table = pd.read_csv(file, sep="\t").rename(columns={"cpu_time": "cpu"})
        rows += table[["s", "cpu", "max_rss"]].assign(rule=rule, file=str(file)).to_dict("records")
    return pd.DataFrame(rows, columns=["rule", "file", "s", "cpu", "max_rss"])


def batch_commands(results: Path) -> pd.DataFrame:
    """One row per command of every ``prosip batch`` job's log: its rule, its verb, its wall
    seconds ``s`` and ``cpu`` seconds (as the batch logged them)."""
    rows = []
    for file in sorted((results / "logs").glob("*/**/*.log")):
        verbs: dict[str, str] = {}
        for line in file.read_text(errors="replace").splitlines():
            if command := _COMMAND.match(line):
                verbs[command.group(1)] = command.group(2)
            elif (spent := _SPENT.match(line)) and spent.group(1) in verbs:
                rule = file.relative_to(results / "logs").parts[0]
                verb = verbs[spent.group(1)]
                rows.append([rule, verb, float(spent.group(2)), float(spent.group(3))])
    return pd.DataFrame(rows, columns=["rule", "verb", "s", "cpu"])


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
