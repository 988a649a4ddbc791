"""The simulated demonstrator: a person cleaning the front edge of the training sink with an
instrumented sponge, seen by an optical tracking system.

Each trial follows a contact path along the front-edge fillet (its position across the fillet
wanders within the series' range), at a speed that varies along the path, with an approach and a
retreat in free space. At every path point the sponge is placed by the hidden policy
(:mod:`prosip.synth.policy`) from the features the dataset stages compute, plus slow per-sample
jitter of the hand. The tracking system reports the markers' rigid body in its own frame, with
sensor noise, single occluded frames and a few short gaps.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import igl
import numpy as np
import pandas as pd
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation
from tqdm import tqdm

from prosip.dataset.filtering import lowpass
from prosip.dataset.projection import ProjectionConfig, contact_frames, path_tangents
from prosip.errors import SettingError
from prosip.geometry.curvature import Curvature, curvature_at, quadric_curvatures
from prosip.geometry.mesh import Mesh, SurfacePoints
from prosip.geometry.polyline import arc_length
from prosip.geometry.rotations import invert_transform
from prosip.synth.policy import (
    MIN_DEPTH,
    SeriesStyle,
    TrialVariation,
    draw_variation,
    edge_sharpness,
    policy_xi,
)
from prosip.synth.sink import SinkSpec, sink_profile, sink_surface_point
from prosip.tables.columns import pose_columns
from prosip.tables.poses import table_from_poses
from prosip.tables.xi import transform_from_xi

__all__ = [
    "FELT_RADIUS",
    "TANGENT_WINDOW",
    "DemoConfig",
    "Demonstration",
    "Lab",
    "demonstrate",
    "sponge_on_path",
    "trial_motion",
    "trial_name",
    "true_curvature",
]

FloatArray = NDArray[np.float64]


def _rotation(axis: str, degrees: float) -> FloatArray:
    return Rotation.from_euler(axis, degrees, degrees=True).as_matrix()


def _pose(R: FloatArray, p: tuple[float, float, float]) -> FloatArray:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, p
    return T


TANGENT_WINDOW = ProjectionConfig().tangent_window
"""The person's path direction is taken like the dataset's: over the same arc length [m]."""


@dataclass(frozen=True)
class Lab:
    """The instrumented sponge and the tracking calibration of the simulated lab.

    Attributes:
        sponge_size: (3,) the sponge box: length (TCP x), width (y), thickness (z) [m].
        T_body_tool: (4, 4) TCP in the tracked rigid body's frame.
        T_object_tracking: (4, 4) tracking frame (Motive: y up) in the object frame.
        marker_offsets: (m, 3) the rigid body's markers in its frame [m].
    """

    sponge_size: tuple[float, float, float] = (0.09, 0.06, 0.03)
    T_body_tool: FloatArray = field(
        default_factory=lambda: _pose(
            _rotation("x", 180.0) @ _rotation("z", 7.0), (0.004, -0.003, -0.052)
        )
    )
    T_object_tracking: FloatArray = field(
        default_factory=lambda: _pose(
            _rotation("z", 20.0) @ _rotation("x", 90.0), (0.42, -1.35, -0.93)
        )
    )
    marker_offsets: FloatArray = field(
        default_factory=lambda: np.array(
            [[0.03, 0.01, 0.0], [-0.025, 0.015, 0.005], [0.0, -0.02, 0.01], [0.04, -0.012, 0.0]]
        )
    )

    @property
    def half_width(self) -> float:
        """Half the sponge's width (its size along the tool y) [m]."""
        return 0.5 * self.sponge_size[1]


@dataclass(frozen=True)
class DemoConfig:
    """Settings of the simulated demonstrations.

    Attributes:
        trials: number of trials of each series.
        rate_hz: capture rate of the tracking system [Hz].
        speed: range of a trial's mean speed along the path [m/s].
        plan_span: half of the plan angle the path covers about the front centre [rad].
        hover_s, approach_s, retreat_s: durations of the free-motion parts [s].
        lift: height of the sponge above the surface before and after contact [m].
        position_noise: tracking noise per axis [m]; rotation_noise: per axis [rad].
        jitter_position, jitter_yaw: standard deviation of the hand's slow jitter [m], [rad].
        jitter_hz: bandwidth of that jitter [Hz].
        occluded_frames: single occluded frames per trial; gaps: short gaps per trial.
        max_gap_frames: longest short gap [frames].
    """

    trials: tuple[int, ...] = (12, 11, 11, 11)
    rate_hz: float = 240.0
    speed: tuple[float, float] = (0.018, 0.026)
    plan_span: float = np.deg2rad(40.0)
    hover_s: float = 0.3
    approach_s: float = 0.75
    retreat_s: float = 0.8
    lift: float = 0.05
    position_noise: float = 0.00015
    rotation_noise: float = np.deg2rad(0.05)
    jitter_position: float = 0.0002
    jitter_yaw: float = np.deg2rad(0.3)
    jitter_hz: float = 1.0
    occluded_frames: int = 6
    gaps: int = 2
    max_gap_frames: int = 12


