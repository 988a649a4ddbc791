"""Verbs of paper Section V (``workflow/rules/model.smk``): training the sub-models, generating
a method's motion on a path (:mod:`prosip.model.methods`: ProSIP, its variants and the
baselines), and the leave-one-trial-out comparison."""

from __future__ import annotations

import argparse
import dataclasses
import time
from typing import TYPE_CHECKING

from prosip.cli.common import (
    SETTINGS_OPTION,
    Verb,
    add_settings,
    log,
    made_by,
    naming_file,
    settings,
    settings_json,
)
from prosip.errors import ConfigError

if TYPE_CHECKING:
    import pandas as pd

    from prosip.model.methods import Method, MethodSettings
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
    from prosip.dataset.speed import process_speed
    from prosip.io.tables import read_table
    from prosip.model.baselines import promp_config
    from prosip.model.config import ModelConfig
    from prosip.model.data import training_data
    from prosip.model.prosip import submodel_data, train_submodel
    from prosip.model.record import save_submodel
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


def _generate_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--method", required=True, metavar="NAME", help="the method (listed below, with -h)"
    )
    p.add_argument("--path", required=True, help="path table (prosip annotate)")
    p.add_argument("--out", required=True, help="the motion (.parquet)")
    p.add_argument(
        "--models", nargs="+", help="every sub-model file (.npz), for a method of prosip train"
    )
    p.add_argument("--features", help="the dataset (.parquet), for a method fitted on it")
    add_settings(p, "conditioning", "model", "evaluation")
    p.formatter_class = _ListsMethods
    p.epilog = _METHODS_HEADING


_METHODS_HEADING = "methods (what they are generated from; their --settings sections):"


class _ListsMethods(argparse.RawDescriptionHelpFormatter):
    """Help whose epilog lists the registered methods. They are imported only when the help is
    shown: the registry imports the model's libraries, which every other command would pay for
    when the parser is built."""

    def _fill_text(self, text: str, width: int, indent: str) -> str:
        if text == _METHODS_HEADING:
            text = "\n".join([_METHODS_HEADING, *_method_lines()])
        return super()._fill_text(text, width, indent)


def _method_lines() -> list[str]:
    from prosip.model.methods import METHODS

    lines = []
    for method in METHODS.values():
        takes = ", ".join(method.sections) or "none"
        lines += [
            f"  {method.name}: {method.help}",
            f"      from {method.trained_from.describe()}; settings: {takes}",
        ]
    return lines


def cmd_generate(args: argparse.Namespace) -> None:
    from prosip.io.tables import read_table, read_table_with_meta, write_table
    from prosip.model.methods import method_named
    from prosip.tables.metadata import ConditionedMeta, PathMeta
    from prosip.tables.schemas import TableKind
    from prosip.tables.xi import motion_table

    method = method_named(args.method)
    from_models = _from_models(args, method)
    method_settings = _method_settings(args, method)
    path, meta = read_table_with_meta(args.path, TableKind.PATH, PathMeta.from_json)
    if from_models:
        generator = method.load(args.models, method_settings)
        inputs = [*args.models, args.path]
    else:
        features = read_table(args.features, TableKind.DATASET)
        with naming_file(args.features):
            generator = method.fit(features, method_settings)
        inputs = [args.features, args.path]
    with naming_file(args.path):
        motion = generator.generate(path)
    table = motion_table(path, motion.xi, motion.cov, motion.columns)
    made = made_by("generate", inputs, method_settings.of(method.sections), method=method.name)
    info = meta if motion.conditioning is None else ConditionedMeta.on(meta, motion.conditioning)
    write_table(table, args.out, info, kind=TableKind.MOTION, provenance=made)
    log(f"{args.path}: {method.name} motion on {len(path)} points from {motion.described}")
    for warning in motion.warnings:
        log(f"warning: {warning}")


def _from_models(args: argparse.Namespace, method: Method) -> bool:
    """Whether the method is generated from ``--models`` (else from ``--features``).

    Raises:
        ConfigError: the one it needs is missing, or the other is given.
    """
    from prosip.model.methods import SubModelFiles

    from_models = isinstance(method.trained_from, SubModelFiles)
    needed, other = ("--models", "--features") if from_models else ("--features", "--models")
    given = {"--models": bool(args.models), "--features": args.features is not None}
    source = f"method {method.name!r} is generated from {method.trained_from.describe()}"
    if not given[needed]:
        raise ConfigError(f"{source}: give {needed}")
    if given[other]:
        raise ConfigError(f"{source}, not from {other}: leave {other} out")
    return from_models


def _method_settings(args: argparse.Namespace, method: Method) -> MethodSettings:
    """The settings of the method's sections from ``--settings``; the others keep defaults.

    Raises:
        ConfigError: ``--settings`` has a section the method does not take, or a bad value.
    """
    from prosip.model.methods import MethodSettings

    args.settings_sections = method.sections
    with naming_file(SETTINGS_OPTION):
        return MethodSettings.from_sections(settings_json(args, f"method {method.name!r}"))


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
    from prosip.model.evaluation import EvaluationConfig
    from prosip.model.held_out import leave_one_trial_out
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
        "generate",
        "a method's tool motion on a path (ProSIP, its variants, the baselines)",
        _generate_arguments,
        cmd_generate,
    ),
    Verb(
        "report-model-evaluation",
        "pool the per-series rows of evaluate-model --series into the summary",
        _report_model_evaluation_arguments,
        cmd_report_model_evaluation,
    ),
    Verb(
        "evaluate-model",
        "leave-one-trial-out scores of every method scored held out",
        _evaluate_model_arguments,
        cmd_evaluate_model,
    ),
)
