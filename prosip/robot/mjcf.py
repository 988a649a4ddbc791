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

from prosip.robot.platform import Joint, Link, Origin, Platform
from prosip.robot.urdf import xml_float, xml_floats

__all__ = ["mjcf_from_platform"]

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


def _add_children(parent: ET.Element, link: str, platform: Platform) -> None:
    """Bodies of the links hanging from ``link``, recursively, and the sites of its frames."""
    for frame in platform.frames_on(link):
        ET.SubElement(parent, "site", {"name": frame.name} | _pose(frame.origin))
    for joint in platform.children(link):
        body = ET.SubElement(parent, "body", {"name": joint.child} | _pose(joint.origin))
        if joint.kind != "fixed":
            _joint(body, joint)
        child = platform.link(joint.child)
        ET.SubElement(
            body,
            "inertial",
            pos=xml_floats(child.inertial.com),
            mass=xml_float(child.inertial.mass),
            diaginertia=xml_floats(child.inertial.diagonal),
        )
        _geom(body, child)
        _add_children(body, joint.child, platform)


def mjcf_from_platform(platform: Platform) -> str:
    """MJCF text of ``platform`` (the simulation's scene adds the sponge's foam, the actuators
    and the object: :func:`prosip.sim.scene.build_scene`)."""
    mujoco = ET.Element("mujoco", model="prosip_platform")
    ET.SubElement(mujoco, "compiler", angle="radian", inertiafromgeom="false")
    ET.SubElement(mujoco, "option", gravity=xml_floats(platform.gravity))
    world = ET.SubElement(mujoco, "worldbody")
    _add_children(world, platform.root, platform)
    if platform.exclusions:
        contact = ET.SubElement(mujoco, "contact")
        for first, second in platform.exclusions:
            ET.SubElement(contact, "exclude", body1=first, body2=second)
    ET.indent(mujoco)
    return ET.tostring(mujoco, encoding="unicode")
