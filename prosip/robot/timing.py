"""Time-optimal timing of a joint-space path with TOPP-RA, sampled at the control rate.

Path parameter. The waypoints q_i are joined by a cubic spline q(s) (toppra.SplineInterpolator)
in a monotone path parameter s [m]: the arc length of the TCP pose,
ds^2 = |dp|^2 + (rotation_length * dtheta)^2 between neighbouring waypoints (p the TCP position,
dtheta the angle the TCP turns by). With ``rotation_length = 0`` it is the TCP's arc length; the
rotational term keeps s increasing where the tool turns on the spot, and keeps the spline from
bending sharply where a small translation comes with a large turn.

Timing. TOPP-RA finds the fastest rest-to-rest s(t) under the joint velocity, acceleration and
torque (pin.rnea) limits and the TCP speed limit (:class:`TcpSpeedConstraint`), on a grid of the
waypoints' own parameters subdivided evenly (by default: plus the midpoints; the automatic grid
overshot the acceleration limit 2.35x between gridpoints, ROBOT.md). Its output
(ParametrizeSpline) is a C2 cubic spline q(t): accelerations are continuous, jerk is not bounded.

Overshoot. TOPP-RA enforces the limits at the gridpoints only, and the spline q(t) rings where
the optimal acceleration switches (measured here: 12-21 % above the acceleration limit, on any
grid). So the result is sampled at the control rate and checked at the samples and between them
(quintic Hermite interpolation of q, qd, qdd; torques by pin.rnea, TCP speed |J_v qd|). Where a
limit is exceeded, the limit given to TOPP-RA is shrunk by the excess, per joint, and the problem
solved again, ``max_rounds`` solves at most. Shrinking does not always converge (the overshoot of
a joint need not lie where its own limit is active), so whatever excess is left after the last
solve is removed by slowing that solution down uniformly, which divides speeds by the slow-down
factor k and accelerations and the dynamic part of the torques by k^2. The returned trajectory is
within every limit at every checked instant. Finer than that it is not checked: where TOPP-RA's
gridpoints are closer in time than a control period, its spline rings faster than the samples
resolve (seen: 11 % over the acceleration limit at 0.8 ms gridpoint spacing, 5 % in the
interpolation of the samples at 16 instants a period, none at 4).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import toppra
import toppra.algorithm
import toppra.constants
import toppra.constraint
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import CubicHermiteSpline
from scipy.spatial.transform import Rotation

from prosip.errors import ConfigError, ProsipError

__all__ = [
    "LIMIT_NAMES",
    "TcpSpeedConstraint",
    "TimingConfig",
    "Trajectory",
    "limit_report",
    "path_parameter",
    "time_optimal",
]

FloatArray = NDArray[np.float64]

LIMIT_NAMES = ("velocity", "acceleration", "torque", "tcp_speed")
"""Keys of :func:`limit_report`'s result."""

_SLACK = 1e-3
"""Shrink a limit or slow down by this fraction beyond the measured excess, so that a peak that
scales with the correction is cleared at once instead of being approached from above."""

_SLOWDOWN_TRIES = 3
"""Uniform slow-downs at most: re-sampling checks new instants, whose peaks may differ slightly."""

_NO_BOUND_X = toppra.constants.JVEL_MAXSD**2
"""Bound on sdot^2 where the TCP does not move with s: the cap toppra's own velocity constraint
uses (its solver needs finite bounds)."""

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
class TimingConfig:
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

    tcp_speed: float
    rate_hz: float = 500.0
    margin: float = 0.0
    grid_subdivisions: int = 2
    rotation_length: float = 0.1
    check_oversampling: int = 4
    max_rounds: int = 3

    def __post_init__(self) -> None:
        if not (math.isfinite(self.tcp_speed) and self.tcp_speed > 0):
            raise ConfigError(f"tcp_speed is {self.tcp_speed} m/s; it must be finite and > 0")
        if not (math.isfinite(self.rate_hz) and self.rate_hz > 0):
            raise ConfigError(f"rate_hz is {self.rate_hz}; it must be finite and > 0")
        if not 0.0 <= self.margin < 1.0:
            raise ConfigError(f"margin is {self.margin}; valid: 0 <= margin < 1")
        if not (math.isfinite(self.rotation_length) and self.rotation_length >= 0):
            raise ConfigError(f"rotation_length is {self.rotation_length} m/rad; it must be >= 0")
        for name in ("grid_subdivisions", "check_oversampling", "max_rounds"):
            if getattr(self, name) < 1:
                raise ConfigError(f"{name} is {getattr(self, name)}; it must be >= 1")


