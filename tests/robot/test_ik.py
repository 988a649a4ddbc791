"""IK of one pose and along paths: accuracy, limits, posture, continuity and reported failures.

The redundant chain is built here, not taken from prosip.robot.platform: two prismatic axes
(x, y, +-1 m) carrying a KUKA LBR iiwa 14 (ROBOT.md's table) with a tool 0.1 m past the flange.
"""

from __future__ import annotations

import re
from dataclasses import replace

import numpy as np
import pinocchio as pin
import pytest
from numpy.typing import NDArray

from prosip.errors import ConfigError, ProsipError, ReachError
from prosip.robot.ik import IKConfig, IKProblem, solve_path, solve_pose

FloatArray = NDArray[np.float64]

# origin xyz [m], origin rpy [rad], range [deg] of the iiwa joints (ROBOT.md)
IIWA = (
    ((0, 0, 0.1575), (0, 0, 0), 170),
    ((0, 0, 0.2025), (np.pi / 2, 0, np.pi), 120),
    ((0, 0.2045, 0), (np.pi / 2, 0, np.pi), 170),
    ((0, 0, 0.2155), (np.pi / 2, 0, 0), 120),
    ((0, 0.1845, 0), (-np.pi / 2, np.pi, 0), 170),
    ((0, 0, 0.2155), (np.pi / 2, 0, 0), 120),
    ((0, 0.081, 0), (-np.pi / 2, np.pi, 0), 175),
)
TCP = "tcp"
SAMPLE_TCP = "effector_body"
# a bent, non-singular arm with the gantry centred
NEUTRAL = np.array([0.0, 0.0, 0.0, 0.5, 0.0, -1.2, 0.0, 0.8, 0.0])
CONFIG = IKConfig()


def _joint(
    name: str,
    kind: str,
    parent: str,
    child: str,
    xyz: tuple[float, ...] = (0, 0, 0),
    rpy: tuple[float, ...] = (0, 0, 0),
    axis: tuple[float, ...] = (0, 0, 1),
    limit: float | None = None,
) -> str:
    def text(v: tuple[float, ...]) -> str:
        return " ".join(f"{x:.17g}" for x in v)

    bound = (
        ""
        if limit is None
        else f'<limit lower="{-limit}" upper="{limit}" effort="1" velocity="1"/>'
    )
    return (
        f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
        f'<origin xyz="{text(xyz)}" rpy="{text(rpy)}"/><axis xyz="{text(axis)}"/>{bound}</joint>'
    )


def _gantry_iiwa() -> pin.Model:
    """The 9-DoF test chain: axis x, axis y, iiwa joints 1-7, tool frame 'tcp'."""
    links = ["base", "carriage_x", "carriage_y", *(f"link_{k}" for k in range(8)), TCP]
    joints = [
        _joint("axis_x", "prismatic", "base", "carriage_x", axis=(1, 0, 0), limit=1.0),
        _joint("axis_y", "prismatic", "carriage_x", "carriage_y", axis=(0, 1, 0), limit=1.0),
        _joint("arm_mount", "fixed", "carriage_y", "link_0"),
    ]
    for k, (xyz, rpy, degrees) in enumerate(IIWA):
        joints.append(
            _joint(
                f"joint_{k + 1}",
                "revolute",
                f"link_{k}",
                f"link_{k + 1}",
                xyz,
                rpy,
                limit=float(np.radians(degrees)),
            )
        )
    joints.append(_joint("tool", "fixed", "link_7", TCP, (0, 0, 0.045 + 0.1)))
    urdf = "".join(
        ['<robot name="gantry_iiwa">', *(f'<link name="{link}"/>' for link in links), *joints]
    )
    return pin.buildModelFromXML(urdf + "</robot>")


@pytest.fixture(scope="module")
def gantry() -> pin.Model:
    return _gantry_iiwa()


@pytest.fixture(scope="module")
def sample() -> pin.Model:
    return pin.buildSampleModelManipulator()


def _limits(model: pin.Model) -> tuple[FloatArray, FloatArray]:
    return model.lowerPositionLimit.copy(), model.upperPositionLimit.copy()


def _fk(model: pin.Model, frame: str, q: FloatArray) -> FloatArray:
    """(4, 4) pose of the frame at q: (dof,), or (n, 4, 4) at q: (n, dof)."""
    data = model.createData()
    frame_id = model.getFrameId(frame)
    poses = []
    for q_i in np.atleast_2d(q):
        pin.framesForwardKinematics(model, data, q_i)
        poses.append(data.oMf[frame_id].homogeneous.copy())
    return np.stack(poses) if np.ndim(q) == 2 else poses[0]


