"""Planning a generated surface motion for the platform: TCP poses in R with an approach and a
retreat, inverse kinematics along them, and the time-optimal timing at the control rate."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from prosip.errors import ConfigError, ReachError
from prosip.geometry.rotations import angle_between_matrices
from prosip.robot.ik import IKConfig, IKProblem, solve_path
from prosip.robot.kinematics import pinocchio_model
from prosip.robot.limits import limit_report
from prosip.robot.path_parameter import path_parameter
from prosip.robot.platform import TCP_FRAME, Platform
from prosip.robot.smoothing import following_axes, smoothed_rotations
from prosip.robot.timing import TimingConfig, time_optimal
from prosip.robot.trajectory import APPROACH, PATH, RETREAT, Trajectory
from prosip.settings import Settings, setting

__all__ = [
    "Plan",
    "PlanConfig",
    "plan_limit_ratios",
    "plan_motion",
    "with_approach",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class PlanConfig(Settings):
    """How a surface motion becomes a robot trajectory.

    Attributes:
        tcp_speed: limit of the TCP speed [m/s]; None: the caller's process speed (the
            workflow takes the median speed of the demonstrations).
        clearance: the TCP comes down onto the first path point, and leaves the last one,
            along the tool z from this far away [m].
        spacing: of the approach and retreat poses [m].
        rate_hz: control rate of the trajectory [Hz].
        margin: fraction taken off every limit before timing (0: plan at the limits).
        max_joint_jump: largest change of a joint between neighbouring poses [rad, m]: more is
            a jump to another IK branch. Round a tight corner the tool turns by up to 0.08 rad
            per 1 mm point, so the bound lies above that and below a branch flip (~1 rad).
        rotation_smoothing: the tool's rotation is smoothed along the path over this arc
            length (Gaussian sigma) before the IK [m]; 0 keeps it as generated
            (:mod:`prosip.robot.smoothing` says why).
        axes_smoothing: the linear axes follow the TCP path smoothed over this arc length
            (Gaussian sigma) and the arm takes the rest [m]; 0 lets the IK move every joint.
    """

    tcp_speed: float | None = setting(
        None,
        low=0,
        low_open=True,
        doc="TCP speed limit [m/s]; null: the median speed of the demonstrations",
    )
    clearance: float = setting(0.02, low=0, doc="approach and retreat along the tool axis [m]")
    spacing: float = setting(
        0.001, low=0.0001, high=0.01, doc="spacing of the approach and retreat poses [m]"
    )
    rate_hz: float = setting(
        500.0, low=10.0, high=10000.0, doc="control rate of the trajectories [Hz]"
    )
    margin: float = setting(
        0.0, low=0, high=1, high_open=True, doc="fraction taken off every limit before timing [-]"
    )
    max_joint_jump: float = setting(
        0.25,
        low=0,
        low_open=True,
        doc=(
            "largest joint change between neighbouring poses before it counts as an IK branch jump"
            " [rad, m]"
        ),
    )
    rotation_smoothing: float = setting(
        0.005,
        low=0,
        doc=(
            "the tool's rotation is smoothed along the path over this arc length (Gaussian "
            "sigma) before the IK; 0: as generated [m]"
        ),
    )
    axes_smoothing: float = setting(
        0.1,
        low=0,
        doc=(
            "the linear axes follow the TCP path smoothed over this arc length (Gaussian "
            "sigma), the arm takes the rest; 0: the IK moves every joint [m]"
        ),
    )


@dataclass(frozen=True)
class Plan:
    """A planned trajectory and where each of its samples is on the surface path.

    Attributes:
        trajectory: the timed joint trajectory at the control rate.
        segment: (m,) :data:`APPROACH`, :data:`PATH` or :data:`RETREAT` of each sample.
        path_point: (m,) fractional index of each sample along the n path points (0 .. n - 1;
            clipped to the first and last point outside the path segment).
        waypoints: (k, 9) the IK solutions the trajectory runs through [m, rad].
        rotation_change: largest angle between a path pose's rotation as given and as
            planned, after the smoothing [rad].
        axes_followed: whether the linear axes follow the smoothed TCP path (False: the IK
            moved every joint, as asked or because the arm could not reach a pose with the
            axes held on it; ``axes_note`` says which).
        axes_note: why the axes were left free, or "".
    """

    trajectory: Trajectory
    segment: NDArray[np.int64]
    path_point: FloatArray
    waypoints: FloatArray
    rotation_change: float = 0.0
    axes_followed: bool = False
    axes_note: str = ""


def with_approach(
    T_robot_tcp: FloatArray, clearance: float, spacing: float
) -> tuple[FloatArray, NDArray[np.int64]]:
    """The path's TCP poses (n, 4, 4) with straight approach and retreat poses along -tool z.

    Returns:
        poses (m, 4, 4) and the segment (m,) of each, m = n + 2 ceil(clearance / spacing).
    """
    steps = math.ceil(clearance / spacing)
    heights = clearance * np.arange(steps, 0, -1) / max(steps, 1)
    approach = _lifted(T_robot_tcp[0], heights)
    retreat = _lifted(T_robot_tcp[-1], heights[::-1])
    segment = np.repeat([APPROACH, PATH, RETREAT], [steps, len(T_robot_tcp), steps])
    return np.concatenate([approach, T_robot_tcp, retreat]), segment


def plan_motion(
    platform: Platform,
    T_robot_tcp: FloatArray,
    config: PlanConfig,
    progress: Callable[[int, int], None] | None = None,
) -> Plan:
    """IK and timing of a path of TCP poses (n, 4, 4) in R, at most ``config.tcp_speed``.

    The tool's rotation is smoothed first (``config.rotation_smoothing``). The first pose is
    solved from the platform's neutral configuration, every later one from its predecessor,
    with the null space pulled towards the neutral configuration. With
    ``config.axes_smoothing``, the path is then solved again with the linear axes held on the
    TCP path smoothed (:func:`~prosip.robot.smoothing.following_axes`); where the arm cannot
    reach a pose that way, the first solution stands and the plan says why.
    ``progress(done, total)`` is called after each pose's IK.

    Raises:
        ConfigError: ``config.tcp_speed`` is not set, or the poses are not (n >= 1, 4, 4).
        ReachError: a pose is out of reach or the joints would jump; the message names the
            index (of the approach, path and retreat poses together) and the pose.
        TimingError: no timing within the limits exists.
    """
    if config.tcp_speed is None:
        raise ConfigError("no TCP speed limit: set tcp_speed (e.g. the demonstrations' speed)")
    if T_robot_tcp.ndim != 3 or T_robot_tcp.shape[1:] != (4, 4) or len(T_robot_tcp) == 0:
        raise ConfigError(f"T_robot_tcp has shape {T_robot_tcp.shape}; expected (n, 4, 4), n >= 1")
    planned = smoothed_rotations(T_robot_tcp, config.rotation_smoothing)
    poses, segment = with_approach(planned, config.clearance, config.spacing)
    model = pinocchio_model(platform)
    limits = platform.limits
    problem = IKProblem(
        model,
        TCP_FRAME,
        limits.lower,
        limits.upper,
        platform.neutral,
        IKConfig(max_joint_jump=config.max_joint_jump),
    )
    n, passes = len(T_robot_tcp), 2 if config.axes_smoothing > 0 else 1
    q = _solved(problem, poses, segment, n, _pass_progress(progress, 0, passes, len(poses)))
    followed, note = False, "the IK moves every joint (axes_smoothing 0)"
    if passes == 2:
        report = _pass_progress(progress, 1, passes, len(poses))
        held = _held_axes(platform, problem, poses, q, config.axes_smoothing)
        try:
            q = _solved(problem, poses, segment, n, report, held)
            followed, note = True, ""
        except ReachError as error:
            note = f"the axes move freely: held on the smoothed TCP path, {error.message}"
    timing = TimingConfig(tcp_speed=config.tcp_speed, rate_hz=config.rate_hz, margin=config.margin)
    trajectory = time_optimal(
        model, TCP_FRAME, q, limits.velocity, limits.acceleration, limits.effort, timing
    )
    s_waypoints = path_parameter(poses, timing.rotation_length)
    index = np.interp(trajectory.s, s_waypoints, np.arange(len(poses), dtype=float))
    start = int(np.argmax(segment == PATH))
    last = start + len(T_robot_tcp) - 1
    path_point = np.clip(index - start, 0.0, len(T_robot_tcp) - 1.0)
    # a tolerance on the spline parameter, so that the path's own ends count as on the path
    slack = 1e-9 * len(poses)
    sample_segment = np.where(
        index < start - slack, APPROACH, np.where(index > last + slack, RETREAT, PATH)
    )
    change = float(angle_between_matrices(T_robot_tcp[:, :3, :3], planned[:, :3, :3]).max())
    return Plan(trajectory, sample_segment, path_point, q, change, followed, note)


def _solved(
    problem: IKProblem,
    poses: FloatArray,
    segment: NDArray[np.int64],
    n: int,
    report: Callable[[int], None] | None,
    held: FloatArray | None = None,
) -> FloatArray:
    """:func:`solve_path` of the poses (approach, n path points, retreat) from the neutral
    configuration, its ReachError naming which part of the motion a pose index is."""
    try:
        return solve_path(problem, poses, problem.q_posture, report, held)
    except ReachError as error:
        start = int(np.argmax(segment == PATH))
        raise ReachError(
            f"{error.message} (poses 0-{start - 1} approach the path, {start}-{start + n - 1} "
            f"are its points 0-{n - 1}, the rest retreat)"
        ) from error


def _held_axes(
    platform: Platform, problem: IKProblem, poses: FloatArray, q: FloatArray, sigma: float
) -> FloatArray:
    """(m, dof) the linear axes held on the smoothed TCP path within their limits, NaN for
    the arm's joints (free)."""
    axes = np.array([i for i, j in enumerate(platform.moving) if j.kind == "prismatic"])
    target = following_axes(problem.model, problem.frame_id, poses, q, axes, sigma)
    held = np.full_like(q, np.nan)
    held[:, axes] = np.clip(target, problem.lower[axes], problem.upper[axes])
    return held