@dataclass(frozen=True)
class Trajectory:
    """A timed joint trajectory, sampled uniformly at the control rate, at rest at both ends.

    Attributes:
        t: (m,) sample times [s], t[0] = 0, step 1 / rate_hz.
        s: (m,) path parameter at the samples [m] (see the module docstring).
        q: (m, dof) joint positions [rad, m].
        qd: (m, dof) joint velocities [rad/s, m/s].
        qdd: (m, dof) joint accelerations [rad/s^2, m/s^2].
        tau: (m, dof) joint torques and forces of the inverse dynamics pin.rnea(q, qd, qdd)
            [N m, N].
        T_robot_tcp: (m, 4, 4) commanded TCP pose in the robot base frame R.
    """

    t: FloatArray
    s: FloatArray
    q: FloatArray
    qd: FloatArray
    qdd: FloatArray
    tau: FloatArray
    T_robot_tcp: FloatArray

    @property
    def duration(self) -> float:
        """Time of the last sample [s]."""
        return float(self.t[-1])


@dataclass(frozen=True)
class _Dense:
    """(M, dof) states q, qd, qdd with their torques tau, and (M,) TCP speeds [m/s]."""

    q: FloatArray
    qd: FloatArray
    qdd: FloatArray
    tau: FloatArray
    tcp_speed: FloatArray


@dataclass(frozen=True)
class _Limits:
    """Symmetric limits: (dof,) velocity, acceleration, torque arrays and the TCP speed [m/s]."""

    velocity: FloatArray
    acceleration: FloatArray
    torque: FloatArray
    tcp_speed: float

    def scaled(self, factor: float) -> _Limits:
        return _Limits(
            self.velocity * factor,
            self.acceleration * factor,
            self.torque * factor,
            self.tcp_speed * factor,
        )

    def shrunk(self, ratios: dict[str, FloatArray]) -> _Limits:
        """Each limit divided by its peak ratio where that exceeds 1, and a little more."""

        def factor(name: str) -> FloatArray:
            ratio = ratios[name]
            return np.where(ratio > 1.0, 1.0 / ((1.0 + _SLACK) * ratio), 1.0)

        return _Limits(
            self.velocity * factor("velocity"),
            self.acceleration * factor("acceleration"),
            self.torque * factor("torque"),
            self.tcp_speed * float(factor("tcp_speed")[0]),
        )

    def ratios(self, dense: _Dense) -> dict[str, FloatArray]:
        """Peak |value| / limit per joint, and (1,) for the TCP speed, keyed by LIMIT_NAMES."""
        return {
            "velocity": np.abs(dense.qd).max(axis=0) / self.velocity,
            "acceleration": np.abs(dense.qdd).max(axis=0) / self.acceleration,
            "torque": np.abs(dense.tau).max(axis=0) / self.torque,
            "tcp_speed": np.array([dense.tcp_speed.max() / self.tcp_speed]),
        }


