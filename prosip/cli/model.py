"""Verbs of paper Section V (``workflow/rules/model.smk``): training the sub-models, generating
motions on a path, the baselines, and the leave-one-trial-out comparison."""

from __future__ import annotations

import argparse
import dataclasses
import time
from typing import TYPE_CHECKING

from prosip.cli.common import Verb, add_settings, log, made_by, naming_file, settings

if TYPE_CHECKING:
    import pandas as pd

    from prosip.tables.provenance import Provenance

__all__ = ["VERBS"]


def _train_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--features", required=True, help="the dataset (.parquet)")
    p.add_argument("--series", required=True, help="a series, or 'all' for the combined k = 0")
    p.add_argument(
        "--out", required=True, help="model file (.npz; its -metadata.json sidecar is written)"
    )
    p.add_argument(
        "--time-indexed",
        action="store_true",
        help="train the time-indexed ProMP baseline (the phase as the feature) instead",
    )
    p.add_argument(
        "--curvature",
        choices=["object", "tool"],
        help="the curvature scale, instead of model.curvature (to compare both)",
    )
    add_settings(p, "model")


def cmd_train(args: argparse.Namespace) -> None:
    from prosip.cli.modelfiles import save_submodel
    from prosip.dataset.speed import process_speed
    from prosip.io.tables import read_table
    from prosip.model.baselines import promp_config
    from prosip.model.config import ModelConfig
    from prosip.model.data import training_data
    from prosip.model.prosip import submodel_data, train_submodel
    from prosip.tables.schemas import TableKind

    config = settings(args, "model", ModelConfig)
    if args.curvature is not None:
        config = dataclasses.replace(config, curvature=args.curvature)
    if args.time_indexed:
        config = promp_config(config)
    frame = read_table(args.features, TableKind.DATASET)
    with naming_file(args.features):
        index, subset = submodel_data(training_data(frame, config.feature_map), args.series)
        trials = frame if index == 0 else frame[frame["series"].astype(str) == args.series]
        speed = process_speed(trials)
    start = time.perf_counter()
    sub = train_submodel(subset, index, args.series, config, speed)
    made = made_by(
        "train", [args.features], {"model": config}, series=args.series,
        time_indexed=args.time_indexed,
    )  # fmt: skip
    save_submodel(sub, args.out, made)
    log(
        f"sub-model {index} ({args.series}): {subset.n_trials} trials, {subset.n_points} points, "
        f"{len(sub.history.mle) - 1} MLE + {len(sub.history.map) - 1} MAP iterations, "
        f"log-likelihood {sub.history.mle[-1]:.1f}, {time.perf_counter() - start:.2f} s"
    )


def _condition_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--models", nargs="+", required=True, help="every sub-model file (.npz)")
    p.add_argument("--path", required=True, help="path table (prosip annotate)")
    p.add_argument("--out", required=True, help="the motion (.parquet)")
    p.add_argument(
        "--aggregation",
        choices=["paper", "intent"],
        help="the aggregation, instead of conditioning.aggregation (to compare both)",
    )
    add_settings(p, "conditioning")


