"""Training and generation cost of every motion method the comparison scores, through the
methods' registry (:func:`prosip.model.methods.held_out_methods`: ProSIP, the time-indexed
ProMP, kernel regression, the constant).

Measures, on one feature table of about 200k points in 45 trials of 4 series, for each method:

1. fitting (``Method.fit``) on about 20k points (every 10th sample of every trial) and on all
   200k; ProSIP's is the training of all N + 1 = 5 sub-models (target < 5 s on 200k);
2. generating (``Generator.generate``) the motion on a 1,000-point path for the method fitted
   on either set; ProSIP's target is < 50 ms, whatever the training-set size, so each
   method's growth from the small to the large set is printed.

Each method runs with the defaults of its settings (``config.yaml``'s).

Data: the Parquet feature table given by ``--features`` when that file exists (the demo
world's dataset), else a seeded synthetic table of the same size (``synthetic_table``). The
time ``t`` need not start at zero per trial: the phase feature subtracts each trial's first
time itself. The path is drawn from the same edges as the training data.

Each call is run once under ``tracemalloc`` (warm-up and peak memory), then timed best of
``--repeats`` without tracing (fewer when they would take more than ``--budget`` seconds).
Nothing is asserted: the script only prints.

Run from the repository root::

    .venv/bin/python benchmarks/bench_model.py [--features results/demo/dataset/features.parquet]
        [--points 200000] [--trials 45] [--small 20000] [--path-points 1000] [--repeats 3]
        [--seed 0]

In a smoke size (about 15 s; what a test can run so that the script cannot rot: the EM's
cost grows with the trials, not the points)::

    .venv/bin/python benchmarks/bench_model.py --points 3000 --trials 8 --small 1000 \
        --path-points 100 --repeats 1
"""

from __future__ import annotations

import argparse
import functools
import math
import os
import shlex
import sys
import time
import tracemalloc
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TypeVar, cast

import numpy as np
import pandas as pd
from numpy.typing import NDArray
from table import print_table

from prosip.model.data import Y_COLUMNS
from prosip.model.methods import Generator, Method, MethodSettings, held_out_methods
from prosip.model.methods.kernel_regression import KernelRegressor
from prosip.model.methods.prosip import ConditionedModel
from prosip.model.prosip import ProSIPModel

FloatArray = NDArray[np.float64]
T = TypeVar("T")

TRAIN_TARGET = 5.0
"""Seconds to train all N + 1 sub-models of ProSIP on ~200k points (2-core machine)."""
GENERATE_TARGET = 0.050
"""Seconds to generate a motion on a 1,000-point path, whatever the training-set size."""

N_SERIES = 4
SAMPLE_RATE = 100.0  # Hz of the synthetic demonstrations
TOOL_SCALE = 2.5  # the synthetic curvature in the sponge's scale: times the normalised one
CURVATURES = ("kappa1", "kappa2", "kappa1_tool", "kappa2_tool")


@dataclass(frozen=True)
class Measurement:
    """Best wall time [s] of ``runs`` timed calls, peak traced memory [B] of the traced one."""

    seconds: float
    peak_bytes: int
    runs: int


@dataclass(frozen=True)
class Row:
    """One line of the table; ``ratio`` is seconds / target or method / ProSIP (``ratio_of``)."""

    task: str
    method: str
    train_points: int
    n: int
    measurement: Measurement
    target: str
    ratio: float | None
    ratio_of: str


def measure(repeats: int, budget: float, fn: Callable[[], T]) -> tuple[Measurement, T]:
    """One traced call (warm-up, peak memory), then the best of ``repeats`` untraced calls;
    fewer when another call would take the timed calls past ``budget`` seconds."""
    tracemalloc.start()
    tracemalloc.reset_peak()
    result = fn()
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    best, spent, runs = math.inf, 0.0, 0
    while runs < repeats and (runs == 0 or spent + best <= budget):
        start = time.perf_counter()
        result = fn()
        elapsed = time.perf_counter() - start
        best, spent, runs = min(best, elapsed), spent + elapsed, runs + 1
    return Measurement(best, peak, runs), result


# --- synthetic data ------------------------------------------------------------------------


