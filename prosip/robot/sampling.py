"""A TOPP-RA timing sampled at the control rate, ending on a tick, and checked against the limits.

The timing's duration is rounded up to a whole control period by slowing the motion uniformly,
so that the last sample is the end of the path, at rest. Slowing by k: q_k(t) = q(t / k), so
qd_k = qd / k and qdd_k = qdd / k^2. The samples are then checked at and between them
(:mod:`prosip.robot.between_samples`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from prosip.robot.between_samples import DenseStates, dense_states
from prosip.robot.chain import Chain
from prosip.robot.limits import Limits, within
from prosip.robot.toppra_problem import ToppraTiming
from prosip.robot.trajectory import Trajectory

__all__ = ["SampledTiming", "Sampler", "sampled"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class SampledTiming:
    """A timing, its samples and their check.

    Attributes:
        timing: the TOPP-RA solution.
        trajectory: its samples at the control rate.
        dense: the samples' states at and between them.
        ratios: the peak ratios of ``dense`` to the limits (:meth:`Limits.ratios`).
    """

    timing: ToppraTiming
    trajectory: Trajectory
    dense: DenseStates
    ratios: dict[str, FloatArray]

    @property
    def within(self) -> bool:
        """Whether the samples keep every limit at every checked instant."""
        return within(self.ratios)


@dataclass(frozen=True)
class Sampler:
    """Samples timings of a chain at the control rate and checks them against its limits.

    Attributes:
        chain: the robot and its TCP frame.
        limits: the limits the samples must keep.
        rate_hz: the control rate [Hz].
        oversampling: instants checked per control period (the samples and evenly between).
    """

    chain: Chain
    limits: Limits
    rate_hz: float
    oversampling: int

    def __call__(self, timing: ToppraTiming, slowdown: float = 1.0) -> SampledTiming:
        """``timing`` slowed by at least ``slowdown`` (>= 1), sampled and checked."""
        trajectory = sampled(self.chain, timing, self.rate_hz, slowdown)
        dense = dense_states(self.chain, trajectory, self.oversampling)
        return SampledTiming(timing, trajectory, dense, self.limits.ratios(dense))


def sampled(chain: Chain, timing: ToppraTiming, rate_hz: float, slowdown: float) -> Trajectory:
    """Samples every 1 / rate_hz [Hz] of ``timing`` slowed by at least ``slowdown``, ending on
    a tick."""
    duration = timing.duration
    steps = math.ceil(duration * slowdown * rate_hz)
    stretch = steps / (duration * rate_hz)
    t = np.arange(steps + 1) / rate_hz
    t_timed = np.minimum(t / stretch, duration)
    q = timing.q_of_time(t_timed)
    qd = timing.q_of_time(t_timed, 1) / stretch
    qdd = timing.q_of_time(t_timed, 2) / stretch**2
    return Trajectory(
        t=t,
        s=timing.s_of_time(t_timed),
        q=q,
        qd=qd,
        qdd=qdd,
        tau=chain.inverse_dynamics(q, qd, qdd),
        T_robot_tcp=chain.tcp_poses(q),
    )
