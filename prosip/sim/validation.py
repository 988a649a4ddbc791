"""Replay a planned trajectory in MuJoCo and measure what it did to the object.

:func:`validate_trajectory` builds the scene (robot, compliant sponge, the object's faces near
the path as prisms), runs the compliant controller along the trajectory
(:func:`simulate`) and reduces the run to :class:`~prosip.sim.metrics.ValidationMetrics`
(:func:`validation_metrics`): contact, normal force, collisions of the mounting plate and of
the robot's links with the object, TCP tracking, the cleaned surface and the real-time factor.
:func:`run_table` is what happened at every step, as a table (the recordings play it back).

Each step is ``mj_step1`` (kinematics, collisions, bias forces of the current state), the
controller, ``mj_step2`` (constraint forces and integration): everything recorded for a step
belongs to the state at its start, the same instant as the step's command.

Collisions are found with the prisms, i.e. the faces within ``prism_margin`` plus the sponge's
half-diagonal of the path; a link that enters the object elsewhere is found by
:func:`prosip.sim.clearance.link_hits` on the simulated joints (``link_object_*``).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree

from prosip.errors import SimulationError
from prosip.geometry.mesh import Mesh
from prosip.geometry.rotations import angle_between_matrices, transform_points
from prosip.geometry.sampling import SurfaceSamples
from prosip.robot.platform import SPONGE_LINK, Platform
from prosip.robot.trajectory import Trajectory
from prosip.settings import Settings, setting
from prosip.sim.cleaning import (
    NEVER_CLEANED,
    cell_pressures,
    cleaning_samples,
    cleaning_steps,
    faces_near_path,
    in_band,
)
from prosip.sim.clearance import LinkHits, link_hits
from prosip.sim.controller import (
    ControllerGains,
    Reference,
    TaskSpaceImpedance,
    reference_at_steps,
)
from prosip.sim.metrics import ValidationMetrics
from prosip.sim.report import FORCE_LIMIT
from prosip.sim.scene import GeomRole, Scene, SceneConfig, build_scene
from prosip.tables.columns import joint_columns
from prosip.tables.poses import table_from_poses

__all__ = [
    "CleanedSurface",
    "SimulationRun",
    "Validation",
    "ValidationConfig",
    "cleaned_points",
    "faces_in_reach",
    "run_cleaning",
    "run_table",
    "simulate",
    "stray_contacts",
    "validate_trajectory",
    "validation_metrics",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]
Progress = Callable[[int], None]


@dataclass(frozen=True)
class ValidationConfig(Settings):
    """Settings of a validation run.

    Attributes:
        scene: the simulated scene.
        gains: the controller.
        prism_margin: faces within the sponge's half-diagonal plus this of the path become
            prisms [m].
        band_distance: the target band runs this far either side of the path [m].
        contact_radius: a path point counts as touched when, at the step the pad's face passed
            nearest it, the sponge touched the object and the point lay under the face within
            this of its plane [m].
        clean_spacing: the surface near the path is measured at samples no farther apart than
            this [m] (:func:`prosip.sim.cleaning.cleaning_samples`).
        clean_tolerance: a cleaned sample lies within this of the pad's face plane [m].
        clean_pressure: a cell of the pad cleans where it presses at least this [Pa].
        stray_margin: a contact of the sponge farther than this outside the commanded pad's
            face (in its plane) touches the object where it should not [m].
        progress_every: steps between calls of the progress hook.
    """

    scene: SceneConfig = setting(factory=SceneConfig, doc="the simulated scene")
    gains: ControllerGains = setting(
        factory=ControllerGains, doc="the task-space impedance of the controller"
    )
    prism_margin: float = setting(
        0.03,
        low=0,
        low_open=True,
        doc=(
            "faces within the sponge's half-diagonal plus this of the path are collidable prisms "
            "[m]"
        ),
    )
    band_distance: float = setting(
        0.005, low=0, low_open=True, doc="the target band runs this far either side of the path [m]"
    )
    contact_radius: float = setting(
        0.005,
        low=0,
        low_open=True,
        doc=(
            "a path point is in contact when, as the pad passes nearest it, the sponge touches and "
            "the point lies under its face within this of its plane [m]"
        ),
    )
    clean_spacing: float = setting(
        0.001,
        low=0.0001,
        doc="the cleaned surface is measured at samples no farther apart than this [m]",
    )
    clean_tolerance: float = setting(
        0.002, low=0, doc="a cleaned sample lies within this of the pad's face plane [m]"
    )
    clean_pressure: float = setting(
        50.0,
        low=0,
        doc=(
            "a cell of the pad cleans where it presses at least this [Pa] (1.3 N spread flat "
            "over a 90 x 60 mm face is 240 Pa)"
        ),
    )
    stray_margin: float = setting(
        0.005,
        low=0,
        doc="a sponge contact this far outside the commanded pad's face is a stray contact [m]",
    )
    progress_every: int = setting(250, low=1, doc="simulation steps between progress updates")


@dataclass(frozen=True)
class SimulationRun:
    """What happened at every simulation step.

    Attributes:
        t: (n,) step times [s].
        q: (n, 9) simulated joints [m, rad].
        T_robot_tcp: (n, 4, 4) simulated rigid TCP (``tcp_rigid``) in R.
        T_robot_pad: (n, 4, 4) the compressed pad's face in R: the TCP moved along its z by
            the mean compression of the columns that touch (the TCP where none does).
        compression: (n, nx, ny) each foam column's compression [m].
        sponge_contact, mount_contact, link_contact: (n,) whether the sponge (one of its
            foam columns pressed), the mounting plate, any other robot geom touches the
            object.
        normal_force: (n,) the force the sponge presses the object with along the contact
            normal [N] (the opposite of the object's push on it, along the reference's normal).
        force_command: (n,) the normal force commanded (0 where none is).
        pressing: (n,) whether the normal was force-controlled.
        contact_steps, contact_points, contact_forces: every contact of the sponge with the
            object: (c,) its step, (c, 3) where in R [m], (c,) its normal force [N].
        torque_saturated: (n,) whether an arm torque command exceeded its joint's limit.
        initial_retraction: how far the deepest foam column was pushed in at the start to
            leave an object it started inside [m].
        warnings: MuJoCo's warnings during the run and how often each was raised (e.g.
            ``mjWARN_BADQACC``: the simulation went unstable and MuJoCo reset its state).
        wall_seconds: wall time of the stepping loop [s].
    """

    t: FloatArray
    q: FloatArray
    T_robot_tcp: FloatArray
    T_robot_pad: FloatArray
    compression: FloatArray
    sponge_contact: BoolArray
    mount_contact: BoolArray
    link_contact: BoolArray
    normal_force: FloatArray
    force_command: FloatArray
    pressing: BoolArray
    contact_steps: IntArray
    contact_points: FloatArray
    contact_forces: FloatArray
    torque_saturated: BoolArray
    initial_retraction: float
    warnings: dict[str, int]
    wall_seconds: float


@dataclass(frozen=True)
class CleanedSurface:
    """The surface near the path, and what of it a run cleaned (:func:`run_cleaning`).

    Attributes:
        samples: (S,) area-uniform samples of the simulated faces, in O.
        steps: (S,) the step of the run at which each was first cleaned, NEVER_CLEANED for a
            sample never cleaned.
        band: (S,) whether each lies in the target band along the path (``band_distance``
            either side).
        sponge_band: (S,) whether each lies in the band as wide as the sponge along the path.
    """

    samples: SurfaceSamples
    steps: IntArray
    band: BoolArray
    sponge_band: BoolArray

    @property
    def cleaned(self) -> BoolArray:
        """(S,) whether each sample was cleaned."""
        cleaned: BoolArray = self.steps != NEVER_CLEANED
        return cleaned


@dataclass(frozen=True)
class Validation:
    """A validation run: its metrics, the run itself, the scene it ran in, and the cleaned
    surface."""

    metrics: ValidationMetrics
    run: SimulationRun
    scene: Scene
    cleaning: CleanedSurface


def validate_trajectory(
    platform: Platform,
    mesh: Mesh,
    T_robot_object: ArrayLike,
    trajectory: Trajectory,
    path_points: ArrayLike,
    config: ValidationConfig = ValidationConfig(),
    progress: Progress | None = None,
    press: tuple[ArrayLike, ArrayLike] | None = None,
) -> Validation:
    """Simulate a planned trajectory against the object and measure it.

    Args:
        platform: the robot description.
        mesh: the object in its frame O.
        T_robot_object: (4, 4) pose of O in R.
        trajectory: the planned motion; its t, q, qd, qdd and T_robot_tcp are commanded (s and
            tau are not used).
        path_points: (n, 3) the surface path in O [m].
        config: settings.
        progress: called with the number of steps done since its last call.
        press: the contact normal (m, 3) in O, out of the object, and the normal force (m,)
            [N] to press with at the trajectory's samples (:class:`ForceGains`); None: the
            impedance only, along the commanded tool's -z.
    """
    T_ro = np.asarray(T_robot_object, dtype=np.float64)
    path = np.asarray(path_points, dtype=np.float64)
    faces = faces_in_reach(mesh, path, platform.link(SPONGE_LINK).collision.size, config)
    scene = build_scene(platform, mesh, T_ro, faces, config.scene)
    normal, force = (None, None) if press is None else press
    reference = reference_at_steps(
        scene,
        trajectory.t,
        trajectory.q,
        trajectory.qd,
        trajectory.qdd,
        trajectory.T_robot_tcp,
        None if normal is None else np.asarray(normal, dtype=np.float64) @ T_ro[:3, :3].T,
        force,
    )
    run = simulate(scene, reference, config.gains, progress, config.progress_every)
    hits = link_hits(platform, run.q, transform_points(T_ro, mesh.vertices))
    cleaning = run_cleaning(scene, run, mesh, T_ro, path, config)
    metrics = validation_metrics(scene, reference, run, hits, mesh, T_ro, path, config, cleaning)
    return Validation(metrics, run, scene, cleaning)


def faces_in_reach(
    mesh: Mesh, path_points: FloatArray, sponge_size: ArrayLike, config: ValidationConfig
) -> IntArray:
    """(p,) the faces of ``mesh`` a sponge of ``sponge_size`` (length, width, ...) [m] can
    reach along the path (n, 3) in O: within its half-diagonal plus ``config.prism_margin``."""
    size = np.asarray(sponge_size, dtype=np.float64)
    radius = 0.5 * float(np.hypot(size[0], size[1])) + config.prism_margin
    return faces_near_path(mesh.vertices, mesh.faces, path_points, radius)


def simulate(
    scene: Scene,
    reference: Reference,
    gains: ControllerGains | None = None,
    progress: Progress | None = None,
    progress_every: int = 250,
) -> SimulationRun:
    """Run the controller (default gains if None) along ``reference``.

    The robot starts at q[0], qd[0]. If the pad starts inside the object, its foam columns are
    pushed in until they are outside (or their travel is used up), as if the sponge had been
    pressed there.

    Raises:
        SimulationError: MuJoCo found the state diverging (it resets it: what follows is no
            result) or ran out of room for the contacts, naming the time.
    """
    model = scene.model
    data = mujoco.MjData(model)
    data.qpos[scene.qpos_q] = reference.q[0]
    data.qvel[scene.dof_q] = reference.qd[0]
    retraction = _retract_pad(scene, data)
    controller = TaskSpaceImpedance(scene, ControllerGains() if gains is None else gains)
    n = len(reference.t)
    record = _Recorder(scene, n)
    limit = model.jnt_actfrcrange[model.dof_jntid[scene.dof_arm], 1]
    reported = 0
    failures = data.warning.number  # a view: MuJoCo's counts as they grow
    start = time.perf_counter()
    for k in range(n):
        mujoco.mj_step1(model, data)
        controller.apply(data, reference, k)
        record.state(data, k, np.abs(data.ctrl[scene.actuator_arm]) > limit)
        record.command(k, controller)
        mujoco.mj_step2(model, data)
        if failures[_FAILING].any():
            _refuse(data, float(reference.t[k]))
        controller.sense(record.forces(data, k, reference.normal[k]))
        if progress is not None and ((k + 1) % progress_every == 0 or k + 1 == n):
            progress(k + 1 - reported)
            reported = k + 1
    wall = time.perf_counter() - start
    return record.run(reference.t, retraction, _warnings(data), wall)


def validation_metrics(
    scene: Scene,
    reference: Reference,
    run: SimulationRun,
    hits: LinkHits,
    mesh: Mesh,
    T_robot_object: FloatArray,
    path_points: FloatArray,
    config: ValidationConfig = ValidationConfig(),
    cleaning: CleanedSurface | None = None,
) -> ValidationMetrics:
    """The metrics of a run along ``reference`` in ``scene``.

    Args:
        scene, reference, run: the scene, the commanded steps and what the simulation did.
        hits: the arm links' hits of the whole object along ``run.q``.
        mesh: the object in its frame O.
        T_robot_object: (4, 4) pose of O in R.
        path_points: (n, 3) the surface path in O [m].
        config: the contact radius, the cleaning's settings and the stray contacts' margin.
        cleaning: :func:`run_cleaning` of the run, if already known.
    """
    contact = run.sponge_contact
    if cleaning is None:
        cleaning = run_cleaning(scene, run, mesh, T_robot_object, path_points, config)
    areas = cleaning.samples.areas
    band_area, band_cleaned = _areas(areas, cleaning.band, cleaning.cleaned)
    sponge_area, sponge_cleaned = _areas(areas, cleaning.sponge_band, cleaning.cleaned)
    size = (float(scene.sponge_size[0]), float(scene.sponge_size[1]))
    stray = stray_contacts(
        reference.T_robot_tcp, run.contact_steps, run.contact_points, size, config.stray_margin
    )
    duration = float(reference.t[-1] - reference.t[0])
    force = run.normal_force[contact]
    path_R = transform_points(T_robot_object, path_points)
    nearest = _nearest_steps(path_R, run.T_robot_pad)
    lateral, full, angle = _tracking_errors(reference.T_robot_tcp, run.T_robot_tcp)
    return ValidationMetrics(
        duration_s=duration,
        steps=len(run.t),
        timestep_s=float(scene.model.opt.timestep),
        contact_fraction=_touched_fraction(
            path_R, run.T_robot_pad, nearest, contact, (*size, config.contact_radius)
        ),
        contact_time_fraction=float(contact.mean()),
        mean_force_n=float(force.mean()) if len(force) else None,
        max_force_n=float(force.max()) if len(force) else None,
        path_force_mean_n=float(run.normal_force[nearest].mean()) if len(force) else None,
        above_60n_s=float(np.count_nonzero(run.normal_force > FORCE_LIMIT))
        * scene.model.opt.timestep,
        wiping_speed_mps=_wiping_speed(run),
        **_force_tracking(run, reference),
        mount_collisions=int(run.mount_contact.sum()),
        mount_collision_first_s=_first_time(run.t, run.mount_contact),
        link_collisions=int(run.link_contact.sum()),
        link_collision_first_s=_first_time(run.t, run.link_contact),
        link_object_hits=int(hits.hits.sum()),
        link_object_hit_first_s=_first_time(run.t[hits.samples], hits.hits),
        link_object_hit_links=list(hits.links),
        link_object_checked_samples=len(hits.samples),
        stray_contact_steps=int(stray.sum()),
        stray_contact_first_s=_first_time(run.t, stray),
        tracking_err_mm=float(lateral.mean()),
        tracking_err_max_mm=float(lateral.max()),
        tracking_mm_mean=float(full.mean()),
        tracking_mm_max=float(full.max()),
        tracking_rotation_deg_mean=float(angle.mean()),
        tracking_rotation_deg_max=float(angle.max()),
        clean_samples=len(areas),
        cleaned_area_m2=float(areas[cleaning.cleaned].sum()),
        band_area_m2=band_area,
        band_cleaned_fraction=band_cleaned / band_area if band_area > 0 else None,
        sponge_band_area_m2=sponge_area,
        sponge_band_cleaned_fraction=sponge_cleaned / sponge_area if sponge_area > 0 else None,
        torque_saturated_steps=int(run.torque_saturated.sum()),
        joint_limit_steps=_joint_limit_steps(scene, run.q),
        initial_pad_retraction_mm=1000.0 * run.initial_retraction,
        mujoco_warnings=run.warnings,
        prism_count=scene.prism_count,
        degenerate_faces_skipped=len(scene.degenerate_faces),
        compile_s=scene.compile_seconds,
        step_us=1e6 * run.wall_seconds / len(run.t),
        realtime_factor=duration / run.wall_seconds if run.wall_seconds > 0 else None,
    )


def run_cleaning(
    scene: Scene,
    run: SimulationRun,
    mesh: Mesh,
    T_robot_object: FloatArray,
    path_points: FloatArray,
    config: ValidationConfig = ValidationConfig(),
) -> CleanedSurface:
    """What ``run`` cleaned of the faces ``scene`` simulated (the object ``mesh`` in O, placed
    at T_robot_object (4, 4) in R), the target band and the band half the sponge's width either
    side of the path (path_points (n, 3) in O [m])."""
    samples = cleaning_samples(mesh, scene.prism_faces, config.clean_spacing)
    size = (float(scene.sponge_size[0]), float(scene.sponge_size[1]))
    pressure = cell_pressures(
        run.T_robot_tcp,
        run.contact_steps,
        run.contact_points,
        run.contact_forces,
        size,
        config.scene.pad_spheres,
    )
    steps = cleaning_steps(
        transform_points(T_robot_object, samples.points),
        run.T_robot_tcp,
        pressure,
        size,
        config.clean_tolerance,
        config.clean_pressure,
        compression=run.compression,
    )
    return CleanedSurface(
        samples,
        steps,
        in_band(samples.points, path_points, config.band_distance),
        in_band(samples.points, path_points, 0.5 * size[1]),
    )


def cleaned_points(cleaning: CleanedSurface, spacing: float = 0.002) -> tuple[FloatArray, IntArray]:
    """The cleaned surface to show: one cleaned sample a cube of ``spacing`` [m] (the first
    cleaned there), as (m, 3) points in O [m] and (m,) the step each was first cleaned, in the
    order of the steps."""
    cleaned = np.flatnonzero(cleaning.cleaned)
    order = cleaned[np.argsort(cleaning.steps[cleaned], kind="stable")]
    cells = np.floor(cleaning.samples.points[order] / spacing).astype(np.int64)
    _, first = np.unique(cells, axis=0, return_index=True)
    shown = order[np.sort(first)]
    return cleaning.samples.points[shown], cleaning.steps[shown]


def run_table(run: SimulationRun, cleaning: CleanedSurface) -> pd.DataFrame:
    """The run as a table of one row per step.

    Args:
        run: the simulation run (n steps).
        cleaning: what it cleaned (:func:`run_cleaning`).

    Returns:
        ``t`` [s], the simulated joints ``q_0 .. q_8`` [m, rad], the simulated rigid TCP
        ``tcp_px .. tcp_qz`` and the pad's face ``pad_px .. pad_qz`` in R,
        ``sponge_contact, mount_contact, link_contact, torque_saturated`` (bool),
        ``normal_force``, ``force_command`` [N], ``pressing`` (bool) and ``cleaned_area_m2``
        (the area cleaned up to and including the step [m^2]).
    """
    cleaned = cleaning.cleaned
    area = np.bincount(
        cleaning.steps[cleaned], weights=cleaning.samples.areas[cleaned], minlength=len(run.t)
    )
    return pd.concat(
        [
            pd.DataFrame({"t": run.t}),
            pd.DataFrame(run.q, columns=joint_columns("q")),
            table_from_poses(run.T_robot_tcp, "tcp"),
            table_from_poses(run.T_robot_pad, "pad"),
            pd.DataFrame(
                {
                    "sponge_contact": run.sponge_contact,
                    "mount_contact": run.mount_contact,
                    "link_contact": run.link_contact,
                    "torque_saturated": run.torque_saturated,
                    "normal_force": run.normal_force,
                    "force_command": run.force_command,
                    "pressing": run.pressing,
                    "cleaned_area_m2": np.cumsum(area),
                }
            ),
        ],
        axis=1,
    )


class _Recorder:
    """Preallocated per-step records of a run."""

    def __init__(self, scene: Scene, n: int) -> None:
        self.scene = scene
        self.q = np.empty((n, 9))
        self.T_tcp = np.tile(np.eye(4), (n, 1, 1))
        self.T_pad = np.tile(np.eye(4), (n, 1, 1))
        self.compression = np.zeros((n, *scene.qpos_pad.shape))
        self.contact = np.zeros((n, 3), dtype=bool)  # sponge, mount, link
        self.force = np.zeros(n)
        self.command_force = np.zeros(n)
        self.pressing = np.zeros(n, dtype=bool)
        self.saturated = np.zeros(n, dtype=bool)
        self.sponge_contacts = np.zeros(0, dtype=np.int64)  # ids into data.contact, last step
        self.sponge_side = np.zeros(0)  # +1 where the sponge is geom2 of that contact, else -1
        self.touches: list[tuple[int, FloatArray, FloatArray]] = []  # step, points, forces

    def state(self, data: mujoco.MjData, k: int, saturated: BoolArray) -> None:
        """Kinematics and contacts of the state at the start of step k."""
        scene = self.scene
        self.q[k] = data.qpos[scene.qpos_q]
        R = data.site_xmat[scene.site_rigid_tcp].reshape(3, 3)
        self.T_tcp[k, :3, :3] = self.T_pad[k, :3, :3] = R
        self.T_tcp[k, :3, 3] = data.site_xpos[scene.site_rigid_tcp]
        compression = self.compression[k]
        compression[:] = -data.qpos[scene.qpos_pad]
        self.saturated[k] = saturated.any()
        self.sponge_contacts, self.sponge_side = _NONE, _NO_SIDE
        pressed = compression[compression > _PRESSED]
        self.T_pad[k, :3, 3] = self.T_tcp[k, :3, 3]
        if len(pressed):
            self.T_pad[k, :3, 3] -= R[:, 2] * float(pressed.mean())
        if data.ncon:
            # every contact pairs one object prism with one robot geom (see scene contype)
            roles = self.scene.geom_role[data.contact.geom]
            robot_part = roles.max(axis=1)
            present = np.zeros(len(GeomRole) + 1, dtype=bool)
            present[robot_part] = True
            self.contact[k] = present[_ROBOT_ROLES]
            self.sponge_contacts = np.flatnonzero(robot_part == _SPONGE)
            # the frame's normal points from geom1 to geom2, and pushes geom2 along it
            self.sponge_side = np.where(roles[self.sponge_contacts, 1] == _SPONGE, 1.0, -1.0)
        self.contact[k, 0] |= len(pressed) > 0

    def command(self, k: int, controller: TaskSpaceImpedance) -> None:
        """The controller's normal force command of step k."""
        self.command_force[k] = controller.command
        self.pressing[k] = controller.pressing

    def forces(self, data: mujoco.MjData, k: int, normal: FloatArray) -> FloatArray:
        """What the sponge's force sensor read over step k, after its step (:func:`_sensed`);
        records the pressing force along ``normal`` (3,) (out of the object) and each
        contact's normal force."""
        contacts = self.sponge_contacts
        local = _contact_forces(data, contacts)
        push = _sensed(self.scene, data, contacts, self.sponge_side * local.T)
        self.force[k] = float(push @ normal)
        if len(contacts):
            self.touches.append((k, data.contact.pos[contacts].copy(), local[:, 0].copy()))
        return push

    def run(
        self, t: FloatArray, retraction: float, warnings: dict[str, int], wall: float
    ) -> SimulationRun:
        steps = [np.full(len(f), k, dtype=np.int64) for k, _, f in self.touches]
        return SimulationRun(
            t=t,
            q=self.q,
            T_robot_tcp=self.T_tcp,
            T_robot_pad=self.T_pad,
            compression=self.compression,
            sponge_contact=self.contact[:, 0].copy(),
            mount_contact=self.contact[:, 1].copy(),
            link_contact=self.contact[:, 2].copy(),
            normal_force=self.force,
            force_command=self.command_force,
            pressing=self.pressing,
            contact_steps=np.concatenate([np.zeros(0, dtype=np.int64), *steps]),
            contact_points=np.concatenate([np.zeros((0, 3)), *(p for _, p, _ in self.touches)]),
            contact_forces=np.concatenate([np.zeros(0), *(f for _, _, f in self.touches)]),
            torque_saturated=self.saturated,
            initial_retraction=retraction,
            warnings=warnings,
            wall_seconds=wall,
        )


