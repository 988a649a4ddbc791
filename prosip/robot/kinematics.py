"""Pinocchio model of the platform and its forward kinematics.

The model is built from the URDF of :func:`prosip.robot.urdf.urdf_from_platform`, so q: (9,) is
[x, y] of the linear axes [m] then iiwa joints 1..7 [rad]. Inverse kinematics and timing work
on the ``pin.Model`` directly.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from prosip.errors import ConfigError
from prosip.robot.platform import TCP_FRAME, Platform
from prosip.robot.urdf import urdf_from_platform

__all__ = ["TCP_FRAME", "frame_pose", "pinocchio_model", "tcp_pose"]

FloatArray = NDArray[np.float64]


def pinocchio_model(platform: Platform) -> pin.Model:
    """The Pinocchio model of ``platform``, with its gravity (URDF has none)."""
    model = pin.buildModelFromXML(urdf_from_platform(platform))
    model.gravity = pin.Motion(np.asarray(platform.gravity, dtype=float), np.zeros(3))
    return model


def frame_pose(model: pin.Model, data: pin.Data, q: ArrayLike, frame: str) -> FloatArray:
    """T_robot_<frame>: (4, 4) pose of a link or named frame in the robot base R at q: (nq,).

    Raises:
        ConfigError: ``frame`` is not in the model, or q has the wrong shape.
    """
    if not model.existFrame(frame):
        names = sorted({f.name for f in model.frames})
        raise ConfigError(f"frame '{frame}' is not in the model; frames: {', '.join(names)}")
    q = np.asarray(q, dtype=float)
    if q.shape != (model.nq,):
        raise ConfigError(f"q has shape {q.shape}; the model needs ({model.nq},)")
    pin.framesForwardKinematics(model, data, q)
    return np.array(data.oMf[model.getFrameId(frame)].homogeneous)


def tcp_pose(model: pin.Model, data: pin.Data, q: ArrayLike) -> FloatArray:
    """T_robot_tcp: (4, 4) pose of the tcp in the robot base R at q: (9,) [m, rad]."""
    return frame_pose(model, data, q, TCP_FRAME)
