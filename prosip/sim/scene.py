"""The MuJoCo scene: the platform with a compliant sponge, actuators, and the object's surface.

MuJoCo collides a mesh geom as its convex hull, and a sink is not convex. So the object is one
thin convex prism per face (the triangle extruded ``prism_depth`` inwards, away from the outside)
for the faces near the path: static geoms that keep the true surface (ROBOT.md: a convex
decomposition is centimetres off the surface, MuJoCo's mesh SDF about 33x slower). With
MuJoCo's sleeping enabled they cost no kinematics; measured here, 24k prisms of the demo sink
compile in 5 s and a step in contact takes about 0.3 ms, controller included.

Contacts are only computed between the robot and the object: robot geoms have contype 1 and
conaffinity 0, object prisms contype 0 and conaffinity 1, so neither the robot's own links nor
neighbouring prisms are tested against each other.

The sponge is foam: its cleaning face collides as a bed of touching spheres, each on a slide
of its own along the tool z with a spring of the foam column it stands for, E A / h (E the
foam's modulus, A the sphere's share of the face, h the sponge's thickness; 40 kPa over a
15 x 15 mm cell of a 30 mm sponge is 300 N/m, the face pressed flat 7.2 N/mm), so that the
pressing force spreads over the face as the surface under it decides: flat on a flat face, on
the columns over an edge. Spheres, not a box: a box sliding over the prisms caught on their
seams (force spikes of 20 N and more at 1.3 N pressing), where a sphere over a seam is pushed
nearly along the face normal. Friction is MuJoCo's own (``condim`` 3, elliptic cones) at each
sphere's contact. A column's slide carries inertia of its own (armature), 30 g at 300 N/m, so
that it filters the contacts' step-to-step swings (:data:`_COLUMN_OMEGA_DT`) and its spring
stays well inside what the explicit step integrates. The site ``tcp`` is the centre of the
uncompressed face (on the rigid holder, as ``tcp_rigid``, the frame the task-space controller
holds); each column's compression is its slide's travel into the sponge.

Actuators: a position actuator on each linear axis (``axis_x``, ``axis_y``: stiffness and
damping of the servo) plus a force actuator on each for the acceleration feed-forward; a torque
actuator on each iiwa joint.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from enum import IntEnum

import mujoco
import numpy as np
from numpy.typing import NDArray

from prosip.errors import ConfigError, SettingError
from prosip.geometry.mesh import Mesh
from prosip.geometry.remeshing import coarsened, submesh
from prosip.geometry.rotations import transform_points
from prosip.robot.mjcf import mjcf_from_platform
from prosip.robot.platform import SPONGE_LINK, TCP_FRAME, Platform
from prosip.settings import Settings, setting

__all__ = [
    "ARM_JOINTS",
    "AXIS_JOINTS",
    "DEFAULT_FOAM_MODULUS",
    "MOUNT_PLATE",
    "RIGID_TCP_SITE",
    "GeomRole",
    "Scene",
    "SceneConfig",
    "build_scene",
    "pad_column_name",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

AXIS_JOINTS = ("axis_x", "axis_y")
ARM_JOINTS = tuple(f"iiwa_joint_{k}" for k in range(1, 8))
MOUNT_PLATE = "mount_plate"
RIGID_TCP_SITE = "tcp_rigid"

DEFAULT_FOAM_MODULUS = 40e3
"""The foam's modulus without one declared [Pa]: the demo world's sponge."""

_ROBOT_CONTYPE, _ROBOT_CONAFFINITY = 1, 0
_COLUMN_OMEGA_DT = 0.2
"""A foam column's natural frequency times the step (16 Hz at 2 ms): its slide's inertia keeps
it this. A column sliding over the seam between two prisms has its contact's force shared
between them afresh each step (the contacts' sum swinging by a third at 12 N); a column this
slow passes on a twentieth of it (at omega dt = 0.5 a fifth)."""
_OBJECT_CONTYPE, _OBJECT_CONAFFINITY = 0, 1
_OBJECT_GROUP = 3  # a visual group of its own, so that viewers can hide the prisms


class GeomRole(IntEnum):
    """What each geom of a scene is (values of :attr:`Scene.geom_role`)."""

    OBJECT = 1
    SPONGE = 2
    MOUNT = 3
    LINK = 4


@dataclass(frozen=True)
class SceneConfig(Settings):
    """Settings of the simulated scene.

    Attributes:
        timestep: simulation step [s]; at most half the contacts' time constant
            (``contact_solref[0]``), below which MuJoCo's soft contacts are stable.
        foam_modulus: the sponge foam's compressive modulus [Pa] (kitchen sponges: about
            10-100 kPa); None: what dataset.yaml declares (``tool.foam_modulus``), else
            :data:`DEFAULT_FOAM_MODULUS`.
        foam_damping: the damping of the whole face [N s/m], each column its share: foam is
            lossy, and at 800 N s/m the arm (10-25 kg of task-space inertia) pressed on the
            face flat (7.2 N/mm) is critically to over-damped; the columns damped only against
            their own inertia let it bounce off the surface at an 18 mm/s touchdown.
        friction: MuJoCo's Coulomb friction coefficient of the robot's geoms, the sponge's
            included, on the object [-].
        prism_depth: how far each face is extruded inwards [m].
        collision_tolerance: the faces near the path collide as the same surface coarsened
            to within this [m] (:func:`prosip.geometry.remeshing.coarsened`); 0: each face a
            prism of its own. A foam column meets every prism its sphere overlaps, one
            contact each: on the demo sink's finely tessellated edge, 31k faces near a path
            made 61 contacts a step, coarsened to 0.2 mm 1.4k prisms made 24, the simulation
            1.6x faster, the force and the cleaned band the same.
        pad_spheres: the sponge's cleaning face collides as a bed of touching spheres, this
            many along the tool x and y (see the module's docstring).
        contact_solref: MuJoCo's (time constant [s], damping ratio [-]) of every contact.
            Stiff: a soft contact lets each foam column's sphere sink into the surface, and on
            a finely tessellated sink it then overlaps about five prisms, each a contact of
            its own; at (0.004, 1) half as many (61 contacts a step on the demo training edge
            at 12 N, against 120 at (0.01, 2)), the simulation 1.5x faster and the force on a
            plate steadier (std 0.03 N at 12 N, against 0.06-0.12).
        max_prisms: refuse scenes with more prisms than this; compiling takes about 0.2 ms a
            prism (24k prisms: 5 s), and each step about 2 ns a prism in the broad phase
            (measured on this machine; the message says what to do instead).
        axis_stiffness: position gain of the linear axes' servos [N/m].
        axis_damping: velocity gain of the linear axes' servos [N s/m].
    """

    timestep: float = setting(
        0.002, low=0.0001, doc="simulation step [s]; at most half contact_solref[0]"
    )
    foam_modulus: float | None = setting(
        None,
        low=1e3,
        high=1e7,
        doc=(
            "the sponge foam's compressive modulus [Pa]; null: dataset.yaml's "
            "tool.foam_modulus, else 40 kPa"
        ),
    )
    foam_damping: float = setting(
        800.0, low=0, doc="damping of the whole face, each foam column its share [N s/m]"
    )
    friction: float = setting(
        0.5, low=0, high=2.0, doc="Coulomb friction of the sponge on the object [-]"
    )
    prism_depth: float = setting(
        0.004,
        low=0,
        low_open=True,
        doc="how far each face near the path is extruded inwards into a prism [m]",
    )
    collision_tolerance: float = setting(
        0.0002,
        low=0,
        high=0.002,
        doc=(
            "the faces near the path collide as the same surface coarsened to within this; "
            "0: a prism per face [m]"
        ),
    )
    max_prisms: int = setting(
        50000, low=1, doc="refuse scenes with more prisms (compiling takes about 0.2 ms a prism)"
    )
    pad_spheres: tuple[int, int] = setting(
        (6, 4),
        low=1,
        doc="the sponge's cleaning face collides as this bed of spheres (along tool x, y)",
    )
    contact_solref: tuple[float, float] = setting(
        (0.004, 1.0),
        low=0,
        low_open=True,
        doc="MuJoCo's contact (time constant [s], damping ratio [-])",
    )
    axis_stiffness: float = setting(
        1.0e5, low=0, low_open=True, doc="position gain of the linear axes' servos [N/m]"
    )
    axis_damping: float = setting(
        5.0e3, low=0, low_open=True, doc="velocity gain of the linear axes' servos [N s/m]"
    )

    def check(self) -> None:
        if self.timestep > self.contact_solref[0] / 2:
            raise SettingError(
                "timestep",
                f"is {self.timestep} s; it must be at most half the contacts' time constant "
                f"contact_solref[0] = {self.contact_solref[0]} s, or MuJoCo's contacts go "
                "unstable",
            )


@dataclass(frozen=True)
class Scene:
    """A compiled scene and the indices the controller and the metrics need.

    Attributes:
        model: the compiled MuJoCo model (world frame = robot base R).
        geom_role: (ngeom,) :class:`GeomRole` of every geom.
        prism_faces: (p,) the mesh's faces the object's prisms stand for (each a prism of its
            own without a ``collision_tolerance``, in the order of the prism geoms).
        prism_count: how many prism geoms the object collides as.
        degenerate_faces: (d,) requested faces without a normal (zero area), left out.
        qpos_axes, qpos_arm: (2,), (7,) qpos addresses of the axes and the iiwa joints; in the
            order of q, ``concatenate([qpos_axes, qpos_arm])`` addresses q (9,).
        dof_axes, dof_arm: (2,), (7,) dof addresses of the same joints.
        qpos_pad, dof_pad: (nx, ny) qpos and qvel addresses of the foam columns' slides, by
            cell of the face (x along the tool x); a slide's position is minus its column's
            compression [m].
        geom_pad: (nx, ny) the columns' sphere geoms.
        pad_stiffness: each column's spring [N/m].
        pad_damping: each column's damping [N s/m].
        actuator_axis_position, actuator_axis_force: (2,) actuator ids on the axes.
        actuator_arm: (7,) torque actuator ids of the iiwa joints.
        site_rigid_tcp: site id of ``tcp_rigid`` (the controlled frame).
        site_pad_face: site id of ``tcp`` (the centre of the uncompressed face).
        body_sponge: body id of the sponge's rigid holder.
        sponge_size: (3,) the sponge box's full lengths along tool x, y, z [m].
        compile_seconds: wall time of building and compiling the model [s].
    """

    model: mujoco.MjModel
    geom_role: IntArray
    prism_faces: IntArray
    prism_count: int
    degenerate_faces: IntArray
    qpos_axes: IntArray
    qpos_arm: IntArray
    dof_axes: IntArray
    dof_arm: IntArray
    qpos_pad: IntArray
    dof_pad: IntArray
    geom_pad: IntArray
    pad_stiffness: float
    pad_damping: float
    actuator_axis_position: IntArray
    actuator_axis_force: IntArray
    actuator_arm: IntArray
    site_rigid_tcp: int
    site_pad_face: int
    body_sponge: int
    sponge_size: FloatArray
    compile_seconds: float

    @property
    def qpos_q(self) -> IntArray:
        """(9,) qpos addresses of the platform's q."""
        return np.concatenate([self.qpos_axes, self.qpos_arm])

    @property
    def dof_q(self) -> IntArray:
        """(9,) dof addresses of the platform's q."""
        return np.concatenate([self.dof_axes, self.dof_arm])


def build_scene(
    platform: Platform,
    mesh: Mesh | None = None,
    T_robot_object: NDArray[np.float64] | None = None,
    face_ids: NDArray[np.int64] | None = None,
    config: SceneConfig = SceneConfig(),
) -> Scene:
    """The platform, with a compliant sponge and actuators, and the object's prisms.

    Args:
        platform: the robot description.
        mesh: the object in its frame O, or None for a scene with the robot only.
        T_robot_object: (4, 4) pose of O in R (identity if None).
        face_ids: (p,) faces that become prisms (every face if None), e.g. those near the
            path (:func:`prosip.sim.cleaning.faces_near_path`).
        config: scene settings.

    Raises:
        ConfigError: more prisms than ``config.max_prisms``, or face ids out of range.
    """
    start = time.perf_counter()
    spec = mujoco.MjSpec.from_string(mjcf_from_platform(platform))
    spec.option.timestep = config.timestep
    # implicit in the joint damping and the servos' velocity gains: stiff axes at 2 ms
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    # the contact's force is then (normal, tangent, tangent) in its frame, and the friction
    # a true cone
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    # the foam columns' slides make the tree 33 dofs, each contact's Jacobian row mostly zeros:
    # sparse, a sixth of a step faster than dense (MuJoCo's own choice below 60 dofs)
    spec.option.jacobian = mujoco.mjtJacobian.mjJAC_SPARSE
    _make_the_object_static(spec)
    stiffness = _add_foam_columns(spec, config)
    _configure_robot_geoms(spec, config)
    _add_rigid_tcp_site(spec)
    _add_actuators(spec, config)
    prism_faces = np.zeros(0, dtype=np.int64)
    degenerate = np.zeros(0, dtype=np.int64)
    if mesh is not None:
        prism_faces, degenerate = _add_prisms(spec, mesh, T_robot_object, face_ids, config)
    model = spec.compile()
    return _indexed(
        model, platform, config, stiffness, prism_faces, degenerate, time.perf_counter() - start
    )


def _make_the_object_static(spec: mujoco.MjSpec) -> None:
    """Let MuJoCo skip the object's geoms in the kinematics, and never put the robot to sleep.

    With sleeping enabled, geoms on the world body are static: their poses are not recomputed
    every step. Without it, 24k prisms cost 345 us a step in the kinematics alone (about 14 ns a
    geom), with it 2 us. The robot is one kinematic tree (rooted at the first axis' carriage)
    whose sleeping is turned off: it must move whenever its controls say so.
    """
    spec.option.enableflags |= mujoco.mjtEnableBit.mjENBL_SLEEP
    spec.worldbody.first_body().sleep = mujoco.mjtSleepPolicy.mjSLEEP_NEVER


def pad_column_name(i: int, j: int) -> str:
    """The body, slide and sphere geom of the foam column at cell (i, j) of the face."""
    return f"{SPONGE_LINK}_column_{i}_{j}"


def _add_foam_columns(spec: mujoco.MjSpec, config: SceneConfig) -> float:
    """Make the sponge's cleaning face a bed of touching spheres on sprung slides (the module's
    docstring), their lowest points on the face, cut the box back to the spheres' centre plane,
    and return each column's spring [N/m].

    Half the sponge's mass moves with the columns (a compressed column's moving part), the
    other half stays with the holder.
    """
    box = spec.geom(SPONGE_LINK)
    sponge = spec.body(SPONGE_LINK)
    half = np.asarray(box.size, dtype=np.float64)
    counts = config.pad_spheres
    face = float(box.pos[2] + half[2])
    radius = min(half[0] / counts[0], half[1] / counts[1])
    if radius >= 2.0 * half[2]:
        raise ConfigError(
            f"pad spheres of radius {radius} m do not fit the sponge's height {2 * half[2]} m; "
            "use more spheres"
        )
    cell_area = 4.0 * half[0] * half[1] / (counts[0] * counts[1])
    modulus = DEFAULT_FOAM_MODULUS if config.foam_modulus is None else config.foam_modulus
    stiffness = modulus * cell_area / (2.0 * half[2])
    mass = 0.5 * sponge.mass / (counts[0] * counts[1])
    inertia = max(stiffness * (config.timestep / _COLUMN_OMEGA_DT) ** 2, mass)
    damping = config.foam_damping / (counts[0] * counts[1])
    x = -half[0] + half[0] / counts[0] * (2 * np.arange(counts[0]) + 1)
    y = -half[1] + half[1] / counts[1] * (2 * np.arange(counts[1]) + 1)
    for i, cx in enumerate(x):
        for j, cy in enumerate(y):
            name = pad_column_name(i, j)
            column = sponge.add_body(name=name, pos=[cx, cy, face - radius])
            column.mass = mass
            column.inertia = [0.4 * mass * radius**2] * 3
            column.explicitinertial = True
            column.add_joint(
                name=name,
                type=mujoco.mjtJoint.mjJNT_SLIDE,
                axis=[0.0, 0.0, 1.0],
                stiffness=stiffness,
                damping=damping,
                armature=inertia - mass,
                range=[-2.0 * half[2], 2.0 * half[2]],
                limited=mujoco.mjtLimited.mjLIMITED_TRUE,
            )
            column.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[radius, 0, 0])
    sponge.mass = 0.5 * sponge.mass
    top = float(box.pos[2] - half[2])
    box.size = [half[0], half[1], 0.5 * (face - radius - top)]
    box.pos = [box.pos[0], box.pos[1], 0.5 * (face - radius + top)]
    return float(stiffness)