def cmd_condition(args: argparse.Namespace) -> None:
    import pandas as pd

    from prosip.cli.modelfiles import load_model
    from prosip.io.tables import read_table_with_meta, write_table
    from prosip.model.aggregation import ConditioningConfig, generate
    from prosip.tables.columns import XI_COLUMNS
    from prosip.tables.metadata import ConditionedMeta, PathMeta
    from prosip.tables.schemas import TableKind
    from prosip.tables.xi import motion_table

    conditioning = settings(args, "conditioning", ConditioningConfig)
    aggregation = args.aggregation or conditioning.aggregation
    model = load_model(args.models)
    path, meta = read_table_with_meta(args.path, TableKind.PATH, PathMeta.from_json)
    series = str(path["series"].iloc[0]) if "series" in path.columns and len(path) else None
    with naming_file(args.path):
        motion = generate(model, path, aggregation=aggregation, series=series)
    k = range(len(model.submodels))
    means = motion.means.transpose(1, 0, 2).reshape(len(path), -1)
    extra = [
        pd.DataFrame(motion.weights, columns=[f"w_{i}" for i in k]),
        pd.DataFrame(means, columns=[f"mean_{i}_{c}" for i in k for c in XI_COLUMNS]),
        pd.DataFrame(motion.in_range, columns=[f"in_range_{i}" for i in k]),
        pd.DataFrame({"extrapolated": motion.extrapolated}),
    ]
    out = motion_table(path, motion.xi, motion.cov, extra)
    outside = float(motion.extrapolated.mean()) if len(path) else 0.0
    used = [sub.name for sub, use in zip(model.submodels, motion.used, strict=True) if use]
    info = ConditionedMeta(
        path_file=meta.path_file,
        series=model.series,
        snap_distances=meta.snap_distances,
        aggregation=aggregation,
        used=tuple(used),
        features=model.config.features,
        curvature=model.config.curvature,
        in_range_fraction=tuple(float(f) for f in motion.in_range.mean(axis=0)),
        extrapolated_fraction=outside,
    )
    made = made_by(
        "condition", [*args.models, args.path], {"conditioning": conditioning},
        aggregation=aggregation,
    )  # fmt: skip
    write_table(out, args.out, info, kind=TableKind.MOTION, provenance=made)
    log(
        f"{args.path}: motion on {len(path)} points from sub-models {', '.join(used)} "
        f"({aggregation} aggregation)"
    )
    if outside > 0.5:
        log(
            f"warning: {outside:.0%} of the path lies outside the training range of every "
            f"sub-model used ({', '.join(used)}): there the motion is the models held at the "
            "edge of what they were trained on, an extrapolation (column 'extrapolated')"
        )


def _predict_kernel_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--features", required=True, help="the dataset (.parquet)")
    p.add_argument("--path", required=True, help="path table with kappa1, kappa2, phi, eta_*")
    p.add_argument("--out", required=True, help="the motion (.parquet)")
    add_settings(p, "model", "evaluation")


def cmd_predict_kernel(args: argparse.Namespace) -> None:
    from prosip.io.tables import read_table, read_table_with_meta, write_table
    from prosip.model.baselines import fit_kernel_regression, predict_kernel_regression
    from prosip.model.config import ModelConfig
    from prosip.model.evaluation import EvaluationConfig
    from prosip.tables.metadata import PathMeta
    from prosip.tables.schemas import TableKind
    from prosip.tables.xi import motion_table

    config = settings(args, "model", ModelConfig)
    evaluation = settings(args, "evaluation", EvaluationConfig)
    kernel = evaluation.kernel
    features = read_table(args.features, TableKind.DATASET)
    path, meta = read_table_with_meta(args.path, TableKind.PATH, PathMeta.from_json)
    model = fit_kernel_regression(features, config.feature_map, kernel)
    prediction = predict_kernel_regression(model, path)
    made = made_by(
        "predict-kernel", [args.features, args.path], {"model": config, "evaluation": evaluation}
    )
    table = motion_table(path, prediction.xi, prediction.cov)
    write_table(table, args.out, meta, kind=TableKind.MOTION, provenance=made)


def _predict_constant_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--features", required=True, help="the dataset (.parquet)")
    p.add_argument("--path", required=True, help="path table (prosip annotate)")
    p.add_argument("--out", required=True, help="the motion (.parquet)")


def cmd_predict_constant(args: argparse.Namespace) -> None:
    from prosip.io.tables import read_table, read_table_with_meta, write_table
    from prosip.model.baselines import fit_constant, predict_constant
    from prosip.tables.metadata import PathMeta
    from prosip.tables.schemas import TableKind
    from prosip.tables.xi import motion_table

    path, meta = read_table_with_meta(args.path, TableKind.PATH, PathMeta.from_json)
    features = read_table(args.features, TableKind.DATASET)
    with naming_file(args.features):
        model = fit_constant(features, str(path["series"].iloc[0]))
    prediction = predict_constant(model, len(path))
    made = made_by("predict-constant", [args.path, args.features])
    table = motion_table(path, prediction.xi, prediction.cov)
    write_table(table, args.out, meta, kind=TableKind.MOTION, provenance=made)


