"""Verbs of paper V-D and VI-B.3 (``workflow/rules/robot.smk``): a generated motion planned for
the 9-DoF platform, and the plan run in a MuJoCo simulation of the robot cleaning the object."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from prosip.cli.common import (
    Verb,
    add_settings,
    log,
    mesh_from,
    naming_file,
    progress_bar,
    settings,
)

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
    p.add_argument("--motion", required=True, help="a motion table (prosip condition)")
    p.add_argument("--out", required=True, help="trajectory table (.parquet)")
    p.add_argument("--features", help="dataset features: the default TCP speed is their median")
    add_settings(p, "robot")


def cmd_plan(args: argparse.Namespace) -> None:
    import dataclasses

    from prosip.dataset.speed import tcp_speed_limit
    from prosip.io.tables import read_table, write_table
    from prosip.project.description import read_description
    from prosip.robot.planning import PlanConfig, plan_limit_ratios, plan_motion
    from prosip.robot.table import table_from_plan
    from prosip.tables.poses import poses_from_table

    description = read_description(args.dataset)
    config = settings(args, "robot", PlanConfig)
    motion, meta = read_table(args.motion, ["object", "eta_px", "eta_py", "eta_pz"])
    obj = str(motion["object"].iloc[0])
    features = None if args.features is None else read_table(args.features)[0]
    speed = tcp_speed_limit(config.tcp_speed, features)
    config = dataclasses.replace(config, tcp_speed=speed)
    T_robot_tcp = description.T_robot_object(obj) @ poses_from_table(motion, "tool")
    platform = _platform(description)
    with progress_bar("inverse kinematics", "pose") as bar:

        def progress(done: int, total: int) -> None:
            bar.total = total
            bar.update(done - bar.n)

        plan = plan_motion(platform, T_robot_tcp, config, progress)
    ratios = plan_limit_ratios(platform, plan.trajectory, speed)
    table = table_from_plan(plan, motion[["eta_px", "eta_py", "eta_pz"]].to_numpy())
    info = {
        **meta,
        "object": obj,
        "motion": str(args.motion),
        "tcp_speed": speed,
        "rate_hz": config.rate_hz,
        "limit_ratios": ratios,
    }
    write_table(table, args.out, info)
    log(
        f"{args.motion}: {len(plan.waypoints)} poses, {plan.trajectory.duration:.2f} s at "
        f"<= {speed * 1e3:.1f} mm/s; peak / limit: "
        + ", ".join(f"{k} {v:.3f}" for k, v in ratios.items())
    )


def _simulate_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--dataset", required=True, help="dataset.yaml or its folder")
    p.add_argument("--object", required=True, help="the object (its pose in R: dataset.yaml)")
    p.add_argument("--mesh", required=True, help="the object's mesh")
    p.add_argument("--trajectory", required=True, help="trajectory table (prosip plan)")
    p.add_argument("--out", required=True, help="validation metrics (.json)")
    add_settings(p, "simulation")


def cmd_simulate(args: argparse.Namespace) -> None:
    from pathlib import Path

    from prosip.io.jsonfile import write_json
    from prosip.io.tables import read_table
    from prosip.project.description import read_description
    from prosip.robot.planning import PATH
    from prosip.robot.table import trajectory_from_table
    from prosip.sim.metrics import record_from_metrics
    from prosip.sim.validation import ValidationConfig, validate_trajectory
    from prosip.tables.columns import TRAJECTORY_COLUMNS

    description = read_description(args.dataset)
    config = settings(args, "simulation", ValidationConfig)
    table, meta = read_table(args.trajectory, [*TRAJECTORY_COLUMNS, "eta_px"])
    on_path = table["segment"] == PATH
    path_points = table.loc[on_path, ["eta_px", "eta_py", "eta_pz"]].to_numpy()
    trajectory = trajectory_from_table(table)
    T_robot_object = description.T_robot_object(args.object)
    platform = _platform(description)
    mesh = mesh_from(args.mesh)
    with progress_bar("simulation", "sample", len(table)) as bar:
        # the simulation steps at its own rate: show its progress in trajectory samples
        scale = float(config.scene.timestep * meta.get("rate_hz", 500.0))

        def progress(steps: int) -> None:
            bar.update(steps * scale)

        validation = validate_trajectory(
            platform, mesh, T_robot_object, trajectory, path_points, config, progress
        )
    metrics = validation.metrics
    record = {
        "object": args.object,
        "path": Path(args.trajectory).stem,
        "trajectory": str(args.trajectory),
        "limit_ratios": meta.get("limit_ratios"),
        **record_from_metrics(metrics),
    }
    write_json(args.out, record)
    log(
        f"{args.trajectory}: {metrics.duration_s:.1f} s simulated at "
        f"{metrics.realtime_factor:.1f}x real time; contact {metrics.contact_fraction:.3f}, "
        f"band cleaned {metrics.band_cleaned_fraction:.3f}, mount collisions "
        f"{metrics.mount_collisions}"
    )


VERBS = (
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
