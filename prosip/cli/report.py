"""Verbs that collect results into the report (``workflow/rules/report.smk``): the tables of all
paths and the figures."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from prosip.cli.common import Verb, log, made_by
from prosip.errors import ConfigError, InputFormatError
from prosip.tables.provenance import PROVENANCE_KEY

if TYPE_CHECKING:
    import pandas as pd

    from prosip.tables.schemas import TableKind

__all__ = ["VERBS"]

_RUN_KEYS = ("object", "path", "trajectory", "limit_ratios", "out_of_range", PROVENANCE_KEY)
"""What a validation record (``prosip simulate``) holds besides the metrics: which run it is,
and what made it."""


def _table_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("inputs", nargs="+", help="one result file per path")
    p.add_argument("--out", required=True, help="the table (.csv)")
    p.add_argument("--markdown", required=True, help="the same table as Markdown (.md)")


def _write_report(
    table: pd.DataFrame, args: argparse.Namespace, kind: TableKind, markdown: str | None = None
) -> None:
    """A report table of ``kind`` to ``args.out`` (CSV, its schema and provenance in its
    sidecar) and ``args.markdown`` (the table itself unless ``markdown`` is given, and a line
    on what made it), and the markdown to the log."""
    from prosip.io.atomic import write_atomic
    from prosip.io.csv_tables import write_csv_table
    from prosip.io.sidecar import sidecar_path

    made = made_by(args.verb, args.inputs)
    write_csv_table(table, args.out, kind, made, "%.4g")
    text = _markdown(table) if markdown is None else markdown
    commit = f", commit {made.git_commit[:12]}" if made.git_commit else ""
    footer = (
        f"Made by `prosip {made.stage}` (prosip {made.prosip_version}{commit}) from "
        f"{len(made.inputs)} files and {len(made.sources)} sources, settings SHA-256 "
        f"{made.settings_sha256[:16]}; the columns' units and the whole provenance are in "
        f"`{sidecar_path(args.out).name}` (`prosip info {args.out}`)."
    )
    write_atomic(args.markdown, lambda tmp: tmp.write_text(f"{text}\n\n{footer}\n", "utf-8"))
    log(text)


def _markdown(table: pd.DataFrame) -> str:
    return str(table.to_markdown(index=False, floatfmt=".3g"))


def cmd_report_generalization(args: argparse.Namespace) -> None:
    import pandas as pd

    from prosip.io.csv_tables import read_csv_table
    from prosip.tables.schemas import TableKind

    columns = ["object", "path", "method", "extrapolated"]
    tables = [read_csv_table(f, columns, TableKind.EVALUATION) for f in args.inputs]
    table = pd.concat(tables, ignore_index=True)
    inside, outside = table[~table["extrapolated"]], table[table["extrapolated"]]
    markdown = (
        "Paths within the training range of the default ProSIP motion's sub-models:\n\n"
        + _markdown(inside.drop(columns="extrapolated"))
        + "\n\nPaths mostly outside it, where every motion is an extrapolation and no method "
        "can know the truth (reported apart):\n\n"
        + (_markdown(outside.drop(columns="extrapolated")) if len(outside) else "none")
    )
    _write_report(table, args, TableKind.EVALUATION, markdown)


def _validation_arguments(p: argparse.ArgumentParser) -> None:
    _table_arguments(p)
    p.add_argument(
        "--truth",
        nargs="*",
        default=[],
        help="the paths' evaluations (prosip evaluate, the demo world's): the person's own "
        "force on each path, and the band their sponge cleans, beside the robot's",
    )


def cmd_report_validation(args: argparse.Namespace) -> None:
    import pandas as pd

    from prosip.io.csv_tables import read_csv_table
    from prosip.io.jsonfile import read_json
    from prosip.sim.metrics import metrics_from_record
    from prosip.sim.report import validation_row
    from prosip.tables.schemas import TableKind

    person: dict[tuple[str, str], tuple[float, float]] = {}
    columns = ["object", "path", "true_force_mean_n", "true_sponge_band_cleaned"]
    for file in args.truth:
        truth = read_csv_table(file, columns, TableKind.EVALUATION)
        person |= {
            (str(o), str(p)): (float(f), float(b))
            for o, p, f, b in truth[columns].itertuples(index=False)
        }
    rows = []
    for file in args.inputs:
        record = read_json(file)
        if not isinstance(record, dict):
            raise InputFormatError("not a validation record: the JSON is not an object", path=file)
        if "failure" in record:
            rows.append(_failure_row(record, file))
            continue
        run = {key: record.pop(key, None) for key in _RUN_KEYS}
        metrics = metrics_from_record(record, file)
        rows.append(
            validation_row(
                metrics,
                run["object"],
                run["path"],
                run["limit_ratios"],
                run["out_of_range"],
                *person.get((str(run["object"]), str(run["path"])), (None, None)),
            )
        )
    table = pd.DataFrame(rows)
    table.insert(2, "failure", table.pop("failure").fillna("") if "failure" in table else "")
    _write_report(table, args, TableKind.VALIDATION)


def _failure_row(record: dict[str, object], file: str) -> dict[str, object]:
    """The validation table's row of a path whose robot stages failed (``prosip batch
    --failure-record``): its names and its error, no measures."""
    names = {key: record.get(key) for key in ("object", "path", "failure")}
    if not all(isinstance(value, str) and value for value in names.values()):
        raise InputFormatError(
            "not a failure record: it needs the object, the path and the failure as text",
            path=file,
        )
    return {**names, "shortfall": ""}


def _summary_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("validation", help="report/validation.csv (prosip report-validation)")


def cmd_summary(args: argparse.Namespace) -> None:
    import numpy as np
    import pandas as pd

    from prosip.io.csv_tables import read_csv_table
    from prosip.tables.schemas import TableKind

    table = read_csv_table(
        args.validation,
        ["object", "path", "shortfall"],
        TableKind.VALIDATION,
        keep_default_na=False,
    )
    failed = table["failure"] != "" if "failure" in table else pd.Series(False, table.index)
    missed = table[(table["shortfall"] != "") & ~failed]
    failures = f"; {failed.sum()} failed (below)" if failed.any() else ""
    print(
        f"{len(table) - len(missed) - failed.sum()} of {len(table)} simulated paths meet every "
        f"target{failures} ({args.validation})"
    )
    fractions = (
        pd.to_numeric(table["out_of_range"], errors="coerce").to_numpy(dtype=float)
        if "out_of_range" in table
        else np.full(len(table), np.nan)
    )
    for (_, row), fraction in zip(table.iterrows(), fractions, strict=True):
        where = f"  {row['object']}/{row['path']}:"
        extrapolated = "" if np.isnan(fraction) else f" {fraction:.0%} outside the training range"
        shortfall = f"; missed: {row['shortfall']}" if row["shortfall"] else ""
        failure = f" failed: {row['failure']}" if row.get("failure") else ""
        print(where + (failure or extrapolated or " -") + shortfall)


def _figure_dataset_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("features", help="the dataset (.parquet)")
    p.add_argument("--out", required=True, help="the figure (.png)")


def cmd_figure_dataset(args: argparse.Namespace) -> None:
    from prosip.io.atomic import write_atomic
    from prosip.io.tables import read_table
    from prosip.tables.schemas import TableKind
    from prosip.viz.dataset_figure import dataset_figure

    columns = ["series", "trial", "s", "d_z", "q_z", "kappa1", "kappa2", "eta_px", "eta_py"]
    dataset = read_table(args.features, TableKind.DATASET, [*columns, "eta_pz"])
    figure = dataset_figure(dataset)
    write_atomic(args.out, lambda tmp: figure.savefig(tmp, dpi=110))


def _figure_motions_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--motions", nargs="+", required=True, help="motion tables (.parquet)")
    p.add_argument("--labels", nargs="+", required=True, help="one label per motion")
    p.add_argument("--xi-out", required=True, help="xi along s (.png)")
    p.add_argument("--weights-out", required=True, help="sub-model weights along s (.png)")


def cmd_figure_motions(args: argparse.Namespace) -> None:
    from prosip.io.atomic import write_atomic
    from prosip.io.tables import read_table
    from prosip.tables.schemas import TableKind
    from prosip.viz.motion_figures import weights_figure, xi_figure

    if len(args.labels) != len(args.motions):
        raise ConfigError(f"{len(args.motions)} motions but {len(args.labels)} labels")
    motions = {
        label: read_table(f, TableKind.MOTION, ["w_0"])
        for label, f in zip(args.labels, args.motions, strict=True)
    }
    xi, weights = xi_figure(motions), weights_figure(motions)
    write_atomic(args.xi_out, lambda tmp: xi.savefig(tmp, dpi=110))
    write_atomic(args.weights_out, lambda tmp: weights.savefig(tmp, dpi=110))


VERBS = (
    Verb(
        "report-generalization",
        "one table of all evaluations",
        _table_arguments,
        cmd_report_generalization,
    ),
    Verb(
        "report-validation",
        "one table of all validation runs",
        _validation_arguments,
        cmd_report_validation,
    ),
    Verb(
        "summary",
        "print what the validation found: the paths that met every target, each path's share "
        "outside the training range, what was missed",
        _summary_arguments,
        cmd_summary,
    ),
    Verb(
        "figure-dataset",
        "draw the dataset's contact paths and poses",
        _figure_dataset_arguments,
        cmd_figure_dataset,
    ),
    Verb(
        "figure-motions",
        "draw xi and the sub-model weights along s",
        _figure_motions_arguments,
        cmd_figure_motions,
    ),
)
