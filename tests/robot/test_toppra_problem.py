"""The TOPP-RA problem: the TCP speed constraint's bounds and the grid of gridpoints."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
import toppra
from numpy.typing import NDArray

from prosip.robot.chain import Chain
from prosip.robot.path_parameter import path_parameter
from prosip.robot.toppra_problem import TcpSpeedConstraint, ToppraProblem
from tests.robot.robots import TCP, arm_path, manipulator

FloatArray = NDArray[np.float64]


@pytest.fixture(scope="module", name="arm_path")
def arm_path_fixture() -> FloatArray:
    return arm_path()


def test_the_tcp_speed_constraint_bounds_sdot_squared_by_the_squared_limit_over_the_tcp_gain(
    arm_path: FloatArray,
) -> None:
    model = manipulator()
    s = np.linspace(0.0, 1.0, len(arm_path))
    path = toppra.SplineInterpolator(s, arm_path)
    gridpoints = np.linspace(0.0, 1.0, 9)
    constraint = TcpSpeedConstraint(model, model.getFrameId(TCP), 0.3)
    xbound = constraint.compute_constraint_params(path, gridpoints)[-1]
    h = 1e-6
    ahead = np.array([pose.translation for pose in _tcp_frames(model, path(gridpoints + h))])
    behind = np.array([pose.translation for pose in _tcp_frames(model, path(gridpoints - h))])
    gain = np.linalg.norm((ahead - behind) / (2.0 * h), axis=1)
    np.testing.assert_allclose(xbound[:, 0], 0.0)
    np.testing.assert_allclose(xbound[:, 1], 0.3**2 / gain**2, rtol=1e-6)


def _tcp_frames(model: pin.Model, q: FloatArray) -> list[pin.SE3]:
    data = model.createData()
    frames = []
    for q_ in q:
        pin.framesForwardKinematics(model, data, q_)
        frames.append(data.oMf[model.getFrameId(TCP)].copy())
    return frames


@pytest.mark.parametrize("subdivisions", [1, 2, 3])
def test_the_grid_is_the_waypoints_parameters_each_interval_split_evenly(
    arm_path: FloatArray, subdivisions: int
) -> None:
    chain = Chain.of(manipulator(), TCP)
    problem = ToppraProblem.of(chain, arm_path, 0.1, subdivisions)
    s = path_parameter(chain.tcp_poses(arm_path), 0.1)
    assert len(problem.gridpoints) == subdivisions * (len(s) - 1) + 1
    np.testing.assert_array_equal(problem.gridpoints[::subdivisions], s)
    inner = problem.gridpoints[1:subdivisions]
    np.testing.assert_allclose(
        inner, s[0] + (s[1] - s[0]) * np.arange(1, subdivisions) / subdivisions
    )
    np.testing.assert_allclose(problem.path(s), arm_path, atol=1e-12)