def _pass_progress(
    progress: Callable[[int, int], None] | None, k: int, passes: int, m: int
) -> Callable[[int], None] | None:
    """The progress of IK pass k (of ``passes`` over m poses each) as ``progress(done, total)``
    over all of them."""
    if progress is None:
        return None
    callback = progress
    return lambda done: callback(k * m + done, passes * m)


def plan_limit_ratios(
    platform: Platform, trajectory: Trajectory, tcp_speed: float
) -> dict[str, float]:
    """Peak |value| / limit of a trajectory of ``platform``, at and between its samples.

    :func:`~prosip.robot.limits.limit_report` with the platform's joint limits and the TCP
    speed limit ``tcp_speed`` [m/s]: ``{"velocity", "acceleration", "torque", "tcp_speed"}``,
    <= 1 within the limits.
    """
    limits = platform.limits
    return limit_report(
        trajectory,
        pinocchio_model(platform),
        TCP_FRAME,
        limits.velocity,
        limits.acceleration,
        limits.effort,
        tcp_speed,
    )


def _lifted(T: FloatArray, heights: FloatArray) -> FloatArray:
    """Copies (k, 4, 4) of a pose moved back along its own z axis by each height [m]."""
    lifted = np.repeat(T[None], len(heights), axis=0)
    lifted[:, :3, 3] -= heights[:, None] * T[:3, 2]
    return lifted