def _pose_errors(model: pin.Model, frame: str, q: FloatArray, T: FloatArray) -> FloatArray:
    """(n, 2) position [m] and rotation [rad] errors of the frame at q: (n, dof) to T (n, 4, 4)."""
    reached = _fk(model, frame, np.atleast_2d(q)).reshape(-1, 4, 4)
    T = T.reshape(-1, 4, 4)
    position = np.linalg.norm(reached[:, :3, 3] - T[:, :3, 3], axis=1)
    rotation = [
        np.linalg.norm(pin.log3(R.T @ R_target))
        for R, R_target in zip(reached[:, :3, :3], T[:, :3, :3], strict=True)
    ]
    return np.column_stack([position, rotation])


def _smooth_curve(n: int) -> FloatArray:
    """(n, 9) the first n of 400 samples of a smooth joint curve from NEUTRAL, out and back;
    its TCP steps are 0.1-3.7 mm."""
    amplitude = np.array([0.3, -0.2, 0.4, 0.2, -0.3, 0.3, 0.5, -0.4, 0.6])
    return NEUTRAL + amplitude * np.sin(np.pi * np.linspace(0.0, 1.0, 400))[:n, None]


def test_random_reachable_poses_of_the_redundant_chain_are_reached_from_a_neutral_start(
    gantry: pin.Model,
) -> None:
    lower, upper = _limits(gantry)
    rng = np.random.default_rng(11)
    targets = _fk(gantry, TCP, rng.uniform(lower, upper, (120, gantry.nq)))
    problem = IKProblem(gantry, TCP, lower, upper, NEUTRAL, CONFIG)
    without_restarts = IKProblem(gantry, TCP, lower, upper, NEUTRAL, replace(CONFIG, restarts=0))
    solutions, needed_restarts = [], 0
    for T in targets:
        try:
            q = solve_pose(without_restarts, T, NEUTRAL)
        except ReachError:
            needed_restarts += 1
            q = solve_pose(problem, T, NEUTRAL)
        solutions.append(q)
    q = np.array(solutions)
    errors = _pose_errors(gantry, TCP, q, targets)
    assert errors[:, 0].max() < 1e-6
    assert errors[:, 1].max() < 1e-5
    assert ((q >= lower) & (q <= upper)).all()
    # measured: 1 of these 120 needs a restart
    assert needed_restarts <= 3


def test_random_reachable_poses_of_the_six_dof_sample_manipulator_are_reached(
    sample: pin.Model,
) -> None:
    lower, upper = _limits(sample)
    rng = np.random.default_rng(12)
    targets = _fk(sample, SAMPLE_TCP, rng.uniform(lower, upper, (30, sample.nq)))
    start = np.array([0.0, 0.5, -1.0, 0.0, 0.5, 0.0])
    problem = IKProblem(sample, SAMPLE_TCP, lower, upper, start, CONFIG)
    q = np.array([solve_pose(problem, T, start) for T in targets])
    errors = _pose_errors(sample, SAMPLE_TCP, q, targets)
    assert errors[:, 0].max() < 1e-6
    assert errors[:, 1].max() < 1e-5
    assert ((q >= lower) & (q <= upper)).all()


def test_a_smooth_path_gives_a_continuous_solution_within_the_limits(gantry: pin.Model) -> None:
    lower, upper = _limits(gantry)
    curve = _smooth_curve(400)
    targets = _fk(gantry, TCP, curve)
    q = solve_path(IKProblem(gantry, TCP, lower, upper, NEUTRAL, CONFIG), targets, curve[0])
    assert q.shape == (400, 9)
    errors = _pose_errors(gantry, TCP, q, targets)
    assert errors[:, 0].max() < 1e-6
    assert errors[:, 1].max() < 1e-5
    assert ((q >= lower) & (q <= upper)).all()
    joint_steps = np.abs(np.diff(q, axis=0)).max(axis=1)
    pose_steps = np.linalg.norm(np.diff(targets[:, :3, 3], axis=0), axis=1)
    # no joint moves more than on the curve that made the poses (measured 3.6e-3 against
    # 4.7e-3), nor out of proportion to the TCP step (measured up to 1.35 rad/m); the 1e-4 is
    # the posture's settling tolerance, seen where the curve turns back and the step is 0
    assert joint_steps.max() <= np.abs(np.diff(curve, axis=0)).max()
    assert (joint_steps <= 2.0 * pose_steps + CONFIG.posture_tolerance).all()


def test_held_joints_stay_where_they_are_held_while_the_others_reach_the_path(
    gantry: pin.Model,
) -> None:
    lower, upper = _limits(gantry)
    curve = _smooth_curve(60)
    targets = _fk(gantry, TCP, curve)
    held = np.full_like(curve, np.nan)
    # the axes held on a slower line than the curve's own: the arm makes up the difference
    held[:, :2] = curve[:, :2] * 0.5 + 0.01
    problem = IKProblem(gantry, TCP, lower, upper, NEUTRAL, CONFIG)
    q = solve_path(problem, targets, curve[0], held=held)
    np.testing.assert_array_equal(q[:, :2], held[:, :2])
    errors = _pose_errors(gantry, TCP, q, targets)
    assert errors[:, 0].max() < 1e-6
    assert errors[:, 1].max() < 1e-5