_FAILURES = {
    mujoco.mjtWarning.mjWARN_BADQACC: "the accelerations diverged",
    mujoco.mjtWarning.mjWARN_BADQPOS: "the positions diverged",
    mujoco.mjtWarning.mjWARN_BADQVEL: "the velocities diverged",
    mujoco.mjtWarning.mjWARN_CONTACTFULL: "the contact buffer overflowed",
    mujoco.mjtWarning.mjWARN_CNSTRFULL: "the constraint buffer overflowed",
}
"""MuJoCo's warnings after which a run is no result."""
_FAILING = np.array([int(kind) for kind in _FAILURES])


_NONE = np.zeros(0, dtype=np.int64)
_NO_SIDE = np.zeros(0)
_SPONGE = int(GeomRole.SPONGE)  # an int: numpy compares an IntEnum member ten times slower
_ROWS = np.arange(3)
_ROBOT_ROLES = np.array([GeomRole.SPONGE, GeomRole.MOUNT, GeomRole.LINK])
_PRESSED = 1e-5
"""[m] a foam column pressed in farther than this touches. The columns, not their contacts: at
a light press (1.4 N over 24 columns) each sphere's contact, sliding with friction, breaks for
a step now and then (a tenth of the steps), while its column stays pressed and decompresses
within 30 ms of a true lift-off."""


