"""The timed joint trajectory: what the timing returns, the table stores and the simulation runs."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from prosip.errors import InputFormatError

__all__ = ["APPROACH", "PATH", "RETREAT", "Trajectory", "check_samples"]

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


# A planned trajectory keeps every joint within its velocity limit; a step of more than this
# many times the limit's reach in one sample is no planned motion (an edited or joined table).
_STEP_MARGIN = 1.5
# Samples of a planned trajectory are 1 / rate_hz apart to rounding.
_RATE_TOLERANCE = 0.01


def check_samples(trajectory: Trajectory, rate_hz: float, velocity: FloatArray) -> None:
    """Refuse a trajectory that is no planned one before it is simulated: rows that do not
    advance at ``rate_hz`` [Hz] (time in another unit), or a joint that moves farther between
    two rows than 1.5 times its velocity limit allows.

    Args:
        trajectory: the trajectory.
        rate_hz: the control rate its metadata declares [Hz].
        velocity: (dof,) the joints' |qd| limits [rad/s, m/s].

    Raises:
        InputFormatError: naming the first offending row (1-based, of the table's rows).
    """
    if len(trajectory.t) < 2:  # nothing to compare (the simulation refuses it)
        return
    period = 1.0 / rate_hz
    steps = np.diff(trajectory.t)
    off = np.flatnonzero(np.abs(steps - period) > _RATE_TOLERANCE * period)
    if len(off):
        raise InputFormatError(
            f"row {off[0] + 2}: t advances {steps[off[0]]:.6g} s a row where its rate of "
            f"{rate_hz:g} Hz says {period:.6g} s: is its time in another unit?"
        )
    jumps = np.abs(np.diff(trajectory.q, axis=0)) / (_STEP_MARGIN * velocity * period)
    row, joint = np.unravel_index(int(np.argmax(jumps)), jumps.shape)
    if jumps[row, joint] > 1.0:
        change = abs(trajectory.q[row + 1, joint] - trajectory.q[row, joint])
        raise InputFormatError(
            f"row {row + 2}: joint {joint} moves {change:.4g} between two rows, more than "
            f"{_STEP_MARGIN:g} times its velocity limit of {velocity[joint]:g} allows at "
            f"{rate_hz:g} Hz: the trajectory jumps (plan it again with prosip plan)"
        )
