"""Placing an object for the platform: a proposal reaches every path point, a check says which
points a bad placement misses."""

from __future__ import annotations

import numpy as np
import pytest

from prosip.errors import ConfigError
from prosip.robot.placement import check_placement, propose_placement
from prosip.robot.platform import build_platform


def _stroke(n: int = 12) -> np.ndarray:
    """Tool poses (n, 4, 4) along a 0.1 m stroke across the top of an object 0.1 m high, the
    sponge pressing down (tool z along -z of O), in the object frame."""
    T = np.tile(np.diag([1.0, -1.0, -1.0, 1.0]), (n, 1, 1))
    T[:, 0, 3] = np.linspace(-0.05, 0.05, n)
    T[:, 1, 3] = -0.12  # the front edge of the object, at -y of O
    T[:, 2, 3] = 0.1
    return T


def test_a_proposed_placement_stands_the_object_up_and_reaches_every_point() -> None:
    placement = propose_placement(
        build_platform(), _stroke(), np.array([0.0, 0.0, 0.05]), np.array([0.0, 0.0, 1.0])
    )
    assert placement.reachable
    R = placement.T_robot_object[:3, :3]
    np.testing.assert_allclose(R[:, 2], [0.0, 0.0, 1.0], atol=1e-12)  # O's z stays up
    # the stroke's side of the object (-y of O) faces the robot at the origin (-x of R)
    np.testing.assert_allclose(R @ [0.0, -1.0, 0.0], [-1.0, 0.0, 0.0], atol=1e-9)


def test_a_check_names_the_points_out_of_reach() -> None:
    T = np.eye(4)
    T[:3, 3] = [0.5, 0.0, -0.1]
    near = check_placement(build_platform(), _stroke(), T)
    T[0, 3] = 3.0
    far = check_placement(build_platform(), _stroke(), T)
    assert near.reachable and not far.reached.any()


def test_an_object_without_paths_cannot_be_placed() -> None:
    with pytest.raises(ConfigError, match="no path"):
        propose_placement(build_platform(), np.zeros((0, 4, 4)), np.zeros(3), np.ones(3))