def _refuse(data: mujoco.MjData, t: float) -> None:
    """Refuse a run once MuJoCo raised one of :data:`_FAILURES`."""
    for kind, what in _FAILURES.items():
        if data.warning[kind].number:
            raise SimulationError(
                f"MuJoCo stopped trusting the simulation at t = {t:.3f} s: {what} "
                f"({kind.name}); the run is no result: check the trajectory, or lower "
                "simulation.scene.timestep"
            )


def _warnings(data: mujoco.MjData) -> dict[str, int]:
    """The MuJoCo warnings raised so far, by name, with their counts."""
    kinds = (mujoco.mjtWarning(i) for i in range(int(mujoco.mjtWarning.mjNWARNING)))
    return {
        kind.name: int(data.warning[kind].number) for kind in kinds if data.warning[kind].number
    }


def _sensed(
    scene: Scene, data: mujoco.MjData, contacts: IntArray, on_sponge: FloatArray
) -> FloatArray:
    """(3,) the force [N] in R the object pushes the sponge with, as a force sensor between
    the holder and the foam reads it: along the tool z what the foam columns' springs pass on,
    in the face's plane the friction of the sponge's ``contacts`` (ids into ``data.contact``,
    their forces on the sponge ``on_sponge`` (3, c) in their frames).

    The springs, not the contacts: a column sliding over a seam between two prisms shares its
    force between them from one step to the next (the contacts' sum swings by a third at
    12 N), while the column itself, and a real sensor behind the foam, barely feel it. Nor the
    columns' dampers: their share is the columns' step-to-step jitter, with no mean (at 1.4 N
    it made the reading swing by 20 %, the springs' by 2 %).
    """
    R = data.site_xmat[scene.site_rigid_tcp].reshape(3, 3)
    push = np.zeros(3)
    if len(contacts):
        # sum over contacts c and their axes j of force[j, c] * frame[c, j, :], one product
        push = R.T @ (on_sponge.T.ravel() @ data.contact.frame[contacts].reshape(-1, 3))
    # a column's slide is at minus its compression: its spring pushes the holder back (-z)
    push[2] = scene.pad_stiffness * float(data.qpos[scene.qpos_pad].sum())
    return R @ push