def test_held_values_off_the_limits_or_of_the_wrong_shape_are_refused(gantry: pin.Model) -> None:
    lower, upper = _limits(gantry)
    curve = _smooth_curve(5)
    targets = _fk(gantry, TCP, curve)
    problem = IKProblem(gantry, TCP, lower, upper, NEUTRAL, CONFIG)
    beyond = np.full_like(curve, np.nan)
    beyond[:, 0] = upper[0] + 0.1
    for held in (beyond, np.full((4, 9), np.nan), np.full_like(curve, np.inf)):
        with pytest.raises(ConfigError, match="held joint values"):
            solve_path(problem, targets, curve[0], held=held)


def test_progress_is_told_the_number_of_points_solved(gantry: pin.Model) -> None:
    lower, upper = _limits(gantry)
    curve = _smooth_curve(7)
    told: list[int] = []
    problem = IKProblem(gantry, TCP, lower, upper, NEUTRAL, CONFIG)
    solve_path(problem, _fk(gantry, TCP, curve), curve[0], progress=told.append)
    assert told == [1, 2, 3, 4, 5, 6, 7]


def test_an_unreachable_pose_in_a_path_is_a_reach_error_naming_its_index(
    gantry: pin.Model,
) -> None:
    lower, upper = _limits(gantry)
    curve = _smooth_curve(6)
    targets = _fk(gantry, TCP, curve)
    targets[3, :3, 3] = [10.0, 0.0, 0.5]
    with pytest.raises(
        ReachError, match=r"path index 3: .*\(10000\.00, 0\.00, 500\.00\) mm"
    ) as caught:
        solve_path(IKProblem(gantry, TCP, lower, upper, NEUTRAL, CONFIG), targets, curve[0])
    assert "quaternion wxyz" in str(caught.value)
    assert isinstance(caught.value, ProsipError)


def test_an_unreachable_single_pose_is_a_reach_error_with_its_residual(gantry: pin.Model) -> None:
    lower, upper = _limits(gantry)
    T = _fk(gantry, TCP, NEUTRAL)
    T[:3, 3] = [0.0, 0.0, 5.0]
    with pytest.raises(ReachError, match=r"best residual (\S+) mm .* after 20 restarts") as caught:
        solve_pose(IKProblem(gantry, TCP, lower, upper, NEUTRAL, CONFIG), T, NEUTRAL)
    residual = re.search(r"best residual (\S+) mm", str(caught.value))
    assert residual is not None
    # the arm stretched upwards ends 1.406 m above the carriage: at least 3.594 m short
    assert float(residual.group(1)) >= 3594.0


def test_a_jump_between_neighbouring_points_is_a_reach_error_naming_the_index(
    gantry: pin.Model,
) -> None:
    lower, upper = _limits(gantry)
    curve = _smooth_curve(5)
    curve[3:] += 0.3
    with pytest.raises(
        ReachError, match=r"path index 3: joint '\w+' jumps by .* from path index 2"
    ):
        solve_path(
            IKProblem(gantry, TCP, lower, upper, NEUTRAL, CONFIG), _fk(gantry, TCP, curve), curve[0]
        )


def test_the_posture_moves_the_solution_in_the_null_space_towards_it(gantry: pin.Model) -> None:
    lower, upper = _limits(gantry)
    rng = np.random.default_rng(3)
    goal = NEUTRAL + np.array([0.1, -0.1, 0.2, 0.1, -0.2, 0.2, 0.3, -0.2, 0.1])
    T = _fk(gantry, TCP, goal)
    shift = rng.normal(0.0, 0.3, 9)
    posture_a, posture_b = goal + shift, goal - shift
    q_a = solve_pose(IKProblem(gantry, TCP, lower, upper, posture_a, CONFIG), T, NEUTRAL)
    q_b = solve_pose(IKProblem(gantry, TCP, lower, upper, posture_b, CONFIG), T, NEUTRAL)
    errors = _pose_errors(gantry, TCP, np.stack([q_a, q_b]), np.stack([T, T]))
    assert errors[:, 0].max() < 1e-6
    assert errors[:, 1].max() < 1e-5
    difference = q_a - q_b
    assert np.abs(difference).max() > 0.1
    data = gantry.createData()
    J_mid = pin.computeFrameJacobian(
        gantry, data, (q_a + q_b) / 2, gantry.getFrameId(TCP), pin.LOCAL_WORLD_ALIGNED
    )
    # same pose at both ends: the chord is a self-motion, J at its midpoint maps it to ~0
    assert np.linalg.norm(J_mid @ difference) < 0.02 * np.linalg.norm(difference)
    assert np.linalg.norm(q_a - posture_a) < np.linalg.norm(q_b - posture_a)
    assert np.linalg.norm(q_b - posture_b) < np.linalg.norm(q_a - posture_b)
    # and the posture has settled: no self-motion brings q_a closer to posture_a
    J_a = pin.computeFrameJacobian(
        gantry, data, q_a, gantry.getFrameId(TCP), pin.LOCAL_WORLD_ALIGNED
    )
    null = np.eye(9) - np.linalg.pinv(J_a) @ J_a
    assert np.abs(null @ (posture_a - q_a)).max() < 1e-3


