"""Inverse kinematics of a (redundant) serial robot, for one TCP pose or along a path of them.

Damped least squares on the 6-D pose error in the robot base R: the position error and the
rotation vector ``log3(R_target R^T)``, with the frame Jacobian in LOCAL_WORLD_ALIGNED, which
maps joint velocities to exactly these two (origin velocity and angular velocity, both in R).
The damping shrinks with the error (Levenberg-Marquardt), so the last iterations are Newton
steps even near a singularity. A posture task pulls towards ``q_posture`` in the null space of
the pose task. Its projector ``N = I - J^+ J`` uses the exact pseudoinverse: the damped one
leaks the posture into the pose task and the solver stalls (ROBOT.md). A large posture step
also leaves the curved self-motion manifold; where that makes the pose error grow, the
posture step is halved, which ends the limit cycles it could otherwise lock the solver into.

Joint limits are hard. A joint sitting at a limit whose step would leave ``[lower, upper]`` is
locked for that step (its Jacobian column taken out), and every iterate is clipped into the
limits, so no returned joint value is outside them. A pose that is not reached to the
tolerances, or a path whose solution jumps between neighbouring points, is a ReachError.

An :class:`IKProblem` holds what stays fixed across poses (the model, its TCP frame, the joint
limits, the posture and the settings), checked once; :func:`solve_pose` and :func:`solve_path`
take it with the targets and the start.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from prosip.errors import ConfigError, ReachError
from prosip.geometry.rotations import quat_from_matrix
from prosip.settings import Settings, setting

__all__ = ["IKConfig", "IKProblem", "solve_path", "solve_pose"]

FloatArray = NDArray[np.float64]

# a step this small [rad or m] moves nothing any more: further iterations cannot help
_STALLED = 1e-12
# keeps the damped inverse finite at an exact singularity with zero error
_DAMPING_FLOOR = 1e-12


@dataclass(frozen=True)
class IKConfig(Settings):
    """Settings of the IK solver.

    Attributes:
        damping: factor w of the Levenberg-Marquardt damping lambda^2 = w |error|^2 + 1e-12
            [-]: strong far from the target, where it keeps steps near a singularity small,
            and vanishing at it, so that the last iterations converge fast even there
            (Sugihara 2011 takes w = 0.5).
        max_iterations: iterations of one descent, from one start.
        position_tolerance: a pose counts as reached within this position error [m].
        rotation_tolerance: ... and this rotation error [rad].
        posture_gain: fraction of the posture error (q_posture - q) taken per iteration [-];
            halved within a descent whenever the pose error grows while not yet reached.
        posture_tolerance: the posture task has settled when its null-space step is below this
            (max over joints) [rad or m]; the descent goes on until it has, or until
            ``max_iterations``, which still returns the reached pose.
        max_step: largest change of a joint in one iteration [rad or m].
        max_joint_jump: largest change of a joint between neighbouring path points [rad or m].
        restarts: further starts (q_posture, then random configurations within the limits) for
            a single pose or the first point of a path that the first start does not reach.
        seed: seed of the random restarts.
    """

    damping: float = setting(0.5, low=0, low_open=True)
    max_iterations: int = setting(200, low=1, high=100000)
    position_tolerance: float = setting(1e-7, low=0, low_open=True)
    rotation_tolerance: float = setting(1e-6, low=0, low_open=True)
    posture_gain: float = setting(0.5, low=0, high=1)
    posture_tolerance: float = setting(1e-4, low=0, low_open=True)
    max_step: float = setting(0.2, low=0, low_open=True)
    max_joint_jump: float = setting(0.05, low=0, low_open=True)
    restarts: int = setting(20, low=0, high=1000)
    seed: int = 0


@dataclass(frozen=True, eq=False)
class IKProblem:
    """The IK of one robot's TCP: model, frame, joint limits, posture and settings, checked once.

    Args:
        model: a Pinocchio model of 1-DoF joints (revolute, prismatic), dof = model.nq.
        tcp_frame: name of the TCP frame in ``model``.
        lower, upper: (dof,) joint limits [rad, m].
        q_posture: (dof,) posture the null space is pulled towards [rad, m].
        config: solver settings.

    Attributes:
        model, tcp_frame, config: as given.
        lower, upper, q_posture: (dof,) as given, as float arrays [rad, m].
        data: scratch data of ``model``, overwritten by every solve.
        frame_id: the TCP frame's index in ``model.frames``.

    Raises:
        ConfigError: the model has a joint that is not 1-DoF, the frame is unknown, or an
            array has the wrong shape or values.
    """

    model: pin.Model
    tcp_frame: str
    lower: FloatArray
    upper: FloatArray
    q_posture: FloatArray
    config: IKConfig = IKConfig()
    data: pin.Data = field(init=False, repr=False)
    frame_id: int = field(init=False)

    def __post_init__(self) -> None:
        _check_model(self.model, self.tcp_frame)
        lower, upper = _joint_limits(self.model, self.lower, self.upper)
        # copies: the problem owns its arrays, whatever the caller does with them later
        posture = _vector(self.q_posture, self.model.nq, "q_posture").copy()
        # frozen: the checked values replace the given ones once, here
        for name, value in (
            ("lower", lower),
            ("upper", upper),
            ("q_posture", posture),
            ("data", self.model.createData()),
            ("frame_id", self.model.getFrameId(self.tcp_frame)),
        ):
            object.__setattr__(self, name, value)


def solve_pose(problem: IKProblem, T_robot_tcp: ArrayLike, q_start: ArrayLike) -> FloatArray:
    """Joint values that put the TCP at one pose, from ``q_start`` (with restarts if needed).

    Args:
        problem: the robot, its TCP frame, limits, posture and solver settings.
        T_robot_tcp: (4, 4) target pose of the TCP in the model's base frame R [m].
        q_start: (dof,) first guess [rad, m]; clipped into the limits.

    Returns:
        (dof,) joint values within ``[lower, upper]`` that reach the pose to the tolerances.

    Raises:
        ReachError: no start reaches the pose within the limits.
        ConfigError: an array has the wrong shape or values.
    """
    T = _poses(T_robot_tcp, 2)
    config = problem.config
    rng = np.random.default_rng(config.seed)
    q = _vector(q_start, problem.model.nq, "q_start")
    return _solve(problem, T, q, rng, config.restarts, "the pose", (problem.lower, problem.upper))


def solve_path(
    problem: IKProblem,
    T_robot_tcp: ArrayLike,
    q_start: ArrayLike,
    progress: Callable[[int], None] | None = None,
    held: ArrayLike | None = None,
) -> FloatArray:
    """Joint values along a path of TCP poses, each warm-started from the one before.

    Point 0 starts from ``q_start`` (with restarts if needed), point i from the solution of
    point i - 1 (no restarts: another start would land on another branch and jump).

    Args:
        problem: the robot, its TCP frame, limits, posture and solver settings.
        T_robot_tcp: (n, 4, 4) target poses of the TCP in the base frame R [m].
        q_start: (dof,) first guess for point 0 [rad, m].
        progress: called with the number of points solved so far after each point.
        held: (n, dof) the value a joint is held at for each point [rad, m], NaN where it is
            free: the other joints reach the pose. Held values must lie within the limits.

    Returns:
        (n, dof) joint values [rad, m], within the limits, every pose reached.

    Raises:
        ReachError: a point is not reached, or the solution changes by more than
            ``config.max_joint_jump`` between neighbouring points; the message names the index.
        ConfigError: an array has the wrong shape or values.
    """
    T = _poses(T_robot_tcp, 3)
    config = problem.config
    rng = np.random.default_rng(config.seed)
    q = np.empty((len(T), problem.model.nq))
    previous = _vector(q_start, problem.model.nq, "q_start")
    lower, upper = _held_bounds(problem, held, len(T))
    for i, T_i in enumerate(T):
        restarts = config.restarts if i == 0 else 0
        bounds = (lower[i], upper[i])
        q[i] = _solve(problem, T_i, previous, rng, restarts, f"path index {i}", bounds)
        if i > 0:
            _check_jump(problem, q[i - 1], q[i], T_i, i)
        previous = q[i]
        if progress is not None:
            progress(i + 1)
    return q


def _solve(
    problem: IKProblem,
    T: FloatArray,
    q_start: FloatArray,
    rng: np.random.Generator,
    restarts: int,
    where: str,
    bounds: tuple[FloatArray, FloatArray],
) -> FloatArray:
    """Joint values reaching pose T (4, 4) within ``bounds`` (lower, upper), each (dof,):
    descents from q_start, then q_posture, then random starts."""
    randoms = (rng.uniform(*bounds) for _ in range(restarts))
    residuals = []
    starts = itertools.chain([q_start, problem.q_posture], randoms)
    for start in itertools.islice(starts, restarts + 1):
        q, residual = _descend(problem, T, start, bounds)
        if _reached(residual, problem.config):
            return q
        residuals.append(residual)
    best = min(residuals, key=sum)
    raise ReachError(_unreached_message(problem.config, T, best, restarts, where))


def _descend(
    problem: IKProblem, T: FloatArray, q_start: FloatArray, bounds: tuple[FloatArray, FloatArray]
) -> tuple[FloatArray, tuple[float, float]]:
    """Damped least squares from q_start within ``bounds``: (dof,) final joint values and their
    residual. A joint whose bounds coincide is held there."""
    config = problem.config
    lower, upper = bounds
    q = np.clip(q_start, lower, upper)
    posture_step, posture_scale, previous = np.inf, 1.0, np.inf
    for _ in range(config.max_iterations):
        error, J = _error_and_jacobian(problem, q, T)
        residual = _residual(error)
        if _reached(residual, config):
            if posture_step <= config.posture_tolerance:
                return q, residual
        elif sum(residual) > previous:
            # the posture step's drift off the self-motion manifold outran the pose task
            posture_scale /= 2
        previous = sum(residual)
        step, posture_step = _step(problem, q, error, J, posture_scale, bounds)
        q_next = np.clip(q + step, lower, upper)
        if np.max(np.abs(q_next - q)) < _STALLED:
            return q, residual
        q = q_next
    return q, _residual(_error_and_jacobian(problem, q, T)[0])


def _error_and_jacobian(
    problem: IKProblem, q: FloatArray, T: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """(6,) pose error (position [m], rotation vector [rad], in R) of q and (6, dof) Jacobian."""
    # computeFrameJacobian runs the forward kinematics and updates data.oMf on the way
    J = pin.computeFrameJacobian(
        problem.model, problem.data, q, problem.frame_id, pin.LOCAL_WORLD_ALIGNED
    )
    placement = problem.data.oMf[problem.frame_id]
    position_error = T[:3, 3] - placement.translation
    rotation_error = pin.log3(T[:3, :3] @ placement.rotation.T)
    return np.concatenate([position_error, rotation_error]), J


def _step(
    problem: IKProblem,
    q: FloatArray,
    error: FloatArray,
    J: FloatArray,
    posture_scale: float,
    bounds: tuple[FloatArray, FloatArray],
) -> tuple[FloatArray, float]:
    """(dof,) joint step [rad, m] and the size of its posture part (max over joints).

    Held joints (equal bounds) do not move. Joints at a bound that the step would push beyond
    are locked and the step solved again without them, until no locked joint is left pushing.
    """
    lower, upper = bounds
    free = lower < upper
    while True:
        step = np.zeros(len(q))
        task, posture = _free_step(problem, q, error, J, free, posture_scale)
        step[free] = task + posture
        step *= min(1.0, problem.config.max_step / max(float(np.max(np.abs(step))), _STALLED))
        pushing = ((q <= lower) & (step < 0)) | ((q >= upper) & (step > 0))
        if not pushing.any():
            posture_size = float(np.max(np.abs(posture))) if posture.size else 0.0
            return step, posture_size
        free &= ~pushing


def _free_step(
    problem: IKProblem,
    q: FloatArray,
    error: FloatArray,
    J: FloatArray,
    free: NDArray[np.bool_],
    posture_scale: float,
) -> tuple[FloatArray, FloatArray]:
    """Task step (damped) and posture step (exact null space) of the free joints."""
    if not free.any():
        return np.zeros(0), np.zeros(0)
    U, s, Vt = np.linalg.svd(J[:, free], full_matrices=False)
    damping = problem.config.damping * float(error @ error) + _DAMPING_FLOOR
    task = Vt.T @ (s / (s**2 + damping) * (U.T @ error))
    # the rank of the exact pseudoinverse, with numpy's pinv cut-off
    rank = int(np.sum(s > s[0] * max(J.shape) * np.finfo(float).eps))
    V_range = Vt[:rank]
    pull = posture_scale * problem.config.posture_gain * (problem.q_posture - q)[free]
    return task, pull - V_range.T @ (V_range @ pull)


def _held_bounds(
    problem: IKProblem, held: ArrayLike | None, n: int
) -> tuple[FloatArray, FloatArray]:
    """(n, dof) lower and upper bounds of each path point: the limits, closed to the held value
    where a joint is held; ConfigError for a held value of the wrong shape or off the limits."""
    lower = np.broadcast_to(problem.lower, (n, problem.model.nq))
    upper = np.broadcast_to(problem.upper, (n, problem.model.nq))
    if held is None:
        return lower, upper
    values = np.asarray(held, dtype=float)
    holding = ~np.isnan(values)
    if values.shape != lower.shape or not (
        np.isfinite(values[holding]).all()
        and ((values >= lower) & (values <= upper) | ~holding).all()
    ):
        raise ConfigError(
            f"held joint values have shape {values.shape} or values off the joint limits; "
            f"expected ({n}, {problem.model.nq}) within them, NaN where a joint is free"
        )
    return np.where(holding, values, lower), np.where(holding, values, upper)


def _residual(error: FloatArray) -> tuple[float, float]:
    """Position [m] and rotation [rad] norms of a (6,) pose error."""
    position, rotation = error[:3], error[3:]
    return math.sqrt(position @ position), math.sqrt(rotation @ rotation)


def _reached(residual: tuple[float, float], config: IKConfig) -> bool:
    """Whether a residual (position [m], rotation [rad]) is within both tolerances."""
    return residual[0] <= config.position_tolerance and residual[1] <= config.rotation_tolerance


def _check_jump(
    problem: IKProblem, q_before: FloatArray, q: FloatArray, T: FloatArray, i: int
) -> None:
    """Raise ReachError if q (dof,) differs from q_before by more than the allowed jump."""
    jumps = np.abs(q - q_before)
    j = int(np.argmax(jumps))
    if jumps[j] > problem.config.max_joint_jump:
        raise ReachError(
            f"path index {i}: joint '{problem.model.names[j + 1]}' jumps by {jumps[j]:.4g} "
            f"[rad or m] from path index {i - 1}, more than max_joint_jump "
            f"{problem.config.max_joint_jump:.4g}; {_pose_text(T)} is reached only on another "
            "IK branch (near a singularity, a joint limit or the workspace border), or the "
            "path points are too far apart"
        )


def _unreached_message(
    config: IKConfig, T: FloatArray, residual: tuple[float, float], restarts: int, where: str
) -> str:
    """What ReachError says about a pose T (4, 4) left with a residual (position, rotation)."""
    return (
        f"{where}: {_pose_text(T)} is not reached within the joint limits: best residual "
        f"{residual[0] * 1e3:.4g} mm and {residual[1]:.4g} rad "
        f"after {restarts} restarts, tolerance {config.position_tolerance * 1e3:.4g} mm and "
        f"{config.rotation_tolerance:.4g} rad; the pose is out of reach or needs a joint "
        "beyond its limits"
    )


def _pose_text(T: FloatArray) -> str:
    """A TCP pose (4, 4) as text: position in mm, quaternion wxyz."""
    position = ", ".join(f"{x * 1e3:.2f}" for x in T[:3, 3])
    quaternion = ", ".join(f"{x:.4f}" for x in quat_from_matrix(T[:3, :3]))
    return f"the TCP pose at ({position}) mm, quaternion wxyz ({quaternion}),"


def _check_model(model: pin.Model, frame: str) -> None:
    """ConfigError unless every joint of ``model`` is 1-DoF and it has the frame ``frame``."""
    if not (model.nq == model.nv == model.njoints - 1):
        raise ConfigError(
            f"the model has nq = {model.nq}, nv = {model.nv} and {model.njoints - 1} joints; "
            "the IK takes only 1-DoF joints (revolute or prismatic), nq = nv = joints"
        )
    if not model.existFrame(frame):
        names = ", ".join(f.name for f in model.frames)
        raise ConfigError(f"frame '{frame}' is not in the model; its frames are: {names}")


def _joint_limits(
    model: pin.Model, lower: ArrayLike, upper: ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """Copies of the (dof,) limits [rad, m], checked to be finite and ordered, or ConfigError."""
    low, high = np.array(lower, dtype=float), np.array(upper, dtype=float)
    finite = np.isfinite(low).all() and np.isfinite(high).all()
    if not (low.shape == high.shape == (model.nq,) and finite):
        raise ConfigError(
            f"joint limits have shapes {low.shape} and {high.shape}; expected finite ({model.nq},)"
        )
    if (low > high).any():
        j = int(np.argmax(low > high))
        raise ConfigError(
            f"joint '{model.names[j + 1]}' has lower limit {low[j]:.6g} above its upper "
            f"limit {high[j]:.6g}"
        )
    return low, high


def _vector(values: ArrayLike, dof: int, name: str) -> FloatArray:
    """A (dof,) finite joint vector, or ConfigError."""
    q = np.asarray(values, dtype=float)
    if q.shape != (dof,) or not np.isfinite(q).all():
        raise ConfigError(
            f"{name} has shape {q.shape} or non-finite values; expected finite ({dof},) [rad, m]"
        )
    return q


def _poses(T: ArrayLike, ndim: int) -> FloatArray:
    """Target poses, (4, 4) for ndim 2 or (n, 4, 4) for ndim 3, checked to be rigid, or
    ConfigError."""
    poses = np.asarray(T, dtype=float)
    if poses.ndim != ndim or poses.shape[-2:] != (4, 4) or poses.size == 0:
        expected = "(4, 4)" if ndim == 2 else "(n, 4, 4), n >= 1"
        raise ConfigError(f"T_robot_tcp has shape {poses.shape}; expected {expected}")
    R = poses[..., :3, :3]
    off = np.abs(np.swapaxes(R, -1, -2) @ R - np.eye(3)).max(axis=(-2, -1))
    rigid = np.isfinite(poses).all(axis=(-2, -1)) & (off <= 1e-6) & (np.linalg.det(R) > 0)
    if not rigid.all():
        where = "T_robot_tcp" if ndim == 2 else f"T_robot_tcp[{int(np.argmin(rigid))}]"
        raise ConfigError(
            f"{where} is not a finite rigid transform: its rotation part must be orthonormal "
            "(to 1e-6) with determinant +1"
        )
    return poses
