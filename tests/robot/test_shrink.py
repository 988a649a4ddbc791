"""The first retry: limits shrunk by the overshoot, and the rounds that bring a timing within."""

from __future__ import annotations

import numpy as np
import pytest

from prosip.robot.chain import Chain
from prosip.robot.limits import CORRECTION_SLACK, Limits
from prosip.robot.sampling import Sampler
from prosip.robot.shrink import shrink_limits, shrunk
from prosip.robot.toppra_problem import ToppraProblem
from tests.robot.robots import ACCELERATION, TCP, VELOCITY, arm_path, gravity_load, manipulator


def test_only_an_exceeded_limit_is_shrunk_by_its_overshoot_and_the_slack() -> None:
    limits = Limits(np.array([2.0, 3.0]), np.array([5.0, 5.0]), np.array([10.0, 20.0]), 0.5)
    ratios = {
        "velocity": np.array([1.25, 0.5]),
        "acceleration": np.array([1.0, 0.99]),
        "torque": np.array([0.1, 2.0]),
        "tcp_speed": np.array([1.1]),
    }
    small = shrunk(limits, ratios)
    slack = 1.0 + CORRECTION_SLACK
    np.testing.assert_allclose(small.velocity, [2.0 / (1.25 * slack), 3.0], rtol=1e-15)
    np.testing.assert_array_equal(small.acceleration, [5.0, 5.0])
    np.testing.assert_allclose(small.torque, [10.0, 20.0 / (2.0 * slack)], rtol=1e-15)
    assert small.tcp_speed == pytest.approx(0.5 / (1.1 * slack), rel=1e-15)


def test_rounds_of_shrunk_limits_bring_a_torque_bound_arm_path_within_every_limit() -> None:
    q = arm_path()
    effort = 1.25 * np.abs(gravity_load(manipulator(), q)).max(axis=0) + 1.0
    chain = Chain.of(manipulator(), TCP)
    sampler = Sampler(chain, Limits(VELOCITY, ACCELERATION, effort, 1.5), 500.0, 4)
    problem = ToppraProblem.of(chain, q, 0.1, 2)
    first = sampler(problem.solve(sampler.limits))
    result = shrink_limits(problem, sampler, max_rounds=3)
    # measured: the first solve overshoots, the third is within
    assert not first.within
    assert result.within
    assert result.trajectory.duration > first.trajectory.duration
