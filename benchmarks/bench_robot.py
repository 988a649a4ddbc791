"""Cost of robot execution: IK per path point, TOPP-RA on a 1,000-point path, and the MuJoCo
validation's real-time factor.

1. IK: ``solve_path`` warm-started along a ``--points`` (1,000) TCP path, against the same
   solver started cold (from the neutral configuration) at every ``--cold-stride``-th point;
2. TOPP-RA: ``time_optimal`` on the 1,000 IK waypoints (gridpoints: the waypoints and their
   midpoints), against the waypoints only and against a grid twice as fine (the duration
   ratio shows how near time-optimal the default grid is); the dense limit check is part of
   the timed call;
3. simulation: ``validate_trajectory`` of a planned motion, real-time factor against the
   target of 5x on one core (BLAS threads are limited to one before numpy loads).

The path of 1. and 2.: a 0.5 m stroke in front of the robot at 0.5 mm spacing, the tool
pointing down, tilting by up to 20 deg and turning by up to 30 deg about its axis as it goes.
The motion of 3.: ``--motion`` (a motion table, default the demo world's training edge,
``results/demo/motions/sink_a/front_edge_ltr.parquet``) on its object in ``--dataset`` when
both exist, else the middle ``--plate-points`` (301: 150 mm) of the same stroke pressed 4 mm
into a flat plate.

Nothing is asserted: the script only prints. Run from the repository root::

    .venv/bin/python benchmarks/bench_robot.py [--points 1000] [--cold-stride 20]
        [--repeats 3] [--dataset data/demo] [--motion FILE] [--plate-points 301]
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import platform as host
import time
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation
from table import print_table

from prosip.geometry.mesh import Mesh
from prosip.robot.ik import IKConfig, IKProblem, solve_path, solve_pose
from prosip.robot.kinematics import pinocchio_model
from prosip.robot.planning import PlanConfig, plan_motion
from prosip.robot.platform import TCP_FRAME, Platform, build_platform
from prosip.robot.table import press_from_table, table_from_plan
from prosip.robot.timing import TimingConfig, time_optimal
from prosip.robot.trajectory import PATH
from prosip.sim.validation import validate_trajectory
from prosip.tables.poses import poses_from_table

FloatArray = NDArray[np.float64]
T = TypeVar("T")

IK_TARGET = 1e-3
"""Seconds per path point of a warm-started IK (a 1,000-point path in a second)."""
TOPPRA_TARGET = 5.0
"""Seconds to time a 1,000-point path."""
REALTIME_TARGET = 5.0
"""Simulated seconds per wall second on one core."""
TCP_SPEED = 0.02  # m/s
PLATE_FORCE = 12.0  # [N] the plate stroke presses with what the demo person does on a flat face


def best_of(repeats: int, fn: Callable[[], T]) -> tuple[float, T]:
    """Best wall time [s] of ``repeats`` calls after a warm-up call, and the last result."""
    result = fn()
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        result = fn()
        best = min(best, time.perf_counter() - start)
    return float(best), result


def stroke(n: int) -> FloatArray:
    """(n, 4, 4) TCP poses of the benchmark stroke in the robot base frame R."""
    u = np.linspace(0.0, 1.0, n)
    tilt = np.deg2rad(20.0) * np.sin(2.0 * np.pi * u)
    turn = np.deg2rad(30.0) * np.sin(np.pi * u)
    down = Rotation.from_matrix(np.diag([-1.0, 1.0, -1.0]))
    tilted = Rotation.from_euler("x", tilt[:, None])
    rotation = tilted * down * Rotation.from_euler("z", turn[:, None])
    T = np.repeat(np.eye(4)[None], n, axis=0)
    T[:, :3, :3] = rotation.as_matrix()
    T[:, 0, 3] = 0.5
    T[:, 1, 3] = 0.5 * (u - 0.5) * (n - 1) / 999.0
    T[:, 2, 3] = 0.1 + 0.02 * np.sin(3.0 * np.pi * u)
    return T


def _ik_problem(platform: Platform) -> IKProblem:
    """The IK of the platform's TCP within its joint limits, pulled to its neutral posture."""
    limits = platform.limits
    return IKProblem(
        pinocchio_model(platform),
        TCP_FRAME,
        limits.lower,
        limits.upper,
        platform.neutral,
        IKConfig(),
    )