def _contact_forces(data: mujoco.MjData, contacts: IntArray) -> FloatArray:
    """(c, 3) the force of each of ``contacts`` (ids into ``data.contact``) in its own frame:
    normal, then the two tangents [N] (elliptic cones: the constraint's rows are these)."""
    address = data.contact.efc_address[contacts]
    dim = data.contact.dim[contacts]
    if (dim == 3).all():
        full: FloatArray = data.efc_force[address[:, None] + _ROWS]
        return full
    rows = address[:, None] + _ROWS
    force: FloatArray = np.where(
        np.arange(3) < dim[:, None],
        data.efc_force[np.minimum(rows, address[:, None] + dim[:, None] - 1)],
        0.0,
    )
    return force


def _retract_pad(scene: Scene, data: mujoco.MjData) -> float:
    """Push each foam column that starts inside the object in until it does not; returns how
    far the deepest went [m]."""
    model = scene.model
    columns = scene.qpos_pad.ravel()
    lower = model.jnt_range[model.dof_jntid[scene.dof_pad.ravel()], 0]
    geoms = scene.geom_pad.ravel()
    for _ in range(10):
        mujoco.mj_forward(model, data)
        depth = np.zeros(len(geoms))
        for c in range(data.ncon):
            for geom in (data.contact.geom1[c], data.contact.geom2[c]):
                hit = np.flatnonzero(geoms == geom)
                if len(hit):
                    depth[hit] = np.maximum(depth[hit], -data.contact.dist[c])
        if depth.max() <= 0:
            break
        data.qpos[columns] = np.maximum(lower, data.qpos[columns] - depth)
    return float(-data.qpos[columns].min())


