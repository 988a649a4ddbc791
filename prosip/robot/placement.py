"""Where to put an object so that the platform reaches its paths.

A placement is T_robot_object. It is checked by solving the inverse kinematics for the tool at
every point of the object's paths (warm-started along each path, restarted where that fails),
and proposed by standing the object upright (its up axis along z of R), turning it about that
axis so that its paths are on the side facing the robot, then trying positions in front of the
arm (:data:`CANDIDATES`) until every point is reached.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from prosip.errors import ConfigError, ReachError
from prosip.robot.ik import IKConfig, IKProblem, solve_pose
from prosip.robot.kinematics import pinocchio_model
from prosip.robot.platform import TCP_FRAME, Platform

__all__ = ["CANDIDATES", "Placement", "check_placement", "propose_placement"]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

CANDIDATES = {
    "x": (0.45, 0.40, 0.50, 0.35, 0.55, 0.60),
    "z": (0.08, 0.00, 0.15, -0.05, 0.25),
}
"""Positions of the paths' centroid in R tried in turn [m]: along x in front of the arm base
(the demo sinks' front edges stand at x = 0.44 m, z = 0.08 m) and heights z."""


@dataclass(frozen=True)
class Placement:
    """A placement and what the robot reaches from it.

    Attributes:
        T_robot_object: (4, 4) pose of the object frame O in R.
        reached: (n,) whether the tool's pose at each path point is reached.
    """

    T_robot_object: FloatArray
    reached: BoolArray

    @property
    def reachable(self) -> bool:
        return bool(self.reached.all())


def check_placement(
    platform: Platform, T_object_tool: FloatArray, T_robot_object: FloatArray
) -> Placement:
    """Which of the tool poses (n, 4, 4) in O are reached with the object at T_robot_object.

    Poses are solved in order, each from the solution of the last reached one; where that
    fails the solver restarts from the platform's neutral posture and random ones.
    """
    problem = IKProblem(
        pinocchio_model(platform),
        TCP_FRAME,
        platform.limits.lower,
        platform.limits.upper,
        platform.neutral,
        IKConfig(restarts=4),
    )
    T = np.asarray(T_robot_object, dtype=float) @ T_object_tool
    reached = np.zeros(len(T), dtype=bool)
    q = platform.neutral
    for i, pose in enumerate(T):
        try:
            q = solve_pose(problem, pose, q)
            reached[i] = True
        except ReachError:
            continue
    return Placement(np.asarray(T_robot_object, dtype=float), reached)


def propose_placement(
    platform: Platform, T_object_tool: FloatArray, centre: FloatArray, up: FloatArray
) -> Placement:
    """A placement that reaches every tool pose (n, 4, 4) in O if one of the candidates does,
    else the candidate that reaches the most.

    Args:
        platform: the robot.
        T_object_tool: (n, 4, 4) the tool at the path points, in O.
        centre: (3,) the object's middle in O [m]: its paths are turned to the robot from there.
        up: (3,) the direction in O that is up when the object stands (O's z for most meshes).

    Raises:
        ConfigError: no tool pose is given.
    """
    if len(T_object_tool) == 0:
        raise ConfigError("the object has no path to place it for")
    R = _orientation(T_object_tool, np.asarray(centre, dtype=float), np.asarray(up, dtype=float))
    centroid = R @ T_object_tool[:, :3, 3].mean(axis=0)
    best: Placement | None = None
    for x, z in itertools.product(CANDIDATES["x"], CANDIDATES["z"]):
        T = np.eye(4)
        T[:3, :3] = R
        T[:3, 3] = np.array([x, 0.0, z]) - centroid
        placement = check_placement(platform, T_object_tool, T)
        if placement.reachable:
            return placement
        if best is None or placement.reached.sum() > best.reached.sum():
            best = placement
    assert best is not None
    return best


def _orientation(T_object_tool: FloatArray, centre: FloatArray, up: FloatArray) -> FloatArray:
    """(3, 3) R_robot_object that stands the object up (``up`` along z of R) and turns the
    paths' side of it towards the robot (-x of R)."""
    upright, _ = Rotation.align_vectors([[0.0, 0.0, 1.0]], [up / np.linalg.norm(up)])
    tilt = upright.as_matrix()
    # where the paths lie from the object's middle, seen from above once tilted
    offset = tilt @ (T_object_tool[:, :3, 3].mean(axis=0) - centre)
    heading = np.arctan2(offset[1], offset[0]) if np.hypot(offset[0], offset[1]) > 1e-9 else 0.0
    turn = Rotation.from_euler("z", np.pi - heading).as_matrix()
    return np.asarray(turn @ tilt, dtype=np.float64)