def _configure_robot_geoms(spec: mujoco.MjSpec, config: SceneConfig) -> None:
    """Contact flags and friction of the robot (a contact takes the larger condim of its two
    geoms, and the prisms have 1)."""
    for geom in spec.geoms:
        geom.contype, geom.conaffinity = _ROBOT_CONTYPE, _ROBOT_CONAFFINITY
        _set_contact(geom, config, 3)


def _set_contact(geom: mujoco.MjsGeom, config: SceneConfig, condim: int) -> None:
    """Friction, condim and solref of a geom; both sides of a contact get the same friction
    and solref, so MuJoCo's mix of the two is these values."""
    geom.friction = [config.friction, geom.friction[1], geom.friction[2]]
    geom.condim = condim if config.friction > 0 else 1  # a zero-width pyramid is degenerate
    geom.solref = list(config.contact_solref)


def _add_rigid_tcp_site(spec: mujoco.MjSpec) -> None:
    """A site on the mounting plate where the ``tcp`` site is."""
    sponge = spec.body(SPONGE_LINK)
    tcp = spec.site(TCP_FRAME)
    pos, quat = np.zeros(3), np.zeros(4)
    mujoco.mju_mulPose(
        pos, quat, np.asarray(sponge.pos), np.asarray(sponge.quat), tcp.pos, tcp.quat
    )
    sponge.parent.add_site(name=RIGID_TCP_SITE, pos=pos, quat=quat)