def edge_curvatures(s: FloatArray, series: int) -> FloatArray:
    """(n, 2) normalised principal curvatures at arc length s (0..1) of the edge of a series:
    a straight run, a rounded corner and a second run, each series on a differently shaped
    part of the object."""
    corner = 0.35 + 0.1 * series
    width = 0.06 + 0.02 * series
    bump = np.exp(-0.5 * ((s - corner) / width) ** 2)
    kappa1 = 0.15 + (0.55 + 0.1 * series) * bump + 0.05 * np.sin(6.0 * np.pi * s + series)
    kappa2 = 0.05 + 0.25 * bump * (0.5 + 0.2 * series) + 0.03 * np.cos(4.0 * np.pi * s)
    return np.stack([kappa1, kappa2], axis=1)


def policy(mean_curvature: FloatArray, series: int) -> FloatArray:
    """(n, 7) noise-free y = [d (m), q_vec, phi (rad)] for the mean curvature (n,) of a series."""
    m = mean_curvature
    return np.stack(
        [
            0.008 * np.tanh(4.0 * m - 1.0) + 0.002 * series,
            0.004 * np.sin(5.0 * m) - 0.001 * series,
            -0.003 + 0.006 * m**2,
            0.08 * m - 0.02 * series,
            0.04 * np.cos(3.0 * m) + 0.01 * series,
            0.015 + 0.05 * m * (1.0 + 0.2 * series),
            0.4 + 0.9 * m - 0.05 * series,
        ],
        axis=1,
    )


def synthetic_table(n_points: int, seed: int, n_trials: int = 45) -> pd.DataFrame:
    """A feature table of ``n_trials`` trials in ``N_SERIES`` series, ~n_points in total.

    Each trial follows its series' edge with its own speed profile and length (+-10 %), and
    xi = policy(mean curvature) + a per-trial offset and gain + a slow per-trial drift +
    per-sample noise; phi is a smooth function of the curvature plus noise.
    """
    rng = np.random.default_rng(seed)
    per_trial = n_points / n_trials
    tables = []
    for j in range(n_trials):
        series = j % N_SERIES
        n = round(per_trial * rng.uniform(0.9, 1.1))
        u = np.linspace(0.0, 1.0, n)
        s = u + rng.uniform(-0.04, 0.04) * np.sin(np.pi * u) * np.sin(2.0 * np.pi * u)
        kappa = edge_curvatures(s, series)
        offset = rng.normal(0.0, [0.0015] * 3 + [0.01] * 3 + [0.02])
        gain = 1.0 + rng.normal(0.0, 0.05)
        drift = np.outer(
            np.sin(np.pi * u * rng.uniform(0.5, 2.0)),
            rng.normal(0.0, [0.0005] * 3 + [0.003] * 3 + [0.005]),
        )
        noise = rng.normal(0.0, [0.0004] * 3 + [0.002] * 3 + [0.004], (n, len(Y_COLUMNS)))
        y = gain * policy(kappa.mean(axis=1), series) + offset + drift + noise
        table = pd.DataFrame(y, columns=list(Y_COLUMNS))
        table.insert(0, "series", f"S{series + 1}")
        table.insert(1, "trial", f"T{j + 1:02d}")
        table.insert(2, "sample", np.arange(n))
        table.insert(3, "s", s)
        table.insert(4, "t", 12.0 * j + np.arange(n) / SAMPLE_RATE)  # absolute clock
        table["kappa1"], table["kappa2"] = kappa[:, 0], kappa[:, 1]
        table["kappa1_tool"], table["kappa2_tool"] = (
            TOOL_SCALE * kappa[:, 0],
            TOOL_SCALE * kappa[:, 1],
        )
        tables.append(table)
    return pd.concat(tables, ignore_index=True)


def synthetic_path(n_points: int, seed: int) -> pd.DataFrame:
    """A path along the edge of series 1, meant for it: both curvature scales, s and a noisy
    policy phi."""
    rng = np.random.default_rng(seed + 1)
    s = np.linspace(0.0, 1.0, n_points)
    kappa = edge_curvatures(s, 0)
    phi = policy(kappa.mean(axis=1), 0)[:, -1] + rng.normal(0.0, 0.004, n_points)
    return pd.DataFrame(
        {
            "series": "S1",
            "kappa1": kappa[:, 0],
            "kappa2": kappa[:, 1],
            "kappa1_tool": TOOL_SCALE * kappa[:, 0],
            "kappa2_tool": TOOL_SCALE * kappa[:, 1],
            "phi": phi,
            "s": s,
        }
    )


# --- real data -----------------------------------------------------------------------------


