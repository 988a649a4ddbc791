"""Verbs of paper V-C and VI-B (``workflow/rules/paths.smk``): new surface paths as path tables,
and, in the demo world, the errors of generated motions against the demonstrator's own."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

import numpy as np

from prosip.cli.common import (
    Verb,
    add_settings,
    description_file,
    loaded_object_mesh,
    log,
    made_by,
    naming_file,
    settings,
)
from prosip.errors import ConfigError

if TYPE_CHECKING:
    from prosip.geometry.pressing import Foam
    from prosip.project.description import DatasetDescription

__all__ = ["VERBS"]


def _annotate_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--dataset", required=True, help="dataset.yaml or its folder")
    p.add_argument("--path-file", required=True, help="paths/<object>/<path>.yaml")
    p.add_argument("--out", required=True, help="the path table (.parquet)")
    p.add_argument("--surface", help="the object's curvature file (computed if not given)")
    add_settings(p, "paths", "projection", "surface")


def cmd_annotate(args: argparse.Namespace) -> None:
    from prosip.dataset.annotation import PathsConfig, path_table
    from prosip.dataset.projection import ProjectionConfig
    from prosip.geometry.curvature import SurfaceConfig, principal_curvatures
    from prosip.io.curvature import read_curvature
    from prosip.io.tables import write_table
    from prosip.project.description import read_description
    from prosip.project.pathfile import read_path_spec
    from prosip.project.polylines import path_points
    from prosip.tables.metadata import PathMeta
    from prosip.tables.schemas import TableKind

    paths = settings(args, "paths", PathsConfig)
    projection = settings(args, "projection", ProjectionConfig)
    window = projection.tangent_window
    surface = settings(args, "surface", SurfaceConfig)
    description = read_description(args.dataset)
    spec = read_path_spec(args.path_file)
    if spec.object not in description.objects:
        raise ConfigError(
            f"names object {spec.object!r}, which the dataset does not have "
            f"({', '.join(description.objects)})",
            path=spec.file,
        )
    ridge_radius = surface.fit_radius_m(description.sponge_half_width)
    polyline = path_points(
        spec, description, paths.snap_tolerance, ridge_radius, loaded_object_mesh
    )
    points = polyline.points
    with naming_file(spec.file):
        loaded = loaded_object_mesh(description, spec.object)
        mesh = loaded.mesh
        curvature = (
            read_curvature(args.surface, len(mesh.vertices))
            if args.surface
            else principal_curvatures(mesh, surface, description.sponge_half_width)
        )
        half_width = description.sponge_half_width
        table = path_table(mesh, curvature, points, paths.spacing, window, half_width)
    table.insert(0, "path", spec.name)
    table.insert(0, "object", spec.object)
    table["series"] = spec.series
    snaps = tuple(float(d) for d in polyline.snaps)
    meta = PathMeta(str(spec.file), spec.series, snaps)
    sections = {"paths": paths, "projection": projection}
    inputs = [description_file(args.dataset), args.path_file, loaded.path]
    made = made_by(
        "annotate",
        [*inputs, args.surface] if args.surface else inputs,
        sections if args.surface else {**sections, "surface": surface},
    )
    write_table(table, args.out, meta, kind=TableKind.PATH, provenance=made)
    length = float(np.sum(np.linalg.norm(np.diff(points, axis=0), axis=1)))
    log(f"{spec.file}: {len(table)} points along {length * 1000:.1f} mm")
    if snaps:
        log(
            f"{spec.file}: {len(snaps)} picked points snapped to the surface, "
            f"at most {max(snaps) * 1000:.2f} mm away"
        )


def _evaluate_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--dataset", required=True, help="the demo world's dataset.yaml or folder")
    p.add_argument("--path-file", required=True, help="paths/<object>/<path>.yaml")
    p.add_argument("--path", required=True, help="the annotated path table")
    p.add_argument("--motion", nargs="+", required=True, metavar="METHOD=FILE")
    p.add_argument("--out", required=True, help="the errors of every method (.csv)")
    add_settings(p, "projection")


def _foam(description: DatasetDescription) -> Foam:
    """The demo person's sponge as ``dataset.yaml`` describes it (a world generated before the
    foam was described has the simulated lab's)."""
    from prosip.geometry.pressing import Foam
    from prosip.synth.demonstrator import Lab

    return Foam(description.sponge_size, description.foam_modulus or Lab().foam_modulus)


