"""The trajectory table: the contract columns, the contact points, and back to the trajectory."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from prosip.errors import InputFormatError
from prosip.robot.planning import Plan, PlanConfig, plan_motion
from prosip.robot.platform import build_platform
from prosip.robot.table import table_from_plan, trajectory_from_table
from prosip.robot.trajectory import PATH
from prosip.tables.columns import TRAJECTORY_COLUMNS
from tests.robot.robots import stroke

PLATFORM = build_platform()


@pytest.fixture(scope="module")
def plan() -> Plan:
    return plan_motion(PLATFORM, stroke(20), PlanConfig(tcp_speed=0.02))


def test_trajectory_table_has_the_contract_columns_and_the_contact_points(plan: Plan) -> None:
    path = stroke(20)
    contact = path[:, :3, 3] - np.array([0.0, 0.0, 0.003])
    table = table_from_plan(plan, contact)
    assert list(table.columns[: len(TRAJECTORY_COLUMNS)]) == TRAJECTORY_COLUMNS
    assert len(table) == len(plan.trajectory.t)
    np.testing.assert_allclose(np.diff(table["t"]), 1.0 / 500.0, atol=1e-12)
    on_path = table["segment"] == PATH
    np.testing.assert_allclose(table.loc[on_path, "eta_pz"], 0.097)
    np.testing.assert_allclose(table.loc[on_path, "tcp_pz"], 0.1, atol=1e-4)


def test_a_trajectory_comes_back_from_its_table_whole(plan: Plan) -> None:
    path = stroke(20)
    table = table_from_plan(plan, path[:, :3, 3])
    back = trajectory_from_table(table)
    trajectory = plan.trajectory
    assert list(table.columns[:2]) == ["t", "s"]
    for name in ("t", "s", "q", "qd", "qdd", "tau"):
        np.testing.assert_array_equal(getattr(back, name), getattr(trajectory, name))
    # the pose goes through a position and a unit quaternion
    np.testing.assert_allclose(back.T_robot_tcp, trajectory.T_robot_tcp, atol=1e-15)
    assert back.duration == trajectory.duration


def test_a_table_without_some_trajectory_columns_is_an_input_format_error_naming_them(
    plan: Plan,
) -> None:
    table = table_from_plan(plan, stroke(20)[:, :3, 3]).drop(columns=["s", "qd_4", "tcp_qw"])
    with pytest.raises(InputFormatError, match="no column s, qd_4, tcp_qw;"):
        trajectory_from_table(table)
    with pytest.raises(InputFormatError, match="no column t, s, q_0"):
        trajectory_from_table(pd.DataFrame({"segment": [1]}))