@dataclass(frozen=True)
class _Timing:
    """A TOPP-RA solution: q(t) (its ParametrizeSpline) and s(t)."""

    q_of_time: toppra.SplineInterpolator
    s_of_time: CubicHermiteSpline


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
        self.model = model
        self.data = model.createData()
        self.frame_id = frame_id
        self.tcp_speed = tcp_speed
        self.dof = model.nv
        self._format_string = f"    TCP speed limit: {tcp_speed} m/s\n"

    def compute_constraint_params(
        self, path: toppra.interpolator.AbstractGeometricPath, gridpoints: FloatArray
    ) -> tuple[None, None, None, None, None, None, FloatArray]:
        """xbound (N + 1, 2): [0, v_max^2 / |J_v q'|^2] at the (N + 1,) gridpoints."""
        gain = (
            _tcp_speeds(self.model, self.data, self.frame_id, path(gridpoints), path(gridpoints, 1))
            ** 2
        )
        safe_gain = np.where(gain > 0.0, gain, 1.0)
        x_max = np.where(gain > 0.0, self.tcp_speed**2 / safe_gain, _NO_BOUND_X)
        xbound = np.column_stack([np.zeros_like(x_max), np.minimum(x_max, _NO_BOUND_X)])
        return None, None, None, None, None, None, xbound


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
        ProsipError: the waypoints are malformed, TOPP-RA finds no timing (the message says
            why, e.g. the gravity load exceeds an effort limit, and what to change), or an
            excess survives the slow-down (not seen in testing).
    """
    frame_id = _frame_id(model, tcp_frame)
    q = _waypoints(model, q)
    limits = _limits(model, velocity, acceleration, effort, config.tcp_speed).scaled(
        1.0 - config.margin
    )
    data = model.createData()
    s_waypoints = path_parameter(_tcp_poses(model, data, frame_id, q), config.rotation_length)
    path = toppra.SplineInterpolator(s_waypoints, q)
    gridpoints = _gridpoints(s_waypoints, config.grid_subdivisions)
    in_use = limits
    for _ in range(config.max_rounds):
        timing = _solve(model, data, frame_id, path, gridpoints, in_use, q)
        trajectory = _sampled(model, data, frame_id, timing, config.rate_hz, 1.0)
        dense = _dense(model, data, frame_id, trajectory, config.check_oversampling)
        ratios = limits.ratios(dense)
        if _within(ratios):
            return trajectory
        in_use = in_use.shrunk(ratios)
    for _ in range(_SLOWDOWN_TRIES):
        stretch = trajectory.duration / float(timing.q_of_time.duration)
        slowdown = stretch * _slowdown(model, data, dense, limits)
        trajectory = _sampled(model, data, frame_id, timing, config.rate_hz, slowdown)
        dense = _dense(model, data, frame_id, trajectory, config.check_oversampling)
        if _within(limits.ratios(dense)):
            return trajectory
    raise ProsipError(
        f"the timed trajectory still exceeds {_worst(limits.ratios(dense))} after "
        f"{config.max_rounds} TOPP-RA solves and a {slowdown:.4g}x slow-down; "
        "give smoother waypoints or raise TimingConfig.grid_subdivisions"
    )


def limit_report(
    trajectory: Trajectory,
    model: pin.Model,
    tcp_frame: str,
    velocity: ArrayLike,
    acceleration: ArrayLike,
    effort: ArrayLike,
    tcp_speed: float,
    *,
    oversampling: int = 4,
) -> dict[str, float]:
    """Peak |value| / limit of a trajectory, checked at and between its samples.

    The states between samples are the quintic Hermite interpolation of the samples' q, qd,
    qdd; torques are pin.rnea of those states and the TCP speed is |J_v(q) qd|.

    Args:
        trajectory: the sampled trajectory.
        model: the robot it was timed for.
        tcp_frame: name of the TCP frame in ``model``.
        velocity: (dof,) joint speed limits [rad/s, m/s].
        acceleration: (dof,) joint acceleration limits [rad/s^2, m/s^2].
        effort: (dof,) joint torque and force limits [N m, N].
        tcp_speed: TCP speed limit [m/s].
        oversampling: instants checked per sample interval (1: the samples only).

    Returns:
        ``{"velocity", "acceleration", "torque", "tcp_speed"}``: the largest ratio over joints
        and instants; <= 1 means within the limits.
    """
    if oversampling < 1:
        raise ConfigError(f"oversampling is {oversampling}; it must be >= 1")
    limits = _limits(model, velocity, acceleration, effort, tcp_speed)
    frame_id = _frame_id(model, tcp_frame)
    ratios = limits.ratios(_dense(model, model.createData(), frame_id, trajectory, oversampling))
    return {name: float(ratios[name].max()) for name in LIMIT_NAMES}


def _solve(
    model: pin.Model,
    data: pin.Data,
    frame_id: int,
    path: toppra.SplineInterpolator,
    gridpoints: FloatArray,
    limits: _Limits,
    q: FloatArray,
) -> _Timing:
    """TOPP-RA's rest-to-rest timing of ``path`` (through the waypoints q) under ``limits``."""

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
        TcpSpeedConstraint(model, frame_id, limits.tcp_speed),
    ]
    instance = toppra.algorithm.TOPPRA(
        constraints, path, gridpoints=gridpoints, solver_wrapper="seidel"
    )
    q_of_time = instance.compute_trajectory(0.0, 0.0)
    if q_of_time is None:
        raise ProsipError(_failure_reason(model, data, q, limits, instance.problem_data))
    t_grid = q_of_time.ss_waypoints
    if len(t_grid) != len(gridpoints):
        raise ProsipError(
            "TOPP-RA dropped gridpoints whose time step was below 1e-8 s; "
            "use fewer TimingConfig.grid_subdivisions"
        )
    # Monotone: ParametrizeSpline spaces t_grid by the trapezoid rule on these slopes.
    s_of_time = CubicHermiteSpline(t_grid, gridpoints, instance.problem_data.sd_vec)
    return _Timing(q_of_time, s_of_time)