@dataclass(frozen=True)
class Demonstration:
    """One simulated trial.

    Attributes:
        series, trial: names.
        truth: noise-free table: ``t``, the rigid body ``px..qz`` in the tracking frame,
            ``valid``, ``contact`` (the true interaction phase), ``tool_px..tool_qz`` (TCP in O),
            ``path_px..path_pz`` (the contact point the person follows; NaN in free motion).
        recorded: what the tracking system reports: ``t, px..qz, valid`` (NaN when occluded).
        t_touch, t_leave: true times the sponge face reaches and leaves the surface [s].
    """

    series: str
    trial: str
    truth: pd.DataFrame
    recorded: pd.DataFrame
    t_touch: float
    t_leave: float


def _front_edge_path(
    spec: SinkSpec, style: SeriesStyle, rng: np.random.Generator, span: float, n: int
) -> tuple[FloatArray, FloatArray]:
    """Plan angles [rad] and profile arc lengths [m] of a wandering path along the front edge."""
    u = np.linspace(0.0, 1.0, n)
    span_a, span_b = span * rng.uniform(0.9, 1.05, size=2)
    theta = -np.pi / 2 + style.direction * (-span_a + (span_a + span_b) * u)
    lo, hi = style.arc
    waves = rng.uniform(1.5, 3.0)
    wander = 0.5 + 0.5 * np.sin(2 * np.pi * waves * u + rng.uniform(0, 2 * np.pi))
    v0, v1 = sink_profile(spec).parts["front_edge"]
    return theta, v0 + (lo + (hi - lo) * wander) * (v1 - v0)


def _path_times(length: FloatArray, mean_speed: float, rng: np.random.Generator) -> FloatArray:
    """Time [s] at which the path reaches each arc length [m]; the speed varies along the path
    and ramps up and down at its ends."""
    s = length
    total = s[-1]
    ramp = np.clip(np.minimum(s, total - s) / 0.015, 0.2, 1.0)
    speed = (
        mean_speed
        * ramp
        * (1.0 + 0.3 * np.sin(2 * np.pi * s / rng.uniform(0.1, 0.2) + rng.uniform(0, 2 * np.pi)))
    )
    dt = np.diff(s) / (0.5 * (speed[1:] + speed[:-1]))
    return np.concatenate([[0.0], np.cumsum(dt)])


def _jitter(
    n: int, rate_hz: float, bandwidth_hz: float, sigma: float, rng: np.random.Generator
) -> FloatArray:
    """(n,) slow random motion of standard deviation ``sigma``."""
    # Filtered noise is pinned to its raw samples at the ends: draw a margin and drop it.
    margin = int(np.ceil(2.0 * rate_hz / bandwidth_hz))
    slow = lowpass(rng.normal(size=n + 2 * margin), rate_hz, bandwidth_hz, order=2)[margin:-margin]
    return sigma * slow / slow.std()


def _contact_path(
    mesh: Mesh, spec: SinkSpec, style: SeriesStyle, config: DemoConfig, rng: np.random.Generator
) -> tuple[FloatArray, SurfacePoints]:
    """Sample times [s] from 0 and the contact points of the path at the capture rate."""
    theta, v = _front_edge_path(spec, style, rng, config.plan_span, 4000)
    dense = mesh.closest_points(sink_surface_point(spec, theta, v)).points
    s = arc_length(dense)
    t = _path_times(s, rng.uniform(*config.speed), rng)
    times = np.arange(0.0, t[-1], 1.0 / config.rate_hz)
    u = np.interp(np.interp(times, t, s), s, np.linspace(0.0, 1.0, len(s)))
    grid = np.linspace(0.0, 1.0, len(s))
    points = sink_surface_point(spec, np.interp(u, grid, theta), np.interp(u, grid, v))
    return times, mesh.closest_points(points)


