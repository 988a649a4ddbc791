"""Small inputs of the recordings, made here (seeded), and a reader of what a recording holds."""

from __future__ import annotations

import subprocess
import sys
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from numpy.typing import NDArray
from rerun.chunk import RrdReader

from prosip.geometry.curvature import Curvature
from prosip.geometry.mesh import Mesh
from prosip.robot.platform import build_platform
from prosip.tables.columns import XI_COLUMNS, joint_columns
from prosip.tables.poses import table_from_poses
from prosip.viz.recording_dataset import DatasetRecording, DemoTrial
from prosip.viz.recording_path import PathRecording
from tests.dataset.shapes import plane_grid

__all__ = [
    "RERUN",
    "Contents",
    "compare",
    "dataset_recording",
    "demo_trial",
    "path_recording",
    "read_recording",
    "verify",
]

RERUN = Path(sys.executable).with_name("rerun")
"""The ``rerun`` command line of the virtual environment."""

SPONGE = (0.09, 0.06, 0.03)
PLATFORM = build_platform()


@dataclass(frozen=True)
class Contents:
    """What a recording holds: per entity its temporal rows and timelines (and its rows on
    each timeline), the static entities, and the number of blueprints."""

    rows: dict[str, int]
    timelines: dict[str, set[str]]
    static: set[str]
    blueprints: int
    recording_ids: list[str]
    rows_on: dict[tuple[str, str], int]


def read_recording(path: Path) -> Contents:
    """The contents of a ``.rrd`` file, read back with the rerun-sdk."""
    reader = RrdReader(path)
    rows: dict[str, int] = defaultdict(int)
    timelines: dict[str, set[str]] = defaultdict(set)
    static: set[str] = set()
    rows_on: dict[tuple[str, str], int] = defaultdict(int)
    for chunk in reader.stream():
        if chunk.is_static:
            static.add(chunk.entity_path)
            continue
        rows[chunk.entity_path] += chunk.num_rows
        timelines[chunk.entity_path] |= set(chunk.timeline_names)
        for timeline in chunk.timeline_names:
            rows_on[chunk.entity_path, timeline] += chunk.num_rows
    ids = [entry.recording_id for entry in reader.recordings()]
    blueprints = len(reader.blueprints())
    return Contents(dict(rows), dict(timelines), static, blueprints, ids, dict(rows_on))


def verify(path: Path) -> subprocess.CompletedProcess[str]:
    """``rerun rrd verify`` of a file."""
    return _rerun("verify", path)


def compare(a: Path, b: Path) -> subprocess.CompletedProcess[str]:
    """``rerun rrd compare`` of two files (exit status 0: the same data, in the same order)."""
    return _rerun("compare", a, b)


def _rerun(command: str, *files: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [str(RERUN), "rrd", command, *map(str, files)], capture_output=True, text=True, check=False
    )


def _poses(p: NDArray[np.float64], yaw: NDArray[np.float64], prefix: str) -> pd.DataFrame:
    """Pose columns of positions (n, 3) turned by ``yaw`` (n,) about z, upside down (z into
    the surface below)."""
    T = np.repeat(np.eye(4)[None], len(p), axis=0)
    c, s = np.cos(yaw), np.sin(yaw)
    T[:, :3, :3] = np.stack(
        [
            np.stack([c, s, 0 * c], 1),
            np.stack([s, -c, 0 * c], 1),
            np.stack([0 * c, 0 * c, -1 + 0 * c], 1),
        ],
        1,
    )
    T[:, :3, 3] = p
    return table_from_poses(T, prefix)