def _sampled(
    model: pin.Model,
    data: pin.Data,
    frame_id: int,
    timing: _Timing,
    rate_hz: float,
    slowdown: float,
) -> Trajectory:
    """Samples every 1 / rate_hz of ``timing`` slowed by at least ``slowdown``, ending on a tick.

    Slowing by k: q_k(t) = q(t / k), so qd_k = qd / k and qdd_k = qdd / k^2.
    """
    duration = float(timing.q_of_time.duration)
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
        tau=_inverse_dynamics(model, data, q, qd, qdd),
        T_robot_tcp=_tcp_poses(model, data, frame_id, q),
    )


def _dense(
    model: pin.Model, data: pin.Data, frame_id: int, trajectory: Trajectory, oversampling: int
) -> _Dense:
    """The trajectory at its samples and ``oversampling - 1`` instants between neighbours."""
    q, qd, qdd = _between_samples(trajectory, oversampling)
    return _Dense(
        q,
        qd,
        qdd,
        _inverse_dynamics(model, data, q, qd, qdd),
        _tcp_speeds(model, data, frame_id, q, qd),
    )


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


def _slowdown(model: pin.Model, data: pin.Data, dense: _Dense, limits: _Limits) -> float:
    """The uniform slow-down factor k >= 1 that brings ``dense`` within ``limits``.

    Speeds scale by 1 / k, accelerations and the dynamic part of the torques (tau minus the
    torque at rest, tau_0) by 1 / k^2, so |tau_0 + (tau - tau_0) / k^2| <= limit needs
    k^2 >= |tau - tau_0| / (limit - sign(tau - tau_0) tau_0).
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
        at_rest = _inverse_dynamics(model, data, dense.q[rows], zeros, zeros)
        dynamic = dense.tau[rows] - at_rest
        headroom = limits.torque - np.sign(dynamic) * at_rest
        if (headroom <= 0.0).any():
            raise ProsipError(
                "the timed trajectory exceeds an effort limit where the gravity load alone "
                "exceeds it, so slowing down cannot help; raise the effort limits"
            )
        k = max(k, math.sqrt(float((np.abs(dynamic) / headroom).max())))
    return k * (1.0 + _SLACK)


def _within(ratios: dict[str, FloatArray]) -> bool:
    return max(float(r.max()) for r in ratios.values()) <= 1.0


def _failure_reason(
    model: pin.Model,
    data: pin.Data,
    q: FloatArray,
    limits: _Limits,
    problem_data: toppra.algorithm.algorithm.ParameterizationData,
) -> str:
    """Why TOPP-RA failed, and what to change: the gravity load if it exceeds an effort limit."""
    code = problem_data.return_code
    reason = f"TOPP-RA found no timing ({code.name}: {code.value})"
    static = _inverse_dynamics(model, data, q, np.zeros_like(q), np.zeros_like(q))
    excess = np.abs(static) / limits.torque
    if excess.max() > 1.0:
        i, j = np.unravel_index(np.argmax(excess), excess.shape)
        return (
            f"{reason}: holding waypoint {i} against gravity needs {abs(static[i, j]):.4g} N m "
            f"(or N) at joint {j} ({_dof_names(model)[j]}), above its effort limit in use "
            f"{limits.torque[j]:.4g}; raise that effort limit (or lower TimingConfig.margin) or "
            "move the path where the gravity load is smaller"
        )
    return (
        f"{reason} although the gravity load is within the effort limits at every waypoint; "
        "check that the limits are consistent with the path, or give smoother waypoints"
    )


def _worst(ratios: dict[str, FloatArray]) -> str:
    """'the acceleration limit of joint 2 by 1.3 %': the largest excess among ``ratios``."""
    name = max(ratios, key=lambda k: float(ratios[k].max()))
    ratio = ratios[name]
    where = "" if name == "tcp_speed" else f" of joint {int(np.argmax(ratio))}"
    return f"the {name} limit{where} by {100.0 * (float(ratio.max()) - 1.0):.2g} %"


def path_parameter(T_waypoints: FloatArray, rotation_length: float) -> FloatArray:
    """The path parameter s of :func:`time_optimal` at each waypoint.

    Args:
        T_waypoints: (n, 4, 4) TCP poses of the waypoints.
        rotation_length: weight l of the rotation [m/rad].

    Returns:
        (n,) s [m]: 0, then the running sum of sqrt(|dp|^2 + (l dtheta)^2) over neighbours.

    Raises:
        ProsipError: two neighbouring poses are the same (s would not increase).
    """
    translation = np.linalg.norm(np.diff(T_waypoints[:, :3, 3], axis=0), axis=1)
    rotations = Rotation.from_matrix(T_waypoints[:, :3, :3])
    turn = (rotations[:-1].inv() * rotations[1:]).magnitude()
    step = np.hypot(translation, rotation_length * turn)
    if not np.all(step > 0.0):
        i = int(np.argmin(step > 0.0))
        raise ProsipError(
            f"waypoints {i} and {i + 1} put the TCP at the same pose, so the path parameter "
            "(the TCP's arc length) does not advance; drop repeated waypoints"
        )
    return np.concatenate([[0.0], np.cumsum(step)])


def _gridpoints(s_waypoints: FloatArray, subdivisions: int) -> FloatArray:
    """The waypoints' parameters with ``subdivisions - 1`` evenly spaced ones in each interval."""
    fractions = np.arange(subdivisions) / subdivisions
    inner = s_waypoints[:-1, None] + np.diff(s_waypoints)[:, None] * fractions
    return np.concatenate([inner.ravel(), s_waypoints[-1:]])