def _add_actuators(spec: mujoco.MjSpec, config: SceneConfig) -> None:
    for joint in AXIS_JOINTS:
        servo = spec.add_actuator(name=f"{joint}_position", target=joint)
        servo.trntype = mujoco.mjtTrn.mjTRN_JOINT
        servo.set_to_position(kp=config.axis_stiffness, kv=config.axis_damping)
        feedforward = spec.add_actuator(name=f"{joint}_force", target=joint)
        feedforward.trntype = mujoco.mjtTrn.mjTRN_JOINT
        feedforward.set_to_motor()
    for joint in ARM_JOINTS:
        motor = spec.add_actuator(name=f"{joint}_torque", target=joint)
        motor.trntype = mujoco.mjtTrn.mjTRN_JOINT
        motor.set_to_motor()


_PRISMS_A_PART = 1000
"""Prisms are built in specs of their own, a thousand each, attached to the scene's: MuJoCo
rebuilds all of a spec's element lists whenever a geom is added, so 30k prisms added to the
scene one by one took 9 s and so take 2 s, for the same compiled model (but the meshes' names)."""


def _add_prisms(
    spec: mujoco.MjSpec,
    mesh: Mesh,
    T_robot_object: NDArray[np.float64] | None,
    face_ids: NDArray[np.int64] | None,
    config: SceneConfig,
) -> tuple[IntArray, IntArray]:
    """Add one static prism geom per usable face; returns their face ids and the degenerate
    faces left out."""
    T = np.eye(4) if T_robot_object is None else np.asarray(T_robot_object, dtype=np.float64)
    faces = np.arange(len(mesh.faces)) if face_ids is None else np.asarray(face_ids, np.int64)
    if len(faces) and (faces.min() < 0 or faces.max() >= len(mesh.faces)):
        raise ConfigError(
            f"face ids must lie in [0, {len(mesh.faces) - 1}], found {faces.min()}..{faces.max()}"
        )
    usable = np.linalg.norm(mesh.face_normals[faces], axis=1) > 0
    if not usable.any():
        return faces[usable], faces[~usable]
    surface = _colliding(mesh, faces[usable], config.collision_tolerance)
    if len(surface.faces) > config.max_prisms:
        raise ConfigError(
            f"{len(surface.faces)} faces near the path would become prisms, more than "
            f"max_prisms = {config.max_prisms}; shrink the prism radius around the path, "
            "simulate the path in pieces, or remesh the object coarser where it is flat"
        )
    normals = surface.face_normals @ T[:3, :3].T
    top = transform_points(T, surface.corners.reshape(-1, 3)).reshape(-1, 3, 3)
    prisms = np.concatenate([top, top - config.prism_depth * normals[:, None, :]], axis=1)
    for start in range(0, len(prisms), _PRISMS_A_PART):
        part = mujoco.MjSpec()
        for k in range(start, min(start + _PRISMS_A_PART, len(prisms))):
            # the mesh and the geom of prism k are both named object_k once attached
            part.add_mesh(name=str(k), uservert=prisms[k].ravel().tolist())
            geom = part.worldbody.add_geom(
                name=str(k), type=mujoco.mjtGeom.mjGEOM_MESH, meshname=str(k)
            )
            geom.contype, geom.conaffinity = _OBJECT_CONTYPE, _OBJECT_CONAFFINITY
            _set_contact(geom, config, 1)
            geom.group = _OBJECT_GROUP
        spec.attach(part, frame=spec.worldbody.add_frame(), prefix="object_")
    return faces[usable], faces[~usable]