def _joint_limit_steps(scene: Scene, q: FloatArray) -> int:
    """Steps whose q (n, 9) has a joint within 1e-6 of its range's ends or beyond."""
    lower, upper = scene.model.jnt_range[scene.model.dof_jntid[scene.dof_q]].T
    return int(np.any((q <= lower + 1e-6) | (q >= upper - 1e-6), axis=1).sum())


def stray_contacts(
    T_robot_commanded: FloatArray,
    contact_steps: IntArray,
    contact_points: FloatArray,
    sponge_size: tuple[float, float],
    margin: float,
) -> BoolArray:
    """Whether a contact of the sponge lay farther than ``margin`` [m] outside the commanded
    pad's face at each step, in its plane: the sponge touching another part of the object, or
    a neighbouring surface, than the one it was sent to.

    Args:
        T_robot_commanded: (n, 4, 4) the commanded pad's face (the TCP) in R at n steps.
        contact_steps: (c,) the step of each of the sponge's contacts.
        contact_points: (c, 3) where each touched the object, in R [m].
        sponge_size: the face's length along its x and width along its y [m].
        margin: [m].

    Returns:
        (n,) bool.
    """
    T = T_robot_commanded[contact_steps]
    local = np.einsum("cji,cj->ci", T[:, :3, :3], contact_points - T[:, :3, 3])
    half = 0.5 * np.asarray(sponge_size, dtype=np.float64)
    outside = (np.abs(local[:, :2]) > half + margin).any(axis=1)
    stray = np.zeros(len(T_robot_commanded), dtype=bool)
    stray[contact_steps[outside]] = True
    return stray


