"""The timed joint trajectory: what the timing returns, the table stores and the simulation runs."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["APPROACH", "PATH", "RETREAT", "Trajectory"]

FloatArray = NDArray[np.float64]

APPROACH, PATH, RETREAT = 0, 1, 2
"""Segments of a planned trajectory: down onto the first path point, along the path, up from
the last."""


@dataclass(frozen=True)
class Trajectory:
    """A timed joint trajectory, sampled uniformly at the control rate, at rest at both ends.

    Attributes:
        t: (m,) sample times [s], t[0] = 0, step 1 / rate_hz.
        s: (m,) path parameter at the samples [m] (see :mod:`prosip.robot.path_parameter`).
        q: (m, dof) joint positions [rad, m].
        qd: (m, dof) joint velocities [rad/s, m/s].
        qdd: (m, dof) joint accelerations [rad/s^2, m/s^2].
        tau: (m, dof) joint torques and forces of the inverse dynamics pin.rnea(q, qd, qdd)
            [N m, N].
        T_robot_tcp: (m, 4, 4) commanded TCP pose in the robot base frame R.
    """

    t: FloatArray
    s: FloatArray
    q: FloatArray
    qd: FloatArray
    qdd: FloatArray
    tau: FloatArray
    T_robot_tcp: FloatArray

    @property
    def duration(self) -> float:
        """Time of the last sample [s]."""
        return float(self.t[-1])
