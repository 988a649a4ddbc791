"""The path parameter: the TCP's arc length with the rotation weighted in, strictly increasing."""

from __future__ import annotations

import numpy as np
import pytest

from prosip.errors import TimingError
from prosip.robot.path_parameter import path_parameter


def test_the_path_parameter_adds_translation_and_weighted_rotation_in_quadrature() -> None:
    poses = np.repeat(np.eye(4)[None], 3, axis=0)
    poses[1, :3, 3] = [0.3, 0.0, 0.0]
    poses[2, :3, 3] = [0.3, 0.4, 0.0]
    angle = 0.5
    poses[2, :2, :2] = [[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]]
    s = path_parameter(poses, rotation_length=0.2)
    np.testing.assert_allclose(s, [0.0, 0.3, 0.3 + np.hypot(0.4, 0.2 * angle)], rtol=1e-12)


def test_a_tool_turning_on_the_spot_advances_by_the_rotation_length_times_the_angle() -> None:
    poses = np.repeat(np.eye(4)[None], 2, axis=0)
    poses[1, :3, :3] = [[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]]  # pi / 2 about x
    np.testing.assert_allclose(path_parameter(poses, 0.1), [0.0, 0.05 * np.pi], rtol=1e-12)


def test_two_neighbours_at_the_same_pose_are_a_timing_error_naming_them() -> None:
    poses = np.repeat(np.eye(4)[None], 4, axis=0)
    poses[:, 0, 3] = [0.0, 0.1, 0.1, 0.2]
    with pytest.raises(TimingError, match="waypoints 1 and 2 put the TCP at the same pose"):
        path_parameter(poses, 0.1)
