"""Time-optimal timing of a joint-space path with TOPP-RA, sampled at the control rate.

:func:`time_optimal` is the one entry point. It solves the TOPP-RA problem of the path
(:mod:`prosip.robot.toppra_problem`, in the path parameter of :mod:`prosip.robot.path_parameter`)
and samples the result at the control rate (:mod:`prosip.robot.sampling`). TOPP-RA enforces the
limits at its gridpoints only, so the samples are checked at and between them
(:mod:`prosip.robot.between_samples`); where a limit is exceeded, the limits given to TOPP-RA
are shrunk by the excess and the problem solved again (:mod:`prosip.robot.shrink`), and what
is left after the last solve is removed by slowing that solution down uniformly
(:mod:`prosip.robot.slowdown`). The returned trajectory is within every limit at every checked
instant. Finer than that it is not checked: where TOPP-RA's gridpoints are closer in time than
a control period, its spline rings faster than the samples resolve (seen: 11 % over the
acceleration limit at 0.8 ms gridpoint spacing, 5 % in the interpolation of the samples at 16
instants a period, none at 4).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from prosip.errors import TimingError
from prosip.robot.chain import Chain
from prosip.robot.limits import Limits
from prosip.robot.sampling import Sampler
from prosip.robot.shrink import shrink_limits
from prosip.robot.slowdown import slow_down
from prosip.robot.toppra_problem import ToppraProblem
from prosip.robot.trajectory import Trajectory
from prosip.settings import Settings, setting

# Trajectory is re-exported: it is what time_optimal returns.
__all__ = ["TimingConfig", "Trajectory", "time_optimal"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class TimingConfig(Settings):
    """How a path is timed and sampled.

    Attributes:
        tcp_speed: limit of the TCP's translational speed [m/s].
        rate_hz: control rate the result is sampled at [Hz].
        margin: fraction (0 <= margin < 1) taken off every limit (joint velocity, acceleration,
            torque, TCP speed) before timing, e.g. 0.05 to plan at 95 % of the limits.
        grid_subdivisions: TOPP-RA gridpoints per waypoint interval: 1 uses the waypoints' own
            path parameters, 2 adds the midpoints (the default), k adds k - 1 evenly spaced.
        rotation_length: weight of the TCP's rotation in the path parameter [m/rad]; 0 makes s
            the TCP's arc length.
        check_oversampling: the result is checked at this many instants per control period
            (the samples and evenly spaced instants between them).
        max_rounds: TOPP-RA solves at most, the first included, with the limits shrunk by the
            overshoot of the previous one; 1 goes straight to the uniform slow-down.
    """

    tcp_speed: float = setting(low=0, low_open=True)
    rate_hz: float = setting(500.0, low=10.0, high=10000.0)
    margin: float = setting(0.0, low=0, high=1, high_open=True)
    grid_subdivisions: int = setting(2, low=1, high=16)
    rotation_length: float = setting(0.1, low=0)
    check_oversampling: int = setting(4, low=1, high=64)
    max_rounds: int = setting(3, low=1, high=20)


def time_optimal(
    model: pin.Model,
    tcp_frame: str,
    q: ArrayLike,
    velocity: ArrayLike,
    acceleration: ArrayLike,
    effort: ArrayLike,
    config: TimingConfig,
) -> Trajectory:
    """The fastest rest-to-rest timing of a joint path within every limit, at the control rate.

    Args:
        model: the robot (every joint with nq = nv: revolute or prismatic).
        tcp_frame: name of the TCP frame in ``model``.
        q: (n, dof) waypoints [rad, m], n >= 2, neighbours at distinct TCP poses.
        velocity: (dof,) joint speed limits |qd| [rad/s, m/s].
        acceleration: (dof,) joint acceleration limits |qdd| [rad/s^2, m/s^2].
        effort: (dof,) joint torque and force limits |tau| [N m, N].
        config: TCP speed limit, control rate, margin, grid and check settings.

    Returns:
        The trajectory, uniform at 1 / rate_hz from t = 0. Its duration is the timing's rounded
        up to a whole control period by slowing the motion uniformly, so that the last sample is
        the end of the path, at rest.

    Raises:
        ConfigError: a limit array has the wrong shape or a non-positive entry, the frame is
            unknown, or the model has a joint with nq != nv.
        TimingError: the waypoints are malformed, TOPP-RA finds no timing (the message says
            why, e.g. the gravity load exceeds an effort limit, and what to change), or an
            excess survives the slow-down (not seen in testing).
    """
    chain = Chain.of(model, tcp_frame)
    q = _waypoints(model, q)
    limits = Limits.checked(model.nv, velocity, acceleration, effort, config.tcp_speed).scaled(
        1.0 - config.margin
    )
    problem = ToppraProblem.of(chain, q, config.rotation_length, config.grid_subdivisions)
    sampler = Sampler(chain, limits, config.rate_hz, config.check_oversampling)
    result = shrink_limits(problem, sampler, config.max_rounds)
    if result.within:
        return result.trajectory
    return slow_down(sampler, result, config.max_rounds)


def _waypoints(model: pin.Model, q: ArrayLike) -> FloatArray:
    """(n >= 2, nq) finite waypoints, or TimingError."""
    q = np.asarray(q, dtype=float)
    if q.ndim != 2 or q.shape[1] != model.nq or q.shape[0] < 2:
        raise TimingError(f"waypoints have shape {q.shape}; expected (n >= 2, {model.nq})")
    bad = ~np.isfinite(q).all(axis=1)
    if bad.any():
        raise TimingError(f"waypoint {int(np.argmax(bad))} is not finite; all must be finite")
    return q