def ik_rows(platform: Platform, T: FloatArray, stride: int, repeats: int) -> list[list[str]]:
    """Warm-started path against cold starts, seconds per point."""
    problem, neutral = _ik_problem(platform), platform.neutral
    warm, _ = best_of(repeats, lambda: solve_path(problem, T, neutral))
    cold_poses = T[::stride]
    cold, _ = best_of(1, lambda: [solve_pose(problem, pose, neutral) for pose in cold_poses])
    per_warm, per_cold = warm / len(T), cold / len(cold_poses)
    return [
        _row("1 IK", "warm-started path", len(T), warm, per_warm * 1e3, IK_TARGET * 1e3),
        ["1 IK", "cold start each point", str(len(cold_poses)), f"{cold:.3f}",
         f"{per_cold * 1e3:.3f}", "-", f"{per_cold / per_warm:.1f}x warm"],
    ]  # fmt: skip


def toppra_rows(platform: Platform, q: FloatArray, repeats: int) -> list[list[str]]:
    """The default grid against the waypoints only and a grid twice as fine."""
    model = pinocchio_model(platform)
    limits = platform.limits
    rows, durations = [], {}
    for name, subdivisions in (("waypoints + midpoints", 2), ("waypoints", 1), ("2x finer", 4)):
        config = TimingConfig(tcp_speed=TCP_SPEED, grid_subdivisions=subdivisions)
        seconds, trajectory = best_of(
            repeats,
            lambda config=config: time_optimal(
                model, TCP_FRAME, q, limits.velocity, limits.acceleration, limits.effort, config
            ),
        )
        durations[name] = trajectory.duration
        ratio = durations[name] / durations["waypoints + midpoints"]
        rows.append(
            ["2 TOPP-RA", name, str(len(q)), f"{seconds:.3f}", f"{trajectory.duration:.3f} s",
             f"{TOPPRA_TARGET:g} s" if subdivisions == 2 else "-",
             f"{seconds / TOPPRA_TARGET:.2f} of target" if subdivisions == 2
             else f"duration {ratio:.4f}x default"]
        )  # fmt: skip
    return rows


def simulation_row(platform: Platform, dataset: Path, motion: Path, plate_points: int) -> list[str]:
    """Plan and simulate the demo motion (or the plate stroke); its real-time factor."""
    mesh, T_robot_object, T_robot_tcp, contact, normals, force, label = _scene_input(
        dataset, motion, plate_points
    )
    plan = plan_motion(platform, T_robot_tcp, PlanConfig(tcp_speed=TCP_SPEED))
    table = table_from_plan(plan, contact, normals, force)
    points = table.loc[plan.segment == PATH, ["eta_px", "eta_py", "eta_pz"]].to_numpy()
    m = validate_trajectory(
        platform, mesh, T_robot_object, plan.trajectory, points, press=press_from_table(table)
    ).metrics
    rtf = m.realtime_factor
    return ["3 simulation", label, str(m.steps), f"{m.duration_s / rtf:.3f}",
            f"{rtf:.2f}x ({m.step_us:.0f} us/step, {m.prism_count} prisms)",
            f"{REALTIME_TARGET:g}x", f"{rtf / REALTIME_TARGET:.2f} of target"]  # fmt: skip


