"""The chain: TCP poses and speeds against Pinocchio's own, and the models it refuses."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from prosip.errors import ConfigError
from prosip.robot.chain import Chain
from tests.robot.robots import TCP, manipulator, smooth_path, tcp_speeds


def test_the_tcp_poses_and_speeds_are_pinocchios_frame_placement_and_velocity() -> None:
    model = manipulator()
    chain = Chain.of(model, TCP)
    rng = np.random.default_rng(8)
    q = smooth_path(seed=8, n=20, q0=np.zeros(6))
    qd = rng.normal(0.0, 1.0, q.shape)
    data = model.createData()
    for q_, T in zip(q, chain.tcp_poses(q), strict=True):
        pin.framesForwardKinematics(model, data, q_)
        np.testing.assert_array_equal(T, data.oMf[model.getFrameId(TCP)].homogeneous)
    np.testing.assert_allclose(chain.tcp_speeds(q, qd), tcp_speeds(model, TCP, q, qd), rtol=1e-12)


def test_an_unknown_frame_is_a_config_error_listing_the_frames() -> None:
    with pytest.raises(ConfigError, match="no frame 'flange'; its frames: universe, "):
        Chain.of(manipulator(), "flange")


def test_a_joint_with_more_coordinates_than_velocities_is_a_config_error() -> None:
    model = pin.Model()
    joint = model.addJoint(0, pin.JointModelSpherical(), pin.SE3.Identity(), "ball")
    model.addFrame(pin.Frame("tcp", joint, 0, pin.SE3.Identity(), pin.FrameType.OP_FRAME))
    with pytest.raises(ConfigError, match="nq = 4 != nv = 3"):
        Chain.of(model, "tcp")
