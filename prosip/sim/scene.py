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

The sponge hangs on the spring-loaded slide ``sponge_slide``. Its cleaning face collides as a
bed of touching spheres: a box sliding over the prisms caught on their seams (force spikes of
20 N and more at 1.3 N pressing), where a sphere over a seam is pushed nearly along the face
normal. Those contacts are frictionless in MuJoCo, and :class:`SpongeFriction` adds Coulomb
friction as a force on the pad. With MuJoCo's own friction
on it, the light pad (20 g), pressed by its spring while the heavy arm dragged it sideways, lost
and regained contact 40 to 60 times a second (the force swinging 0 to 2 N around 1.3 N, the
contact broken 10 % of the time); no cone, impratio, solver, solref or timestep setting tried
removed it, a frictionless contact did. The site ``tcp`` rides on the pad (the centre of the
compressed face), the site ``tcp_rigid`` added here stays where ``tcp`` is with the slide at
rest: the frame the task-space controller holds.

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
from prosip.geometry.rotations import transform_points
from prosip.robot.mjcf import SPONGE_SLIDE, mjcf_from_platform
from prosip.robot.platform import SPONGE_LINK, TCP_FRAME, Platform
from prosip.settings import Settings, setting

__all__ = [
    "ARM_JOINTS",
    "AXIS_JOINTS",
    "MOUNT_PLATE",
    "RIGID_TCP_SITE",
    "GeomRole",
    "Scene",
    "SceneConfig",
    "SpongeFriction",
    "build_scene",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

AXIS_JOINTS = ("axis_x", "axis_y")
ARM_JOINTS = tuple(f"iiwa_joint_{k}" for k in range(1, 8))
MOUNT_PLATE = "mount_plate"
RIGID_TCP_SITE = "tcp_rigid"

_ROBOT_CONTYPE, _ROBOT_CONAFFINITY = 1, 0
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
        sponge_stiffness: spring of the sponge's slide [N/m].
        sponge_damping: damping of the sponge's slide [N s/m].
        friction: Coulomb friction coefficient of the sponge on the object (applied by
            :class:`SpongeFriction`) and MuJoCo's sliding friction of the other robot geoms [-].
        prism_depth: how far each face is extruded inwards [m].
        pad_spheres: the sponge's cleaning face collides as a bed of touching spheres, this
            many along the tool x and y (see the module's docstring).
        contact_solref: MuJoCo's (time constant [s], damping ratio [-]) of every contact.
            Overdamped: at MuJoCo's default (0.02, 1) the light pad, pressed by its spring,
            bounced on the surface in a limit cycle (8 Hz, the force swinging 0 to 2 N at a
            1.3 N mean); at (0.01, 2) it rests, the force steady to 1 mN.
        max_prisms: refuse scenes with more prisms than this; compiling takes about 0.2 ms a
            prism (24k prisms: 5 s), and each step about 2 ns a prism in the broad phase
            (measured on this machine; the message says what to do instead).
        axis_stiffness: position gain of the linear axes' servos [N/m].
        axis_damping: velocity gain of the linear axes' servos [N s/m].
    """

    timestep: float = setting(
        0.002, low=0, low_open=True, doc="simulation step [s]; at most half contact_solref[0]"
    )
    sponge_stiffness: float = setting(
        1500.0, low=0, low_open=True, doc="spring of the sponge's slide [N/m]"
    )
    sponge_damping: float = setting(20.0, low=0, doc="damping of the sponge's slide [N s/m]")
    friction: float = setting(0.5, low=0, doc="Coulomb friction of the sponge on the object [-]")
    prism_depth: float = setting(
        0.004,
        low=0,
        low_open=True,
        doc="how far each face near the path is extruded inwards into a prism [m]",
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
        (0.01, 2.0),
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
        prism_faces: (p,) mesh face id of each object prism, in the order of the prism geoms.
        degenerate_faces: (d,) requested faces without a normal (zero area), left out.
        qpos_axes, qpos_arm: (2,), (7,) qpos addresses of the axes and the iiwa joints; in the
            order of q, ``concatenate([qpos_axes, qpos_arm])`` addresses q (9,).
        dof_axes, dof_arm: (2,), (7,) dof addresses of the same joints.
        qpos_slide, dof_slide: address of the sponge's slide in qpos and in qvel.
        actuator_axis_position, actuator_axis_force: (2,) actuator ids on the axes.
        actuator_arm: (7,) torque actuator ids of the iiwa joints.
        site_rigid_tcp: site id of ``tcp_rigid`` (the controlled frame).
        site_pad_face: site id of ``tcp`` (the centre of the compressed pad's face).
        body_sponge: body id of the sponge (the pad).
        friction: Coulomb coefficient of the sponge on the object [-].
        sponge_size: (3,) the sponge box's full lengths along tool x, y, z [m].
        compile_seconds: wall time of building and compiling the model [s].
    """

    model: mujoco.MjModel
    geom_role: IntArray
    prism_faces: IntArray
    degenerate_faces: IntArray
    qpos_axes: IntArray
    qpos_arm: IntArray
    dof_axes: IntArray
    dof_arm: IntArray
    qpos_slide: int
    dof_slide: int
    actuator_axis_position: IntArray
    actuator_axis_force: IntArray
    actuator_arm: IntArray
    site_rigid_tcp: int
    site_pad_face: int
    body_sponge: int
    friction: float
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


class SpongeFriction:
    """Coulomb friction of the sponge on the object, as one force at the centre of the pad's
    face.

    After ``mj_step2``, :meth:`measure` takes the normal force of the sponge's contacts (their
    sum) and their force-weighted mean normal; after the next ``mj_step1``, :meth:`apply` pushes
    against the face centre's sliding velocity in the plane of that normal with
    ``scene.friction`` times that force, or less where that would stop a ``stop_mass`` body
    within one step: slower than that the friction is viscous, and being explicit it can then
    never reverse the sliding of the arm (whose task-space inertia at the pad is 5 kg and more).

    Args:
        scene: the scene; ``scene.model.opt.timestep`` is the step.
        stop_mass: [kg].
    """

    def __init__(self, scene: Scene, stop_mass: float = 1.0) -> None:
        self.scene = scene
        self._viscous = stop_mass / scene.model.opt.timestep
        self._force = 0.0
        self._normal = np.zeros(3)
        self._velocity = np.zeros(6)
        self._push = np.zeros(3)
        self._zero = np.zeros(3)

    def measure(self, data: mujoco.MjData, contacts: IntArray) -> FloatArray:
        """(c,) normal force [N] of each of the sponge's ``contacts`` (ids into
        ``data.contact``)."""
        # frictionless (condim 1): one constraint row per contact, its force the normal force
        force: FloatArray = data.efc_force[data.contact.efc_address[contacts]]
        self._force = float(force.sum())
        self._normal = force @ data.contact.frame[contacts, :3]
        return force

    def apply(self, data: mujoco.MjData) -> None:
        """Write the friction of the last measured contact into ``data.qfrc_applied``."""
        data.qfrc_applied[:] = 0.0
        length = np.linalg.norm(self._normal)
        if self._force <= 0 or length == 0:
            return
        scene = self.scene
        normal = self._normal / length
        mujoco.mj_objectVelocity(
            scene.model, data, mujoco.mjtObj.mjOBJ_SITE, scene.site_pad_face, self._velocity, 0
        )
        sliding = self._velocity[3:] - (self._velocity[3:] @ normal) * normal
        speed = float(np.linalg.norm(sliding))
        if speed == 0:
            return
        magnitude = min(scene.friction * self._force, self._viscous * speed)
        self._push[:] = -magnitude / speed * sliding
        mujoco.mj_applyFT(
            scene.model,
            data,
            self._push,
            self._zero,
            data.site_xpos[scene.site_pad_face],
            scene.body_sponge,
            data.qfrc_applied,
        )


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
    xml = mjcf_from_platform(
        platform,
        compliant_sponge=True,
        sponge_stiffness=config.sponge_stiffness,
        sponge_damping=config.sponge_damping,
    )
    spec = mujoco.MjSpec.from_string(xml)
    spec.option.timestep = config.timestep
    # implicit in the joint damping and the servos' velocity gains: stiff axes at 2 ms
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    _make_the_object_static(spec)
    _add_pad_spheres(spec, config.pad_spheres)
    _configure_robot_geoms(spec, config)
    _add_rigid_tcp_site(spec)
    _add_actuators(spec, config)
    prism_faces = np.zeros(0, dtype=np.int64)
    degenerate = np.zeros(0, dtype=np.int64)
    if mesh is not None:
        prism_faces, degenerate = _add_prisms(spec, mesh, T_robot_object, face_ids, config)
    model = spec.compile()
    return _indexed(model, platform, config, prism_faces, degenerate, time.perf_counter() - start)


def _make_the_object_static(spec: mujoco.MjSpec) -> None:
    """Let MuJoCo skip the object's geoms in the kinematics, and never put the robot to sleep.

    With sleeping enabled, geoms on the world body are static: their poses are not recomputed
    every step. Without it, 24k prisms cost 345 us a step in the kinematics alone (about 14 ns a
    geom), with it 2 us. The robot is one kinematic tree (rooted at the first axis' carriage)
    whose sleeping is turned off: it must move whenever its controls say so.
    """
    spec.option.enableflags |= mujoco.mjtEnableBit.mjENBL_SLEEP
    spec.worldbody.first_body().sleep = mujoco.mjtSleepPolicy.mjSLEEP_NEVER


def _add_pad_spheres(spec: mujoco.MjSpec, counts: tuple[int, int]) -> None:
    """Make the sponge's cleaning face a bed of touching spheres, their lowest points on the
    face, and cut the box back to the spheres' centre plane.

    A box sliding over the prisms caught on every seam between them: where a new prism comes
    under its leading edge, the least penetration is sideways, and the contact pushed the pad
    back (force spikes of 20 N and more at 1.3 N pressing). A sphere over a seam is pushed
    along the line from the seam's edge to its centre, nearly along the face normal.
    """
    box = spec.geom(SPONGE_LINK)
    half = np.asarray(box.size, dtype=np.float64)
    face = float(box.pos[2] + half[2])
    radius = min(half[0] / counts[0], half[1] / counts[1])
    if radius >= 2.0 * half[2]:
        raise ConfigError(
            f"pad spheres of radius {radius} m do not fit the sponge's height {2 * half[2]} m; "
            "use more spheres"
        )
    x = -half[0] + half[0] / counts[0] * (2 * np.arange(counts[0]) + 1)
    y = -half[1] + half[1] / counts[1] * (2 * np.arange(counts[1]) + 1)
    for i, (cx, cy) in enumerate(np.array(np.meshgrid(x, y)).reshape(2, -1).T):
        box.parent.add_geom(
            name=f"{SPONGE_LINK}_pad_{i}",
            type=mujoco.mjtGeom.mjGEOM_SPHERE,
            size=[radius, 0.0, 0.0],
            pos=[cx, cy, face - radius],
        )
    top = float(box.pos[2] - half[2])
    box.size = [half[0], half[1], 0.5 * (face - radius - top)]
    box.pos = [box.pos[0], box.pos[1], 0.5 * (face - radius + top)]


def _configure_robot_geoms(spec: mujoco.MjSpec, config: SceneConfig) -> None:
    """Contact flags of the robot; the sponge's contacts are frictionless (condim 1: a
    contact takes the larger condim of its two geoms, and the prisms have 1)."""
    for geom in spec.geoms:
        geom.contype, geom.conaffinity = _ROBOT_CONTYPE, _ROBOT_CONAFFINITY
        _set_contact(geom, config, 1 if geom.parent.name == SPONGE_LINK else 3)


def _set_contact(geom: mujoco.MjsGeom, config: SceneConfig, condim: int) -> None:
    """Friction, condim and solref of a geom; both sides of a contact get the same friction
    and solref, so MuJoCo's mix of the two is these values."""
    geom.friction = [config.friction, geom.friction[1], geom.friction[2]]
    geom.condim = condim if config.friction > 0 else 1  # a zero-width pyramid is degenerate
    geom.solref = list(config.contact_solref)


def _add_rigid_tcp_site(spec: mujoco.MjSpec) -> None:
    """A site on the mounting plate where the ``tcp`` site is with the slide at rest."""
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
    if len(faces) > config.max_prisms:
        raise ConfigError(
            f"{len(faces)} faces near the path would become prisms, more than max_prisms = "
            f"{config.max_prisms}; shrink the prism radius around the path, simulate the path in "
            "pieces, or remesh the object coarser where it is flat"
        )
    usable = np.linalg.norm(mesh.face_normals[faces], axis=1) > 0
    normals = mesh.face_normals[faces[usable]] @ T[:3, :3].T
    top = transform_points(T, mesh.corners[faces[usable]].reshape(-1, 3)).reshape(-1, 3, 3)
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


def _ids(model: mujoco.MjModel, kind: mujoco.mjtObj, names: tuple[str, ...]) -> IntArray:
    return np.array([mujoco.mj_name2id(model, kind, name) for name in names], dtype=np.int64)


def _indexed(
    model: mujoco.MjModel,
    platform: Platform,
    config: SceneConfig,
    prism_faces: IntArray,
    degenerate: IntArray,
    seconds: float,
) -> Scene:
    joint = mujoco.mjtObj.mjOBJ_JOINT
    actuator = mujoco.mjtObj.mjOBJ_ACTUATOR
    axes, arm = _ids(model, joint, AXIS_JOINTS), _ids(model, joint, ARM_JOINTS)
    slide = mujoco.mj_name2id(model, joint, SPONGE_SLIDE)
    return Scene(
        model=model,
        geom_role=_geom_roles(model),
        prism_faces=prism_faces,
        degenerate_faces=degenerate,
        qpos_axes=model.jnt_qposadr[axes].astype(np.int64),
        qpos_arm=model.jnt_qposadr[arm].astype(np.int64),
        dof_axes=model.jnt_dofadr[axes].astype(np.int64),
        dof_arm=model.jnt_dofadr[arm].astype(np.int64),
        qpos_slide=int(model.jnt_qposadr[slide]),
        dof_slide=int(model.jnt_dofadr[slide]),
        actuator_axis_position=_ids(model, actuator, tuple(f"{j}_position" for j in AXIS_JOINTS)),
        actuator_axis_force=_ids(model, actuator, tuple(f"{j}_force" for j in AXIS_JOINTS)),
        actuator_arm=_ids(model, actuator, tuple(f"{j}_torque" for j in ARM_JOINTS)),
        site_rigid_tcp=mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, RIGID_TCP_SITE),
        site_pad_face=mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, TCP_FRAME),
        body_sponge=model.body(SPONGE_LINK).id,
        friction=config.friction,
        sponge_size=np.asarray(platform.link(SPONGE_LINK).collision.size, dtype=np.float64),
        compile_seconds=seconds,
    )


def _geom_roles(model: mujoco.MjModel) -> IntArray:
    """Roles by body: the world's geoms are the object, the sponge's and the mounting plate's
    are theirs, every other body's is a link."""
    role = np.full(model.ngeom, GeomRole.LINK, dtype=np.int64)
    body = model.geom_bodyid
    role[body == 0] = GeomRole.OBJECT
    role[body == model.body(SPONGE_LINK).id] = GeomRole.SPONGE
    role[body == model.body(MOUNT_PLATE).id] = GeomRole.MOUNT
    return role