def cmd_evaluate(args: argparse.Namespace) -> None:
    import pandas as pd

    from prosip.dataset.projection import ProjectionConfig
    from prosip.io.csv_tables import write_csv_table
    from prosip.io.tables import read_table, read_table_with_meta
    from prosip.project.description import read_description
    from prosip.project.pathfile import read_path_spec
    from prosip.synth.demonstrator import true_curvature
    from prosip.synth.policy import SERIES
    from prosip.synth.truth import (
        extrapolation_flags,
        force_errors,
        motion_errors,
        observed_xi,
        person_band_cleaned,
        person_on_path,
    )
    from prosip.tables.columns import XI_COLUMNS
    from prosip.tables.metadata import ConditionedMeta, motion_meta_from_json
    from prosip.tables.schemas import TableKind

    projection = settings(args, "projection", ProjectionConfig)
    description = read_description(args.dataset)
    spec = read_path_spec(args.path_file)
    styles = {s.name: s for s in SERIES}
    if spec.series not in styles:
        raise ConfigError(
            f"series {spec.series!r} has no known truth: only the demo world's series "
            f"({', '.join(styles)}) do",
            path=spec.file,
        )
    methods = [item.partition("=") for item in args.motion]
    path = read_table(args.path, TableKind.PATH)
    mesh = loaded_object_mesh(description, spec.object).mesh
    # The person feels the true surface, not the dataset's estimate of it.
    curvature = true_curvature(mesh, description.sponge_half_width)
    points = path[["eta_px", "eta_py", "eta_pz"]].to_numpy()
    style = styles[spec.series]
    foam = _foam(description)
    person = person_on_path(mesh, curvature, points, style, foam)
    truth, true_force = observed_xi(person, mesh, curvature, points, foam, projection)
    band = person_band_cleaned(person, mesh, points, foam)
    rows = []
    for method, _, file in methods:
        motion, meta = read_table_with_meta(file, TableKind.MOTION, motion_meta_from_json)
        conditioned = meta.conditioning if isinstance(meta, ConditionedMeta) else None
        errors = motion_errors(motion[list(XI_COLUMNS)].to_numpy(), truth, points)
        force = motion["f_n"].to_numpy() if "f_n" in motion else None
        rows.append(
            {
                "object": spec.object,
                "path": spec.name,
                "method": method,
                "heldout": spec.object != description.training_object,
                "curvature": None if conditioned is None else conditioned.curvature,
                "aggregation": None if conditioned is None else conditioned.aggregation,
                "out_of_range": motion["extrapolated"].mean() if "extrapolated" in motion else None,
            }
            | errors
            | force_errors(force, true_force)
            | {"true_sponge_band_cleaned": band}
        )
    table = extrapolation_flags(pd.DataFrame(rows))
    files = [description_file(args.dataset), args.path_file, args.path]
    motions = [file for _, _, file in methods]
    made = made_by("evaluate", [*files, *motions], {"projection": projection})
    write_csv_table(table, args.out, TableKind.EVALUATION, made, "%.6g")
    log(table.to_string(index=False))


VERBS = (
    Verb(
        "annotate",
        "turn a path file into a path table with frames and features",
        _annotate_arguments,
        cmd_annotate,
    ),
    Verb(
        "evaluate",
        "errors of motions on a demo path against the truth",
        _evaluate_arguments,
        cmd_evaluate,
    ),
)
