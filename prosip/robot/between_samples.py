"""A sampled trajectory at and between its samples, where its limits are checked.

TOPP-RA enforces the limits at its gridpoints only, and its spline q(t) rings where the optimal
acceleration switches (measured: 12-21 % above the acceleration limit, on any grid), so a
timing is checked at the control-rate samples and evenly between them. Between two samples the
state is the quintic Hermite interpolation of the two samples' q, qd and qdd; torques are
pin.rnea of those states and the TCP speed is |J_v(q) qd|.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from prosip.robot.chain import Chain
from prosip.robot.trajectory import Trajectory

__all__ = ["DenseStates", "dense_states"]

FloatArray = NDArray[np.float64]

# Monomial coefficients (columns: u^0 .. u^5) of the quintic Hermite basis on u in [0, 1], for
# the data [q0, h qd0, h^2 qdd0, q1, h qd1, h^2 qdd1] of an interval of length h.
_QUINTIC_HERMITE = np.array(
    [
        [1.0, 0.0, 0.0, -10.0, 15.0, -6.0],
        [0.0, 1.0, 0.0, -6.0, 8.0, -3.0],
        [0.0, 0.0, 0.5, -1.5, 1.5, -0.5],
        [0.0, 0.0, 0.0, 10.0, -15.0, 6.0],
        [0.0, 0.0, 0.0, -4.0, 7.0, -3.0],
        [0.0, 0.0, 0.0, 0.5, -1.0, 0.5],
    ]
)


@dataclass(frozen=True)
class DenseStates:
    """States at M instants of a trajectory.

    Attributes:
        q, qd, qdd: (M, dof) joint positions, velocities, accelerations [rad, m, per s, s^2].
        tau: (M, dof) their inverse dynamics [N m, N].
        tcp_speed: (M,) the TCP's translational speed [m/s].
    """

    q: FloatArray
    qd: FloatArray
    qdd: FloatArray
    tau: FloatArray
    tcp_speed: FloatArray


def dense_states(chain: Chain, trajectory: Trajectory, oversampling: int) -> DenseStates:
    """The trajectory of ``chain`` at its m samples and ``oversampling - 1`` evenly spaced
    instants between neighbours: M = (m - 1) oversampling + 1 states."""
    q, qd, qdd = _between_samples(trajectory, oversampling)
    return DenseStates(q, qd, qdd, chain.inverse_dynamics(q, qd, qdd), chain.tcp_speeds(q, qd))


def _between_samples(
    trajectory: Trajectory, oversampling: int
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """q, qd, qdd: ((m - 1) oversampling + 1, dof) at the samples and evenly between them.

    Quintic Hermite interpolation of each interval's end values of q, qd and qdd.
    """
    h = np.diff(trajectory.t)[:, None, None]
    ends = np.stack(
        [
            trajectory.q[:-1],
            h[:, 0] * trajectory.qd[:-1],
            h[:, 0] ** 2 * trajectory.qdd[:-1],
            trajectory.q[1:],
            h[:, 0] * trajectory.qd[1:],
            h[:, 0] ** 2 * trajectory.qdd[1:],
        ],
        axis=1,
    )
    u = np.arange(oversampling)[:, None] / oversampling
    powers = np.arange(6)
    value = u**powers
    first = powers * u ** np.maximum(powers - 1, 0)
    second = powers * (powers - 1) * u ** np.maximum(powers - 2, 0)

    def interpolate(monomials: FloatArray, final: FloatArray, order: int) -> FloatArray:
        inside = np.einsum("un,bn,ibd->iud", monomials, _QUINTIC_HERMITE, ends) / h**order
        return np.concatenate([inside.reshape(-1, ends.shape[2]), final[None]])

    return (
        interpolate(value, trajectory.q[-1], 0),
        interpolate(first, trajectory.qd[-1], 1),
        interpolate(second, trajectory.qdd[-1], 2),
    )
