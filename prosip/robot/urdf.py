"""The platform as a URDF string, for Pinocchio (``pin.buildModelFromXML``).

Primitives only, no meshes and no package paths. The named frames (``flange``, ``tcp``) become
massless links on fixed joints called ``<frame>_joint``. URDF carries no acceleration limits and
no gravity: those are in :attr:`Platform.limits` and :attr:`Platform.gravity`.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Iterable

from prosip.robot.platform import Frame, Joint, Link, Origin, Platform, Primitive

__all__ = ["urdf_from_platform", "xml_float", "xml_floats"]


def xml_float(value: float) -> str:
    """Shortest round-trip text of ``value``: a parser reads back the description's exact double,
    so that the two emitted files agree to rounding, not to the printed digits."""
    return repr(float(value))


def xml_floats(values: Iterable[float]) -> str:
    """Space-separated :func:`xml_float` text of ``values``."""
    return " ".join(xml_float(v) for v in values)


def _origin(parent: ET.Element, origin: Origin) -> None:
    ET.SubElement(parent, "origin", xyz=xml_floats(origin.xyz), rpy=xml_floats(origin.rpy))


def _geometry(primitive: Primitive) -> ET.Element:
    geometry = ET.Element("geometry")
    if primitive.shape == "cylinder":
        radius, length = primitive.size
        ET.SubElement(geometry, "cylinder", radius=xml_float(radius), length=xml_float(length))
    elif primitive.shape == "sphere":
        ET.SubElement(geometry, "sphere", radius=xml_float(primitive.size[0]))
    else:
        ET.SubElement(geometry, "box", size=xml_floats(primitive.size))
    return geometry


def _link(link: Link) -> ET.Element:
    element = ET.Element("link", name=link.name)
    inertial = ET.SubElement(element, "inertial")
    _origin(inertial, Origin(link.inertial.com))
    ET.SubElement(inertial, "mass", value=xml_float(link.inertial.mass))
    ixx, iyy, izz = link.inertial.diagonal
    ET.SubElement(
        inertial,
        "inertia",
        ixx=xml_float(ixx),
        iyy=xml_float(iyy),
        izz=xml_float(izz),
        ixy="0",
        ixz="0",
        iyz="0",
    )
    collision = ET.SubElement(element, "collision", name=link.name)
    _origin(collision, link.collision.origin)
    collision.append(_geometry(link.collision))
    return element


def _joint(joint: Joint) -> ET.Element:
    element = ET.Element("joint", name=joint.name, type=joint.kind)
    ET.SubElement(element, "parent", link=joint.parent)
    ET.SubElement(element, "child", link=joint.child)
    _origin(element, joint.origin)
    if joint.kind != "fixed":
        ET.SubElement(element, "axis", xyz=xml_floats(joint.axis))
        ET.SubElement(
            element,
            "limit",
            lower=xml_float(joint.lower),
            upper=xml_float(joint.upper),
            velocity=xml_float(joint.velocity),
            effort=xml_float(joint.effort),
        )
        ET.SubElement(element, "dynamics", damping=xml_float(joint.damping), friction="0")
    return element


def _frame(frame: Frame) -> tuple[ET.Element, ET.Element]:
    """A massless link for ``frame`` and the fixed joint that holds it."""
    joint = Joint(f"{frame.name}_joint", "fixed", frame.parent, frame.name, frame.origin)
    return ET.Element("link", name=frame.name), _joint(joint)


def urdf_from_platform(platform: Platform) -> str:
    """URDF text of ``platform``: links with inertials and collision primitives, joints with
    ``<limit lower upper velocity effort>`` and damping, and a massless link per named frame."""
    robot = ET.Element("robot", name="prosip_platform")
    robot.append(ET.Element("link", name=platform.root))
    robot.extend(_link(link) for link in platform.links)
    robot.extend(_joint(joint) for joint in platform.joints)
    for frame in platform.frames:
        robot.extend(_frame(frame))
    ET.indent(robot)
    return ET.tostring(robot, encoding="unicode")