def _scene_input(
    dataset: Path, motion: Path, plate_points: int
) -> tuple[Mesh, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray | None, str]:
    """Mesh in O, T_robot_object, TCP poses in R, contact points and normals (out of the
    object) in O, the normal force to press with [N] (the motion's, None for a motion without
    one; PLATE_FORCE on the plate) and a label; the plate stroke is the middle
    ``plate_points`` (0.5 mm apart) of the 1,000-point stroke."""
    if (dataset / "dataset.yaml").is_file() and motion.is_file():
        from prosip.io.mesh import read_mesh
        from prosip.io.tables import read_table
        from prosip.project.description import read_description

        description = read_description(dataset)
        table = read_table(motion)
        obj = str(table["object"].iloc[0])
        T_robot_object = description.T_robot_object(obj)
        contact = table[["eta_px", "eta_py", "eta_pz"]].to_numpy()
        normals = -poses_from_table(table, "eta")[:, :3, 2]
        force = table["f_n"].to_numpy() if "f_n" in table else None
        T = T_robot_object @ poses_from_table(table, "tool")
        mesh = Mesh(*read_mesh(description.mesh_path(obj)))
        return mesh, T_robot_object, T, contact, normals, force, obj
    start = 500 - (plate_points - 1) // 2  # 301 points: a 150 mm stroke, 350..650
    T = stroke(1000)[start : start + plate_points]
    vertices, faces = _plate(x=(0.38, 0.62), y=(-0.3, 0.3), z=0.104, cell=0.0025)
    T[:, :3, :3] = np.diag([-1.0, 1.0, -1.0])
    T[:, 2, 3] = 0.1
    contact = T[:, :3, 3] + np.array([0.0, 0.0, 0.004])
    normals = np.tile([0.0, 0.0, 1.0], (len(T), 1))
    force = np.full(len(T), PLATE_FORCE)
    return Mesh(vertices, faces), np.eye(4), T, contact, normals, force, "plate stroke"


def _plate(
    x: tuple[float, float], y: tuple[float, float], z: float, cell: float
) -> tuple[FloatArray, NDArray[np.int64]]:
    """A flat rectangle at height z [m], square cells of ``cell`` [m] split in two, normal +z."""
    nx, ny = round((x[1] - x[0]) / cell), round((y[1] - y[0]) / cell)
    gx, gy = np.meshgrid(np.linspace(*x, nx + 1), np.linspace(*y, ny + 1), indexing="ij")
    vertices = np.column_stack([gx.ravel(), gy.ravel(), np.full(gx.size, z)])
    corner = np.arange((nx + 1) * (ny + 1)).reshape(nx + 1, ny + 1)[:-1, :-1].ravel()
    faces = np.vstack(
        [np.column_stack([corner, corner + ny + 1, corner + 1]),
         np.column_stack([corner + 1, corner + ny + 1, corner + ny + 2])]
    )  # fmt: skip
    return vertices, faces


def _row(
    task: str, method: str, n: int, seconds: float, per_ms: float, target_ms: float
) -> list[str]:
    return [task, method, str(n), f"{seconds:.3f}", f"{per_ms:.3f}", f"{target_ms:g}",
            f"{per_ms / target_ms:.2f} of target"]  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=1000)
    parser.add_argument("--cold-stride", type=int, default=20)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--dataset", type=Path, default=Path("data/demo"))
    parser.add_argument(
        "--motion", type=Path, default=Path("results/demo/motions/sink_a/front_edge_ltr.parquet")
    )
    parser.add_argument(
        "--plate-points",
        type=int,
        default=301,
        help="points of the plate stroke (0.5 mm apart, at most 1000) when there is no motion",
    )
    args = parser.parse_args()
    platform = build_platform()
    T = stroke(args.points)
    q = solve_path(_ik_problem(platform), T, platform.neutral)
    rows = ik_rows(platform, T, args.cold_stride, args.repeats)
    rows += toppra_rows(platform, q, args.repeats)
    rows.append(simulation_row(platform, args.dataset, args.motion, args.plate_points))
    header = ["task", "variant", "n", "seconds", "per point [ms] / result", "target", "ratio"]
    print_table(header, rows, right={2, 3, 4})
    threads = os.environ["OMP_NUM_THREADS"]
    print(f"\nmachine: {host.processor() or host.machine()}, {os.cpu_count()} cores, "
          f"BLAS threads {threads}, Python {host.python_version()}")  # fmt: skip


if __name__ == "__main__":
    main()
