"""The platform as an MJCF string, for MuJoCo (``mujoco.MjModel.from_xml_string``).

Bodies are the platform's links, nested as the joints nest them, each at its joint's origin;
geoms are the collision primitives, named after their links; the named frames (``flange``,
``tcp``) are sites; the platform's exclusions are contact excludes. Angles are radians
(``<compiler angle="radian"/>``: MuJoCo reads degrees by default, which would make every joint
range 57x too tight). Inertials are explicit, armature is 0 and there are no actuators: the
simulation adds them. Each moving joint's effort limit is its ``actuatorfrcrange``, so that
whatever actuators are added cannot exceed it.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from scipy.spatial.transform import Rotation

from prosip.errors import ConfigError
from prosip.robot.platform import SPONGE_LINK, Joint, Link, Origin, Platform
from prosip.robot.urdf import xml_float, xml_floats

__all__ = ["SPONGE_SLIDE", "SPONGE_TRAVEL", "mjcf_from_platform"]

SPONGE_SLIDE = "sponge_slide"
SPONGE_TRAVEL = 0.015
"""Range of the compliant sponge's slide, +- [m]."""

_MJCF_JOINT = {"prismatic": "slide", "revolute": "hinge"}


def _pose(origin: Origin) -> dict[str, str]:
    """MJCF ``pos`` and scalar-first ``quat`` of an origin (URDF rpy is extrinsic x-y-z)."""
    quat = Rotation.from_euler("xyz", origin.rpy).as_quat(scalar_first=True)
    return {"pos": xml_floats(origin.xyz), "quat": xml_floats(quat)}


def _geom(body: ET.Element, link: Link) -> None:
    primitive = link.collision
    size: tuple[float, ...]
    if primitive.shape == "cylinder":
        radius, length = primitive.size
        size = (radius, length / 2)
    elif primitive.shape == "sphere":
        size = primitive.size
    else:
        size = tuple(s / 2 for s in primitive.size)
    attributes = {"name": link.name, "type": primitive.shape, "size": xml_floats(size)}
    ET.SubElement(body, "geom", attributes | _pose(primitive.origin))


def _joint(body: ET.Element, joint: Joint) -> None:
    ET.SubElement(
        body,
        "joint",
        name=joint.name,
        type=_MJCF_JOINT[joint.kind],
        axis=xml_floats(joint.axis),
        range=xml_floats((joint.lower, joint.upper)),
        damping=xml_float(joint.damping),
        armature="0",
        actuatorfrcrange=xml_floats((-joint.effort, joint.effort)),
    )


def _sponge_slide(body: ET.Element, stiffness: float, damping: float) -> None:
    ET.SubElement(
        body,
        "joint",
        name=SPONGE_SLIDE,
        type="slide",
        axis="0 0 1",
        range=xml_floats((-SPONGE_TRAVEL, SPONGE_TRAVEL)),
        stiffness=xml_float(stiffness),
        springref="0",
        damping=xml_float(damping),
        armature="0",
    )


def _add_children(
    parent: ET.Element, link: str, platform: Platform, slide: tuple[float, float] | None
) -> None:
    """Bodies of the links hanging from ``link``, recursively, and the sites of its frames."""
    for frame in platform.frames_on(link):
        ET.SubElement(parent, "site", {"name": frame.name} | _pose(frame.origin))
    for joint in platform.children(link):
        body = ET.SubElement(parent, "body", {"name": joint.child} | _pose(joint.origin))
        if joint.kind != "fixed":
            _joint(body, joint)
        elif joint.child == SPONGE_LINK and slide is not None:
            _sponge_slide(body, *slide)
        child = platform.link(joint.child)
        ET.SubElement(
            body,
            "inertial",
            pos=xml_floats(child.inertial.com),
            mass=xml_float(child.inertial.mass),
            diaginertia=xml_floats(child.inertial.diagonal),
        )
        _geom(body, child)
        _add_children(body, joint.child, platform, slide)


def mjcf_from_platform(
    platform: Platform,
    *,
    compliant_sponge: bool = False,
    sponge_stiffness: float = 1500.0,
    sponge_damping: float = 20.0,
) -> str:
    """MJCF text of ``platform``.

    Args:
        platform: the description.
        compliant_sponge: hang the sponge body (and with it the ``tcp`` site) on a slide joint
            ``sponge_slide`` along the tool z, range +- ``SPONGE_TRAVEL``, spring reference 0;
            qpos then has one more entry, after the platform's. A rigid sponge sliding under a
            stiff controller chattered (ROBOT.md).
        sponge_stiffness: the slide's spring [N/m], > 0.
        sponge_damping: the slide's damping [N s/m], >= 0.

    Raises:
        ConfigError: a compliant sponge with a stiffness <= 0 or a damping < 0.
    """
    slide = None
    if compliant_sponge:
        if not sponge_stiffness > 0 or not sponge_damping >= 0:
            raise ConfigError(
                f"sponge_stiffness={sponge_stiffness!r}, sponge_damping={sponge_damping!r}; "
                "need a stiffness > 0 [N/m] and a damping >= 0 [N s/m]"
            )
        slide = (sponge_stiffness, sponge_damping)
    mujoco = ET.Element("mujoco", model="prosip_platform")
    ET.SubElement(mujoco, "compiler", angle="radian", inertiafromgeom="false")
    ET.SubElement(mujoco, "option", gravity=xml_floats(platform.gravity))
    world = ET.SubElement(mujoco, "worldbody")
    _add_children(world, platform.root, platform, slide)
    if platform.exclusions:
        contact = ET.SubElement(mujoco, "contact")
        for first, second in platform.exclusions:
            ET.SubElement(contact, "exclude", body1=first, body2=second)
    ET.indent(mujoco)
    return ET.tostring(mujoco, encoding="unicode")
