"""Verbs of paper Section IV (``workflow/rules/dataset.smk``): from tracking exports to the
dataset of features, and the demo world's check against its noise-free reference."""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Generic, TypeVar

from prosip.cli.common import (
    Verb,
    add_object,
    add_settings,
    check_same_mesh,
    description_file,
    loaded_object_mesh,
    log,
    made_by,
    naming_file,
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
    from prosip.tables.metadata import ObjectTrialMeta, TableMeta, TrialMeta, WrenchMeta
    from prosip.tables.provenance import Provenance
    from prosip.tables.schemas import TableKind

__all__ = ["VERBS"]


def _read_tracking_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", help="Motive CSV, QTM 6-DoF TSV or plain CSV export")
    p.add_argument("--out", required=True, help="raw pose table (.parquet)")
    p.add_argument("--rigid-body", help="the body to read (needed when the file has several)")


M = TypeVar("M", bound="TableMeta")


@dataclass(frozen=True)
class _Made(Generic[M]):
    """A stage's table, the metadata it passes on, and its provenance."""

    table: pd.DataFrame
    meta: M
    provenance: Provenance

    def write(self, path: str | Path, kind: TableKind) -> None:
        """Write the table as a ``kind`` table, with its metadata and provenance."""
        from prosip.io.tables import write_table

        write_table(self.table, path, self.meta, kind=kind, provenance=self.provenance)


@dataclass(frozen=True)
class _OnObject:
    """The object a stage works on: its name, its mesh, and the two files it comes from
    (dataset.yaml and the mesh file, inputs of the stage's provenance)."""

    name: str
    mesh: Mesh
    files: tuple[Path, Path]


def _on_object(dataset: str, description: DatasetDescription, obj: str) -> _OnObject:
    """Object ``obj`` of ``description``, read from the ``--dataset`` argument ``dataset``."""
    loaded = loaded_object_mesh(description, obj)
    return _OnObject(obj, loaded.mesh, (description_file(dataset), loaded.path))


def _raw(path: str | Path, rigid_body: str | None) -> _Made[TrialMeta]:
    """The raw pose table of a tracking export, its metadata and provenance."""
    from prosip.io.tracking import read_tracking
    from prosip.tables.metadata import TrackedBody, TrialMeta

    raw = read_tracking(path, rigid_body)
    origin = TrackedBody(raw.attrs["rigid_body"], str(path))
    log(
        f"{path}: {len(raw)} frames of {raw.attrs['rigid_body']!r} at "
        f"{raw.attrs['rate_hz']} Hz, {int((~raw['valid']).sum())} occluded"
    )
    made = made_by("read-tracking", [path], rigid_body=rigid_body)
    return _Made(raw, TrialMeta(raw.attrs["rate_hz"], origin), made)


def _filtered(
    raw: pd.DataFrame, meta: TrialMeta, config: FilterConfig, path: str | Path
) -> _Made[TrialMeta]:
    """The filtered table of the raw table read from ``path``."""
    from prosip.dataset.filtering import filter_trajectory

    filtered = filter_trajectory(raw, float(meta.rate_hz), config)
    parts = filtered["part"].nunique()
    log(f"{path}: {len(raw)} frames -> {len(filtered)} samples in {parts} part(s)")
    made = made_by("filter", [path], {"filter": config})
    return _Made(filtered, dataclasses.replace(meta, rate_hz=config.target_rate_hz), made)


def _tool(
    filtered: pd.DataFrame,
    meta: TrialMeta,
    description: DatasetDescription,
    dataset: str,
    series: str,
    path: str | Path,
) -> _Made[TrialMeta]:
    """The TCP in the object frame of the filtered table read from ``path``; ``dataset`` is
    the ``--dataset`` argument ``description`` was read from."""
    from prosip.dataset.transform import tool_in_object

    T_object_tracking, T_body_tool = description.calibration(series)
    tool = tool_in_object(filtered, T_object_tracking, T_body_tool)
    made = made_by("transform", [path, description_file(dataset)], series=series)
    return _Made(tool, meta, made)


def _segmented(
    tool: pd.DataFrame,
    meta: TrialMeta,
    on: _OnObject,
    config: SegmentationConfig,
    path: str | Path,
) -> _Made[ObjectTrialMeta]:
    """The interaction phases of the TCP table read from ``path``."""
    from prosip.dataset.segmentation import segment
    from prosip.tables.metadata import ObjectTrialMeta

    segmented = segment(tool, on.mesh, float(meta.rate_hz), config)
    log(
        f"{path}: {int(segmented['contact'].sum())} of {len(segmented)} samples in "
        f"contact, {segmented['phase'].max() + 1} phase(s)"
    )
    made = made_by("segment", [path, *on.files], {"segmentation": config}, object=on.name)
    return _Made(segmented, ObjectTrialMeta(meta, on.name, on.mesh.fingerprint), made)


def _projected(
    segmented: pd.DataFrame,
    meta: ObjectTrialMeta,
    on: _OnObject,
    config: ProjectionConfig,
    path: str | Path,
) -> _Made[ObjectTrialMeta]:
    """The segmented table read from ``path``, projected onto the surface."""
    from prosip.dataset.projection import project

    check_same_mesh(meta, on.mesh.fingerprint, path, on.name)
    with naming_file(path):
        projected = project(segmented, on.mesh, config)
    made = made_by("project", [path, *on.files], {"projection": config}, object=on.name)
    return _Made(projected, meta, made)


def _wrench(
    segmented: pd.DataFrame,
    meta: ObjectTrialMeta,
    on: _OnObject,
    description: DatasetDescription,
    files: tuple[str | Path, ...],
    config: FilterConfig,
    raw: pd.DataFrame | None,
) -> _Made[WrenchMeta]:
    """The force/torque export ``files[1]`` at the samples of the segmented table read from
    ``files[0]`` (the raw table's path after them, if given): bias removed, clock aligned by
    the samples that ``raw`` (the trial's raw table; None: every sample) did not fill in over
    an occlusion, in the tool frame, low-passed as the poses are (``config``)."""
    from prosip.dataset.forces import align_wrench, tracked
    from prosip.geometry.pressing import Foam
    from prosip.io.forcetorque import read_force_torque
    from prosip.tables.metadata import WrenchMeta

    path, export, *more = files
    if description.T_tool_sensor is None:
        raise ConfigError(
            "tool has no T_tool_sensor: reading a force/torque export needs the sensor's pose "
            "in the TCP frame (tool: T_tool_sensor: {position: [...], quaternion_wxyz: [...]})",
            path=description.root / "dataset.yaml",
        )
    ft = read_force_torque(export)
    foam = Foam(description.sponge_size, description.foam_modulus or 1.0)
    t = segmented["t"].to_numpy(dtype=float)
    trusted = None
    if raw is not None:
        valid = raw["valid"].to_numpy(dtype=bool)
        trusted = tracked(t, raw["t"].to_numpy(dtype=float), valid)
    with naming_file(export):
        table, found = align_wrench(
            ft, segmented, on.mesh, foam, description.T_tool_sensor, config.cutoff_hz, trusted
        )
    log(
        f"{export}: {len(ft)} readings at {ft.attrs['rate_hz']:g} Hz; sensor clock "
        f"{found.clock_offset:+.4f} s from the tracking's (correlation {found.correlation:.4f}), "
        f"foam modulus {found.foam_modulus / 1e3:.1f} kPa as the force and the tracked "
        "compression imply"
    )
    inputs = [path, export, *more, *on.files]
    made = made_by("forces", inputs, {"filter": config}, object=on.name)
    wrench_meta = WrenchMeta(meta, str(export), found.clock_offset, found.bias,
                             found.correlation, found.foam_modulus)  # fmt: skip
    return _Made(table, wrench_meta, made)


def _features(
    projected: pd.DataFrame,
    meta: ObjectTrialMeta,
    on: _OnObject,
    surface: tuple[str | Path, Curvature],
    description: DatasetDescription,
    names: tuple[str, str, str | Path],
    wrench: tuple[str | Path, pd.DataFrame, float] | None = None,
) -> _Made[ObjectTrialMeta]:
    """The trial's dataset rows; ``names`` are its series, its trial and the projected table's
    path; ``surface`` the curvature file and its curvature; ``wrench`` the wrench table's path,
    the table and the clock offset it was aligned by [s] (None: the trial has no force/torque
    export)."""
    from prosip.dataset.features import dataset_rows, trial_features

    series, trial, path = names
    aligned = None if wrench is None else (wrench[1], wrench[2])
    features = trial_features(
        projected, on.mesh, surface[1], description.sponge_half_width, aligned
    )
    rows = dataset_rows(features, series, trial, on.name)
    inputs = [path, *on.files, surface[0], *([] if wrench is None else [wrench[0]])]
    made = made_by("features", inputs, series=series, trial=trial, object=on.name)
    return _Made(rows, meta, made)


def cmd_read_tracking(args: argparse.Namespace) -> None:
    from prosip.tables.schemas import TableKind

    _raw(args.file, args.rigid_body).write(args.out, TableKind.RAW)


def _stage_arguments(p: argparse.ArgumentParser, section: str, mesh: bool) -> None:
    p.add_argument("input", help="the previous stage's table (.parquet)")
    p.add_argument("--out", required=True, help="this stage's table (.parquet)")
    if mesh:
        add_object(p)
    add_settings(p, section)


def cmd_filter(args: argparse.Namespace) -> None:
    from prosip.dataset.filtering import FilterConfig
    from prosip.io.tables import read_table_with_meta
    from prosip.tables.metadata import TrialMeta
    from prosip.tables.schemas import TableKind

    config = settings(args, "filter", FilterConfig)
    raw, meta = read_table_with_meta(args.input, TableKind.RAW, TrialMeta.from_json)
    _filtered(raw, meta, config, args.input).write(args.out, TableKind.FILTERED)


def _transform_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("input", help="filtered rigid-body table (.parquet)")
    p.add_argument("--dataset", required=True, help="dataset.yaml or its folder")
    p.add_argument("--series", required=True)
    p.add_argument("--out", required=True, help="TCP table in the object frame (.parquet)")


def cmd_transform(args: argparse.Namespace) -> None:
    from prosip.io.tables import read_table_with_meta
    from prosip.project.description import read_description
    from prosip.tables.metadata import TrialMeta
    from prosip.tables.schemas import TableKind

    description = read_description(args.dataset)
    description.calibration(args.series)  # a bad series before the table is read
    filtered, meta = read_table_with_meta(args.input, TableKind.FILTERED, TrialMeta.from_json)
    made = _tool(filtered, meta, description, args.dataset, args.series, args.input)
    made.write(args.out, TableKind.TOOL)


def _object_of(args: argparse.Namespace) -> _OnObject:
    """The verb's ``--object`` of its ``--dataset``."""
    from prosip.project.description import read_description

    return _on_object(args.dataset, read_description(args.dataset), args.object)


def cmd_segment(args: argparse.Namespace) -> None:
    from prosip.dataset.segmentation import SegmentationConfig
    from prosip.io.tables import read_table_with_meta
    from prosip.tables.metadata import TrialMeta
    from prosip.tables.schemas import TableKind

    config = settings(args, "segmentation", SegmentationConfig)
    tool, meta = read_table_with_meta(args.input, TableKind.TOOL, TrialMeta.from_json)
    on = _object_of(args)
    _segmented(tool, meta, on, config, args.input).write(args.out, TableKind.SEGMENTED)


def cmd_project(args: argparse.Namespace) -> None:
    from prosip.dataset.projection import ProjectionConfig
    from prosip.io.tables import read_table_with_meta
    from prosip.tables.metadata import ObjectTrialMeta
    from prosip.tables.schemas import TableKind

    config = settings(args, "projection", ProjectionConfig)
    segmented, meta = read_table_with_meta(
        args.input, TableKind.SEGMENTED, ObjectTrialMeta.from_json
    )
    on = _object_of(args)
    _projected(segmented, meta, on, config, args.input).write(args.out, TableKind.PROJECTED)


def _forces_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("input", help="the trial's segmented table (.parquet)")
    p.add_argument("--ft", required=True, help="the trial's force/torque export (.ft.csv)")
    p.add_argument(
        "--raw", help="the trial's raw table: its occluded frames are left out of the alignment"
    )
    p.add_argument("--out", required=True, help="the wrench at every sample (.parquet)")
    add_object(p)
    add_settings(p, "filter")


def cmd_forces(args: argparse.Namespace) -> None:
    from prosip.dataset.filtering import FilterConfig
    from prosip.io.tables import read_table, read_table_with_meta
    from prosip.project.description import read_description
    from prosip.tables.metadata import ObjectTrialMeta
    from prosip.tables.schemas import TableKind

    config = settings(args, "filter", FilterConfig)
    description = read_description(args.dataset)
    segmented, meta = read_table_with_meta(
        args.input, TableKind.SEGMENTED, ObjectTrialMeta.from_json
    )
    raw = None if args.raw is None else read_table(args.raw, TableKind.RAW)
    on = _on_object(args.dataset, description, args.object)
    check_same_mesh(meta, on.mesh.fingerprint, args.input, args.object)
    files = (args.input, args.ft, *([] if args.raw is None else [args.raw]))
    made = _wrench(segmented, meta, on, description, files, config, raw)
    made.write(args.out, TableKind.WRENCH)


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
    description = read_description(args.dataset)
    loaded = object_mesh(description, args.object)
    mesh = loaded.mesh
    for line in loaded.report.lines():
        log(f"{loaded.path}: {line}")
    start = time.perf_counter()
    curvature = principal_curvatures(mesh, config, description.sponge_half_width)
    lo, hi = curvature.bounds
    if not hi > lo:
        raise MeshError(f"no curvature to normalise by: range [{lo}, {hi}] 1/m", path=loaded.path)
    inputs = [description_file(args.dataset), loaded.path]
    made = made_by("surface", inputs, {"surface": config}, object=args.object)
    write_curvature(args.out, curvature, mesh.fingerprint, made)
    log(
        f"{loaded.path}: {len(mesh.vertices)} vertices and {len(mesh.faces)} faces used, "
        f"{_estimated(curvature)} in [{lo:.2f}, {hi:.2f}] 1/m "
        f"({time.perf_counter() - start:.1f} s)"
    )


def _estimated(curvature: Curvature) -> str:
    """How the curvature was estimated, in words."""
    if curvature.radius is None:
        return "curvature at the vertices (libigl)"
    return f"curvature at the sponge's scale (fit radius {curvature.radius * 1e3:g} mm)"


def _features_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("input", help="projected table (.parquet)")
    add_object(p)
    p.add_argument("--surface", required=True, help="the object's curvature file")
    p.add_argument("--series", required=True)
    p.add_argument("--trial", required=True)
    p.add_argument("--out", required=True, help="the trial's dataset rows (.parquet)")
    p.add_argument("--wrench", help="the trial's wrench table (prosip forces), if it has one")


def cmd_features(args: argparse.Namespace) -> None:
    from prosip.io.curvature import read_curvature
    from prosip.io.tables import read_table_with_meta
    from prosip.project.description import read_description
    from prosip.tables.metadata import ObjectTrialMeta
    from prosip.tables.schemas import TableKind

    description = read_description(args.dataset)
    projected, meta = read_table_with_meta(
        args.input, TableKind.PROJECTED, ObjectTrialMeta.from_json
    )
    on = _on_object(args.dataset, description, args.object)
    check_same_mesh(meta, on.mesh.fingerprint, args.input, args.object)
    curvature = read_curvature(args.surface, len(on.mesh.vertices), on.mesh.fingerprint)
    names = (args.series, args.trial, args.input)
    wrench = None
    if args.wrench is not None:
        from prosip.tables.metadata import WrenchMeta

        table, wrench_meta = read_table_with_meta(
            args.wrench, TableKind.WRENCH, WrenchMeta.from_json
        )
        wrench = (args.wrench, table, wrench_meta.clock_offset)
    made = _features(projected, meta, on, (args.surface, curvature), description, names, wrench)
    made.write(args.out, TableKind.FEATURES)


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
    p.add_argument("--ft", help="the trial's force/torque export (.ft.csv), if it has one")
    p.add_argument(
        "--reference",
        metavar="TRUTH",
        help="then the same stages, in the same process, on the demo world's noise-free poses "
        "of the trial (its truth table), into --reference-dir",
    )
    p.add_argument("--reference-dir", help="the folder of the reference's stage tables")
    add_settings(p, "filter", "segmentation", "projection")


@dataclass(frozen=True)
class _Trial:
    """What the stages of every trial of a ``prosip demonstration`` share: its series and
    trial names, the description, the object, the curvature file and its curvature, and the
    stages' settings."""

    series: str
    trial: str
    dataset: str
    description: DatasetDescription
    on: _OnObject
    surface: tuple[str, Curvature]
    configs: tuple[FilterConfig, SegmentationConfig, ProjectionConfig]
    ft: str | None


def cmd_demonstration(args: argparse.Namespace) -> None:
    """Every dataset stage of one trial in one process: the same tables as the stage verbs
    one after the other (raw for an export, filtered, tool, segmented, projected, features),
    each table written as soon as it is made, with the provenance the stage verb would give
    it (each stage's input is the table before it, by its path in ``--out-dir``); with
    ``--reference``, then the same for the trial's noise-free poses."""
    from prosip.dataset.filtering import FilterConfig
    from prosip.dataset.projection import ProjectionConfig
    from prosip.dataset.segmentation import SegmentationConfig
    from prosip.io.curvature import read_curvature
    from prosip.project.description import read_description

    configs = (
        settings(args, "filter", FilterConfig),
        settings(args, "segmentation", SegmentationConfig),
        settings(args, "projection", ProjectionConfig),
    )
    if (args.reference is None) != (args.reference_dir is None):
        raise ConfigError("--reference and --reference-dir go together: give both or neither")
    description = read_description(args.dataset)
    description.calibration(args.series)  # a bad series before anything is written
    on = _on_object(args.dataset, description, description.series[args.series].object)
    curvature = read_curvature(args.surface, len(on.mesh.vertices), on.mesh.fingerprint)
    trial = _Trial(
        args.series, args.trial, args.dataset, description, on, (args.surface, curvature),
        configs, args.ft,
    )  # fmt: skip
    # both raw tables are read before anything is written: a bad one leaves no table behind
    reference = _raw_table(args.reference, None, None) if args.reference else None
    out = Path(args.out_dir)
    _demonstration_stages(trial, _raw_table(args.input, args.rigid_body, out), out)
    if reference is not None:
        _demonstration_stages(trial, reference, Path(args.reference_dir))


def _raw_table(
    source: str | Path, rigid_body: str | None, out: Path | None
) -> tuple[pd.DataFrame, TrialMeta, str | Path]:
    """The raw table of a trial, its metadata and its path: read from ``source`` when it is
    a raw table (.parquet) or no ``out`` is given, else read from the export and written as
    ``out/raw.parquet``."""
    from prosip.io.tables import read_table_with_meta
    from prosip.tables.metadata import TrialMeta
    from prosip.tables.schemas import TableKind

    if Path(source).suffix == ".parquet" or out is None:
        return (*read_table_with_meta(source, TableKind.RAW, TrialMeta.from_json), source)
    made = _raw(source, rigid_body)
    made.write(out / "raw.parquet", TableKind.RAW)
    return made.table, made.meta, out / "raw.parquet"


def _demonstration_stages(
    trial: _Trial, raw_table: tuple[pd.DataFrame, TrialMeta, str | Path], out: Path
) -> None:
    """The stage tables of one trial from its raw table (and its path), into ``out``."""
    from prosip.tables.schemas import TableKind

    def table(kind: TableKind) -> Path:
        return out / f"{kind}.parquet"

    raw, meta, raw_path = raw_table
    filter_config, segmentation_config, projection_config = trial.configs
    posed = _filtered(raw, meta, filter_config, raw_path)
    posed.write(table(TableKind.FILTERED), TableKind.FILTERED)
    posed = _tool(
        posed.table, posed.meta, trial.description, trial.dataset, trial.series,
        table(TableKind.FILTERED),
    )  # fmt: skip
    posed.write(table(TableKind.TOOL), TableKind.TOOL)
    on = _segmented(posed.table, posed.meta, trial.on, segmentation_config, table(TableKind.TOOL))
    on.write(table(TableKind.SEGMENTED), TableKind.SEGMENTED)
    wrench = None
    if trial.ft is not None:
        files = (table(TableKind.SEGMENTED), trial.ft, raw_path)
        made = _wrench(on.table, on.meta, trial.on, trial.description, files, filter_config, raw)
        made.write(table(TableKind.WRENCH), TableKind.WRENCH)
        wrench = (table(TableKind.WRENCH), made.table, made.meta.clock_offset)
    on = _projected(on.table, on.meta, trial.on, projection_config, table(TableKind.SEGMENTED))
    on.write(table(TableKind.PROJECTED), TableKind.PROJECTED)
    names = (trial.series, trial.trial, table(TableKind.PROJECTED))
    on = _features(on.table, on.meta, trial.on, trial.surface, trial.description, names, wrench)
    on.write(table(TableKind.FEATURES), TableKind.FEATURES)


def _dataset_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("inputs", nargs="+", help="every trial's dataset rows (.parquet)")
    p.add_argument("--out", required=True, help="the dataset (.parquet)")
    p.add_argument(
        "--by-trial",
        metavar="FOLDER",
        help="the dataset as well as a hive-partitioned Parquet dataset, "
        "FOLDER/series=<series>/trial=<trial>/part-0.parquet (replaced whole)",
    )


def cmd_dataset(args: argparse.Namespace) -> None:
    import numpy as np
    import pandas as pd

    from prosip.io.partitions import write_partitioned
    from prosip.io.tables import read_table, write_table
    from prosip.tables.metadata import DatasetMeta
    from prosip.tables.schemas import TableKind

    tables, seen = [], dict[tuple[str, str], str]()
    for path in args.inputs:
        table = read_table(path, TableKind.FEATURES)
        for series, trial in table[["series", "trial"]].drop_duplicates().itertuples(index=False):
            if (series, trial) in seen:
                raise InputFormatError(
                    f"holds trial {trial!r} of series {series!r}, which "
                    f"{seen[series, trial]} holds too: each trial goes in once",
                    path=path,
                )
            seen[series, trial] = path
        tables.append(table)
    _check_forces(tables, args.inputs)
    dataset = pd.concat(tables, ignore_index=True)
    trials = int(dataset.groupby(["series", "trial"]).ngroups)
    meta = DatasetMeta(trials)
    write_table(
        dataset, args.out, meta, kind=TableKind.DATASET, provenance=made_by("dataset", args.inputs)
    )
    if args.by_trial:
        files = write_partitioned(
            dataset, args.by_trial, ("series", "trial"), TableKind.DATASET, DatasetMeta(1),
            lambda key: made_by("dataset", [seen[(key[0], key[1])]]),
        )  # fmt: skip
        log(f"{args.by_trial}: {len(files)} partitions (series=.../trial=...)")
    series = dataset["series"].nunique()
    log(f"{args.out}: {len(dataset)} samples, {series} series, {trials} trials")
    if "f_n" in dataset:
        pressed = dataset["f_n"].to_numpy()
        log(
            f"normal force {np.median(pressed):.1f} N median, {np.percentile(pressed, 5):.1f}-"
            f"{np.percentile(pressed, 95):.1f} N (5-95 %), from the force/torque exports"
        )
    else:
        log("no force/torque exports (demos/<series>/<trial>.ft.csv): the dataset has no force")


def _check_forces(tables: list[pd.DataFrame], paths: list[str]) -> None:
    """Refuse trials with a force and trials without in one dataset: the model learns the
    force from every trial or from none."""
    with_force = [path for table, path in zip(tables, paths, strict=True) if "f_n" in table]
    if with_force and len(with_force) < len(paths):
        without = next(p for t, p in zip(tables, paths, strict=True) if "f_n" not in t)
        raise InputFormatError(
            f"has no force (f_n), while {len(with_force)} of the {len(paths)} trials do (e.g. "
            f"{with_force[0]}): give every trial its force/torque export, or none",
            path=without,
        )


def _check_reference_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--features", required=True, help="the dataset from the tracking exports")
    p.add_argument("--reference", required=True, help="the dataset from the noise-free poses")
    p.add_argument("--dataset", required=True, help="the demo world's dataset.yaml or folder")
    p.add_argument("--out", required=True, help="the comparison (.json)")
    add_settings(p, "filter")


def cmd_check_reference(args: argparse.Namespace) -> None:
    from prosip.dataset.filtering import FilterConfig
    from prosip.dataset.reference import compare_with_reference, force_errors, switching_errors
    from prosip.io.jsonfile import write_json
    from prosip.io.tables import read_table, read_table_with_meta
    from prosip.project.description import read_description
    from prosip.tables.metadata import ContactTimes, TrialMeta
    from prosip.tables.schemas import TableKind

    config = settings(args, "filter", FilterConfig)
    description = read_description(args.dataset)
    if description.truth is None:
        raise ConfigError("names no truth folder: only the demo world has one", path=args.dataset)
    dataset = read_table(args.features, TableKind.DATASET)
    reference = read_table(args.reference, TableKind.DATASET)
    truth, forces = {}, {}
    truth_files = sorted(description.truth.glob("*/*.parquet"))
    for path in truth_files:
        table, meta = read_table_with_meta(path, TableKind.TRUTH, TrialMeta.from_json)
        if not isinstance(meta.origin, ContactTimes):
            raise InputFormatError("is not a demo truth table: it names a rigid body", path=path)
        key = (path.parent.name, path.stem)
        truth[key] = (meta.origin.t_touch, meta.origin.t_leave)
        if meta.origin.ft_clock_offset is not None and "f_n" in table:
            forces[key] = (meta.origin.ft_clock_offset, table)
    report = {
        **compare_with_reference(dataset, reference),
        **switching_errors(dataset, truth, config.target_rate_hz),
    }
    if "f_n" in dataset and forces:
        report |= force_errors(dataset, forces)
    inputs = [args.features, args.reference, description_file(args.dataset), *truth_files]
    made = made_by("check-reference", inputs, {"filter": config})
    write_json(args.out, report, indent=2, provenance=made)
    log(json.dumps(report, indent=2))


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
    Verb(
        "forces",
        "a force/torque export at a segmented trial's samples: bias, clock, tool frame",
        _forces_arguments,
        cmd_forces,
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