def path_from_trial(frame: pd.DataFrame, n_points: int) -> pd.DataFrame:
    """A path of n_points resampled (linear in the sample index) from the longest trial,
    meant for its series."""
    sizes = frame.groupby(["series", "trial"], sort=True).size()
    series, trial = cast(tuple[object, object], sizes.idxmax())
    rows = frame[(frame["series"] == series) & (frame["trial"] == trial)]
    rows = rows.sort_values("sample") if "sample" in rows.columns else rows
    index = np.linspace(0.0, len(rows) - 1.0, n_points)
    columns: dict[str, object] = {"series": str(series)}
    columns |= {
        c: np.interp(index, np.arange(len(rows)), rows[c].to_numpy(dtype=float))
        for c in (*CURVATURES, "phi")
        if c in rows.columns
    }
    if "s" in rows.columns:
        s = np.interp(index, np.arange(len(rows)), rows["s"].to_numpy(dtype=float))
        span = s.max() - s.min()
        columns["s"] = (s - s.min()) / span if span > 0 else np.linspace(0.0, 1.0, n_points)
    else:
        columns["s"] = np.linspace(0.0, 1.0, n_points)
    return pd.DataFrame(columns)


def subsample(frame: pd.DataFrame, n_points: int) -> pd.DataFrame:
    """Every k-th sample of every trial, k chosen so that about n_points remain."""
    step = max(1, round(len(frame) / n_points))
    keep = frame.groupby(["series", "trial"], sort=False).cumcount().to_numpy() % step == 0
    return frame[keep].reset_index(drop=True)


def n_trials(frame: pd.DataFrame) -> int:
    return int(frame.groupby(["series", "trial"]).ngroups)


# --- benchmark -----------------------------------------------------------------------------


def stored_bytes(generator: Generator) -> int | None:
    """Bytes a fitted method keeps: ProSIP's parameters and bases of all sub-models, the
    kernel regression's database; None for another method."""
    if isinstance(generator, ConditionedModel):
        return model_bytes(generator.model)
    if isinstance(generator, KernelRegressor):
        return generator.model.inputs.nbytes + generator.model.outputs.nbytes
    return None


def model_bytes(model: ProSIPModel) -> int:
    """Bytes of the parameters and basis of all sub-models."""
    return sum(
        sub.params.mu_z.nbytes
        + sub.params.sigma_z.nbytes
        + sub.params.sigma_y.nbytes
        + sub.basis.centres.nbytes
        + sub.basis.widths.nbytes
        for sub in model.submodels
    )


FIT, GENERATE = "1 fit", "2 generate"
_TARGETS = {FIT: TRAIN_TARGET, GENERATE: GENERATE_TARGET}


@dataclass(frozen=True)
class Timed:
    """A method's fitting and generation (by task) on one training set, and what it keeps."""

    by_task: dict[str, Measurement]
    stored: int | None


def time_method(
    method: Method,
    frame: pd.DataFrame,
    path: pd.DataFrame,
    repeats: int,
    budget: float,
) -> Timed:
    """Fit the method on ``frame`` and generate its motion on ``path``, each timed."""
    settings = MethodSettings()
    fit, generator = measure(repeats, budget, functools.partial(method.fit, frame, settings))
    generated, _ = measure(repeats, budget, functools.partial(generator.generate, path))
    return Timed({FIT: fit, GENERATE: generated}, stored_bytes(generator))


def run(
    large: pd.DataFrame, small: pd.DataFrame, path: pd.DataFrame, repeats: int, budget: float
) -> tuple[list[Row], list[str]]:
    n_small, n_large = len(small), len(large)
    timed = {
        (method.name, len(frame)): time_method(method, frame, path, repeats, budget)
        for method in held_out_methods()
        for frame in (small, large)
    }
    rows = [
        _row(task, name, n, len(path) if task == GENERATE else n, t, timed["prosip", n], n_large)
        for task in _TARGETS
        for (name, n), t in timed.items()
    ]
    growth = ", ".join(
        f"{name} {_ratio(timed[name, n_large], timed[name, n_small], GENERATE):.2f}x"
        for name, n in timed
        if n == n_large
    )
    stored = ", ".join(
        f"{name} {t.stored / 1e6:.3f} MB at {n:,} points"
        for (name, n), t in timed.items()
        if t.stored is not None
    )
    notes = [
        f"generation time, {n_large:,} / {n_small:,} training points: {growth} (training "
        f"points grew {n_large / n_small:.1f}x)",
        f"stored models: {stored} (ProSIP's independent of n; kernel regression keeps its "
        "database)",
    ]
    return rows, notes


