"""Verbs of paper Section IV (``workflow/rules/dataset.smk``): from tracking exports to the
dataset of features, and the demo world's check against its noise-free reference."""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

from prosip.cli.common import (
    Verb,
    add_object,
    add_settings,
    check_same_mesh,
    log,
    naming_file,
    object_mesh_of,
    settings,
)
from prosip.errors import ConfigError, InputFormatError, MeshError

if TYPE_CHECKING:
    import pandas as pd

    from prosip.dataset.filtering import FilterConfig
    from prosip.dataset.projection import ProjectionConfig
    from prosip.dataset.segmentation import SegmentationConfig
    from prosip.geometry.curvature import Curvature
    from prosip.geometry.mesh import Mesh
    from prosip.project.description import DatasetDescription

__all__ = ["VERBS"]


def _read_tracking_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", help="Motive CSV, QTM 6-DoF TSV or plain CSV export")
    p.add_argument("--out", required=True, help="raw pose table (.parquet)")
    p.add_argument("--rigid-body", help="the body to read (needed when the file has several)")


Meta = dict[str, Any]


def _raw(path: str | Path, rigid_body: str | None) -> tuple[pd.DataFrame, Meta]:
    """The raw pose table of a tracking export and its metadata."""
    from prosip.io.tracking import read_tracking

    raw = read_tracking(path, rigid_body)
    meta = {"rate_hz": raw.attrs["rate_hz"], "rigid_body": raw.attrs["rigid_body"]}
    log(
        f"{path}: {len(raw)} frames of {raw.attrs['rigid_body']!r} at "
        f"{raw.attrs['rate_hz']} Hz, {int((~raw['valid']).sum())} occluded"
    )
    return raw, {**meta, "source": str(path)}


def _filtered(
    raw: pd.DataFrame, meta: Meta, config: FilterConfig, path: str
) -> tuple[pd.DataFrame, Meta]:
    from prosip.dataset.filtering import filter_trajectory

    if "rate_hz" not in meta:
        raise ConfigError("the table does not record its sampling rate (rate_hz)", path=path)
    filtered = filter_trajectory(raw, float(meta["rate_hz"]), config)
    parts = filtered["part"].nunique()
    log(f"{path}: {len(raw)} frames -> {len(filtered)} samples in {parts} part(s)")
    return filtered, {**meta, "rate_hz": config.target_rate_hz}


def _segmented(
    tool: pd.DataFrame, meta: Meta, mesh: Mesh, obj: str, config: SegmentationConfig, path: str
) -> tuple[pd.DataFrame, Meta]:
    from prosip.dataset.segmentation import segment

    segmented = segment(tool, mesh, float(meta["rate_hz"]), config)
    log(
        f"{path}: {int(segmented['contact'].sum())} of {len(segmented)} samples in "
        f"contact, {segmented['phase'].max() + 1} phase(s)"
    )
    return segmented, {**meta, "object": obj, "mesh": mesh.fingerprint}


def _projected(
    segmented: pd.DataFrame, meta: Meta, mesh: Mesh, obj: str, config: ProjectionConfig, path: str
) -> tuple[pd.DataFrame, Meta]:
    from prosip.dataset.projection import project

    check_same_mesh(meta, mesh.fingerprint, path, obj)
    with naming_file(path):
        return project(segmented, mesh, config), meta


def _features(
    projected: pd.DataFrame,
    meta: Meta,
    mesh: Mesh,
    curvature: Curvature,
    description: DatasetDescription,
    names: tuple[str, str, str],
) -> tuple[pd.DataFrame, Meta]:
    """The trial's dataset rows; ``names`` are its series, trial and object."""
    from prosip.dataset.features import dataset_rows, trial_features

    series, trial, obj = names
    features = trial_features(projected, mesh, curvature, description.sponge_half_width)
    return dataset_rows(features, series, trial, obj), meta


def _write(made: tuple[pd.DataFrame, Meta], path: str) -> None:
    """Write a stage's table with its metadata."""
    from prosip.io.tables import write_table

    write_table(made[0], path, made[1])


def cmd_read_tracking(args: argparse.Namespace) -> None:
    _write(_raw(args.file, args.rigid_body), args.out)


def _stage_arguments(p: argparse.ArgumentParser, section: str, mesh: bool) -> None:
    p.add_argument("input", help="the previous stage's table (.parquet)")
    p.add_argument("--out", required=True, help="this stage's table (.parquet)")
    if mesh:
        add_object(p)
    add_settings(p, section)


def cmd_filter(args: argparse.Namespace) -> None:
    from prosip.dataset.filtering import FilterConfig
    from prosip.io.tables import read_table

    config = settings(args, "filter", FilterConfig)
    raw, meta = read_table(args.input, "raw")
    _write(_filtered(raw, meta, config, args.input), args.out)


def _transform_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("input", help="filtered rigid-body table (.parquet)")
    p.add_argument("--dataset", required=True, help="dataset.yaml or its folder")
    p.add_argument("--series", required=True)
    p.add_argument("--out", required=True, help="TCP table in the object frame (.parquet)")


