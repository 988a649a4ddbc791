"""Verbs of paper V-D and VI-B.3 (``workflow/rules/paths.smk``, rule ``path_robot``): a generated
motion planned for the 9-DoF platform, and the plan run in a MuJoCo simulation of the robot
cleaning the object."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from prosip.cli.common import (
    Verb,
    add_object,
    add_settings,
    description_file,
    loaded_object_mesh,
    log,
    made_by,
    naming_file,
    object_mesh_of,
    progress_bar,
    settings,
)
from prosip.errors import ConfigError, InputFormatError, ReachError

if TYPE_CHECKING:
    from prosip.project.description import DatasetDescription
    from prosip.robot.platform import Platform

__all__ = ["VERBS"]


def _platform(description: DatasetDescription) -> Platform:
    """The platform that dataset.yaml describes (defaults where it is silent)."""
    from prosip.robot.platform import PlatformConfig, build_platform
    from prosip.settings import settings_from_dict

    with naming_file(description.root / "dataset.yaml"):
        config = settings_from_dict(PlatformConfig, description.platform, "robot")
    return build_platform(config)


def _plan_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--dataset", required=True, help="dataset.yaml or its folder")
    p.add_argument("--motion", required=True, help="a motion table (prosip generate)")
    p.add_argument("--out", required=True, help="trajectory table (.parquet)")
    p.add_argument(
        "--models",
        nargs="+",
        help="the sub-model files: the default TCP speed is the demonstrations' they record",
    )
    add_settings(p, "robot")


def cmd_plan(args: argparse.Namespace) -> None:
    import dataclasses
    import math

    from prosip.dataset.speed import tcp_speed_limit
    from prosip.io.tables import read_table_with_meta, write_table
    from prosip.model.record import load_model
    from prosip.project.description import read_description
    from prosip.robot.planning import PlanConfig, plan_limit_ratios, plan_motion
    from prosip.robot.table import check_motion, table_from_plan
    from prosip.tables.columns import pose_columns
    from prosip.tables.metadata import TrajectoryMeta, motion_meta_from_json
    from prosip.tables.poses import poses_from_table
    from prosip.tables.schemas import TableKind

    description = read_description(args.dataset)
    config = settings(args, "robot", PlanConfig)
    motion, meta = read_table_with_meta(
        args.motion,
        TableKind.MOTION,
        motion_meta_from_json,
        ["object", *pose_columns("eta"), *pose_columns("tool")],
    )
    check_motion(motion, description.sponge_size[2], args.motion)
    obj = str(motion["object"].iloc[0])
    combined = load_model(args.models).submodels[0].summary if args.models else None
    with naming_file(args.models[0] if args.models else args.motion):
        speed = tcp_speed_limit(config.tcp_speed, combined.process_speed if combined else None)
    config = dataclasses.replace(config, tcp_speed=speed)
    T_robot_tcp = description.T_robot_object(obj) @ poses_from_table(motion, "tool")
    platform = _platform(description)
    with progress_bar("inverse kinematics", "pose") as bar:

        def progress(done: int, total: int) -> None:
            bar.total = total
            bar.update(done - bar.n)

        plan = plan_motion(platform, T_robot_tcp, config, progress)
    ratios = plan_limit_ratios(platform, plan.trajectory, speed)
    # the contact frame's z looks into the object
    normals = -poses_from_table(motion, "eta")[:, :3, 2]
    force = motion["f_n"].to_numpy() if "f_n" in motion else None
    table = table_from_plan(plan, motion[["eta_px", "eta_py", "eta_pz"]].to_numpy(), normals, force)
    info = TrajectoryMeta(meta, obj, str(args.motion), speed, config.rate_hz, ratios)
    inputs = [description_file(args.dataset), args.motion, *(args.models or ())]
    made = made_by("plan", inputs, {"robot": config})
    write_table(table, args.out, info, kind=TableKind.TRAJECTORY, provenance=made)
    log(
        f"{args.motion}: {len(plan.waypoints)} poses, {plan.trajectory.duration:.2f} s at "
        f"<= {speed * 1e3:.1f} mm/s; peak / limit: "
        + ", ".join(f"{k} {v:.3f}" for k, v in ratios.items())
        + f"; the tool's rotation smoothed by at most {math.degrees(plan.rotation_change):.2f} deg"
    )
    if not plan.axes_followed and config.axes_smoothing > 0:
        log(f"warning: {args.motion}: {plan.axes_note}")


def _simulate_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--dataset", required=True, help="dataset.yaml or its folder")
    p.add_argument("--object", required=True, help="the object (its mesh, its pose in R)")
    p.add_argument("--trajectory", required=True, help="trajectory table (prosip plan)")
    p.add_argument("--out", required=True, help="validation metrics (.json)")
    p.add_argument(
        "--run-out",
        help="what happened at every simulation step (.parquet): joints, pad, contact, force, "
        "the area cleaned so far, and the cleaned surface with when each part of it was first "
        "cleaned (the recordings play it back)",
    )
    add_settings(p, "simulation")


def cmd_simulate(args: argparse.Namespace) -> None:
    import dataclasses
    from pathlib import Path

    from prosip.io.jsonfile import write_json
    from prosip.io.tables import read_table_with_meta, write_table
    from prosip.project.description import read_description
    from prosip.robot.table import press_from_table, trajectory_from_table
    from prosip.robot.trajectory import PATH, check_samples
    from prosip.sim.metrics import record_from_metrics
    from prosip.sim.validation import (
        ValidationConfig,
        cleaned_points,
        run_table,
        validate_trajectory,
    )
    from prosip.tables.metadata import ConditionedMeta, RunMeta, TrajectoryMeta
    from prosip.tables.schemas import TableKind

    description = read_description(args.dataset)
    config = settings(args, "simulation", ValidationConfig)
    if config.scene.foam_modulus is None and description.foam_modulus is not None:
        scene = dataclasses.replace(config.scene, foam_modulus=description.foam_modulus)
        config = dataclasses.replace(config, scene=scene)
    table, meta = read_table_with_meta(
        args.trajectory, TableKind.TRAJECTORY, TrajectoryMeta.from_json
    )
    on_path = table["segment"] == PATH
    if not on_path.any():
        raise InputFormatError(
            f"none of its {len(table)} samples is on the path (segment {PATH}): it is cut short "
            "or not a trajectory of prosip plan",
            path=args.trajectory,
        )
    path_points = table.loc[on_path, ["eta_px", "eta_py", "eta_pz"]].to_numpy()
    trajectory = trajectory_from_table(table)
    with naming_file(args.trajectory):
        press = press_from_table(table)
    T_robot_object = description.T_robot_object(args.object)
    platform = _platform(description)
    with naming_file(args.trajectory):
        check_samples(trajectory, meta.rate_hz, platform.limits.velocity)
    mesh = object_mesh_of(args)
    mesh_file = description.objects[args.object]
    with progress_bar("simulation", "sample", len(table)) as bar:
        # the simulation steps at its own rate: show its progress in trajectory samples
        scale = float(config.scene.timestep * meta.rate_hz)

        def progress(steps: int) -> None:
            bar.update(steps * scale)

        with naming_file(args.trajectory):
            validation = validate_trajectory(
                platform, mesh, T_robot_object, trajectory, path_points, config, progress, press
            )
    metrics = validation.metrics
    record = {
        "object": args.object,
        "path": Path(args.trajectory).stem,
        "trajectory": str(args.trajectory),
        "limit_ratios": dict(meta.limit_ratios),
        "out_of_range": (
            meta.motion.conditioning.extrapolated_fraction
            if isinstance(meta.motion, ConditionedMeta)
            else None
        ),
        **record_from_metrics(metrics),
    }
    # Both outputs are made before either is written: a fault leaves neither behind.
    steps = run_table(validation.run, validation.cleaning)
    points, when = cleaned_points(validation.cleaning)
    inputs = [description_file(args.dataset), args.trajectory, mesh_file]
    made = made_by("simulate", inputs, {"simulation": config}, object=args.object)
    if args.run_out:
        run_meta = RunMeta(
            record["object"], record["path"], record["trajectory"],
            tuple(map(tuple, points.tolist())), tuple(when.tolist()),
        )  # fmt: skip
        write_table(steps, args.run_out, run_meta, kind=TableKind.RUN, provenance=made)
    write_json(args.out, record, provenance=made)
    log(
        f"{args.trajectory}: {metrics.duration_s:.1f} s simulated at "
        f"{metrics.realtime_factor:.1f}x real time; contact {metrics.contact_fraction:.3f}, "
        f"cleaned {metrics.cleaned_area_m2 * 1e4:.0f} cm^2, of the target band "
        f"{metrics.band_cleaned_fraction or 0.0:.3f}, of the sponge-wide band "
        f"{metrics.sponge_band_cleaned_fraction or 0.0:.3f}, mount collisions "
        f"{metrics.mount_collisions}"
    )


def _place_arguments(p: argparse.ArgumentParser) -> None:
    add_object(p)
    p.add_argument(
        "--check",
        action="store_true",
        help="check the placement dataset.yaml gives (robot.objects) instead of proposing one",
    )
    p.add_argument(
        "--up",
        choices=list(_UP),
        help="the axis of the mesh that points up when the object stands (not given: z, as "
        "prosip's object frame has it; SweetHome3D models are y-up)",
    )
    add_settings(p, "paths", "projection", "surface")


_UP = {"x": (1, 0, 0), "y": (0, 1, 0), "z": (0, 0, 1), "-x": (-1, 0, 0), "-y": (0, -1, 0)}
"""The up axes ``prosip place --up`` takes."""

_NOMINAL_DEPTH = 0.003
"""How far the sponge is pressed in for the reach check [m]: about what the demonstrations do."""

_CHECK_SPACING = 0.005
"""Path points are checked this far apart [m]."""


def cmd_place(args: argparse.Namespace) -> None:
    import numpy as np
    import yaml

    from prosip.dataset.annotation import PathsConfig, path_frames
    from prosip.dataset.projection import ProjectionConfig
    from prosip.geometry.curvature import SurfaceConfig
    from prosip.project.description import dict_from_pose, read_description
    from prosip.project.folders import DataFolder
    from prosip.project.pathfile import find_path_specs
    from prosip.project.polylines import path_points
    from prosip.robot.placement import check_placement, propose_placement

    paths = settings(args, "paths", PathsConfig)
    window = settings(args, "projection", ProjectionConfig).tangent_window
    surface = settings(args, "surface", SurfaceConfig)
    description = read_description(args.dataset)
    ridge_radius = surface.fit_radius_m(description.sponge_half_width)
    mesh = loaded_object_mesh(description, args.object).mesh
    specs = [s for s in find_path_specs(DataFolder(description.root)) if s.object == args.object]
    if not specs:
        raise ConfigError(
            f"has no path on object {args.object!r} to place it for (paths/{args.object}/*.yaml)",
            path=description.root,
        )
    press = np.eye(4)
    press[2, 3] = _NOMINAL_DEPTH
    poses, names = [], []
    for spec in specs:
        polyline = path_points(
            spec, description, paths.snap_tolerance, ridge_radius, loaded_object_mesh
        )
        with naming_file(spec.file):
            _, _, T_object_contact = path_frames(mesh, polyline.points, _CHECK_SPACING, window)
        poses.append(T_object_contact @ press)
        names += [(spec.name, i) for i in range(len(T_object_contact))]
    T_object_tool = np.concatenate(poses)
    platform = _platform(description)
    if args.check:
        placement = check_placement(
            platform, T_object_tool, description.T_robot_object(args.object)
        )
    else:
        centre = 0.5 * (mesh.vertices.min(axis=0) + mesh.vertices.max(axis=0))
        up = np.asarray(_UP[args.up or "z"], dtype=float)
        placement = propose_placement(platform, T_object_tool, centre, up)
    missed = [names[i] for i in np.flatnonzero(~placement.reached)]
    print(
        yaml.safe_dump(
            {"robot": {"objects": {args.object: dict_from_pose(placement.T_robot_object)}}},
            sort_keys=False,
        ),
        end="",
    )
    verdict = "reaches" if placement.reachable else "does not reach"
    log(
        f"{args.object}: the placement {verdict} every point of its {len(specs)} path(s) "
        f"({int(placement.reached.sum())} of {len(names)} checked, {_CHECK_SPACING * 1e3:g} mm "
        "apart)"
    )
    for path_name in dict.fromkeys(name for name, _ in missed):
        points = [i for name, i in missed if name == path_name]
        log(
            f"  path {path_name}: out of reach at checked points {points[:10]}"
            + (f" ... ({len(points)} in all)" if len(points) > 10 else "")
        )
    if args.check and not placement.reachable:
        raise ReachError(
            f"the robot does not reach {len(missed)} path point(s) of {args.object!r} placed as "
            "dataset.yaml says; `prosip place` without --check proposes a placement",
            path=description.root / "dataset.yaml",
        )


VERBS = (
    Verb(
        "place",
        "propose where to put an object so that the robot reaches its paths (or check it)",
        _place_arguments,
        cmd_place,
    ),
    Verb(
        "plan",
        "IK and time-optimal trajectory of a motion for the robot",
        _plan_arguments,
        cmd_plan,
    ),
    Verb(
        "simulate",
        "run a trajectory in MuJoCo and measure contact, cleaning",
        _simulate_arguments,
        cmd_simulate,
    ),
)
