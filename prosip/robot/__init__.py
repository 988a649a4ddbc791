"""The 9-DoF platform: two linear axes carrying a KUKA LBR iiwa 14 R820 with a sponge holder.

Modules: ``platform`` (the one description: links, joints, frames, limits, neutral posture),
``urdf`` (the description as URDF, for Pinocchio), ``mjcf`` (the description as MJCF, for
MuJoCo), ``kinematics`` (the Pinocchio model and the tcp pose), ``ik`` (inverse kinematics
along a path), ``timing`` (time-optimal parametrization with TOPP-RA, the entry point) and its
parts: ``trajectory`` (the timed trajectory), ``path_parameter`` (s, the TCP's arc length),
``chain`` (TCP poses, speeds and torques at many states), ``toppra_problem`` (the TOPP-RA
solve and the TCP speed constraint), ``sampling`` (at the control rate), ``between_samples``
and ``limits`` (the limits, checked at and between the samples), ``shrink`` and ``slowdown``
(the two retries that bring a solution within the limits); ``planning`` (a surface motion to a
trajectory: approach, IK, timing) and ``table`` (the trajectory table and back).
"""

from prosip.robot.ik import IKConfig, IKProblem, solve_path, solve_pose
from prosip.robot.kinematics import TCP_FRAME, frame_pose, pinocchio_model, tcp_pose
from prosip.robot.limits import limit_report
from prosip.robot.mjcf import SPONGE_SLIDE, mjcf_from_platform
from prosip.robot.planning import Plan, PlanConfig, plan_limit_ratios, plan_motion
from prosip.robot.platform import (
    FLANGE_FRAME,
    JointLimits,
    Platform,
    PlatformConfig,
    build_platform,
)
from prosip.robot.table import table_from_plan, trajectory_from_table
from prosip.robot.timing import TimingConfig, time_optimal
from prosip.robot.trajectory import Trajectory
from prosip.robot.urdf import urdf_from_platform

__all__ = [
    "FLANGE_FRAME",
    "SPONGE_SLIDE",
    "TCP_FRAME",
    "IKConfig",
    "IKProblem",
    "JointLimits",
    "Plan",
    "PlanConfig",
    "Platform",
    "PlatformConfig",
    "TimingConfig",
    "Trajectory",
    "build_platform",
    "frame_pose",
    "limit_report",
    "mjcf_from_platform",
    "pinocchio_model",
    "plan_limit_ratios",
    "plan_motion",
    "solve_path",
    "solve_pose",
    "table_from_plan",
    "tcp_pose",
    "time_optimal",
    "trajectory_from_table",
    "urdf_from_platform",
]