def _tcp_poses(model: pin.Model, data: pin.Data, frame_id: int, q: FloatArray) -> FloatArray:
    """(m, 4, 4) pose of the TCP frame in the model's world (the robot base R) at each q."""
    poses = np.empty((len(q), 4, 4))
    for k, q_ in enumerate(q):
        pin.framesForwardKinematics(model, data, q_)
        poses[k] = data.oMf[frame_id].homogeneous
    return poses


def _tcp_speeds(
    model: pin.Model, data: pin.Data, frame_id: int, q: FloatArray, qd: FloatArray
) -> FloatArray:
    """(m,) |J_v(q) qd|: the TCP's translational speed at each (m, dof) state [m/s]."""
    return np.array(
        [
            np.linalg.norm(
                pin.computeFrameJacobian(model, data, q_, frame_id, pin.LOCAL_WORLD_ALIGNED)[:3]
                @ qd_
            )
            for q_, qd_ in zip(q, qd, strict=True)
        ]
    )


def _inverse_dynamics(
    model: pin.Model, data: pin.Data, q: FloatArray, qd: FloatArray, qdd: FloatArray
) -> FloatArray:
    """(m, dof) pin.rnea at each of the (m, dof) states."""
    return np.array(
        [pin.rnea(model, data, *state) for state in zip(q, qd, qdd, strict=True)]
    ).reshape(q.shape)


def _dof_names(model: pin.Model) -> list[str]:
    """The name of the joint each velocity coordinate belongs to."""
    return [model.names[k] for k in range(1, model.njoints) for _ in range(model.joints[k].nv)]


def _frame_id(model: pin.Model, tcp_frame: str) -> int:
    if not model.existFrame(tcp_frame):
        names = ", ".join(frame.name for frame in model.frames)
        raise ConfigError(f"the model has no frame {tcp_frame!r}; its frames: {names}")
    if model.nq != model.nv:
        raise ConfigError(
            f"the model has nq = {model.nq} != nv = {model.nv}; only joints with one coordinate "
            "per degree of freedom (revolute, prismatic) are supported"
        )
    return int(model.getFrameId(tcp_frame))


def _waypoints(model: pin.Model, q: ArrayLike) -> FloatArray:
    q = np.asarray(q, dtype=float)
    if q.ndim != 2 or q.shape[1] != model.nq or q.shape[0] < 2:
        raise ProsipError(f"waypoints have shape {q.shape}; expected (n >= 2, {model.nq})")
    bad = ~np.isfinite(q).all(axis=1)
    if bad.any():
        raise ProsipError(f"waypoint {int(np.argmax(bad))} is not finite; all must be finite")
    return q


def _limits(
    model: pin.Model,
    velocity: ArrayLike,
    acceleration: ArrayLike,
    effort: ArrayLike,
    tcp_speed: float,
) -> _Limits:
    """The limits, checked: one finite positive value a joint, and a positive TCP speed."""
    arrays = []
    for name, values in (
        ("velocity", velocity),
        ("acceleration", acceleration),
        ("effort", effort),
    ):
        limit = np.asarray(values, dtype=float)
        if limit.shape != (model.nv,) or not (np.isfinite(limit).all() and (limit > 0).all()):
            raise ConfigError(
                f"{name} limits are {limit.tolist()}; expected {model.nv} finite values > 0, "
                "one a joint"
            )
        arrays.append(limit)
    if not (math.isfinite(tcp_speed) and tcp_speed > 0):
        raise ConfigError(f"tcp_speed is {tcp_speed} m/s; it must be finite and > 0")
    return _Limits(arrays[0], arrays[1], arrays[2], tcp_speed)