def _ratio(a: Timed, b: Timed, task: str) -> float:
    return a.by_task[task].seconds / b.by_task[task].seconds


def _row(
    task: str, method: str, n_train: int, n: int, timed: Timed, prosip: Timed, n_large: int
) -> Row:
    """A line of the table: ProSIP's against its target (its fit on the large set only), the
    others' against ProSIP's at the same training points."""
    measured = timed.by_task[task]
    if method != "prosip":
        ratio = _ratio(timed, prosip, task)
        return Row(task, method, n_train, n, measured, "-", ratio, "x prosip")
    if task == FIT and n_train != n_large:
        return Row(task, method, n_train, n, measured, "-", None, "")
    target = _TARGETS[task]
    text = f"< {target:g} s" if task == FIT else f"< {target * 1000:g} ms"
    return Row(task, method, n_train, n, measured, text, measured.seconds / target, "of target")


def print_results(rows: list[Row]) -> None:
    header = (
        "task",
        "method",
        "training points",
        "n",
        "seconds",
        "runs",
        "peak memory [MB]",
        "target",
        "ratio",
    )
    cells = [
        (
            r.task,
            r.method,
            f"{r.train_points:,}",
            f"{r.n:,}",
            f"{r.measurement.seconds:.4f}",
            str(r.measurement.runs),
            f"{r.measurement.peak_bytes / 1e6:,.1f}",
            r.target,
            f"{r.ratio:.3g} {r.ratio_of}" if r.ratio is not None else "",
        )
        for r in rows
    ]
    print_table(header, cells, right={2, 3, 4, 5, 6})


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--features",
        type=Path,
        default=Path("results/demo/dataset/features.parquet"),
        help="feature table (Parquet); synthetic data of --points when it does not exist",
    )
    parser.add_argument("--points", type=int, default=202_306, help="synthetic table size")
    parser.add_argument("--trials", type=int, default=45, help="synthetic table's trials (>= 8)")
    parser.add_argument("--small", type=int, default=20_000, help="points of the small set")
    parser.add_argument("--path-points", type=int, default=1_000, help="points of the path")
    parser.add_argument("--repeats", type=int, default=3, help="best of this many timed runs")
    parser.add_argument(
        "--budget", type=float, default=20.0, help="seconds of timed runs per call at most"
    )
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)

    started = time.perf_counter()
    if args.features.is_file():
        large = pd.read_parquet(args.features)
        path = path_from_trial(large, args.path_points)
        source = f"feature table {args.features}"
    else:
        large = synthetic_table(args.points, args.seed, args.trials)
        path = synthetic_path(args.path_points, args.seed)
        source = f"synthetic table, seed {args.seed} ({args.features} does not exist)"
    small = subsample(large, args.small)
    n_series = large["series"].nunique()
    print(f"data: {source}")
    print(
        f"      {len(large):,} points in {n_trials(large)} trials of {n_series} series; small "
        f"set {len(small):,} points (every {round(len(large) / len(small))}th sample, "
        f"{n_trials(small)} trials); path {len(path):,} points"
    )
    print()

    rows, notes = run(large, small, path, args.repeats, args.budget)
    print_results(rows)
    print()
    for note in notes:
        print(note)
    print()
    executable = os.path.relpath(sys.executable)
    executable = executable if not executable.startswith("..") else sys.executable
    command = shlex.join([executable, *sys.argv])
    print(
        f"machine: os.cpu_count() = {os.cpu_count()}, numpy {np.__version__}, pandas "
        f"{pd.__version__}, Python {sys.version.split()[0]}"
    )
    print(f"command: {command}")
    print(
        f"seconds: best of {args.repeats} runs (fewer, see 'runs', when they would exceed "
        f"{args.budget:g} s) after one warm-up run; the warm-up runs under "
        "tracemalloc and gives the peak memory, which counts Python/numpy allocations made "
        "during the call (not BLAS work buffers, not the input table)"
    )
    print(
        f"targets: ProSIP's fit (all sub-models) on ~200k points < {TRAIN_TARGET:g} s "
        f"(2 cores); its generation on a {args.path_points:,}-point path < "
        f"{GENERATE_TARGET * 1000:g} ms, flat in the training-set size; ratio 'of target' = "
        "seconds / target, 'x prosip' = method seconds / ProSIP seconds at the same "
        "training points"
    )
    print(f"total benchmark time: {time.perf_counter() - started:.0f} s")


if __name__ == "__main__":
    main()