def demo_trial(series: str, trial: str, n: int, seed: int) -> DemoTrial:
    """A stroke along x over the plate: n filtered samples at 200 Hz, the middle half in
    contact, the raw export at 240 Hz with every tenth frame occluded."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) / 200.0
    x = np.linspace(-0.05, 0.05, n)
    lift = np.where(np.abs(np.arange(n) - n / 2) < n / 4, 0.0, 0.02)
    tool = np.stack([x, 0.002 * rng.standard_normal(n), lift + 0.001], 1)
    segmented = pd.concat([pd.DataFrame({"part": 0, "t": t}), _poses(tool, 0 * t, "tool")], axis=1)
    segmented["distance"] = lift + 0.001
    segmented["contact"] = lift == 0
    segmented["phase"] = np.where(segmented["contact"], 0, -1)
    m = round(n * 1.2)
    raw_t = np.arange(m) / 240.0
    raw_p = np.stack([np.interp(raw_t, t, tool[:, k]) for k in range(3)], 1)
    raw = pd.concat([pd.DataFrame({"t": raw_t}), _poses(raw_p, 0 * raw_t, "")], axis=1)
    raw["valid"] = np.arange(m) % 10 != 0
    touching = segmented[segmented["contact"]].reset_index(drop=True)
    surface = touching[["tool_px", "tool_py"]].to_numpy()
    features = pd.concat(
        [
            pd.DataFrame({"series": series, "trial": trial, "t": touching["t"], "phase": 0}),
            pd.DataFrame({"s": np.linspace(0.0, 1.0, len(touching))}),
            _poses(np.c_[surface, np.zeros(len(surface))], 0 * surface[:, 0], "eta"),
        ],
        axis=1,
    )
    return DemoTrial(series, trial, raw, segmented, features, np.eye(4))


def small_mesh() -> Mesh:
    """A 0.2 m plate in the plane z = 0, 2 cm cells."""
    return plane_grid(half_size=0.1, cells=10)


def dataset_recording(trials: list[DemoTrial]) -> DatasetRecording:
    mesh = small_mesh()
    x = mesh.vertices[:, 0]
    curvature = Curvature(
        10 * x, -5 * x, np.eye(3)[np.zeros(len(x), int)], np.eye(3)[np.ones(len(x), int)]
    )
    return DatasetRecording("lab", mesh, curvature, trials, SPONGE)


def _motion(n: int, in_range: bool) -> pd.DataFrame:
    s = np.linspace(0.0, 1.0, n)
    eta = np.stack([np.linspace(-0.05, 0.05, n), 0 * s, 0 * s], 1)
    table = pd.concat(
        [
            pd.DataFrame({"object": "plate", "path": "stroke", "point": np.arange(n), "s": s}),
            _poses(eta, 0 * s, "eta"),
            _poses(eta + np.array([0.0, 0.0, 0.003]), 0 * s, "tool"),
        ],
        axis=1,
    )
    for k, column in enumerate(XI_COLUMNS):
        table[column] = 0.001 * (k + 1) * np.sin(3 * s)
        table[f"var_{column}"] = 1e-8
    for k in range(3):
        table[f"w_{k}"] = [0.5, 0.3, 0.2][k]
        if in_range:
            table[f"in_range_{k}"] = s < 0.8
    if in_range:
        table["extrapolated"] = s >= 0.8
    return table


def _trajectory(m: int, n_points: int) -> pd.DataFrame:
    """m samples at 500 Hz: 10 % approach, 80 % along the n_points path, 10 % retreat."""
    t = np.arange(m) / 500.0
    u = np.clip((np.arange(m) - 0.1 * m) / (0.8 * m), 0.0, 1.0)
    segment = np.where(np.arange(m) < 0.1 * m, 0, np.where(u >= 1.0, 2, 1))
    q = PLATFORM.neutral + 0.1 * np.sin(2 * np.pi * t[:, None] / t[-1]) * np.ones(9)
    table = pd.DataFrame({"t": t, "s": u, "segment": segment, "path_point": u * (n_points - 1)})
    for prefix, values in (("q", q), ("qd", 0.2 * np.cos(t)[:, None] * np.ones(9))):
        table[joint_columns(prefix)] = values
    table[joint_columns("qdd")] = 0.1
    table[joint_columns("tau")] = 5.0
    return table


def _run(m: int) -> pd.DataFrame:
    t = np.arange(m) / 500.0
    pad = np.stack([np.linspace(-0.05, 0.05, m) + 0.55, 0 * t, 0 * t + 0.1], 1)
    table = pd.concat([pd.DataFrame({"t": t}), _poses(pad, 0 * t, "pad")], axis=1)
    contact = (t > 0.1 * t[-1]) & (t < 0.9 * t[-1])
    table["sponge_contact"] = contact
    table["mount_contact"] = False
    table["link_contact"] = False
    table["normal_force"] = np.where(contact, 1.2, 0.0)
    # 2 cm^2 cleaned at step 50, 1 cm^2 more at step 120
    table["cleaned_area_m2"] = 1e-4 * (2.0 * (np.arange(m) >= 50) + (np.arange(m) >= 120))
    return table


def path_recording(n_points: int = 40, m: int = 300, in_range: bool = True) -> PathRecording:
    """A path recording of a stroke over the small plate: n_points path points, m trajectory
    samples (and simulation steps), three points cleaned: two at step 50, one at step 120."""
    T_robot_object = np.eye(4)
    T_robot_object[:3, 3] = [0.55, 0.0, 0.1]
    return PathRecording(
        dataset="lab",
        obj="plate",
        path="stroke",
        mesh=small_mesh(),
        T_robot_object=T_robot_object,
        motion=_motion(n_points, in_range),
        labels=["k = 0 (all)", "k = 1 (a)", "k = 2 (b)"],
        trajectory=_trajectory(m, n_points),
        platform=PLATFORM,
        run=_run(m),
        cleaned=([(0.0, 0.0, 0.0), (0.002, 0.0, 0.0), (0.01, 0.0, 0.0)], [50, 50, 120]),
        sponge_size=SPONGE,
    )
