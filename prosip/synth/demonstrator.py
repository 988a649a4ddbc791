"""The simulated demonstrator: a person cleaning the front edge of the training sink with an
instrumented sponge, seen by an optical tracking system.

Each trial follows a contact path along the front-edge fillet (its position across the fillet
wanders within the series' range), at 0.1-0.3 m/s, varying along the path, with an approach and a
retreat in free space. At every path point the sponge is placed by the hidden policy
(:mod:`prosip.synth.policy`) from the features the dataset stages compute, plus slow per-sample
jitter of the hand, and pressed with the policy's force: how deep its face sinks is what makes
that force in the foam over the surface under it (:mod:`prosip.geometry.pressing`). The
tracking system reports the markers' rigid body in its own frame, with sensor noise, single
occluded frames and a few short gaps. The force/torque sensor between handle and sponge reports
the wrench the sponge passes on (the surface's pressure and Coulomb friction, and the sponge's
weight) in its own frame, at its own rate, on its own clock, with a bias and noise.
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
from prosip.geometry.pressing import (
    Foam,
    depth_for_force,
    pressing_force,
    pressure_centre,
    surface_offsets,
)
from prosip.geometry.rotations import invert_transform
from prosip.synth.policy import (
    SeriesStyle,
    TrialVariation,
    draw_variation,
    edge_sharpness,
    policy_force,
    policy_xi,
)
from prosip.synth.sink import SinkSpec, sink_profile, sink_surface_point
from prosip.tables.columns import FT_COLUMNS, pose_columns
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
        foam_modulus: the sponge foam's compressive modulus [Pa] (40 kPa: the whole face
            pressed flat is 7.2 N/mm).
        sponge_mass: the sponge and its plate under the force/torque sensor [kg].
        friction: Coulomb friction coefficient of the wet sponge on the object.
        T_body_tool: (4, 4) TCP in the tracked rigid body's frame.
        T_tool_sensor: (4, 4) the force/torque sensor's frame in the TCP's: behind the sponge
            and its plate, z pointing away from the face.
        T_object_tracking: (4, 4) tracking frame (Motive: y up) in the object frame.
        marker_offsets: (m, 3) the rigid body's markers in its frame [m].
    """

    sponge_size: tuple[float, float, float] = (0.09, 0.06, 0.03)
    foam_modulus: float = 40e3
    sponge_mass: float = 0.035
    friction: float = 0.5
    T_body_tool: FloatArray = field(
        default_factory=lambda: _pose(
            _rotation("x", 180.0) @ _rotation("z", 7.0), (0.004, -0.003, -0.052)
        )
    )
    T_tool_sensor: FloatArray = field(
        default_factory=lambda: _pose(_rotation("x", 180.0) @ _rotation("z", 30.0), (0, 0, -0.038))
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

    @property
    def foam(self) -> Foam:
        """The sponge as foam pressed face-first."""
        return Foam(self.sponge_size, self.foam_modulus)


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
        jitter_position, jitter_yaw: standard deviation of the hand's slow jitter [m], [rad];
        jitter_force: of its force, relative.
        jitter_hz: bandwidth of that jitter [Hz].
        occluded_frames: single occluded frames per trial; gaps: short gaps per trial.
        max_gap_frames: longest short gap [frames].
        ft_rate_hz: the force/torque sensor's rate [Hz].
        ft_clock_offset: range of its clock's time at the tracking's zero [s].
        ft_noise: its noise per axis, force [N] and torque [N m].
        ft_bias: standard deviation of its bias per axis, force [N] and torque [N m].
    """

    trials: tuple[int, ...] = (12, 11, 11, 11)
    rate_hz: float = 240.0
    speed: tuple[float, float] = (0.15, 0.25)
    plan_span: float = np.deg2rad(40.0)
    hover_s: float = 0.3
    approach_s: float = 0.4
    retreat_s: float = 0.4
    lift: float = 0.05
    position_noise: float = 0.00015
    rotation_noise: float = np.deg2rad(0.05)
    jitter_position: float = 0.0002
    jitter_yaw: float = np.deg2rad(0.3)
    jitter_force: float = 0.05
    jitter_hz: float = 1.0
    occluded_frames: int = 6
    gaps: int = 2
    max_gap_frames: int = 12
    ft_rate_hz: float = 1000.0
    ft_clock_offset: tuple[float, float] = (0.5, 30.0)
    ft_noise: tuple[float, float] = (0.05, 0.002)
    ft_bias: tuple[float, float] = (2.0, 0.05)


@dataclass(frozen=True)
class Demonstration:
    """One simulated trial.

    Attributes:
        series, trial: names.
        truth: noise-free table: ``t``, the rigid body ``px..qz`` in the tracking frame,
            ``valid``, ``contact`` (the true interaction phase), ``tool_px..tool_qz`` (TCP in O),
            ``path_px..path_pz`` (the contact point the person follows; NaN in free motion),
            ``f_n`` and ``f_t``: the normal force the sponge presses with and the friction
            force along the surface [N].
        recorded: what the tracking system reports: ``t, px..qz, valid`` (NaN when occluded).
        wrench: what the force/torque sensor reports (``t`` on its clock, ``fx..tz``).
        t_touch, t_leave: true times the sponge face reaches and leaves the surface [s].
        ft_clock_offset: the sensor clock's time when the tracking clock reads 0 [s].
    """

    series: str
    trial: str
    truth: pd.DataFrame
    recorded: pd.DataFrame
    wrench: pd.DataFrame
    t_touch: float
    t_leave: float
    ft_clock_offset: float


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
    n = len(times)
    hand = np.column_stack(
        [
            _jitter(n, config.rate_hz, config.jitter_hz, sigma, rng)
            for sigma in (config.jitter_position, config.jitter_yaw, config.jitter_force)
        ]
    )
    T_oc, xi, _ = sponge_on_path(mesh, curvature, surface, style, lab.foam, variation, hand)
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
    foam: Foam,
    variation: TrialVariation | None = None,
    hand: FloatArray | None = None,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Where the person puts the sponge along a contact path, and how hard they press it.

    Args:
        mesh, curvature: the object.
        surface: (n) points of the contact path, in order.
        style: the series.
        foam: the sponge; against its half-width (its size across the tool x axis, halved)
            the person judges how sharp an edge is.
        variation: the trial's deviation from the series (none: its mean).
        hand: (n, 3) the hand's jitter: across the path [m], about the normal [rad], and of
            the force, relative (none: no jitter).

    Returns:
        ``T_object_contact`` (n, 4, 4), the contact frames along the path; ``xi`` (n, 6), the
        sponge pose in each of them (``T_object_tool = T_object_contact @ H(xi)``), its depth
        ``d_z`` what makes the force in the foam over the surface under the face; and that
        normal force (n,) [N].
    """
    tangents = path_tangents(surface.points, TANGENT_WINDOW)
    T_oc = np.tile(np.eye(4), (len(tangents), 1, 1))
    T_oc[:, :3, :3] = contact_frames(mesh.normals_at(surface), tangents)
    T_oc[:, :3, 3] = surface.points
    at = curvature_at(mesh, curvature, surface)
    across = _across(T_oc[:, :3, :3], at.d_max)
    half_width = 0.5 * foam.size[1]
    sharpness = edge_sharpness(at.k_max, half_width)
    xi = policy_xi(sharpness, across, style, variation)
    force = policy_force(sharpness, variation)
    if hand is not None:
        xi[:, 1] += hand[:, 0]
        xi[:, 5] = np.sin(np.arcsin(xi[:, 5]) + hand[:, 1] / 2)
        force = force * (1.0 + hand[:, 2])
    # the tool's z is C's z (the sponge only turns about the normal): sinking is along d_z
    offsets = surface_offsets(mesh, T_oc @ transform_from_xi(xi), foam)
    xi[:, 2] = depth_for_force(offsets, foam, force)
    return T_oc, xi, force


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
    """One trial: the true motion, seen by the tracking system with noise and occlusions, and
    the sponge's wrench, seen by the force/torque sensor."""
    t, T_object_tool, aimed, t_touch, t_leave = trial_motion(
        mesh, curvature, spec, style, draw_variation(rng), lab, config, rng
    )
    contact = contact_wrench(mesh, T_object_tool, lab, config.rate_hz)
    T_body = (
        invert_transform(lab.T_object_tracking) @ T_object_tool @ invert_transform(lab.T_body_tool)
    )
    truth = pd.concat([pd.DataFrame({"t": t}), table_from_poses(T_body)], axis=1)
    truth["valid"] = True
    truth["contact"] = (t >= t_touch) & (t <= t_leave)
    truth = pd.concat([truth, table_from_poses(T_object_tool, "tool")], axis=1)
    truth[["path_px", "path_py", "path_pz"]] = aimed
    truth["f_n"] = -contact[:, 2]
    truth["f_t"] = np.linalg.norm(contact[:, :2], axis=1)
    recorded = pd.concat(
        [pd.DataFrame({"t": t}), table_from_poses(_record(T_body, config, rng))], axis=1
    )
    valid = _occlusions(len(t), config, rng)
    recorded.loc[~valid, pose_columns()] = np.nan
    recorded["valid"] = valid
    offset = float(rng.uniform(*config.ft_clock_offset))
    sensed = _sensed(t, sensor_wrench(T_object_tool, contact, lab), offset, config, rng)
    return Demonstration(style.name, trial, truth, recorded, sensed, t_touch, t_leave, offset)


_GRAVITY = np.array([0.0, 0.0, -9.81])  # [m/s^2] in the object frame (z up)
_SLIDING = 1e-3  # [m/s] slower than this along the surface, the sponge sticks


def contact_wrench(mesh: Mesh, T_object_tool: FloatArray, lab: Lab, rate_hz: float) -> FloatArray:
    """(n, 6) the wrench the surface exerts on the sponge's face, in the tool frame, about the
    TCP: force [N] (the foam's push along -z, Coulomb friction against the sliding in the
    face's plane) and torque [N m], for TCP poses (n, 4, 4) sampled at ``rate_hz`` [Hz]."""
    foam = lab.foam
    offsets = surface_offsets(mesh, T_object_tool, foam)
    press = pressing_force(offsets, foam)
    velocity = np.gradient(T_object_tool[:, :3, 3], 1.0 / rate_hz, axis=0)
    sliding = np.einsum("nji,nj->ni", T_object_tool[:, :3, :2], velocity)
    speed = np.linalg.norm(sliding, axis=1, keepdims=True)
    direction = np.where(speed > _SLIDING, sliding / np.maximum(speed, _SLIDING), 0.0)
    force = np.column_stack([-lab.friction * press[:, None] * direction, -press])
    centre = np.zeros((len(press), 3))
    centre[:, :2] = np.nan_to_num(pressure_centre(offsets, foam))
    return np.column_stack([force, np.cross(centre, force)])


def sensor_wrench(T_object_tool: FloatArray, contact: FloatArray, lab: Lab) -> FloatArray:
    """(n, 6) what the force/torque sensor between handle and sponge reads without bias or
    noise: the ``contact`` wrench (n, 6) (:func:`contact_wrench`) and the weight of the
    sponge and its plate, about the sensor's origin, in the sensor frame [N, N m]."""
    R_ts, p_ts = lab.T_tool_sensor[:3, :3], lab.T_tool_sensor[:3, 3]
    weight = lab.sponge_mass * np.einsum("nji,j->ni", T_object_tool[:, :3, :3], _GRAVITY)
    sponge_centre = np.array([0.0, 0.0, -0.5 * lab.sponge_size[2]])
    force = contact[:, :3] + weight
    torque = (
        contact[:, 3:] - np.cross(p_ts, contact[:, :3]) + np.cross(sponge_centre - p_ts, weight)
    )
    return np.column_stack([force @ R_ts, torque @ R_ts])


def _sensed(
    t: FloatArray,
    wrench: FloatArray,
    offset: float,
    config: DemoConfig,
    rng: np.random.Generator,
) -> pd.DataFrame:
    """The sensor's export: the wrench (n, 6) at tracking times ``t`` (n,) [s], sampled at the
    sensor's rate on its own clock (``offset`` [s] at the tracking's zero), from a little
    before the tracking starts to a little after it ends, with a bias and noise."""
    dt = 1.0 / config.ft_rate_hz
    first = np.ceil((offset - 0.1) / dt) * dt
    clock = np.arange(first, offset + t[-1] + 0.1, dt)
    local = np.clip(clock - offset, t[0], t[-1])
    sampled = np.column_stack([np.interp(local, t, wrench[:, k]) for k in range(6)])
    scale = np.repeat([config.ft_bias, config.ft_noise], 3, axis=1)
    bias = rng.normal(0.0, scale[0])
    noisy = sampled + bias + rng.normal(0.0, 1.0, sampled.shape) * scale[1]
    return pd.DataFrame(np.column_stack([clock, noisy]), columns=list(FT_COLUMNS))
