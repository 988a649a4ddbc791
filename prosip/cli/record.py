"""Verbs that record what the workflow did (``workflow/rules/record.smk``): Rerun recordings of
the dataset and of every path, and the report page that a user reads first."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from prosip.cli.common import Verb, add_object, log, naming_file, object_mesh_of
from prosip.errors import ConfigError
from prosip.tables.columns import XI_COLUMNS, pose_columns

if TYPE_CHECKING:
    import pandas as pd

    from prosip.project.description import DatasetDescription
    from prosip.viz.recording_dataset import DemoTrial
    from prosip.viz.report_page import RecordingLink

__all__ = ["VERBS"]

_RAW = ["t", *pose_columns()]
_SEGMENTED = ["t", *pose_columns("tool"), "distance", "contact"]
_FEATURES = ["series", "trial", "t", "s", *pose_columns("eta")]
_MOTION = [
    "s",
    *pose_columns("eta"),
    *pose_columns("tool"),
    *XI_COLUMNS,
    *(f"var_{c}" for c in XI_COLUMNS),
    "w_0",
]
_RUN = ["t", *pose_columns("pad"), "normal_force", "cleaned_area_m2"]
"""The columns each recording reads (the tables' schemas check the rest where present)."""


def _record_dataset_arguments(p: argparse.ArgumentParser) -> None:
    add_object(p)
    p.add_argument("--curvature", required=True, help="the object's curvature (prosip surface)")
    p.add_argument("--features", required=True, help="the dataset (prosip dataset)")
    p.add_argument(
        "--trials",
        nargs="+",
        required=True,
        help="the trials' folders (results/<ds>/demos/<series>/<trial>), each with raw.parquet "
        "and segmented.parquet",
    )
    p.add_argument("--out", required=True, help="the recording (.rrd)")


def cmd_record_dataset(args: argparse.Namespace) -> None:
    import time

    from prosip.io.curvature import read_curvature
    from prosip.io.recording import write_recording
    from prosip.io.tables import read_table
    from prosip.project.description import read_description
    from prosip.tables.schemas import TableKind
    from prosip.viz.recording_dataset import DatasetRecording, dataset_blueprint, record_dataset

    start = time.perf_counter()
    description = read_description(args.dataset)
    mesh = object_mesh_of(args)
    curvature = read_curvature(args.curvature, len(mesh.vertices))
    features = read_table(args.features, TableKind.DATASET, _FEATURES)
    trials = [_trial(Path(folder), features, description) for folder in args.trials]
    dataset = DatasetRecording(description.name, mesh, curvature, trials, description.sponge_size)
    write_recording(
        args.out,
        f"{description.name}/dataset",
        f"{description.name}: dataset",
        dataset_blueprint(sorted({trial.series for trial in trials})),
        lambda stream: record_dataset(stream, dataset),
    )
    _report(args.out, start)


def _trial(folder: Path, features: pd.DataFrame, description: DatasetDescription) -> DemoTrial:
    """A trial's tables from its folder ``.../<series>/<trial>`` and the dataset."""
    from prosip.io.tables import read_table
    from prosip.tables.schemas import TableKind
    from prosip.viz.recording_dataset import DemoTrial

    series, trial = folder.parent.name, folder.name
    rows = features[(features["series"] == series) & (features["trial"] == trial)]
    if rows.empty:
        raise ConfigError(
            f"the dataset has no interaction sample of series {series!r}, trial {trial!r}",
            path=folder,
        )
    raw = read_table(folder / "raw.parquet", TableKind.RAW, _RAW)
    segmented = read_table(folder / "segmented.parquet", TableKind.SEGMENTED, _SEGMENTED)
    with naming_file(folder):
        T_object_tracking, _ = description.calibration(series)
    return DemoTrial(series, trial, raw, segmented, rows.reset_index(drop=True), T_object_tracking)


def _record_path_arguments(p: argparse.ArgumentParser) -> None:
    add_object(p)
    p.add_argument("--motion", required=True, help="the motion table (prosip generate)")
    p.add_argument("--trajectory", required=True, help="the trajectory table (prosip plan)")
    p.add_argument(
        "--simulation", required=True, help="the simulation's steps (prosip simulate --run-out)"
    )
    p.add_argument("--out", required=True, help="the recording (.rrd)")


def cmd_record_path(args: argparse.Namespace) -> None:
    import time

    from prosip.cli.robot import _platform
    from prosip.io.recording import write_recording
    from prosip.io.tables import read_table, read_table_with_meta
    from prosip.project.description import read_description
    from prosip.tables.metadata import ConditionedMeta, RunMeta
    from prosip.tables.schemas import TableKind
    from prosip.viz.recording_motion import submodel_labels
    from prosip.viz.recording_path import PathRecording, path_blueprint, record_path

    start = time.perf_counter()
    description = read_description(args.dataset)
    motion, meta = read_table_with_meta(
        args.motion, TableKind.MOTION, ConditionedMeta.from_json, _MOTION
    )
    trajectory = read_table(args.trajectory, TableKind.TRAJECTORY)
    run, run_meta = read_table_with_meta(args.simulation, TableKind.RUN, RunMeta.from_json, _RUN)
    path = str(motion["path"].iloc[0]) if "path" in motion else Path(args.motion).stem
    recording = PathRecording(
        dataset=description.name,
        obj=args.object,
        path=path,
        mesh=object_mesh_of(args),
        T_robot_object=description.T_robot_object(args.object),
        motion=motion,
        labels=submodel_labels(motion, meta.conditioning.series),
        trajectory=trajectory,
        platform=_platform(description),
        run=run,
        cleaned=(run_meta.cleaned_points, run_meta.cleaned_steps),
        sponge_size=description.sponge_size,
    )
    write_recording(
        args.out,
        f"{description.name}/{args.object}/{path}",
        f"{description.name}: {args.object} / {path}",
        path_blueprint(recording),
        lambda stream: record_path(stream, recording),
    )
    _report(args.out, start)


def _report_page_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--name", required=True, help="the dataset's name (the page's title)")
    p.add_argument(
        "--features",
        nargs="*",
        default=[],
        help="the dataset (its summary), if the run has its own demonstrations",
    )
    p.add_argument("--tables", nargs="*", default=[], help="report tables (.csv), in order")
    p.add_argument("--figures", nargs="*", default=[], help="report figures (.png), in order")
    p.add_argument(
        "--recordings",
        nargs="*",
        default=[],
        help="recordings (.rrd), as the page should name them: relative to the workflow's folder; "
        "a missing one (its path failed) shows as 'no recording'",
    )
    p.add_argument(
        "--pictures",
        nargs="*",
        default=[],
        help="a picture of each path (.../<object>/<path>.png), shown beside its recording; a "
        "missing file shows as 'no picture'",
    )
    p.add_argument(
        "--models-from",
        default="",
        help="where the models came from, when not from this dataset's demonstrations (the "
        "page says so, and what it therefore lacks)",
    )
    p.add_argument("--out", required=True, help="the page (.html)")


