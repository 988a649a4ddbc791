"""Generalization to real third-party meshes: the demo world's skill on a washbasin, a bowl and a
kitchen sink, scored against the simulated person on the same paths, for every option of the
feature map and the aggregation, the time-indexed ProMP, the kernel regression and the constant.

For each object a path is placed programmatically (the washbasin's front rim, the bowl's rim, the
kitchen sink's front edge), the object is placed for the robot (``propose_placement``), and each
method's motion is generated from the trained demo-world models in ``--results``, compared with
the truth (the demonstrator's policy run through the projection and feature stages, as
``prosip evaluate`` does), planned and simulated. The table has one row per object and method:
the fraction of the path outside the training range (the ProSIP motions' own flags; the
baselines' from the default motion), the position and rotation errors (median, 95th
percentile), the mean normal force against the person's and its median error, and the
simulation's contact fraction and cleaned fraction of the band as wide as the sponge.

Run after ``make run`` (it needs ``results/demo``); it skips with a message when the real data
folder is absent::

    .venv/bin/python benchmarks/bench_real_geometry.py [--results results/demo]
        [--realdata ../shared/realdata] [--no-simulation] [--objects washbasin ycb_bowl ...]
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from prosip.dataset.annotation import path_frames, path_table
from prosip.dataset.projection import ProjectionConfig
from prosip.geometry.curvature import SurfaceConfig, principal_curvatures
from prosip.geometry.geodesic import geodesic_through
from prosip.geometry.mesh import Mesh
from prosip.model.aggregation import generate
from prosip.model.baselines import (
    fit_constant,
    fit_kernel_regression,
    predict_constant,
    predict_kernel_regression,
)
from prosip.model.config import ModelConfig
from prosip.model.data import N_XI
from prosip.model.prosip import ProSIPModel
from prosip.model.record import load_model
from prosip.project.objects import load_mesh
from prosip.robot.placement import propose_placement
from prosip.robot.planning import PlanConfig, plan_motion
from prosip.robot.platform import Platform, PlatformConfig, build_platform
from prosip.robot.table import press_from_table, table_from_plan
from prosip.sim.metrics import ValidationMetrics
from prosip.sim.validation import ValidationConfig, validate_trajectory
from prosip.synth.demonstrator import Lab
from prosip.synth.policy import SERIES
from prosip.synth.truth import force_errors, motion_errors, true_xi
from prosip.tables.poses import poses_from_table
from prosip.tables.xi import motion_table

sys.path.insert(0, str(Path(__file__).parent))
from table import print_table

FloatArray = NDArray[np.float64]
STYLE = SERIES[0]  # front_edge_ltr: the sponge along the path
FOAM = Lab().foam  # the demo world's sponge
HALF_WIDTH = 0.5 * FOAM.size[1]  # [m]


@dataclass(frozen=True)
class RealObject:
    """A real mesh, its scale to metres, its up axis, and the points its path runs through (in
    its frame, metres; snapped to the nearest vertices, as a path file's points are)."""

    name: str
    file: str
    scale: float
    up: tuple[float, float, float]
    points: tuple[tuple[float, float, float], ...]


_BOWL_RIM = tuple(
    (0.079 * np.cos(a), 0.079 * np.sin(a), 0.054) for a in np.deg2rad([-140, -110, -80, -50])
)

OBJECTS = (
    # SweetHome3D exports at an arbitrary scale: 0.3 makes the basin 54 cm wide (its catalogue
    # entry says 56 cm); y is up, the front is +z: the path runs over its rounded front lip.
    RealObject(
        "washbasin",
        "sh3d_washbasin.obj",
        0.3,
        (0.0, 1.0, 0.0),
        ((-0.12, 0.176, 0.18), (-0.04, 0.176, 0.182), (0.04, 0.176, 0.182), (0.12, 0.176, 0.18)),
    ),
    RealObject("ycb_bowl", "ycb_bowl_16k.stl", 1.0, (0.0, 0.0, 1.0), _BOWL_RIM),
    # the rounded front edge of the kitchen sink's top, corner to corner (metres, y up, the
    # front at +z): a low-poly model, whose edge has vertices at its two ends only
    RealObject(
        "kitchen_sink",
        "sh3d_sink.obj",
        1.0,
        (0.0, 1.0, 0.0),
        ((-0.175, 0.233, 0.246), (0.907, 0.233, 0.246)),
    ),
)


def picks(obj: RealObject, mesh: Mesh) -> NDArray[np.int64]:
    """The vertices nearest to the object's path points."""
    _, ids = cKDTree(mesh.vertices).query(np.asarray(obj.points))
    return np.asarray(ids, dtype=np.int64)


def motions(
    path: pd.DataFrame, results: Path, features: pd.DataFrame, config: ModelConfig
) -> dict[str, tuple[FloatArray, NDArray[np.bool_] | None]]:
    """Every method's outputs (n, D) on the path (xi, and the normal force [N] where the models
    learned it) and, for ProSIP, its per-point extrapolation flags."""
    out: dict[str, tuple[FloatArray, NDArray[np.bool_] | None]] = {}
    other = "object" if config.curvature == "tool" else "tool"
    models = {config.curvature: results / "models", other: results / f"models_{other}"}
    for curvature, folder in models.items():
        model = load_model(sorted(folder.glob("*.npz")))
        for aggregation in ("paper", "intent"):
            motion = generate(model, path, aggregation=aggregation, series=STYLE.name)
            out[f"prosip-{curvature}-{aggregation}"] = (motion.xi, motion.extrapolated)
    promp: ProSIPModel = load_model(sorted((results / "models_promp").glob("*.npz")))
    out["promp_time"] = (generate(promp, path, aggregation="intent", series=STYLE.name).xi, None)
    kernel = fit_kernel_regression(features, config.feature_map)
    out["kernel_regression"] = (predict_kernel_regression(kernel, path).xi, None)
    out["constant"] = (predict_constant(fit_constant(features, STYLE.name), len(path)).xi, None)
    return out


def simulated_metrics(
    platform: Platform,
    mesh: Mesh,
    motion: pd.DataFrame,
    T_robot_object: FloatArray,
    speed: float,
    config: ValidationConfig | None = None,
) -> ValidationMetrics:
    """A motion table on ``mesh`` planned at ``speed`` [m/s] and simulated, as ``prosip plan``
    and ``prosip simulate`` do (with the simulation settings ``config``), pressing with the
    motion's force where it has one."""
    plan = plan_motion(
        platform, T_robot_object @ poses_from_table(motion, "tool"), PlanConfig(tcp_speed=speed)
    )
    points = motion[["eta_px", "eta_py", "eta_pz"]].to_numpy()
    normals = -poses_from_table(motion, "eta")[:, :3, 2]
    force = motion["f_n"].to_numpy() if "f_n" in motion else None
    press = press_from_table(table_from_plan(plan, points, normals, force))
    settings = config or ValidationConfig()
    return validate_trajectory(
        platform, mesh, T_robot_object, plan.trajectory, points, settings, press=press
    ).metrics


def simulated(
    mesh: Mesh, path: pd.DataFrame, xi: FloatArray, T_robot_object: FloatArray, speed: float
) -> tuple[float, float]:
    """Contact and sponge-band cleaned fractions of the motion (outputs ``xi`` (n, D)) planned
    and simulated."""
    table = motion_table(path, xi, np.tile(np.eye(xi.shape[1]) * 1e-8, (len(xi), 1, 1)))
    platform = build_platform(PlatformConfig())
    metrics = simulated_metrics(platform, mesh, table, T_robot_object, speed)
    return metrics.contact_fraction, metrics.sponge_band_cleaned_fraction or 0.0


def run(args: argparse.Namespace) -> list[list[str]]:
    results = Path(args.results)
    config = ModelConfig()
    features = pd.read_parquet(results / "dataset/features.parquet")
    speed = (
        load_model(sorted((results / "models").glob("*.npz"))).submodels[0].summary.process_speed
    )
    window = ProjectionConfig().tangent_window
    rows = []
    for obj in (o for o in OBJECTS if o.name in args.objects):
        start = time.perf_counter()
        mesh = load_mesh(Path(args.realdata) / "meshes" / obj.file, obj.scale).mesh
        curvature = principal_curvatures(mesh, SurfaceConfig(), HALF_WIDTH)
        points = geodesic_through(mesh, picks(obj, mesh))
        path = path_table(mesh, curvature, points, 0.001, window, HALF_WIDTH)
        eta = path[["eta_px", "eta_py", "eta_pz"]].to_numpy()
        truth, true_force = true_xi(mesh, curvature, eta, STYLE, FOAM)
        _, _, frames = path_frames(mesh, points, 0.005, window)
        press = np.eye(4)
        press[2, 3] = 0.003
        centre = 0.5 * (mesh.vertices.min(axis=0) + mesh.vertices.max(axis=0))
        placement = propose_placement(build_platform(), frames @ press, centre, np.asarray(obj.up))
        default = f"prosip-{config.curvature}-intent"
        generated = motions(path, results, features, config)
        default_outside = float(generated[default][1].mean())  # type: ignore[union-attr]
        for method, (xi, flags) in generated.items():
            force = xi[:, N_XI] if xi.shape[1] > N_XI else None
            errors = motion_errors(xi[:, :N_XI], truth, eta) | force_errors(force, true_force)
            outside = default_outside if flags is None else float(flags.mean())
            contact, cleaned = (
                simulated(mesh, path, xi, placement.T_robot_object, speed or 0.018)
                if args.simulation and placement.reachable
                else (float("nan"), float("nan"))
            )
            rows.append(
                [
                    obj.name,
                    method + (" (default)" if method == default else ""),
                    f"{len(path)}",
                    f"{outside:.2f}",
                    f"{errors['pos_err_median_mm']:.2f}",
                    f"{errors['pos_err_p95_mm']:.2f}",
                    f"{errors['rot_err_median_deg']:.2f}",
                    f"{errors['rot_err_p95_deg']:.2f}",
                    f"{errors['force_mean_n']:.1f}",
                    f"{errors['true_force_mean_n']:.1f}",
                    f"{errors['force_err_median_n']:.2f}",
                    f"{contact:.3f}",
                    f"{cleaned:.3f}",
                ]
            )
        print(
            f"{obj.name}: {len(path)} path points, reachable: {placement.reachable}, "
            f"{time.perf_counter() - start:.0f} s",
            file=sys.stderr,
        )
    return rows


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--results", default="results/demo", help="the demo world's results")
    parser.add_argument("--realdata", default="../shared/realdata", help="the real data folder")
    parser.add_argument("--no-simulation", dest="simulation", action="store_false")
    names = [obj.name for obj in OBJECTS]
    parser.add_argument(
        "--objects", nargs="+", choices=names, default=names, help="these objects only (all)"
    )
    args = parser.parse_args(argv)
    if not (Path(args.realdata) / "meshes").is_dir():
        print(f"skipped: the real data folder {args.realdata}/meshes is absent")
        return
    rows = run(args)
    header = [
        "object",
        "method",
        "points",
        "out of range",
        "pos med mm",
        "pos p95 mm",
        "rot med deg",
        "rot p95 deg",
        "F mean N",
        "person F mean N",
        "F err med N",
        "contact",
        "sponge band cleaned",
    ]
    print_table(header, rows, right=set(range(2, len(header))))


if __name__ == "__main__":
    main()