def _areas(areas: FloatArray, band: BoolArray, cleaned: BoolArray) -> tuple[float, float]:
    """The area [m^2] of a band of samples (areas (S,), band (S,)), and of its cleaned part."""
    return float(areas[band].sum()), float(areas[band & cleaned].sum())


def _nearest_steps(path: FloatArray, T_pad: FloatArray) -> IntArray:
    """(n,) the step at which the pad's face (poses (k, 4, 4)) passed nearest each path point
    (n, 3)."""
    _, nearest = cKDTree(T_pad[:, :3, 3]).query(path)
    return np.asarray(nearest, dtype=np.int64)


def _touched_fraction(
    path: FloatArray,
    T_pad: FloatArray,
    nearest: IntArray,
    contact: BoolArray,
    face: tuple[float, float, float],
) -> float:
    """Fraction of the path points (n, 3) touched: at the step the pad's face (poses (k, 4, 4))
    passes nearest them (``nearest`` (n,)), the sponge is in contact (``contact`` (k,)) and
    they lie under the face, its length and width ``face[:2]`` [m], within ``face[2]`` of its
    plane [m]. A point the sponge passed lifted off is missed, whatever the steps before and
    after touched."""
    if not contact.any():
        return 0.0
    T = T_pad[nearest]
    local = np.einsum("nji,nj->ni", T[:, :3, :3], path - T[:, :3, 3])
    under = np.all(np.abs(local) <= 0.5 * np.array([face[0], face[1], 2.0 * face[2]]), axis=1)
    return float(np.mean(under & contact[nearest]))


