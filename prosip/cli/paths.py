"""Verbs of paper V-C and VI-B (``workflow/rules/paths.smk``): new surface paths as path tables,
and, in the demo world, the errors of generated motions against the demonstrator's own."""

from __future__ import annotations

import argparse

import numpy as np

from prosip.cli.common import Verb, add_settings, log, naming_file, settings
from prosip.errors import ConfigError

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
    from prosip.project.objects import object_mesh
    from prosip.project.pathfile import read_path_spec
    from prosip.project.polylines import path_points

    spacing = settings(args, "paths", PathsConfig).spacing
    window = settings(args, "projection", ProjectionConfig).tangent_window
    surface = settings(args, "surface", SurfaceConfig)
    description = read_description(args.dataset)
    spec = read_path_spec(args.path_file)
    if spec.object not in description.objects:
        raise ConfigError(
            f"names object {spec.object!r}, which the dataset does not have "
            f"({', '.join(description.objects)})",
            path=spec.file,
        )
    points = path_points(spec, description)
    with naming_file(spec.file):
        mesh = object_mesh(description, spec.object)
        curvature = (
            read_curvature(args.surface, len(mesh.vertices))
            if args.surface
            else principal_curvatures(mesh, surface)
        )
        table = path_table(mesh, curvature, points, spacing, window)
    table.insert(0, "path", spec.name)
    table.insert(0, "object", spec.object)
    table["series"] = spec.series
    write_table(table, args.out, {"path_file": str(spec.file), "series": spec.series})
    length = float(np.sum(np.linalg.norm(np.diff(points, axis=0), axis=1)))
    log(f"{spec.file}: {len(table)} points along {length * 1000:.1f} mm")


def _evaluate_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--dataset", required=True, help="the demo world's dataset.yaml or folder")
    p.add_argument("--path-file", required=True, help="paths/<object>/<path>.yaml")
    p.add_argument("--path", required=True, help="the annotated path table")
    p.add_argument("--surface", required=True, help="the object's curvature file")
    p.add_argument("--motion", nargs="+", required=True, metavar="METHOD=FILE")
    p.add_argument("--out", required=True, help="the errors of every method (.csv)")
    add_settings(p, "projection")


def cmd_evaluate(args: argparse.Namespace) -> None:
    import pandas as pd

    from prosip.dataset.projection import ProjectionConfig
    from prosip.io.atomic import write_atomic
    from prosip.io.curvature import read_curvature
    from prosip.io.tables import read_table
    from prosip.project.description import read_description
    from prosip.project.objects import object_mesh
    from prosip.project.pathfile import read_path_spec
    from prosip.synth.policy import SERIES
    from prosip.synth.truth import motion_errors, true_xi
    from prosip.tables.columns import PATH_COLUMNS, XI_COLUMNS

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
    path, _ = read_table(args.path, PATH_COLUMNS)
    mesh = object_mesh(description, spec.object)
    curvature = read_curvature(args.surface, len(mesh.vertices))
    points = path[["eta_px", "eta_py", "eta_pz"]].to_numpy()
    truth = true_xi(mesh, curvature, points, styles[spec.series], projection)
    rows = []
    for method, _, file in methods:
        motion, _ = read_table(file, list(XI_COLUMNS))
        errors = motion_errors(motion[list(XI_COLUMNS)].to_numpy(), truth, points)
        heldout = spec.object != description.training_object
        rows.append(
            {"object": spec.object, "path": spec.name, "method": method, "heldout": heldout}
            | errors
        )
    table = pd.DataFrame(rows)
    write_atomic(args.out, lambda tmp: table.to_csv(tmp, index=False, float_format="%.6g"))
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