def trial_motion(
    mesh: Mesh,
    curvature: Curvature,
    spec: SinkSpec,
    style: SeriesStyle,
    variation: TrialVariation,
    lab: Lab,
    config: DemoConfig,
    rng: np.random.Generator,
) -> tuple[FloatArray, FloatArray, FloatArray, float, float]:
    """The true TCP motion of one trial.

    Returns:
        ``t`` (n,) [s] from 0 at the capture rate, ``T_object_tool`` (n, 4, 4), the contact
        point the person aims at (n, 3) [m] (NaN in free motion), and the true times of
        touching and leaving the surface [s].
    """
    times, surface = _contact_path(mesh, spec, style, config, rng)
    T_oc, xi = sponge_on_path(mesh, curvature, surface, style, lab.half_width, variation)
    n = len(times)
    xi[:, 1] += _jitter(n, config.rate_hz, config.jitter_hz, config.jitter_position, rng)
    xi[:, 2] = np.maximum(
        xi[:, 2] + _jitter(n, config.rate_hz, config.jitter_hz, config.jitter_position, rng),
        MIN_DEPTH,
    )
    yaw = 2 * np.arcsin(xi[:, 5]) + _jitter(
        n, config.rate_hz, config.jitter_hz, config.jitter_yaw, rng
    )
    xi[:, 5] = np.sin(yaw / 2)
    path = T_oc @ transform_from_xi(xi)
    inward = T_oc[:, :3, 2]
    approach, t_touch = _free_motion(path[0], inward[0], xi[0, 2], config, arriving=True)
    retreat, t_leave = _free_motion(path[-1], inward[-1], xi[-1, 2], config, arriving=False)
    T = np.concatenate([approach, path, retreat])
    t = np.arange(len(T)) / config.rate_hz
    aimed = np.full((len(T), 3), np.nan)
    aimed[len(approach) : len(approach) + n] = surface.points
    return t, T, aimed, t_touch, t[len(approach) + n - 1] + t_leave


def sponge_on_path(
    mesh: Mesh,
    curvature: Curvature,
    surface: SurfacePoints,
    style: SeriesStyle,
    half_width: float,
    variation: TrialVariation | None = None,
) -> tuple[FloatArray, FloatArray]:
    """Where the person puts the sponge along a contact path, without the hand's jitter.

    Args:
        mesh, curvature: the object.
        surface: (n) points of the contact path, in order.
        style: the series.
        half_width: the sponge's half-width [m] (its size across the tool x axis, halved),
            against which the person judges how sharp an edge is.
        variation: the trial's deviation from the series (none: its mean).

    Returns:
        ``T_object_contact`` (n, 4, 4), the contact frames along the path, and ``xi`` (n, 6),
        the sponge pose in each of them; ``T_object_tool = T_object_contact @ H(xi)``.
    """
    tangents = path_tangents(surface.points, TANGENT_WINDOW)
    T_oc = np.tile(np.eye(4), (len(tangents), 1, 1))
    T_oc[:, :3, :3] = contact_frames(mesh.normals_at(surface), tangents)
    T_oc[:, :3, 3] = surface.points
    at = curvature_at(mesh, curvature, surface)
    across = _across(T_oc[:, :3, :3], at.d_max)
    xi = policy_xi(edge_sharpness(at.k_max, half_width), across, style, variation)
    return T_oc, xi


def _across(R_object_contact: FloatArray, d_max: FloatArray) -> FloatArray:
    """(n, 2) the maximum principal directions (n, 3) in C's x-y plane, unit, on C's +y side;
    C's y where the surface is flat and has no principal direction (the edge response is 0
    there, so the direction does not matter)."""
    local = np.einsum("nji,nj->ni", R_object_contact[:, :, :2], d_max)
    local *= np.where(local[:, 1:] < 0.0, -1.0, 1.0)
    norm = np.linalg.norm(local, axis=1, keepdims=True)
    return np.where(norm > 1e-12, local / np.maximum(norm, 1e-300), [0.0, 1.0])


def _free_motion(
    T_contact: FloatArray, inward: FloatArray, depth: float, config: DemoConfig, arriving: bool
) -> tuple[FloatArray, float]:
    """Hover and approach (or retreat and hover) along the normal, keeping the contact pose's
    orientation, so that the face-to-surface distance is ``lift - depth`` throughout.

    The height above the contact pose is ``lift (1 - tau / D)^2`` on the way in and
    ``lift (tau / D)^2`` on the way out: the sponge still moves at a few cm/s when it touches.

    Returns:
        (k, 4, 4) poses, excluding the contact pose itself, and the time of touching [s]: from
        the first returned pose when arriving, from the contact pose when leaving.
    """
    dt = 1.0 / config.rate_hz
    hover = np.full(round(config.hover_s / dt), config.lift)
    steps = round((config.approach_s if arriving else config.retreat_s) / dt)
    duration = steps * dt
    level = duration * np.sqrt(depth / config.lift)
    if arriving:
        tau = np.arange(steps) * dt
        lift = np.concatenate([hover, config.lift * (1 - tau / duration) ** 2])
        touch = len(hover) * dt + duration - level
    else:
        tau = np.arange(1, steps + 1) * dt
        lift = np.concatenate([config.lift * (tau / duration) ** 2, hover])
        touch = level
    T = np.tile(T_contact, (len(lift), 1, 1))
    T[:, :3, 3] -= lift[:, None] * inward
    return T, touch