_SETTLING = 0.5
"""[s] after the command reaches the reference, the touchdown's overshoot is still looked for."""


def _wiping_speed(run: SimulationRun) -> float | None:
    """Median speed [m/s] of the pad's face over the steps in contact; None without any."""
    speed = np.linalg.norm(np.gradient(run.T_robot_pad[:, :3, 3], run.t, axis=0), axis=1)
    moving = speed[run.sponge_contact]
    return float(np.median(moving)) if len(moving) else None


def _force_tracking(run: SimulationRun, reference: Reference) -> dict[str, float | None]:
    """How the run's normal force followed the reference's (the fields ``force_*`` and
    ``touchdown_overshoot_pct`` of :class:`ValidationMetrics`; None each without a force in the
    reference, or where no step was tracking)."""
    names = ("median_n", "p95_n", "median_pct", "p95_pct")
    empty: dict[str, float | None] = {f"force_err_{n}": None for n in names}
    empty |= {"force_reference_mean_n": None, "touchdown_overshoot_pct": None}
    if reference.force is None or not (reference.force > 0).any():
        return empty
    target = reference.force
    out = dict(empty, force_reference_mean_n=float(target[target > 0].mean()))
    tracking = (
        run.pressing & np.isclose(run.force_command, target, rtol=0, atol=1e-9) & (target > 0)
    )
    if not tracking.any():
        return out
    error = np.abs(run.normal_force - target)[tracking]
    relative = 100.0 * error / target[tracking]
    for name, values in (("n", error), ("pct", relative)):
        out[f"force_err_median_{name}"] = float(np.median(values))
        out[f"force_err_p95_{name}"] = float(np.percentile(values, 95))
    touch = int(np.argmax(run.pressing))
    settled = run.t[int(np.argmax(tracking))] + _SETTLING
    window = (run.t >= run.t[touch]) & (run.t <= settled) & (target > 0)
    rise = 100.0 * (run.normal_force[window] - target[window]) / target[window]
    out["touchdown_overshoot_pct"] = max(0.0, float(rise.max())) if window.any() else 0.0
    return out


def _first_time(t: FloatArray, happened: BoolArray) -> float | None:
    """The first of the times t (k,) at which ``happened`` (k,) holds; None if it never does."""
    ids = np.flatnonzero(happened)
    return float(t[ids[0]]) if len(ids) else None


def _tracking_errors(
    T_commanded: FloatArray, T_simulated: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Per step (n,) of the poses (n, 4, 4): the TCP position error in the commanded tool's x-y
    plane [mm], in 3-D [mm], and the rotation error [deg]."""
    R_c = T_commanded[:, :3, :3]
    offset = np.einsum("nji,nj->ni", R_c, T_simulated[:, :3, 3] - T_commanded[:, :3, 3])
    lateral = 1000.0 * np.linalg.norm(offset[:, :2], axis=1)
    full = 1000.0 * np.linalg.norm(offset, axis=1)
    return lateral, full, np.degrees(angle_between_matrices(R_c, T_simulated[:, :3, :3]))
