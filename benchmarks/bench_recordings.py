"""What recording costs a finished run: the time of the recording rules against the rest of the
workflow, and the size of the recordings.

1. time: the wall seconds (``s``) and CPU seconds (``cpu_time``) of every job's Snakemake
   benchmark file (``results/<ds>/benchmarks/<rule>/...tsv``), summed per rule, and of the
   ``prosip record-path`` commands inside the ``path_robot`` jobs (each batch's log gives every
   command's seconds); the recordings (``record_dataset``, ``record-path``, ``report_page``)
   against all the rest, target <= 20 % (on a machine busy with other work, a job's wall seconds
   grow while its CPU seconds do not). With the Snakemake log of a whole run (``--log``, default
   the newest ``.snakemake/log/*.log``), also the run's elapsed wall time and the recordings'
   time as a share of it: what they would add if they ran alone after everything else (an upper
   bound, since they run beside the other jobs);
2. size: the files under ``results/<ds>/recordings``, target < 300 MB in all.

Nothing is asserted: the script only prints. Run from the workflow's folder after a run::

    .venv/bin/python benchmarks/bench_recordings.py [--results results/demo] [--log FILE]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd
from runs import batch_commands, elapsed_seconds, job_seconds, newest_log
from table import print_table

RECORDING_RULES = ("record_dataset", "report_page")
RECORDING_VERB = "record-path"
"""The recording made inside each path's ``path_robot`` job."""
OVERHEAD_TARGET = 0.20
"""Largest job time of the recording rules, as a fraction of the other rules'."""
SIZE_TARGET = 300e6
"""Largest size of all recordings of the demo world [bytes]."""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", default="results/demo", help="a finished run's results")
    parser.add_argument("--log", help="its Snakemake log (default: the newest)")
    args = parser.parse_args()
    results = Path(args.results)
    jobs = job_seconds(results)
    if jobs.empty:
        raise SystemExit(f"{results}/benchmarks has no benchmark file: run the workflow first")
    inside = batch_commands(results)
    inside = inside[inside["verb"] == RECORDING_VERB]
    rows = [jobs[jobs["rule"] == rule].assign(what=rule) for rule in RECORDING_RULES]
    recording = pd.concat([*rows, inside.assign(what=f"{RECORDING_VERB} (in path_robot)")])
    cells = [
        ["recording", what, str(len(part)), f"{part['s'].sum():.1f}", f"{part['cpu'].sum():.1f}"]
        for what, part in recording.groupby("what", sort=False)
    ]
    spent, cpu = recording["s"].sum(), recording["cpu"].sum()
    rest, rest_cpu = jobs["s"].sum() - spent, jobs["cpu"].sum() - cpu
    cells.append(["recording", "all", str(len(recording)), f"{spent:.1f}", f"{cpu:.1f}"])
    cells.append(["other", "all", "", f"{rest:.1f}", f"{rest_cpu:.1f}"])
    print_table(["what", "rule or verb", "jobs", "s", "cpu s"], cells, right={2, 3, 4})
    print(
        f"\nrecording time: {100 * spent / rest:.1f} % of the rest's wall seconds, "
        f"{100 * cpu / rest_cpu:.1f} % of its CPU seconds (target <= {100 * OVERHEAD_TARGET:.0f} %)"
    )
    log = Path(args.log) if args.log else newest_log()
    wall = elapsed_seconds(log) if log is not None and log.is_file() else None
    if wall:
        print(
            f"workflow wall time {wall:.0f} s ({log}); the recordings' time is "
            f"{100 * spent / wall:.1f} % of it (the most they add, run alone at the end)"
        )
    files = sorted((results / "recordings").rglob("*.rrd"))
    size = sum(f.stat().st_size for f in files)
    print(
        f"recordings: {len(files)} files, {size / 1e6:.1f} MB in all "
        f"(target < {SIZE_TARGET / 1e6:.0f} MB); largest "
        + (f"{max(f.stat().st_size for f in files) / 1e6:.1f} MB" if files else "none")
    )


if __name__ == "__main__":
    main()