def _record(
    T_tracking_body: FloatArray, config: DemoConfig, rng: np.random.Generator
) -> FloatArray:
    """(n, 4, 4) poses as the tracking system measures them (noisy)."""
    n = len(T_tracking_body)
    noise = Rotation.from_rotvec(rng.normal(0.0, config.rotation_noise, size=(n, 3))).as_matrix()
    T = T_tracking_body.copy()
    T[:, :3, :3] = T[:, :3, :3] @ noise
    T[:, :3, 3] += rng.normal(0.0, config.position_noise, size=(n, 3))
    return T


def _occlusions(n: int, config: DemoConfig, rng: np.random.Generator) -> NDArray[np.bool_]:
    """(n,) True for frames the tracking system sees."""
    valid = np.ones(n, dtype=bool)
    valid[rng.choice(np.arange(20, n - 20), config.occluded_frames, replace=False)] = False
    for start in rng.choice(np.arange(50, n - 50), config.gaps, replace=False):
        valid[start : start + rng.integers(3, config.max_gap_frames + 1)] = False
    return valid


FELT_RADIUS = 0.5
"""The scale at which the simulated person feels the surface, in sponge half-widths (15 mm for
the demo sponge): the size of the surface patch a reading is fitted over, and how far across an
edge the sponge meets it."""


def true_curvature(mesh: Mesh, half_width: float) -> Curvature:
    """The curvature the simulated person feels with a sponge of half-width ``half_width`` [m]:
    the surface at the sponge's scale, libigl's quadric fit at each vertex of the demo world's
    fine mesh over a ball of about :data:`FELT_RADIUS` half-widths (a whole number of the mesh's
    mean edge lengths, as libigl takes it), met across an edge as far as that (its ``reach``).

    It is the world's truth, deliberately neither of the dataset's estimators: the ``vertex``
    one fits over rings at the mesh's own scale, the ``sponge`` one fits the normals of area
    samples with a smooth weight. On the demo front edges it reads 5-13 % above the fillet's
    1/r at its middle (a quadric fitted over the flats beside it overshoots).
    """
    edge = float(igl.avg_edge_length(mesh.vertices, mesh.faces))
    rings = max(1, round(FELT_RADIUS * half_width / edge))
    return quadric_curvatures(mesh, rings, ball=True, reach=FELT_RADIUS * half_width)


def trial_name(j: int) -> str:
    """Name of the j-th trial of a series."""
    return f"trial_{j:02d}"


def demonstrate(
    mesh: Mesh,
    curvature: Curvature,
    spec: SinkSpec,
    styles: tuple[SeriesStyle, ...],
    lab: Lab,
    config: DemoConfig,
    seed: int,
    progress: bool = False,
) -> list[Demonstration]:
    """All simulated trials of all series, deterministic for a seed (``progress``: show a
    progress bar on stderr).

    Raises:
        SettingError: if ``config.trials`` does not hold one trial count per series style.
    """
    if len(styles) != len(config.trials):
        names = ", ".join(style.name for style in styles)
        raise SettingError(
            "trials",
            f"is {config.trials!r}; it must have {len(styles)} counts, one per series ({names})",
            owner="DemoConfig",
        )
    rng = np.random.default_rng(seed)
    jobs = [
        (style, j) for style, count in zip(styles, config.trials, strict=True) for j in range(count)
    ]
    return [
        _demonstration(mesh, curvature, spec, style, trial_name(j), lab, config, rng)
        for style, j in tqdm(jobs, desc="demonstrations", disable=not progress)
    ]


def _demonstration(
    mesh: Mesh,
    curvature: Curvature,
    spec: SinkSpec,
    style: SeriesStyle,
    trial: str,
    lab: Lab,
    config: DemoConfig,
    rng: np.random.Generator,
) -> Demonstration:
    """One trial: the true motion, seen by the tracking system with noise and occlusions."""
    t, T_object_tool, aimed, t_touch, t_leave = trial_motion(
        mesh, curvature, spec, style, draw_variation(rng), lab, config, rng
    )
    T_body = (
        invert_transform(lab.T_object_tracking) @ T_object_tool @ invert_transform(lab.T_body_tool)
    )
    truth = pd.concat([pd.DataFrame({"t": t}), table_from_poses(T_body)], axis=1)
    truth["valid"] = True
    truth["contact"] = (t >= t_touch) & (t <= t_leave)
    truth = pd.concat([truth, table_from_poses(T_object_tool, "tool")], axis=1)
    truth[["path_px", "path_py", "path_pz"]] = aimed
    recorded = pd.concat(
        [pd.DataFrame({"t": t}), table_from_poses(_record(T_body, config, rng))], axis=1
    )
    valid = _occlusions(len(t), config, rng)
    recorded.loc[~valid, pose_columns()] = np.nan
    recorded["valid"] = valid
    return Demonstration(style.name, trial, truth, recorded, t_touch, t_leave)
