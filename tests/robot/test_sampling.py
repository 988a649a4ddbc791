"""Sampling at the control rate: a whole number of periods, ending at rest on the path's end."""

from __future__ import annotations

import math

import numpy as np
import pytest

from prosip.robot.chain import Chain
from prosip.robot.limits import Limits
from prosip.robot.sampling import sampled
from prosip.robot.toppra_problem import ToppraProblem, ToppraTiming
from tests.robot.robots import ACCELERATION, TCP, VELOCITY, arm_path, manipulator

RATE_HZ = 500.0


@pytest.fixture(scope="module")
def timing() -> tuple[Chain, ToppraTiming]:
    chain = Chain.of(manipulator(), TCP)
    problem = ToppraProblem.of(chain, arm_path(), 0.1, 2)
    return chain, problem.solve(Limits(VELOCITY, ACCELERATION, np.full(6, 200.0), 1.5))


@pytest.mark.parametrize("slowdown", [1.0, 1.37])
def test_the_samples_end_on_the_first_tick_after_the_slowed_down_duration_at_rest(
    timing: tuple[Chain, ToppraTiming], slowdown: float
) -> None:
    chain, solution = timing
    trajectory = sampled(chain, solution, RATE_HZ, slowdown)
    steps = math.ceil(solution.duration * slowdown * RATE_HZ)
    assert len(trajectory.t) == steps + 1
    assert trajectory.duration == steps / RATE_HZ
    np.testing.assert_allclose(trajectory.q[-1], arm_path()[-1], atol=1e-9)
    assert np.abs(trajectory.qd[[0, -1]]).max() < 1e-6


def test_slowing_down_by_k_divides_speeds_by_k_and_accelerations_by_k_squared(
    timing: tuple[Chain, ToppraTiming],
) -> None:
    chain, solution = timing
    base = sampled(chain, solution, RATE_HZ, 1.0)
    slow = sampled(chain, solution, RATE_HZ, 2.0)
    k = slow.duration / solution.duration
    # the slowed samples at t are the timing's states at t / k
    t = slow.t[::50]
    np.testing.assert_allclose(slow.q[::50], solution.q_of_time(t / k), atol=1e-12)
    np.testing.assert_allclose(slow.qd[::50], solution.q_of_time(t / k, 1) / k, atol=1e-12)
    np.testing.assert_allclose(slow.qdd[::50], solution.q_of_time(t / k, 2) / k**2, atol=1e-12)
    assert np.abs(slow.qd).max() == pytest.approx(np.abs(base.qd).max() / 2.0, rel=0.01)