def cmd_transform(args: argparse.Namespace) -> None:
    from prosip.dataset.transform import tool_in_object
    from prosip.io.tables import read_table, write_table
    from prosip.project.description import read_description

    T_object_tracking, T_body_tool = read_description(args.dataset).calibration(args.series)
    filtered, meta = read_table(args.input, "filtered")
    write_table(tool_in_object(filtered, T_object_tracking, T_body_tool), args.out, meta)


def cmd_segment(args: argparse.Namespace) -> None:
    from prosip.dataset.segmentation import SegmentationConfig
    from prosip.io.tables import read_table

    config = settings(args, "segmentation", SegmentationConfig)
    tool, meta = read_table(args.input, "tool")
    mesh = object_mesh_of(args)
    _write(_segmented(tool, meta, mesh, args.object, config, args.input), args.out)


def cmd_project(args: argparse.Namespace) -> None:
    from prosip.dataset.projection import ProjectionConfig
    from prosip.io.tables import read_table

    config = settings(args, "projection", ProjectionConfig)
    segmented, meta = read_table(args.input, "segmented")
    mesh = object_mesh_of(args)
    _write(_projected(segmented, meta, mesh, args.object, config, args.input), args.out)


def _surface_arguments(p: argparse.ArgumentParser) -> None:
    add_object(p)
    p.add_argument("--out", required=True, help="curvature file (.npz)")
    add_settings(p, "surface")


def cmd_surface(args: argparse.Namespace) -> None:
    from prosip.geometry.curvature import SurfaceConfig, principal_curvatures
    from prosip.io.curvature import write_curvature
    from prosip.project.description import read_description
    from prosip.project.objects import object_mesh

    config = settings(args, "surface", SurfaceConfig)
    loaded = object_mesh(read_description(args.dataset), args.object)
    mesh = loaded.mesh
    for line in loaded.report.lines():
        log(f"{loaded.path}: {line}")
    start = time.perf_counter()
    curvature = principal_curvatures(mesh, config)
    lo, hi = curvature.bounds
    if not hi > lo:
        raise MeshError(f"no curvature to normalise by: range [{lo}, {hi}] 1/m", path=loaded.path)
    write_curvature(args.out, curvature, mesh.fingerprint)
    log(
        f"{loaded.path}: {len(mesh.vertices)} vertices and {len(mesh.faces)} faces used, "
        f"curvature in [{lo:.2f}, {hi:.2f}] 1/m ({time.perf_counter() - start:.1f} s)"
    )


def _features_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("input", help="projected table (.parquet)")
    add_object(p)
    p.add_argument("--surface", required=True, help="the object's curvature file")
    p.add_argument("--series", required=True)
    p.add_argument("--trial", required=True)
    p.add_argument("--out", required=True, help="the trial's dataset rows (.parquet)")


def cmd_features(args: argparse.Namespace) -> None:
    from prosip.io.curvature import read_curvature
    from prosip.io.tables import read_table
    from prosip.project.description import read_description

    description = read_description(args.dataset)
    projected, meta = read_table(args.input, "projected")
    mesh = object_mesh_of(args)
    check_same_mesh(meta, mesh.fingerprint, args.input, args.object)
    curvature = read_curvature(args.surface, len(mesh.vertices), mesh.fingerprint)
    names = (args.series, args.trial, args.object)
    _write(_features(projected, meta, mesh, curvature, description, names), args.out)


def _demonstration_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "input", help="a tracking export, or a raw pose table (.parquet: the demo's truth)"
    )
    p.add_argument("--dataset", required=True, help="dataset.yaml or its folder")
    p.add_argument("--series", required=True)
    p.add_argument("--trial", required=True)
    p.add_argument("--surface", required=True, help="the series object's curvature file")
    p.add_argument("--out-dir", required=True, help="the trial's folder of stage tables")
    p.add_argument("--rigid-body", help="the body to read (needed when the export has several)")
    add_settings(p, "filter", "segmentation", "projection")


def cmd_demonstration(args: argparse.Namespace) -> None:
    """Every dataset stage of one trial in one process: the same tables as the stage verbs
    one after the other (raw for an export, filtered, tool, segmented, projected, features),
    each table written as soon as it is made."""
    from prosip.dataset.filtering import FilterConfig
    from prosip.dataset.projection import ProjectionConfig
    from prosip.dataset.segmentation import SegmentationConfig
    from prosip.dataset.transform import tool_in_object
    from prosip.io.curvature import read_curvature
    from prosip.io.tables import read_table, write_table
    from prosip.project.description import read_description
    from prosip.project.objects import object_mesh

    configs = (
        settings(args, "filter", FilterConfig),
        settings(args, "segmentation", SegmentationConfig),
        settings(args, "projection", ProjectionConfig),
    )
    description = read_description(args.dataset)
    T_object_tracking, T_body_tool = description.calibration(args.series)
    obj = description.series[args.series].object
    mesh = object_mesh(description, obj).mesh
    curvature = read_curvature(args.surface, len(mesh.vertices), mesh.fingerprint)
    out = Path(args.out_dir)

    def table(stage: str) -> str:
        return str(out / f"{stage}.parquet")

    if Path(args.input).suffix == ".parquet":
        raw, meta = read_table(args.input, "raw")
    else:
        raw, meta = _raw(args.input, args.rigid_body)
        write_table(raw, table("raw"), meta)
    filtered, meta = _filtered(raw, meta, configs[0], args.input)
    write_table(filtered, table("filtered"), meta)
    tool = tool_in_object(filtered, T_object_tracking, T_body_tool)
    write_table(tool, table("tool"), meta)
    segmented, meta = _segmented(tool, meta, mesh, obj, configs[1], table("tool"))
    write_table(segmented, table("segmented"), meta)
    projected, meta = _projected(segmented, meta, mesh, obj, configs[2], table("segmented"))
    write_table(projected, table("projected"), meta)
    names = (args.series, args.trial, obj)
    rows, meta = _features(projected, meta, mesh, curvature, description, names)
    write_table(rows, table("features"), meta)


