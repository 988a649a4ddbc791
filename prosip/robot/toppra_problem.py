"""The TOPP-RA problem of a joint path: its spline, its grid, its constraints and the solve.

The waypoints q_i are joined by a cubic spline q(s) (toppra.SplineInterpolator) in the path
parameter s (:mod:`prosip.robot.path_parameter`). TOPP-RA finds the fastest rest-to-rest s(t)
under the joint velocity, acceleration and torque (pin.rnea) limits and the TCP speed limit
(:class:`TcpSpeedConstraint`), on a grid of the waypoints' own parameters subdivided evenly (by
default: plus the midpoints; the automatic grid overshot the acceleration limit 2.35x between
gridpoints, ROBOT.md). Its output (ParametrizeSpline) is a C2 cubic spline q(t): accelerations
are continuous, jerk is not bounded. The limits hold at the gridpoints only.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import toppra
import toppra.algorithm
import toppra.constants
import toppra.constraint
from numpy.typing import NDArray
from scipy.interpolate import CubicHermiteSpline

from prosip.errors import TimingError
from prosip.robot.chain import Chain
from prosip.robot.limits import Limits
from prosip.robot.path_parameter import path_parameter

__all__ = ["TcpSpeedConstraint", "ToppraProblem", "ToppraTiming"]

FloatArray = NDArray[np.float64]

_NO_BOUND_X = toppra.constants.JVEL_MAXSD**2
"""Bound on sdot^2 where the TCP does not move with s: the cap toppra's own velocity constraint
uses (its solver needs finite bounds)."""


class TcpSpeedConstraint(toppra.constraint.LinearConstraint):  # type: ignore[misc]
    """TOPP-RA constraint sdot^2 <= v_max^2 / |J_v(q(s)) q'(s)|^2 at every gridpoint.

    J_v is the translational Jacobian of the TCP frame in world-aligned axes
    (pin.LOCAL_WORLD_ALIGNED), so J_v q' sdot is the TCP's velocity and v_max bounds its norm.

    Args:
        model: the robot (nq = nv).
        frame_id: the TCP frame's index in ``model.frames``.
        tcp_speed: v_max [m/s].
    """

    def __init__(self, model: pin.Model, frame_id: int, tcp_speed: float) -> None:
        super().__init__()
        self.chain = Chain(model, model.createData(), frame_id)
        self.tcp_speed = tcp_speed
        self.dof = model.nv
        self._format_string = f"    TCP speed limit: {tcp_speed} m/s\n"

    def compute_constraint_params(
        self, path: toppra.interpolator.AbstractGeometricPath, gridpoints: FloatArray
    ) -> tuple[None, None, None, None, None, None, FloatArray]:
        """xbound (N + 1, 2): [0, v_max^2 / |J_v q'|^2] at the (N + 1,) gridpoints."""
        gain = self.chain.tcp_speeds(path(gridpoints), path(gridpoints, 1)) ** 2
        safe_gain = np.where(gain > 0.0, gain, 1.0)
        x_max = np.where(gain > 0.0, self.tcp_speed**2 / safe_gain, _NO_BOUND_X)
        xbound = np.column_stack([np.zeros_like(x_max), np.minimum(x_max, _NO_BOUND_X)])
        return None, None, None, None, None, None, xbound


@dataclass(frozen=True)
class ToppraTiming:
    """A TOPP-RA solution.

    Attributes:
        q_of_time: q(t), its ParametrizeSpline [rad, m].
        s_of_time: s(t) [m].
    """

    q_of_time: toppra.SplineInterpolator
    s_of_time: CubicHermiteSpline

    @property
    def duration(self) -> float:
        """Time from rest to rest [s]."""
        return float(self.q_of_time.duration)


@dataclass(frozen=True, eq=False)
class ToppraProblem:
    """The path of a chain through its waypoints, on TOPP-RA's grid; solved for given limits.

    Attributes:
        chain: the robot and its TCP frame.
        q: (n, dof) the waypoints [rad, m].
        path: the cubic spline q(s) through them.
        gridpoints: (N + 1,) TOPP-RA's gridpoints in s [m].
    """

    chain: Chain
    q: FloatArray
    path: toppra.SplineInterpolator
    gridpoints: FloatArray

    @classmethod
    def of(
        cls, chain: Chain, q: FloatArray, rotation_length: float, subdivisions: int
    ) -> ToppraProblem:
        """The problem of the waypoints q (n, dof), with the rotation weighted by
        ``rotation_length`` [m/rad] in s and ``subdivisions`` gridpoints a waypoint interval.

        Raises:
            TimingError: neighbouring waypoints put the TCP at the same pose.
        """
        s_waypoints = path_parameter(chain.tcp_poses(q), rotation_length)
        path = toppra.SplineInterpolator(s_waypoints, q)
        return cls(chain, q, path, _gridpoints(s_waypoints, subdivisions))

    def solve(self, limits: Limits) -> ToppraTiming:
        """TOPP-RA's rest-to-rest timing of the path under ``limits``.

        Raises:
            TimingError: TOPP-RA finds no timing (the message says why and what to change), or
                it dropped gridpoints.
        """
        model, data = self.chain.model, self.chain.data

        def inverse_dynamics(q_: FloatArray, qd_: FloatArray, qdd_: FloatArray) -> FloatArray:
            return np.asarray(pin.rnea(model, data, q_, qd_, qdd_))

        constraints = [
            toppra.constraint.JointVelocityConstraint(limits.velocity),
            toppra.constraint.JointAccelerationConstraint(limits.acceleration),
            toppra.constraint.JointTorqueConstraint(
                inverse_dynamics,
                np.column_stack([-limits.torque, limits.torque]),
                np.zeros(model.nv),
                discretization_scheme=toppra.constraint.DiscretizationType.Interpolation,
            ),
            TcpSpeedConstraint(model, self.chain.frame_id, limits.tcp_speed),
        ]
        instance = toppra.algorithm.TOPPRA(
            constraints, self.path, gridpoints=self.gridpoints, solver_wrapper="seidel"
        )
        q_of_time = instance.compute_trajectory(0.0, 0.0)
        if q_of_time is None:
            raise TimingError(self._failure_reason(limits, instance.problem_data))
        t_grid = q_of_time.ss_waypoints
        if len(t_grid) != len(self.gridpoints):
            raise TimingError(
                "TOPP-RA dropped gridpoints whose time step was below 1e-8 s; "
                "use fewer TimingConfig.grid_subdivisions"
            )
        # Monotone: ParametrizeSpline spaces t_grid by the trapezoid rule on these slopes.
        s_of_time = CubicHermiteSpline(t_grid, self.gridpoints, instance.problem_data.sd_vec)
        return ToppraTiming(q_of_time, s_of_time)

    def _failure_reason(
        self, limits: Limits, problem_data: toppra.algorithm.algorithm.ParameterizationData
    ) -> str:
        """Why TOPP-RA failed, and what to change: the gravity load if it exceeds an effort
        limit."""
        code = problem_data.return_code
        reason = f"TOPP-RA found no timing ({code.name}: {code.value})"
        q = self.q
        static = self.chain.inverse_dynamics(q, np.zeros_like(q), np.zeros_like(q))
        excess = np.abs(static) / limits.torque
        if excess.max() > 1.0:
            i, j = np.unravel_index(np.argmax(excess), excess.shape)
            return (
                f"{reason}: holding waypoint {i} against gravity needs {abs(static[i, j]):.4g} "
                f"N m (or N) at joint {j} ({self.chain.dof_names()[j]}), above its effort limit "
                f"in use {limits.torque[j]:.4g}; raise that effort limit (or lower "
                "TimingConfig.margin) or move the path where the gravity load is smaller"
            )
        return (
            f"{reason} although the gravity load is within the effort limits at every waypoint; "
            "check that the limits are consistent with the path, or give smoother waypoints"
        )


def _gridpoints(s_waypoints: FloatArray, subdivisions: int) -> FloatArray:
    """The waypoints' parameters with ``subdivisions - 1`` evenly spaced ones in each interval."""
    fractions = np.arange(subdivisions) / subdivisions
    inner = s_waypoints[:-1, None] + np.diff(s_waypoints)[:, None] * fractions
    return np.concatenate([inner.ravel(), s_waypoints[-1:]])
