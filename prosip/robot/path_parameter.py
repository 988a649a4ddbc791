"""The path parameter s [m] of a joint path: the arc length of its TCP poses.

Between neighbouring waypoints, ds^2 = |dp|^2 + (rotation_length * dtheta)^2 (p the TCP
position, dtheta the angle the TCP turns by). With ``rotation_length = 0`` it is the TCP's arc
length; the rotational term keeps s increasing where the tool turns on the spot, and keeps the
joint spline q(s) of the timing from bending sharply where a small translation comes with a
large turn.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from prosip.errors import TimingError

__all__ = ["path_parameter"]

FloatArray = NDArray[np.float64]


def path_parameter(T_waypoints: FloatArray, rotation_length: float) -> FloatArray:
    """The path parameter s at each waypoint.

    Args:
        T_waypoints: (n, 4, 4) TCP poses of the waypoints.
        rotation_length: weight l of the rotation [m/rad].

    Returns:
        (n,) s [m]: 0, then the running sum of sqrt(|dp|^2 + (l dtheta)^2) over neighbours.

    Raises:
        TimingError: two neighbouring poses are the same (s would not increase).
    """
    translation = np.linalg.norm(np.diff(T_waypoints[:, :3, 3], axis=0), axis=1)
    rotations = Rotation.from_matrix(T_waypoints[:, :3, :3])
    turn = (rotations[:-1].inv() * rotations[1:]).magnitude()
    step = np.hypot(translation, rotation_length * turn)
    if not np.all(step > 0.0):
        i = int(np.argmin(step > 0.0))
        raise TimingError(
            f"waypoints {i} and {i + 1} put the TCP at the same pose, so the path parameter "
            "(the TCP's arc length) does not advance; drop repeated waypoints"
        )
    return np.concatenate([[0.0], np.cumsum(step)])
