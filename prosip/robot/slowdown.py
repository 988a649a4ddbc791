"""Second retry of the timing: slow the last solution down uniformly until it keeps the limits.

Slowing down by k divides speeds by k, and accelerations and the dynamic part of the torques
by k^2 (:mod:`prosip.robot.sampling`), so the factor that clears every excess follows from the
peak ratios. Re-sampling checks new instants, whose peaks may differ slightly, so the factor is
measured again a few times.
"""

from __future__ import annotations

import math

import numpy as np

from prosip.errors import TimingError
from prosip.robot.between_samples import DenseStates
from prosip.robot.chain import Chain
from prosip.robot.limits import CORRECTION_SLACK, Limits, worst_excess
from prosip.robot.sampling import SampledTiming, Sampler
from prosip.robot.trajectory import Trajectory

__all__ = ["slow_down", "slowdown_factor"]

_SLOWDOWN_TRIES = 3
"""Uniform slow-downs at most: re-sampling checks new instants, whose peaks may differ slightly."""


def slow_down(sampler: Sampler, last: SampledTiming, solves: int) -> Trajectory:
    """The samples of ``last.timing``, slowed down uniformly to keep ``sampler.limits``.

    Args:
        sampler: samples and checks a timing.
        last: the last solution and its check (:func:`prosip.robot.shrink.shrink_limits`).
        solves: TOPP-RA solves that led to it (for the message).

    Raises:
        TimingError: the gravity load alone exceeds an effort limit where the samples exceed
            it, or an excess survives the slow-downs.
    """
    result = last
    for _ in range(_SLOWDOWN_TRIES):
        stretch = result.trajectory.duration / result.timing.duration
        slowdown = stretch * slowdown_factor(sampler.chain, sampler.limits, result.dense)
        result = sampler(last.timing, slowdown)
        if result.within:
            return result.trajectory
    raise TimingError(
        f"the timed trajectory still exceeds {worst_excess(result.ratios)} after "
        f"{solves} TOPP-RA solves and a {slowdown:.4g}x slow-down; "
        "give smoother waypoints or raise TimingConfig.grid_subdivisions"
    )


def slowdown_factor(chain: Chain, limits: Limits, dense: DenseStates) -> float:
    """The uniform slow-down factor k >= 1 that brings the states ``dense`` of ``chain`` within
    ``limits``.

    Speeds scale by 1 / k, accelerations and the dynamic part of the torques (tau minus the
    torque at rest, tau_0) by 1 / k^2, so |tau_0 + (tau - tau_0) / k^2| <= limit needs
    k^2 >= |tau - tau_0| / (limit - sign(tau - tau_0) tau_0).

    Raises:
        TimingError: a torque is exceeded where the torque at rest alone exceeds its limit.
    """
    ratios = limits.ratios(dense)
    k = max(
        1.0,
        float(ratios["velocity"].max()),
        float(ratios["tcp_speed"].max()),
        math.sqrt(float(ratios["acceleration"].max())),
    )
    rows = np.flatnonzero((np.abs(dense.tau) > limits.torque).any(axis=1))
    if len(rows):
        zeros = np.zeros_like(dense.q[rows])
        at_rest = chain.inverse_dynamics(dense.q[rows], zeros, zeros)
        dynamic = dense.tau[rows] - at_rest
        headroom = limits.torque - np.sign(dynamic) * at_rest
        if (headroom <= 0.0).any():
            raise TimingError(
                "the timed trajectory exceeds an effort limit where the gravity load alone "
                "exceeds it, so slowing down cannot help; raise the effort limits"
            )
        k = max(k, math.sqrt(float((np.abs(dynamic) / headroom).max())))
    return k * (1.0 + CORRECTION_SLACK)
