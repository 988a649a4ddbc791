"""First retry of the timing: shrink the limits TOPP-RA is given by the overshoot, solve again.

Where the samples of a solution exceed a limit, that limit (per joint) is divided by its peak
ratio, and a little more (:data:`~prosip.robot.limits.CORRECTION_SLACK`), and the problem solved
again. Shrinking does not always converge: the overshoot of a joint need not lie where its own
limit is active, so the rounds are bounded and what is left goes to the uniform slow-down
(:mod:`prosip.robot.slowdown`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from prosip.robot.limits import CORRECTION_SLACK, Limits
from prosip.robot.sampling import SampledTiming, Sampler
from prosip.robot.toppra_problem import ToppraProblem

__all__ = ["shrink_limits", "shrunk"]

FloatArray = NDArray[np.float64]


def shrink_limits(problem: ToppraProblem, sampler: Sampler, max_rounds: int) -> SampledTiming:
    """Solve ``problem`` under ``sampler.limits``, then under shrunk limits while the samples
    exceed them, ``max_rounds`` (>= 1) solves at most.

    Returns:
        The first solution within the limits, else the last one.

    Raises:
        TimingError: TOPP-RA finds no timing.
    """
    in_use = sampler.limits
    result = sampler(problem.solve(in_use))
    for _ in range(max_rounds - 1):
        if result.within:
            break
        in_use = shrunk(in_use, result.ratios)
        result = sampler(problem.solve(in_use))
    return result


def shrunk(limits: Limits, ratios: dict[str, FloatArray]) -> Limits:
    """Each limit divided by its peak ratio where that exceeds 1, and by 1 + CORRECTION_SLACK
    more; the others as they are."""

    def factor(name: str) -> FloatArray:
        ratio = ratios[name]
        return np.where(ratio > 1.0, 1.0 / ((1.0 + CORRECTION_SLACK) * ratio), 1.0)

    return Limits(
        limits.velocity * factor("velocity"),
        limits.acceleration * factor("acceleration"),
        limits.torque * factor("torque"),
        limits.tcp_speed * float(factor("tcp_speed")[0]),
    )