def cmd_report_page(args: argparse.Namespace) -> None:

    from prosip.io.atomic import write_atomic
    from prosip.io.csv_tables import read_csv_table
    from prosip.io.tables import read_table
    from prosip.tables.schemas import TableKind
    from prosip.viz.report_page import (
        RecordingLink,
        ReportFigure,
        ReportTable,
        dataset_summary,
        figure_caption,
        report_page,
        table_caption,
    )

    summary = None
    if len(args.features) > 1:
        raise ConfigError(f"--features takes one dataset, got {len(args.features)}")
    if args.features:
        features = read_table(args.features[0], TableKind.DATASET, ["series", "trial", "object"])
        summary = dataset_summary(features)
    tables = [
        ReportTable(
            Path(f).stem,
            *table_caption(Path(f).stem),
            read_csv_table(f, dtype=str, keep_default_na=False),
        )
        for f in args.tables
    ]
    figures = [
        ReportFigure(Path(f).stem, *figure_caption(Path(f).stem), Path(f).read_bytes())
        for f in args.figures
    ]
    pictures = {_path_of(Path(f)): _picture(Path(f)) for f in args.pictures}
    recordings = [_recording_link(f, pictures) for f in args.recordings]
    recorded = {r.path for r in recordings}
    recordings += [
        RecordingLink(_recording_label(Path(obj, f"{path}.png")), "", 0, (obj, path), png)
        for (obj, path), png in pictures.items()
        if (obj, path) not in recorded
    ]
    page = report_page(
        args.name,
        summary,
        tables,
        figures,
        recordings,
        pictures=bool(args.pictures),
        models_from=args.models_from,
    )
    write_atomic(args.out, lambda tmp: tmp.write_text(page, encoding="utf-8"))
    found = sum(png is not None for png in pictures.values())
    log(
        f"{args.out}: {len(tables)} tables, {len(figures)} figures, {len(args.recordings)} "
        f"recordings, {found} of {len(pictures)} pictures"
    )


def _recording_link(file: str, pictures: dict[tuple[str, str], bytes | None]) -> RecordingLink:
    """A recording's entry on the page; a failed path has no recording, and the page says so."""
    from prosip.viz.report_page import RecordingLink

    there = Path(file).is_file()
    path = _path_of(Path(file)) if Path(file).stem != "dataset" else None
    return RecordingLink(
        _recording_label(Path(file)),
        f"rerun {file}" if there else "",
        Path(file).stat().st_size if there else 0,
        path,
        pictures.get(path) if path is not None else None,
    )


def _path_of(file: Path) -> tuple[str, str]:
    """The ``(object, path)`` a file ``.../<object>/<path>.<ext>`` is of."""
    return file.parent.name, file.stem


def _picture(file: Path) -> bytes | None:
    """A path's picture, or None where the file is missing."""
    return file.read_bytes() if file.is_file() else None


def _recording_label(file: Path) -> str:
    """What a recording shows, from its name: the dataset, or ``<object> / <path>``."""
    return "the demonstrations" if file.stem == "dataset" else f"{file.parent.name} / {file.stem}"


def _report(out: str, start: float) -> None:
    import time

    size = Path(out).stat().st_size
    seconds = time.perf_counter() - start
    log(f"{out}: {size / 1e6:.1f} MB in {seconds:.1f} s; open it with `rerun {out}`")


VERBS = (
    Verb(
        "record-dataset",
        "write the Rerun recording of the demonstrations on the training object",
        _record_dataset_arguments,
        cmd_record_dataset,
    ),
    Verb(
        "record-path",
        "write the Rerun recording of a path: motion, robot plan and simulation",
        _record_path_arguments,
        cmd_record_path,
    ),
    Verb(
        "report-page",
        "write the report page (index.html): summary, tables, figures, recordings",
        _report_page_arguments,
        cmd_report_page,
    ),
)