def _dataset_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("inputs", nargs="+", help="every trial's dataset rows (.parquet)")
    p.add_argument("--out", required=True, help="the dataset (.parquet)")


def cmd_dataset(args: argparse.Namespace) -> None:
    import pandas as pd

    from prosip.io.tables import read_table, write_table

    tables, seen = [], dict[tuple[str, str], str]()
    for path in args.inputs:
        table, _ = read_table(path, "features")
        for series, trial in table[["series", "trial"]].drop_duplicates().itertuples(index=False):
            if (series, trial) in seen:
                raise InputFormatError(
                    f"holds trial {trial!r} of series {series!r}, which "
                    f"{seen[series, trial]} holds too: each trial goes in once",
                    path=path,
                )
            seen[series, trial] = path
        tables.append(table)
    dataset = pd.concat(tables, ignore_index=True)
    trials = int(dataset.groupby(["series", "trial"]).ngroups)
    write_table(dataset, args.out, {"trials": trials})
    series = dataset["series"].nunique()
    log(f"{args.out}: {len(dataset)} samples, {series} series, {trials} trials")


def _check_reference_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--features", required=True, help="the dataset from the tracking exports")
    p.add_argument("--reference", required=True, help="the dataset from the noise-free poses")
    p.add_argument("--dataset", required=True, help="the demo world's dataset.yaml or folder")
    p.add_argument("--out", required=True, help="the comparison (.json)")
    add_settings(p, "filter")


def cmd_check_reference(args: argparse.Namespace) -> None:
    from prosip.dataset.filtering import FilterConfig
    from prosip.dataset.reference import compare_with_reference, switching_errors
    from prosip.io.atomic import write_atomic
    from prosip.io.tables import read_table
    from prosip.project.description import read_description

    rate = settings(args, "filter", FilterConfig).target_rate_hz
    description = read_description(args.dataset)
    if description.truth is None:
        raise ConfigError("names no truth folder: only the demo world has one", path=args.dataset)
    dataset, _ = read_table(args.features, "features")
    reference, _ = read_table(args.reference, "features")
    truth = {}
    for path in sorted(description.truth.glob("*/*.parquet")):
        _, meta = read_table(path)
        truth[(path.parent.name, path.stem)] = (float(meta["t_touch"]), float(meta["t_leave"]))
    report = {
        **compare_with_reference(dataset, reference),
        **switching_errors(dataset, truth, rate),
    }
    text = json.dumps(report, indent=2)
    write_atomic(args.out, lambda tmp: tmp.write_text(text + "\n"))
    log(text)


VERBS = (
    Verb(
        "read-tracking",
        "read a tracking export into a pose table",
        _read_tracking_arguments,
        cmd_read_tracking,
    ),
    Verb(
        "filter",
        "fill gaps, filter and downsample a pose table",
        lambda p: _stage_arguments(p, "filter", mesh=False),
        cmd_filter,
    ),
    Verb(
        "transform",
        "transform rigid-body poses to TCP poses in the object frame",
        _transform_arguments,
        cmd_transform,
    ),
    Verb(
        "segment",
        "find the interaction phases of a TCP table",
        lambda p: _stage_arguments(p, "segmentation", mesh=True),
        cmd_segment,
    ),
    Verb(
        "project",
        "project the interaction phases onto the surface",
        lambda p: _stage_arguments(p, "projection", mesh=True),
        cmd_project,
    ),
    Verb("surface", "principal curvatures of an object's mesh", _surface_arguments, cmd_surface),
    Verb(
        "features",
        "xi, normalised curvatures and context of a projected trial",
        _features_arguments,
        cmd_features,
    ),
    Verb(
        "demonstration",
        "every dataset stage of one trial in one process (read-tracking to features)",
        _demonstration_arguments,
        cmd_demonstration,
    ),
    Verb("dataset", "collect the trials' features into one table", _dataset_arguments, cmd_dataset),
    Verb(
        "check-reference",
        "compare the dataset with the noise-free reference",
        _check_reference_arguments,
        cmd_check_reference,
    ),
)
