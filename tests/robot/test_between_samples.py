"""The states between samples: the quintic Hermite interpolation reproduces a quintic exactly."""

from __future__ import annotations

import numpy as np

from prosip.robot.between_samples import dense_states
from prosip.robot.chain import Chain
from prosip.robot.trajectory import Trajectory
from tests.robot.robots import TCP, manipulator


def test_a_quintic_motion_is_reproduced_between_samples_with_its_torques_and_tcp_speed() -> None:
    rng = np.random.default_rng(4)
    coefficients = rng.normal(0.0, 1.0, (6, 6))  # (power, joint)
    polynomials = [np.polynomial.Polynomial(c) for c in coefficients.T]

    def states(t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return tuple(  # type: ignore[return-value]
            np.column_stack([p.deriv(order)(t) for p in polynomials]) for order in range(3)
        )

    t = np.linspace(0.0, 0.6, 7)
    q, qd, qdd = states(t)
    trajectory = Trajectory(t, t, q, qd, qdd, np.zeros_like(q), np.zeros((len(t), 4, 4)))
    chain = Chain.of(manipulator(), TCP)
    dense = dense_states(chain, trajectory, 5)
    t_dense = np.linspace(0.0, 0.6, 31)
    q_true, qd_true, qdd_true = states(t_dense)
    np.testing.assert_allclose(dense.q, q_true, atol=1e-12)
    np.testing.assert_allclose(dense.qd, qd_true, atol=1e-11)
    np.testing.assert_allclose(dense.qdd, qdd_true, atol=1e-10)
    np.testing.assert_allclose(dense.tau, chain.inverse_dynamics(q_true, qd_true, qdd_true))
    np.testing.assert_allclose(dense.tcp_speed, chain.tcp_speeds(q_true, qd_true))
