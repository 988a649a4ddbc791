"""The 9-DoF platform: two linear axes carrying a KUKA LBR iiwa 14 R820 with a sponge holder.

Modules: ``platform`` (the one description: links, joints, frames, limits, neutral posture),
``urdf`` (the description as URDF, for Pinocchio), ``mjcf`` (the description as MJCF, for
MuJoCo), ``kinematics`` (the Pinocchio model and the tcp pose), ``ik`` (inverse kinematics
along a path), ``timing`` (time-optimal parametrization with TOPP-RA), ``planning`` (a surface
motion to a trajectory: approach, IK, timing) and ``table`` (the trajectory table).
"""

from prosip.robot.ik import IKConfig, solve_path, solve_pose
from prosip.robot.kinematics import TCP_FRAME, frame_pose, pinocchio_model, tcp_pose
from prosip.robot.mjcf import SPONGE_SLIDE, mjcf_from_platform
from prosip.robot.planning import Plan, PlanConfig, plan_motion
from prosip.robot.platform import (
    FLANGE_FRAME,
    JointLimits,
    Platform,
    PlatformConfig,
    build_platform,
)
from prosip.robot.table import TRAJECTORY_COLUMNS, table_from_plan
from prosip.robot.timing import TimingConfig, Trajectory, limit_report, time_optimal
from prosip.robot.urdf import urdf_from_platform

__all__ = [
    "FLANGE_FRAME",
    "SPONGE_SLIDE",
    "TCP_FRAME",
    "TRAJECTORY_COLUMNS",
    "IKConfig",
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
    "plan_motion",
    "solve_path",
    "solve_pose",
    "table_from_plan",
    "tcp_pose",
    "time_optimal",
    "urdf_from_platform",
]