def _evaluate_model_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--features", required=True, help="the dataset (.parquet)")
    p.add_argument(
        "--series",
        help="hold out the trials of this series only and write their rows (one per method and "
        "trial, for report-model-evaluation); without it, every series and the summary",
    )
    p.add_argument("--out", required=True, help="CSV table: per method and series, or per trial")
    add_settings(p, "model", "evaluation")


def cmd_evaluate_model(args: argparse.Namespace) -> None:
    from prosip.io.csv_tables import write_csv_table
    from prosip.io.tables import read_table
    from prosip.model.config import ModelConfig
    from prosip.model.evaluation import EvaluationConfig, leave_one_trial_out
    from prosip.tables.schemas import TableKind

    config = settings(args, "model", ModelConfig)
    evaluation = settings(args, "evaluation", EvaluationConfig)
    frame = read_table(args.features, TableKind.DATASET)
    table = leave_one_trial_out(frame, config, evaluation, series=args.series, progress=True)
    made = made_by(
        "evaluate-model",
        [args.features],
        {"model": config, "evaluation": evaluation},
        series=args.series,
    )
    if args.series is None:
        _write_summary(table, args.out, made)
    else:
        write_csv_table(table, args.out, TableKind.MODEL_EVALUATION, made, "%.17g")


def _report_model_evaluation_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("inputs", nargs="+", help="the per-trial rows of evaluate-model --series")
    p.add_argument("--out", required=True, help="CSV table, a row per method and series")


def cmd_report_model_evaluation(args: argparse.Namespace) -> None:
    import pandas as pd

    from prosip.io.csv_tables import read_csv_table
    from prosip.tables.schemas import TableKind

    columns = ["method", "series", "trial", "n_points", "log_lik", "rmse_xi", "rmse_d", "rmse_q"]
    tables = [
        read_csv_table(
            path, columns, TableKind.MODEL_EVALUATION, dtype={"series": str, "trial": str}
        )
        for path in args.inputs
    ]
    made = made_by(args.verb, args.inputs)
    _write_summary(pd.concat(tables, ignore_index=True), args.out, made)


def _write_summary(table: pd.DataFrame, path: str, made: Provenance) -> None:
    """The per-series summary of leave-one-trial-out rows, to the log and to ``path``."""
    from prosip.io.csv_tables import write_csv_table
    from prosip.model.evaluation import per_series
    from prosip.tables.schemas import TableKind

    summary = per_series(table)
    write_csv_table(summary, path, TableKind.MODEL_SUMMARY, made, "%.6g")
    log(summary.to_string(index=False))


VERBS = (
    Verb(
        "train", "train one sub-model (a series, or 'all' for k = 0)", _train_arguments, cmd_train
    ),
    Verb(
        "condition",
        "generate the tool motion on a path from the sub-models",
        _condition_arguments,
        cmd_condition,
    ),
    Verb(
        "predict-kernel",
        "the kernel-regression baseline's motion on a path",
        _predict_kernel_arguments,
        cmd_predict_kernel,
    ),
    Verb(
        "predict-constant",
        "the constant baseline's motion on a path: its series' mean xi",
        _predict_constant_arguments,
        cmd_predict_constant,
    ),
    Verb(
        "report-model-evaluation",
        "pool the per-series rows of evaluate-model --series into the summary",
        _report_model_evaluation_arguments,
        cmd_report_model_evaluation,
    ),
    Verb(
        "evaluate-model",
        "leave-one-trial-out scores of all methods",
        _evaluate_model_arguments,
        cmd_evaluate_model,
    ),
)
