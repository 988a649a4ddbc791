"""The 9-DoF platform: two linear axes carrying a KUKA LBR iiwa 14 R820 with a sponge holder.

One description in plain numbers, from which :mod:`prosip.robot.urdf` emits the URDF for
Pinocchio and :mod:`prosip.robot.mjcf` the MJCF for MuJoCo. The arm's numbers are those of
ROBOT.md (joint table, link inertials, collision primitives, flange offset).

Chain: the robot base frame R (``robot_base``, the world, z up) -> prismatic ``axis_x`` along
R's x -> ``carriage_x`` -> prismatic ``axis_y`` along y -> ``carriage_y`` -> fixed at
``arm_mount`` -> ``iiwa_link_0`` -> revolute ``iiwa_joint_1`` ... ``iiwa_joint_7`` (each about
its local z) -> ``iiwa_link_7`` -> fixed frame ``flange`` at (0, 0, 0.045) -> ``mount_plate``
(its frame is the flange's) -> ``sponge`` (its frame on the plate's far face) -> frame ``tcp`` at
the centre of the sponge's cleaning face, axes parallel to the flange's, z out of the face.
The configuration q: (9,) is [x, y] of the axes [m] then iiwa joints 1..7 [rad].
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from prosip.errors import ConfigError
from prosip.settings import Settings, setting

__all__ = [
    "FLANGE_FRAME",
    "ROOT_LINK",
    "SPONGE_LINK",
    "TCP_FRAME",
    "Frame",
    "Inertial",
    "Joint",
    "JointKind",
    "JointLimits",
    "Link",
    "Origin",
    "Platform",
    "PlatformConfig",
    "Primitive",
    "ShapeKind",
    "build_platform",
]

FloatArray = NDArray[np.float64]
Vec3 = tuple[float, float, float]
JointKind = Literal["prismatic", "revolute", "fixed"]
ShapeKind = Literal["cylinder", "sphere", "box"]

ROOT_LINK = "robot_base"
FLANGE_FRAME = "flange"
TCP_FRAME = "tcp"
SPONGE_LINK = "sponge"
_ZERO: Vec3 = (0.0, 0.0, 0.0)
_HALF_PI = math.pi / 2


@dataclass(frozen=True)
class Origin:
    """Pose of a child frame in its parent frame.

    Attributes:
        xyz: translation [m].
        rpy: URDF roll, pitch, yaw [rad]: R = Rz(yaw) Ry(pitch) Rx(roll).
    """

    xyz: Vec3 = _ZERO
    rpy: Vec3 = _ZERO


@dataclass(frozen=True)
class Primitive:
    """A collision shape in its link's frame.

    Attributes:
        shape: ``"cylinder"`` (size = radius, length [m]; axis along the origin's z),
            ``"sphere"`` (size = radius,) or ``"box"`` (size = full lengths x, y, z [m]).
        size: as above.
        origin: pose of the shape's centre in the link frame.
    """

    shape: ShapeKind
    size: tuple[float, ...]
    origin: Origin = Origin()


@dataclass(frozen=True)
class Inertial:
    """Mass properties of a link.

    Attributes:
        mass: [kg].
        com: centre of mass in the link frame [m].
        diagonal: Ixx, Iyy, Izz about the COM, axes parallel to the link frame [kg m^2].
    """

    mass: float
    com: Vec3
    diagonal: Vec3


@dataclass(frozen=True)
class Link:
    """A rigid body; its collision primitive is named after it in both emitted files."""

    name: str
    inertial: Inertial
    collision: Primitive


@dataclass(frozen=True)
class Joint:
    """A joint from ``parent`` to ``child``; the child link's frame is the joint frame.

    Attributes:
        origin: pose of the joint frame in the parent link frame at q = 0.
        axis: unit axis in the joint frame (ignored for ``"fixed"``).
        lower, upper: position limits [m or rad].
        velocity, acceleration, effort: limits of |qd| [m/s, rad/s], |qdd| [m/s^2, rad/s^2]
            and |tau| [N, N m].
        damping: viscous joint damping [N s/m, N m s/rad].
    The limits and damping of a ``"fixed"`` joint are unused and stay 0.
    """

    name: str
    kind: JointKind
    parent: str
    child: str
    origin: Origin
    axis: Vec3 = (0.0, 0.0, 1.0)
    lower: float = 0.0
    upper: float = 0.0
    velocity: float = 0.0
    acceleration: float = 0.0
    effort: float = 0.0
    damping: float = 0.0


@dataclass(frozen=True)
class Frame:
    """A massless named frame fixed to a link (URDF: a link on a fixed joint; MJCF: a site)."""

    name: str
    parent: str
    origin: Origin


@dataclass(frozen=True)
class JointLimits:
    """Limits of the moving joints, in the order of q.

    Attributes:
        lower, upper: (n,) position limits [m, rad].
        velocity: (n,) |qd| limits [m/s, rad/s].
        acceleration: (n,) |qdd| limits [m/s^2, rad/s^2].
        effort: (n,) |tau| limits [N, N m].
    """

    lower: FloatArray
    upper: FloatArray
    velocity: FloatArray
    acceleration: FloatArray
    effort: FloatArray


@dataclass(frozen=True)
class Platform:
    """A kinematic tree with inertials, collision primitives and named frames.

    Attributes:
        links: every link but the root ``robot_base`` (the world frame R, massless).
        joints: depth first, parents before children; the moving ones, in this order, are q.
        frames: named frames (``flange``, ``tcp``).
        neutral: (n,) a working posture [m, rad] (see :func:`build_platform`).
        exclusions: pairs of links whose primitives overlap in every configuration, so a
            collision check must skip them (as an SRDF's disabled collisions; URDF cannot
            carry them).
        gravity: (3,) gravitational acceleration in R [m/s^2].
        root: the root link, the frame the others are posed in.
    """

    links: tuple[Link, ...]
    joints: tuple[Joint, ...]
    frames: tuple[Frame, ...]
    neutral: FloatArray
    exclusions: tuple[tuple[str, str], ...] = ()
    gravity: Vec3 = (0.0, 0.0, -9.81)
    root: str = ROOT_LINK

    @property
    def moving(self) -> tuple[Joint, ...]:
        """The prismatic and revolute joints, in the order of q."""
        return tuple(j for j in self.joints if j.kind != "fixed")

    @property
    def limits(self) -> JointLimits:
        """Limits of the moving joints, each (n,)."""

        def column(name: str) -> FloatArray:
            return np.array([getattr(j, name) for j in self.moving], dtype=float)

        return JointLimits(
            lower=column("lower"),
            upper=column("upper"),
            velocity=column("velocity"),
            acceleration=column("acceleration"),
            effort=column("effort"),
        )

    def link(self, name: str) -> Link:
        """The link called ``name``.

        Raises:
            ConfigError: there is no such link.
        """
        for link in self.links:
            if link.name == name:
                return link
        names = ", ".join(link.name for link in self.links)
        raise ConfigError(f"the platform has no link '{name}'; links: {names}")

    def children(self, link: str) -> tuple[Joint, ...]:
        """The joints whose parent is ``link``."""
        return tuple(j for j in self.joints if j.parent == link)

    def frames_on(self, link: str) -> tuple[Frame, ...]:
        """The named frames fixed to ``link``."""
        return tuple(f for f in self.frames if f.parent == link)


@dataclass(frozen=True)
class PlatformConfig(Settings):
    """Gantry and holder settings of the platform (the arm's numbers are fixed by ROBOT.md).

    The gantry's limits are not published; these defaults are ROBOT.md's / dataset.yaml's.
    ``gantry_force`` (400 N) and ``gantry_damping`` (10 N s/m) are not published either: they
    are assumed values for a screw- or belt-driven linear axis with a 20 kg carriage.

    Attributes:
        gantry_travel: each linear axis moves in [-travel, +travel] [m].
        gantry_velocity: |qd| limit of each axis [m/s].
        gantry_acceleration: |qdd| limit of each axis [m/s^2].
        carriage_mass: mass of each carriage [kg].
        gantry_force: |force| limit of each axis [N].
        gantry_damping: viscous damping of each axis [N s/m].
        arm_mount: position of the arm base (iiwa_link_0) on the y carriage [m].
        plate_radius, plate_thickness: the mounting plate, a cylinder on the flange [m].
        plate_mass: [kg].
        sponge_size: the sponge box's length (tool x), width (y), height (z) [m].
        sponge_mass: [kg].
        iiwa_damping: viscous damping of each iiwa joint [N m s/rad].
    """

    gantry_travel: float = setting(1.0, low=0, low_open=True)
    gantry_velocity: float = setting(0.5, low=0, low_open=True)
    gantry_acceleration: float = setting(1.0, low=0, low_open=True)
    carriage_mass: float = setting(20.0, low=0, low_open=True)
    gantry_force: float = setting(400.0, low=0, low_open=True)
    gantry_damping: float = setting(10.0, low=0)
    arm_mount: Vec3 = _ZERO
    plate_radius: float = setting(0.05, low=0, low_open=True)
    plate_thickness: float = setting(0.012, low=0, low_open=True)
    plate_mass: float = setting(0.35, low=0, low_open=True)
    sponge_size: Vec3 = setting((0.09, 0.06, 0.03), low=0, low_open=True)
    sponge_mass: float = setting(0.02, low=0, low_open=True)
    iiwa_damping: float = setting(0.5, low=0)


# ROBOT.md's joint table: origin xyz [m], origin rpy [rad], range +- [deg], v max [rad/s],
# torque max [N m], acceleration max [rad/s^2].
_IIWA_JOINTS: tuple[tuple[Vec3, Vec3, float, float, float, float], ...] = (
    ((0.0, 0.0, 0.1575), _ZERO, 170.0, 1.4835, 320.0, 8.57),
    ((0.0, 0.0, 0.2025), (_HALF_PI, 0.0, math.pi), 120.0, 1.4835, 320.0, 8.57),
    ((0.0, 0.2045, 0.0), (_HALF_PI, 0.0, math.pi), 170.0, 1.7453, 176.0, 8.74),
    ((0.0, 0.0, 0.2155), (_HALF_PI, 0.0, 0.0), 120.0, 1.3090, 176.0, 11.36),
    ((0.0, 0.1845, 0.0), (-_HALF_PI, math.pi, 0.0), 170.0, 2.2689, 110.0, 12.23),
    ((0.0, 0.0, 0.2155), (_HALF_PI, 0.0, 0.0), 120.0, 2.3562, 40.0, 15.72),
    ((0.0, 0.081, 0.0), (-_HALF_PI, math.pi, 0.0), 175.0, 2.3562, 40.0, 15.72),
)

_ABOUT_Y = (_HALF_PI, 0.0, 0.0)  # rpy that turns a cylinder's z axis onto the link's y axis

# ROBOT.md's link table, links 0..7.
_IIWA_LINKS: tuple[tuple[Inertial, Primitive], ...] = (
    (
        Inertial(5.0, (-0.1, 0.0, 0.07), (0.05, 0.06, 0.03)),
        Primitive("cylinder", (0.139, 0.17), Origin((-0.015, 0.0, 0.07))),
    ),
    (
        Inertial(5.76, (0.0, -0.03, 0.12), (0.033, 0.0333, 0.0123)),
        Primitive("cylinder", (0.101, 0.29), Origin((0.0, -0.014, 0.14))),
    ),
    (
        Inertial(6.35, (0.0003, 0.059, 0.042), (0.0305, 0.0304, 0.011)),
        Primitive("cylinder", (0.101, 0.29), Origin((0.0, 0.056, 0.035), _ABOUT_Y)),
    ),
    (
        Inertial(3.5, (0.0, 0.03, 0.13), (0.025, 0.0238, 0.0076)),
        Primitive("cylinder", (0.092, 0.29), Origin((0.0, 0.025, 0.137))),
    ),
    (
        Inertial(3.5, (0.0, 0.067, 0.034), (0.017, 0.0164, 0.006)),
        Primitive("cylinder", (0.092, 0.25), Origin((0.0, 0.056, 0.025), _ABOUT_Y)),
    ),
    (
        Inertial(3.5, (0.0001, 0.021, 0.076), (0.01, 0.0087, 0.00449)),
        Primitive("cylinder", (0.07, 0.29), Origin((0.0, 0.03, 0.13), (-0.3, 0.0, 0.0))),
    ),
    (
        Inertial(1.8, (0.0, 0.0006, 0.0004), (0.0049, 0.0047, 0.0036)),
        Primitive("sphere", (0.07,), Origin((0.0, 0.0, -0.03))),
    ),
    (
        Inertial(1.2, (0.0, 0.0, 0.02), (0.001, 0.001, 0.001)),
        Primitive("sphere", (0.06,), Origin()),
    ),
)

_FLANGE_OFFSET: Vec3 = (0.0, 0.0, 0.045)

# ROBOT.md's link 5 cylinder reaches past joint 6 into link 7's sphere at every angle of
# joints 6 and 7 (measured: in contact in 5000 of 5000 random configurations).
_EXCLUSIONS = (("iiwa_link_5", "iiwa_link_7"),)

# Stand-in carriage volumes (the gantry's geometry is not published), stacked below the arm
# base so that at the default mount they do not overlap link 0's collision cylinder.
_CARRIAGE_SIZE: Vec3 = (0.30, 0.30, 0.05)
_CARRIAGE_X_CENTRE: Vec3 = (0.0, 0.0, -0.09)
_CARRIAGE_Y_CENTRE: Vec3 = (0.0, 0.0, -0.04)

# iiwa joints 1..7 [rad] of the neutral posture: the tool's pitch from R's z is
# q2 - q4 + q6, so joint 6 closes it to pi and the tool points straight down.
_IIWA_NEUTRAL = (0.0, 0.6, 0.0, -1.4, 0.0, math.pi - 2.0, 0.0)


def _box_inertia(mass: float, size: Vec3) -> Vec3:
    """Ixx, Iyy, Izz of a solid box of full lengths ``size`` [kg m^2]."""
    x, y, z = (s * s for s in size)
    return (mass * (y + z) / 12, mass * (x + z) / 12, mass * (x + y) / 12)


def _cylinder_inertia(mass: float, radius: float, length: float) -> Vec3:
    """Ixx, Iyy, Izz of a solid cylinder along z [kg m^2]."""
    across = mass * (3 * radius * radius + length * length) / 12
    return (across, across, mass * radius * radius / 2)


def _linear_axis(
    axis: str, direction: Vec3, parent: str, centre: Vec3, config: PlatformConfig
) -> tuple[Link, Joint]:
    """The carriage ``carriage_<axis>`` and the prismatic ``axis_<axis>`` that moves it."""
    name, mass = f"carriage_{axis}", config.carriage_mass
    carriage = Link(
        name,
        Inertial(mass, centre, _box_inertia(mass, _CARRIAGE_SIZE)),
        Primitive("box", _CARRIAGE_SIZE, Origin(centre)),
    )
    joint = Joint(
        f"axis_{axis}",
        "prismatic",
        parent,
        name,
        Origin(),
        axis=direction,
        lower=-config.gantry_travel,
        upper=config.gantry_travel,
        velocity=config.gantry_velocity,
        acceleration=config.gantry_acceleration,
        effort=config.gantry_force,
        damping=config.gantry_damping,
    )
    return carriage, joint


def _arm(config: PlatformConfig) -> tuple[tuple[Link, ...], tuple[Joint, ...]]:
    """The iiwa's links 0..7, its mount on the y carriage and its seven revolute joints."""
    links = tuple(Link(f"iiwa_link_{k}", *row) for k, row in enumerate(_IIWA_LINKS))
    mount = Joint("arm_mount", "fixed", "carriage_y", "iiwa_link_0", Origin(config.arm_mount))
    revolute = tuple(
        Joint(
            f"iiwa_joint_{k}",
            "revolute",
            f"iiwa_link_{k - 1}",
            f"iiwa_link_{k}",
            Origin(xyz, rpy),
            lower=-math.radians(limit),
            upper=math.radians(limit),
            velocity=velocity,
            acceleration=acceleration,
            effort=effort,
            damping=config.iiwa_damping,
        )
        for k, (xyz, rpy, limit, velocity, effort, acceleration) in enumerate(_IIWA_JOINTS, 1)
    )
    return links, (mount, *revolute)


def _holder(config: PlatformConfig) -> tuple[tuple[Link, ...], tuple[Joint, ...], Frame]:
    """Mounting plate on the flange, the sponge box beyond it, and the tcp on its far face."""
    radius, thickness = config.plate_radius, config.plate_thickness
    height = config.sponge_size[2]
    plate_centre: Vec3 = (0.0, 0.0, thickness / 2)
    sponge_centre: Vec3 = (0.0, 0.0, height / 2)
    plate = Link(
        "mount_plate",
        Inertial(
            config.plate_mass, plate_centre, _cylinder_inertia(config.plate_mass, radius, thickness)
        ),
        Primitive("cylinder", (radius, thickness), Origin(plate_centre)),
    )
    sponge = Link(
        SPONGE_LINK,
        Inertial(
            config.sponge_mass, sponge_centre, _box_inertia(config.sponge_mass, config.sponge_size)
        ),
        Primitive("box", config.sponge_size, Origin(sponge_centre)),
    )
    joints = (
        Joint("plate_mount", "fixed", "iiwa_link_7", "mount_plate", Origin(_FLANGE_OFFSET)),
        Joint("sponge_mount", "fixed", "mount_plate", SPONGE_LINK, Origin((0.0, 0.0, thickness))),
    )
    tcp = Frame(TCP_FRAME, SPONGE_LINK, Origin((0.0, 0.0, height)))
    return (plate, sponge), joints, tcp


def build_platform(config: PlatformConfig = PlatformConfig()) -> Platform:
    """The platform described by ``config`` and ROBOT.md.

    T_flange_tcp is the translation (0, 0, plate_thickness + sponge height).

    The neutral configuration (9,) has both axes centred and the iiwa at joints
    (0, 0.6, 0, -1.4, 0, pi - 2, 0) [rad]: shoulder (2) forward, elbow (4) bent back and the
    wrist (6) turning the tool straight down (tcp z = -z of R), the tcp about 0.60 m in front
    of (+x) and 0.37 m above the arm base, as for work on a table in front of the robot; every
    joint is at least 0.69 rad (gantry: 1 m) from its limits.
    """
    carriage_x, axis_x = _linear_axis("x", (1.0, 0.0, 0.0), ROOT_LINK, _CARRIAGE_X_CENTRE, config)
    carriage_y, axis_y = _linear_axis(
        "y", (0.0, 1.0, 0.0), "carriage_x", _CARRIAGE_Y_CENTRE, config
    )
    arm_links, arm_joints = _arm(config)
    holder_links, holder_joints, tcp = _holder(config)
    flange = Frame(FLANGE_FRAME, "iiwa_link_7", Origin(_FLANGE_OFFSET))
    neutral = np.array([0.0, 0.0, *_IIWA_NEUTRAL])
    neutral.flags.writeable = False
    return Platform(
        links=(carriage_x, carriage_y, *arm_links, *holder_links),
        joints=(axis_x, axis_y, *arm_joints, *holder_joints),
        frames=(flange, tcp),
        neutral=neutral,
        exclusions=_EXCLUSIONS,
    )
