"""Training and generation cost of the ProSIP model against its two baselines.

Measures, on one feature table of about 200k points in 45 trials of 4 series:

1. ProSIP training: ``train`` of all N + 1 = 5 sub-models (target < 5 s);
2. ProSIP generation: ``generate`` on a 1,000-point path for models trained on about 20k
   points (every 10th sample of every trial) and on all 200k (target < 50 ms each; the time
   must not grow with the training set, so their ratio is printed);
3. the time-indexed ProMP baseline: ``fit_promp`` on the same 200k points;
4. the kernel-regression baseline: ``fit_kernel_regression`` and
   ``predict_kernel_regression`` on the same 20k / 200k points and path, against ProSIP's
   training and generation time.

Data: the Parquet feature table given by ``--features`` when that file exists (the demo
world's dataset), else a seeded synthetic table of the same size (``synthetic_table``). The
time ``t`` need not start at zero per trial: the phase feature subtracts each trial's first
time itself. The path is drawn from the same edges as the training data.

Each call is run once under ``tracemalloc`` (warm-up and peak memory), then timed best of
``--repeats`` without tracing (fewer when they would take more than ``--budget`` seconds).
Nothing is asserted: the script only prints.

Run from the repository root::

    .venv/bin/python benchmarks/bench_model.py [--features results/demo/dataset/features.parquet]
        [--points 200000] [--small 20000] [--path-points 1000] [--repeats 3] [--seed 0]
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

from prosip.model.aggregation import generate
from prosip.model.baselines import fit_kernel_regression, fit_promp, predict_kernel_regression
from prosip.model.config import ModelConfig
from prosip.model.data import Y_COLUMNS
from prosip.model.prosip import ProSIPModel, train

FloatArray = NDArray[np.float64]
T = TypeVar("T")

TRAIN_TARGET = 5.0
"""Seconds to train all N + 1 sub-models on ~200k points (2-core machine)."""
GENERATE_TARGET = 0.050
"""Seconds to generate a motion on a 1,000-point path, whatever the training-set size."""

N_SERIES = 4
N_TRIALS = 45
SAMPLE_RATE = 100.0  # Hz of the synthetic demonstrations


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


def synthetic_table(n_points: int, seed: int) -> pd.DataFrame:
    """A feature table of ``N_TRIALS`` trials in ``N_SERIES`` series, ~n_points in total.

    Each trial follows its series' edge with its own speed profile and length (+-10 %), and
    xi = policy(mean curvature) + a per-trial offset and gain + a slow per-trial drift +
    per-sample noise; phi is a smooth function of the curvature plus noise.
    """
    rng = np.random.default_rng(seed)
    per_trial = n_points / N_TRIALS
    tables = []
    for j in range(N_TRIALS):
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
        tables.append(table)
    return pd.concat(tables, ignore_index=True)


def synthetic_path(n_points: int, seed: int) -> pd.DataFrame:
    """A path along the edge of series 1: kappa1, kappa2, s and a noisy policy phi."""
    rng = np.random.default_rng(seed + 1)
    s = np.linspace(0.0, 1.0, n_points)
    kappa = edge_curvatures(s, 0)
    phi = policy(kappa.mean(axis=1), 0)[:, -1] + rng.normal(0.0, 0.004, n_points)
    return pd.DataFrame({"kappa1": kappa[:, 0], "kappa2": kappa[:, 1], "phi": phi, "s": s})


# --- real data -----------------------------------------------------------------------------


def path_from_trial(frame: pd.DataFrame, n_points: int) -> pd.DataFrame:
    """A path of n_points resampled (linear in the sample index) from the longest trial."""
    sizes = frame.groupby(["series", "trial"], sort=True).size()
    series, trial = cast(tuple[object, object], sizes.idxmax())
    rows = frame[(frame["series"] == series) & (frame["trial"] == trial)]
    rows = rows.sort_values("sample") if "sample" in rows.columns else rows
    index = np.linspace(0.0, len(rows) - 1.0, n_points)
    columns = {
        c: np.interp(index, np.arange(len(rows)), rows[c].to_numpy(dtype=float))
        for c in ("kappa1", "kappa2", "phi")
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


def run(
    large: pd.DataFrame, small: pd.DataFrame, path: pd.DataFrame, repeats: int, budget: float
) -> tuple[list[Row], list[str]]:
    config = ModelConfig()
    n_large, n_small, n_path = len(large), len(small), len(path)
    rows: list[Row] = []

    train_large, model_large = measure(repeats, budget, lambda: train(large, config))
    train_small, model_small = measure(repeats, budget, lambda: train(small, config))
    k = len(model_large.submodels)
    rows.append(
        Row(
            "1 training",
            f"ProSIP train ({k} sub-models)",
            n_large,
            n_large,
            train_large,
            f"< {TRAIN_TARGET:g} s",
            train_large.seconds / TRAIN_TARGET,
            "of target",
        )
    )

    gen: dict[int, Measurement] = {}
    for n_train, model in ((n_small, model_small), (n_large, model_large)):
        gen[n_train], _ = measure(repeats, budget, functools.partial(generate, model, path))
        rows.append(
            Row(
                "2 generation",
                "ProSIP generate",
                n_train,
                n_path,
                gen[n_train],
                f"< {GENERATE_TARGET * 1000:g} ms",
                gen[n_train].seconds / GENERATE_TARGET,
                "of target",
            )
        )

    promp, _ = measure(repeats, budget, lambda: fit_promp(large, config))
    rows.append(
        Row(
            "3 ProMP",
            f"fit_promp ({k} sub-models, phase)",
            n_large,
            n_large,
            promp,
            "-",
            promp.seconds / train_large.seconds,
            "x ProSIP train",
        )
    )

    kr_bytes: dict[int, int] = {}
    for n_train, frame, prosip_train in (
        (n_small, small, train_small),
        (n_large, large, train_large),
    ):
        fit, kr = measure(repeats, budget, functools.partial(fit_kernel_regression, frame, "mean"))
        kr_bytes[n_train] = kr.inputs.nbytes + kr.outputs.nbytes
        predict, _ = measure(
            repeats, budget, functools.partial(predict_kernel_regression, kr, path)
        )
        rows += [
            Row(
                "4 kernel regr.",
                "fit_kernel_regression",
                n_train,
                n_train,
                fit,
                "-",
                fit.seconds / prosip_train.seconds,
                "x ProSIP train",
            ),
            Row(
                "4 kernel regr.",
                "predict_kernel_regression",
                n_train,
                n_path,
                predict,
                "-",
                predict.seconds / gen[n_train].seconds,
                "x ProSIP generate",
            ),
        ]

    growth = gen[n_large].seconds / gen[n_small].seconds
    kr_growth = rows[-1].measurement.seconds / rows[-3].measurement.seconds
    notes = [
        f"generation time, {n_large:,} / {n_small:,} training points: ProSIP {growth:.2f}x, "
        f"kernel regression {kr_growth:.2f}x (training points grew {n_large / n_small:.1f}x)",
        f"stored model: ProSIP {model_bytes(model_large) / 1e3:.1f} kB ({k} sub-models, "
        f"independent of n); kernel regression keeps its database: "
        + ", ".join(f"{b / 1e6:.1f} MB at {n:,} points" for n, b in kr_bytes.items()),
        f"ProSIP training on {n_small:,} points: {train_small.seconds:.3f} s, "
        f"peak {train_small.peak_bytes / 1e6:.1f} MB",
    ]
    return rows, notes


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
        large = synthetic_table(args.points, args.seed)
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
        f"targets: ProSIP train of all sub-models on ~200k points < {TRAIN_TARGET:g} s "
        f"(2 cores); ProSIP generate on a {args.path_points:,}-point path < "
        f"{GENERATE_TARGET * 1000:g} ms, flat in the training-set size; ratio 'of target' = "
        "seconds / target, 'x ProSIP ...' = method seconds / ProSIP seconds at the same "
        "training points"
    )
    print(f"total benchmark time: {time.perf_counter() - started:.0f} s")


if __name__ == "__main__":
    main()