def test_a_pose_reachable_only_beyond_a_joint_limit_is_reported_not_returned(
    sample: pin.Model,
) -> None:
    q_true = np.array([0.4, -0.6, 1.1, 0.3, -0.8, 0.5])
    T = _fk(sample, SAMPLE_TCP, q_true)
    # the other IK branches of this arm are > 0.3 rad away in some joint: only q_true fits
    lower, upper = q_true - 0.3, q_true + 0.3
    centre = (lower + upper) / 2
    q = solve_pose(IKProblem(sample, SAMPLE_TCP, lower, upper, centre, CONFIG), T, centre - 0.1)
    np.testing.assert_allclose(q, q_true, atol=1e-5)
    upper[2] = q_true[2] - 0.1
    with pytest.raises(ReachError, match=r"the pose: .* is not reached within the joint limits"):
        solve_pose(IKProblem(sample, SAMPLE_TCP, lower, upper, centre, CONFIG), T, centre - 0.1)


def test_joints_held_at_their_limits_still_reach_the_pose(gantry: pin.Model) -> None:
    goal = NEUTRAL + np.array([0.2, 0.1, 0.3, -0.2, 0.2, 0.3, -0.1, 0.2, 0.1])
    T = _fk(gantry, TCP, goal)
    lower, upper = goal - 0.2, goal + 0.2
    # a posture beyond every upper limit pushes each joint there until the pose stops it
    q = solve_pose(IKProblem(gantry, TCP, lower, upper, goal + 1.0, CONFIG), T, goal - 0.15)
    errors = _pose_errors(gantry, TCP, q, T)
    assert errors[0, 0] < 1e-6
    assert errors[0, 1] < 1e-5
    assert ((q >= lower) & (q <= upper)).all()
    # measured: joint_1 and joint_4 end at their upper limits (and joint_5 at its lower)
    assert np.sum(q == upper) >= 2


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"tcp_frame": "flange"}, "frame 'flange' is not in the model"),
        ({"q_start": np.zeros(8)}, r"q_start has shape \(8,\)"),
        ({"lower": np.full(9, 2.0)}, "joint 'axis_x' has lower limit 2 above its upper limit 1"),
        ({"upper": np.ones(3)}, r"joint limits have shapes \(9,\) and \(3,\); expected finite"),
        ({"T_robot_tcp": np.diag([2.0, 1.0, 1.0, 1.0])}, "not a finite rigid transform"),
        ({"T_robot_tcp": np.eye(3)}, r"T_robot_tcp has shape \(3, 3\)"),
    ],
)
def test_bad_input_is_a_config_error_saying_what_is_valid(
    gantry: pin.Model, change: dict[str, object], message: str
) -> None:
    lower, upper = _limits(gantry)
    target: dict[str, object] = {"T_robot_tcp": np.eye(4), "q_start": NEUTRAL}
    problem: dict[str, object] = {
        "model": gantry,
        "tcp_frame": TCP,
        "lower": lower,
        "upper": upper,
        "q_posture": NEUTRAL,
        "config": CONFIG,
    }
    for key, value in change.items():
        (target if key in target else problem)[key] = value
    with pytest.raises(ConfigError, match=message):
        solve_pose(IKProblem(**problem), **target)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    "setting", [{"damping": 0.0}, {"posture_gain": 1.5}, {"restarts": -1}, {"max_step": -0.1}]
)
def test_an_invalid_solver_setting_is_a_config_error(setting: dict[str, float]) -> None:
    with pytest.raises(ConfigError, match=f"IKConfig.{next(iter(setting))} is"):
        IKConfig(**setting)  # type: ignore[arg-type]


def test_a_path_pose_that_is_not_rigid_is_a_config_error_naming_its_index(
    gantry: pin.Model,
) -> None:
    lower, upper = _limits(gantry)
    targets = np.stack([np.eye(4)] * 4)
    targets[2, :3, :3] *= 1.01
    with pytest.raises(ConfigError, match=r"T_robot_tcp\[2\] is not a finite rigid transform"):
        solve_path(IKProblem(gantry, TCP, lower, upper, NEUTRAL, CONFIG), targets, NEUTRAL)
