"""The planned robot motion in a path recording (paper V-D): the platform animated over the
trajectory's time, and its joint velocities, accelerations and torques beside their limits.

The platform is the URDF that :func:`prosip.robot.urdf.urdf_from_platform` writes, loaded as
Rerun's URDF tree (its collision primitives, under ``/world/<robot>``, its root link placed at
R = ``/world``); each moving joint's transform at every trajectory sample goes in as one
column (``/world/<robot>/joints/<joint>`` on ``t`` and ``s``; every row names the parent and
child frames it connects, as Rerun wants of a frame that ``/tf_static`` also names).

``/robot/velocity``, ``/robot/acceleration`` and ``/robot/torque`` hold each joint's signed
fraction of its limit (qd / qd_max, qdd / qdd_max, tau / tau_max; the axes' forces count as
torques), so that all nine joints share one plot whose limits, ``.../limit``, are +-1.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import rerun as rr
from numpy.typing import NDArray

from prosip.errors import ConfigError
from prosip.io.recording import urdf_tree
from prosip.robot.platform import Platform
from prosip.robot.urdf import urdf_from_platform
from prosip.tables.columns import joint_columns
from prosip.viz.colours import indexed_colours
from prosip.viz.signals import send_series
from prosip.viz.timelines import time_columns

__all__ = ["LIMITS", "ROBOT_ENTITY", "ROBOT_PREFIX", "collision_entity", "record_robot"]

ROBOT_PREFIX = "world"
"""The URDF tree's entities are under ``/world/<robot name>``."""
ROBOT_ENTITY = f"/{ROBOT_PREFIX}/prosip_platform"
"""The URDF tree's root entity (the robot's name that
:func:`~prosip.robot.urdf.urdf_from_platform` writes)."""
LIMITS = "/robot"
_KINDS = (("velocity", "qd"), ("acceleration", "qdd"), ("torque", "tau"))
_LIMIT_COLOUR = (200, 200, 200, 255)


def record_robot(
    stream: rr.RecordingStream,
    platform: Platform,
    trajectory: pd.DataFrame,
    s: NDArray[np.float64],
) -> None:
    """Log the platform and its planned motion into ``stream``.

    Args:
        stream: the recording.
        platform: the robot description.
        trajectory: the trajectory table (m samples): ``t``, ``q_*``, ``qd_*``, ``qdd_*``,
            ``tau_*``.
        s: (m,) the path position of each sample (0 before the path, 1 after it).
    """
    tree = urdf_tree(urdf_from_platform(platform), ROBOT_PREFIX)
    root = tree.root_link().name
    stream.log(
        f"/{ROBOT_PREFIX}/robot_base",
        rr.Transform3D(parent_frame=f"tf#/{ROBOT_PREFIX}", child_frame=root),
        static=True,
    )
    tree.log_urdf_to_recording(stream)
    indexes = time_columns(t=trajectory["t"], s=s)
    q = trajectory[joint_columns("q")].to_numpy(dtype=np.float64)
    for k, joint in enumerate(platform.moving):
        urdf_joint = tree.get_joint_by_name(joint.name)
        if urdf_joint is None:
            raise ConfigError(f"the platform's URDF has no joint {joint.name!r}")
        entity = f"/{ROBOT_PREFIX}/{tree.name}/joints/{joint.name}"
        columns = urdf_joint.compute_transform_columns(q[:, k].tolist(), clamp=False)
        stream.send_columns(entity, indexes, columns)
    _record_limits(stream, platform, trajectory, indexes, s)


def collision_entity(platform: Platform, link: str) -> str:
    """The entity of a link's collision shape (the robot's sponge: ``.../box/sponge``)."""
    shape = platform.link(link).collision.shape
    return f"{ROBOT_ENTITY}/collision_geometries/{shape}/{link}"


def _record_limits(
    stream: rr.RecordingStream,
    platform: Platform,
    trajectory: pd.DataFrame,
    indexes: list[rr.TimeColumn],
    s: NDArray[np.float64],
) -> None:
    """Each joint's velocity, acceleration and torque as a fraction of its limit, and +-1."""
    limits = platform.limits
    names = [joint.name for joint in platform.moving]
    colours = indexed_colours(len(names))
    t = trajectory["t"].to_numpy(dtype=np.float64)
    ends = time_columns(t=t[[0, -1]], s=s[[0, -1]])
    for kind, prefix in _KINDS:
        limit = getattr(limits, "effort" if kind == "torque" else kind)
        values = trajectory[joint_columns(prefix)].to_numpy(dtype=np.float64) / limit
        entity = f"{LIMITS}/{kind}"
        send_series(stream, entity, values, indexes, rr.SeriesLines(colors=colours, names=names))
        bounds = rr.SeriesLines(colors=[_LIMIT_COLOUR] * 2, names=["+limit", "-limit"])
        send_series(stream, f"{entity}/limit", [[1.0, -1.0], [1.0, -1.0]], ends, bounds)
