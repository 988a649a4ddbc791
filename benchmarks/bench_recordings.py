"""What recording costs a finished run: the time of the recording rules against the rest of the
workflow, and the size of the recordings.

1. time: the wall seconds (``s``) and CPU seconds (``cpu_time``) of every job's Snakemake
   benchmark file (``results/<ds>/benchmarks/<rule>/...tsv``), summed per rule; the recording
   rules (``record_dataset``, ``record_path``, ``report_page``) against all the others, target
   <= 20 % (on a machine busy with other work, a job's wall seconds grow while its CPU seconds
   do not). With the Snakemake log of a whole run (``--log``, default the newest
   ``.snakemake/log/*.log``), also the run's elapsed wall time and the recording rules' job time
   as a share of it: what the recordings would add if they ran alone after everything else (an
   upper bound, since they run beside the other jobs);
2. size: the files under ``results/<ds>/recordings``, target < 300 MB in all.

The recording rules have jobs of their own only in a run with ``--config job_grouping=split``
(batched, ``prosip record-path`` runs inside each path's ``path_robot`` job).

Nothing is asserted: the script only prints. Run from the workflow's folder after a run::

    .venv/bin/python benchmarks/bench_recordings.py [--results results/demo] [--log FILE]
"""

from __future__ import annotations

import argparse
from pathlib import Path

from runs import elapsed_seconds, job_seconds, newest_log
from table import print_table

RECORDING_RULES = ("record_dataset", "record_path", "report_page")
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
    if "path_robot" in set(jobs["rule"]):
        raise SystemExit(
            f"{results}: a batched run records each path inside its path_robot job; time the "
            "recordings in a run with --config job_grouping=split"
        )
    recording = jobs["rule"].isin(RECORDING_RULES)
    cells = [
        ["recording", rule, str(len(rows)), f"{rows['s'].sum():.1f}", f"{rows['cpu'].sum():.1f}"]
        for rule in RECORDING_RULES
        for rows in [jobs[jobs["rule"] == rule]]
    ]
    for group, rows in (("recording", jobs[recording]), ("other", jobs[~recording])):
        cells.append(
            [group, "all", str(len(rows)), f"{rows['s'].sum():.1f}", f"{rows['cpu'].sum():.1f}"]
        )
    print_table(["rules", "rule", "jobs", "job s", "cpu s"], cells, right={2, 3, 4})
    spent, rest = jobs.loc[recording, "s"].sum(), jobs.loc[~recording, "s"].sum()
    cpu = jobs.loc[recording, "cpu"].sum() / jobs.loc[~recording, "cpu"].sum()
    print(
        f"\nrecording job time: {100 * spent / rest:.1f} % of the other rules' wall seconds, "
        f"{100 * cpu:.1f} % of their CPU seconds (target <= {100 * OVERHEAD_TARGET:.0f} %)"
    )
    log = Path(args.log) if args.log else newest_log()
    wall = elapsed_seconds(log) if log is not None and log.is_file() else None
    if wall:
        print(
            f"workflow wall time {wall:.0f} s ({log}); the recording rules' job time is "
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
