"""The second retry: the uniform slow-down factor clears speeds, accelerations and torques."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from prosip.errors import TimingError
from prosip.robot.between_samples import DenseStates
from prosip.robot.chain import Chain
from prosip.robot.limits import CORRECTION_SLACK, Limits
from prosip.robot.slowdown import slowdown_factor
from tests.robot.robots import TCP, manipulator, smooth_path

SLACK = 1.0 + CORRECTION_SLACK


def _states(chain: Chain, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> DenseStates:
    return DenseStates(q, qd, qdd, chain.inverse_dynamics(q, qd, qdd), chain.tcp_speeds(q, qd))


def _limits(torque: np.ndarray) -> Limits:
    return Limits(np.full(6, 2.0), np.full(6, 5.0), torque, 10.0)


def test_speeds_set_the_factor_directly_and_accelerations_by_its_square_root() -> None:
    chain = Chain.of(manipulator(), TCP)
    q = smooth_path(seed=2, n=10, q0=np.full(6, 0.3))
    qd, qdd = np.zeros_like(q), np.zeros_like(q)
    qd[4, 1] = 2.0 * 1.2
    assert slowdown_factor(chain, _limits(np.full(6, 1e3)), _states(chain, q, qd, qdd)) == (
        pytest.approx(1.2 * SLACK, rel=1e-12)
    )
    qdd[6, 3] = -5.0 * 1.69
    assert slowdown_factor(chain, _limits(np.full(6, 1e3)), _states(chain, q, qd, qdd)) == (
        pytest.approx(1.3 * SLACK, rel=1e-12)
    )


def test_the_factor_brings_the_torques_of_an_accelerating_arm_just_within_their_limits() -> None:
    chain = Chain.of(manipulator(), TCP)
    rng = np.random.default_rng(6)
    q = smooth_path(seed=6, n=10, q0=np.full(6, 0.3))
    qdd = rng.normal(0.0, 4.0, q.shape)
    zero = np.zeros_like(q)
    at_rest = chain.inverse_dynamics(q, zero, zero)
    torque = np.abs(at_rest).max(axis=0) + 2.0
    k = slowdown_factor(chain, _limits(torque), _states(chain, q, zero, qdd))
    # at rest in velocity, the torque is at_rest + M(q) qdd: slowing by k leaves qdd / k^2
    slowed = np.abs(chain.inverse_dynamics(q, zero, qdd / k**2)) / torque
    assert k > 1.5
    assert slowed.max() == pytest.approx(1.0, abs=2.5 * CORRECTION_SLACK)
    assert slowed.max() <= 1.0


def test_an_excess_where_gravity_alone_exceeds_the_torque_limit_is_a_timing_error() -> None:
    chain = Chain.of(manipulator(), TCP)
    q = smooth_path(seed=6, n=10, q0=np.full(6, 0.3))
    zero = np.zeros_like(q)
    at_rest = chain.inverse_dynamics(q, zero, zero)
    # qdd = M(q)^-1 sign(tau_0): the dynamic torque pushes the way the torque at rest does,
    # which alone is beyond the limit, so no slow-down helps
    model, data = chain.model, chain.data
    pull = np.sign(at_rest)
    qdd = np.array(
        [np.linalg.solve(pin.crba(model, data, q_), p) for q_, p in zip(q, pull, strict=True)]
    )
    limits = _limits(0.5 * np.abs(at_rest).max(axis=0) + 1e-3)
    with pytest.raises(TimingError, match="gravity load alone exceeds it"):
        slowdown_factor(chain, limits, _states(chain, q, zero, qdd))
