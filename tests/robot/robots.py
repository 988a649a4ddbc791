"""Robots and paths the robot tests share: Pinocchio's 6-DoF sample arm, a 9-DoF stand-in for
the platform, smooth joint paths and a straight stroke of TCP poses for the real platform."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

TCP = "effector_body"
VELOCITY = np.full(6, 2.0)
ACCELERATION = np.full(6, 5.0)

# KUKA LBR iiwa 14 (ROBOT.md): joint origin xyz, rpy, link mass, COM, inertia diagonal.
IIWA = (
    ((0, 0, 0.1575), (0, 0, 0), 5.76, (0, -0.03, 0.12), (0.033, 0.0333, 0.0123)),
    ((0, 0, 0.2025), (np.pi / 2, 0, np.pi), 6.35, (0.0003, 0.059, 0.042), (0.0305, 0.0304, 0.011)),
    ((0, 0.2045, 0), (np.pi / 2, 0, np.pi), 3.5, (0, 0.03, 0.13), (0.025, 0.0238, 0.0076)),
    ((0, 0, 0.2155), (np.pi / 2, 0, 0), 3.5, (0, 0.067, 0.034), (0.017, 0.0164, 0.006)),
    ((0, 0.1845, 0), (-np.pi / 2, np.pi, 0), 3.5, (0.0001, 0.021, 0.076), (0.01, 0.0087, 0.0045)),
    ((0, 0, 0.2155), (np.pi / 2, 0, 0), 1.8, (0, 0.0006, 0.0004), (0.0049, 0.0047, 0.0036)),
    ((0, 0.081, 0), (-np.pi / 2, np.pi, 0), 1.2, (0, 0, 0.02), (0.001, 0.001, 0.001)),
)
PLATFORM_VELOCITY = np.array([0.5, 0.5, 1.4835, 1.4835, 1.7453, 1.3090, 2.2689, 2.3562, 2.3562])
PLATFORM_ACCELERATION = np.array([1.0, 1.0, 8.57, 8.57, 8.74, 11.36, 12.23, 15.72, 15.72])
PLATFORM_EFFORT = np.array([200.0, 200.0, 320.0, 320.0, 176.0, 176.0, 110.0, 40.0, 40.0])


def manipulator() -> pin.Model:
    """Pinocchio's 6-dof sample arm."""
    return pin.buildSampleModelManipulator()


def platform_standin() -> pin.Model:
    """A 9-dof stand-in for the platform: x and y carriages (20 kg each) under an iiwa 14."""
    model = pin.Model()
    parent = 0
    for name, joint in (("x", pin.JointModelPX()), ("y", pin.JointModelPY())):
        parent = model.addJoint(parent, joint, pin.SE3.Identity(), f"gantry_{name}")
        model.appendBodyToJoint(
            parent, pin.Inertia.FromBox(20.0, 0.3, 0.3, 0.1), pin.SE3.Identity()
        )
    for k, (xyz, rpy, mass, com, inertia) in enumerate(IIWA):
        placement = pin.SE3(pin.rpy.rpyToMatrix(*rpy), np.array(xyz, dtype=float))
        parent = model.addJoint(parent, pin.JointModelRZ(), placement, f"iiwa_{k + 1}")
        body = pin.Inertia(mass, np.array(com, dtype=float), np.diag(inertia))
        model.appendBodyToJoint(parent, body, pin.SE3.Identity())
    flange_to_tcp = pin.SE3(np.eye(3), np.array([0.0, 0.0, 0.145]))
    model.addFrame(pin.Frame("tcp", parent, 0, flange_to_tcp, pin.FrameType.OP_FRAME))
    return model


def smooth_path(seed: int, n: int, q0: FloatArray, scale: float = 0.6) -> FloatArray:
    """(n, dof) waypoints of a smooth, non-self-retracing joint path around q0."""
    rng = np.random.default_rng(seed)
    u = np.linspace(0.0, 1.0, n)[:, None]
    a, b, c = rng.normal(0.0, scale, (3, len(q0)))
    return q0 + a * u + b * np.sin(np.pi * u) + 0.5 * c * np.sin(2.0 * np.pi * u)


def gravity_load(model: pin.Model, q: FloatArray) -> FloatArray:
    """(n, dof) torques that hold each waypoint at rest."""
    data = model.createData()
    zero = np.zeros(model.nv)
    return np.array([pin.rnea(model, data, q_, zero, zero) for q_ in q])


def tcp_speeds(model: pin.Model, frame: str, q: FloatArray, qd: FloatArray) -> FloatArray:
    """(m,) TCP speed from Pinocchio's frame velocity, independently of the module's Jacobian."""
    data = model.createData()
    frame_id = model.getFrameId(frame)
    speeds = []
    for q_, qd_ in zip(q, qd, strict=True):
        pin.forwardKinematics(model, data, q_, qd_)
        velocity = pin.getFrameVelocity(model, data, frame_id, pin.LOCAL_WORLD_ALIGNED)
        speeds.append(np.linalg.norm(velocity.linear))
    return np.array(speeds)


def arm_path() -> FloatArray:
    """(150, 6) the sample arm's smooth path of the timing tests."""
    return smooth_path(seed=7, n=150, q0=np.full(6, 0.3))


def stroke(n: int = 60, spacing: float = 0.001) -> FloatArray:
    """TCP poses along a straight stroke in front of the robot, tool pointing down."""
    T = np.repeat(np.eye(4)[None], n, axis=0)
    T[:, :3, :3] = np.diag([-1.0, 1.0, -1.0])
    T[:, 0, 3] = 0.55
    T[:, 1, 3] = np.arange(n) * spacing - 0.5 * n * spacing
    T[:, 2, 3] = 0.1
    return T