def _colliding(mesh: Mesh, faces: IntArray, tolerance: float) -> Mesh:
    """The surface of ``faces`` (k,) of ``mesh`` the object collides as: those faces, coarsened
    to within ``tolerance`` [m] if it is > 0, without faces of no area."""
    part = submesh(mesh, faces)
    surface = coarsened(part, tolerance) if tolerance > 0 else part
    keep = np.linalg.norm(surface.face_normals, axis=1) > 0
    return Mesh(surface.vertices, surface.faces[keep])


def _ids(model: mujoco.MjModel, kind: mujoco.mjtObj, names: tuple[str, ...]) -> IntArray:
    return np.array([mujoco.mj_name2id(model, kind, name) for name in names], dtype=np.int64)


def _indexed(
    model: mujoco.MjModel,
    platform: Platform,
    config: SceneConfig,
    pad_stiffness: float,
    prism_faces: IntArray,
    degenerate: IntArray,
    seconds: float,
) -> Scene:
    joint = mujoco.mjtObj.mjOBJ_JOINT
    actuator = mujoco.mjtObj.mjOBJ_ACTUATOR
    axes, arm = _ids(model, joint, AXIS_JOINTS), _ids(model, joint, ARM_JOINTS)
    nx, ny = config.pad_spheres
    columns = np.array(
        [[model.joint(pad_column_name(i, j)).id for j in range(ny)] for i in range(nx)]
    )
    geoms = [[model.geom(pad_column_name(i, j)).id for j in range(ny)] for i in range(nx)]
    return Scene(
        model=model,
        geom_role=_geom_roles(model),
        prism_faces=prism_faces,
        prism_count=int(np.count_nonzero(model.geom_bodyid == 0)),
        degenerate_faces=degenerate,
        qpos_axes=model.jnt_qposadr[axes].astype(np.int64),
        qpos_arm=model.jnt_qposadr[arm].astype(np.int64),
        dof_axes=model.jnt_dofadr[axes].astype(np.int64),
        dof_arm=model.jnt_dofadr[arm].astype(np.int64),
        qpos_pad=model.jnt_qposadr[columns].astype(np.int64),
        dof_pad=model.jnt_dofadr[columns].astype(np.int64),
        geom_pad=np.array(geoms, dtype=np.int64),
        pad_stiffness=pad_stiffness,
        pad_damping=config.foam_damping / columns.size,
        actuator_axis_position=_ids(model, actuator, tuple(f"{j}_position" for j in AXIS_JOINTS)),
        actuator_axis_force=_ids(model, actuator, tuple(f"{j}_force" for j in AXIS_JOINTS)),
        actuator_arm=_ids(model, actuator, tuple(f"{j}_torque" for j in ARM_JOINTS)),
        site_rigid_tcp=mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, RIGID_TCP_SITE),
        site_pad_face=mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, TCP_FRAME),
        body_sponge=model.body(SPONGE_LINK).id,
        sponge_size=np.asarray(platform.link(SPONGE_LINK).collision.size, dtype=np.float64),
        compile_seconds=seconds,
    )


def _geom_roles(model: mujoco.MjModel) -> IntArray:
    """Roles by body: the world's geoms are the object, the sponge's and the mounting plate's
    are theirs, every other body's is a link."""
    role = np.full(model.ngeom, GeomRole.LINK, dtype=np.int64)
    body = model.geom_bodyid
    role[body == 0] = GeomRole.OBJECT
    sponge = model.body(SPONGE_LINK).id
    role[(body == sponge) | (model.body_parentid[body] == sponge)] = GeomRole.SPONGE
    role[body == model.body(MOUNT_PLATE).id] = GeomRole.MOUNT
    return role
