"""Every script of ``benchmarks/`` runs, in a smoke size, so that none of them rots: each must
exit 0 and print its table. The numbers are the scripts' business (they assert nothing); the
timings at these sizes mean nothing. The scripts that read a finished run read ``demo_run``."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from tests.workflow_runs import ROOT, run_env

BENCHMARKS = ROOT / "benchmarks"


def _bench(script: str, *args: str | Path, cwd: Path = ROOT) -> str:
    """Run a benchmark script as its README does; its standard output."""
    command = [sys.executable, str(BENCHMARKS / script), *map(str, args)]
    env = run_env({"OMP_NUM_THREADS": "1"})
    result = subprocess.run(
        command, cwd=cwd, env=env, capture_output=True, text=True, timeout=900, check=False
    )
    assert result.returncode == 0, result.stderr[-3000:]
    return result.stdout


def test_bench_geometry_runs_in_a_smoke_size() -> None:
    out = _bench(
        "bench_geometry.py", "--faces", "20000", "--queries", "2000", "--trimesh-queries",
        "200", "--poses", "20", "--trimesh-poses", "2", "--trimesh-vertices", "200",
        "--repeats", "1",
    )  # fmt: skip
    assert "projection" in out and "curvature" in out and "trimesh" in out


def test_bench_model_runs_every_held_out_method_in_a_smoke_size(tmp_path: Path) -> None:
    out = _bench(
        "bench_model.py", "--features", tmp_path / "none.parquet", "--points", "3000",
        "--trials", "8", "--small", "1000", "--path-points", "50", "--repeats", "1",
    )  # fmt: skip
    for method in ("prosip", "promp_time", "kernel_regression", "constant"):
        assert method in out, out


def test_bench_robot_runs_in_a_smoke_size(tmp_path: Path) -> None:
    out = _bench(
        "bench_robot.py", "--points", "40", "--cold-stride", "10", "--repeats", "1",
        "--dataset", tmp_path, "--plate-points", "41",
    )  # fmt: skip
    assert "IK" in out and "TOPP-RA" in out and "simulation" in out


def _results(folder: Path, xi: float) -> Path:
    """A tiny results folder: one report table holding the value ``xi``."""
    report = folder / "report"
    report.mkdir(parents=True)
    (report / "generalization.csv").write_text(f"method,pos_err_median_mm\nprosip,{xi}\n")
    return folder


def test_compare_results_tells_identical_runs_from_differing_ones(tmp_path: Path) -> None:
    a, same, other = (_results(tmp_path / n, x) for n, x in [("a", 1.5), ("b", 1.5), ("c", 2.5)])
    assert "1 files in both runs: 1 identical, 0 differ" in _bench("compare_results.py", a, same)
    differ = _bench("compare_results.py", a, other)
    assert "1 identical" not in differ and "report/generalization.csv" in differ


@pytest.mark.slow
def test_bench_recordings_reads_a_finished_run(demo_run: Path) -> None:
    out = _bench("bench_recordings.py", cwd=demo_run)
    assert "record-path" in out and "recordings" in out


@pytest.mark.slow
def test_benchmarks_workflow_reads_a_finished_run_and_writes_the_profiles_needs(
    demo_run: Path,
) -> None:
    out = _bench("workflow.py", "--workdir", demo_run)
    assert "path_robot" in out and "critical" in out
    needs = _bench("workflow.py", "--needs", demo_run)
    assert "rule\tjobs\tmax_s\tmax_rss_mb" in needs and "path_robot\t" in needs


@pytest.mark.slow
def test_bench_real_geometry_runs_on_one_real_mesh(demo_run: Path, realdata: Path) -> None:
    out = _bench(
        "bench_real_geometry.py", "--results", demo_run / "results/demo", "--realdata",
        realdata, "--no-simulation", "--objects", "washbasin",
    )  # fmt: skip
    assert "washbasin" in out


def test_bench_resolution_compares_a_decimated_sink() -> None:
    # Without --results: the motions' columns need a finished run, and this test would then
    # wait for demo_run at the end of the suite.
    out = _bench(
        "bench_resolution.py", "--sinks", "sink_b", "--faces", "5000", "--no-real",
        "--no-refined", "--region", "0.06",
    )  # fmt: skip
    rows = [line.split() for line in out.splitlines() if line.startswith("sink_b")]
    assert [row[1] for row in rows] == ["reference", "5k"]
    assert all(len(row) == 5 for row in rows)  # sink, mesh, faces and two differences


def test_every_benchmark_script_has_a_smoke_test() -> None:
    scripts = {p.name for p in BENCHMARKS.glob("*.py")} - {"runs.py", "table.py"}  # helpers
    source = Path(__file__).read_text()
    assert {s for s in scripts if f'"{s}"' not in source} == set()


def test_compare_results_reads_a_model_sidecar_by_either_name(tmp_path: Path) -> None:
    """A run of 57650ce names a model's sidecar ``m.json``, later ones ``m.npz-metadata.json``:
    the two are paired."""
    before, after = tmp_path / "before/models", tmp_path / "after/models"
    for folder, name in ((before, "all.json"), (after, "all.npz-metadata.json")):
        folder.mkdir(parents=True)
        (folder / name).write_text(json.dumps({"index": 0, "series": "all"}))
    out = _bench("compare_results.py", before.parent, after.parent)
    assert "1 files in both runs: 1 identical" in out, out
