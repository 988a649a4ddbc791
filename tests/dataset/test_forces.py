"""The force/torque export brought to the tracked samples: its bias removed, its clock found to
within 2 ms of the simulated one, its wrench in the tool and the contact frames."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from prosip.dataset.filtering import FilterConfig, filter_trajectory
from prosip.dataset.forces import align_wrench, contact_forces, tracked, wrench_in_tool
from prosip.dataset.transform import tool_in_object
from prosip.errors import InputFormatError
from prosip.geometry.mesh import Mesh
from prosip.synth.demonstrator import Demonstration
from prosip.synth.world import TRAINING_OBJECT, World
from prosip.tables.columns import WRENCH_COLUMNS
from prosip.tables.poses import poses_from_table

FILTER = FilterConfig()


def _tool(world: World, demo: Demonstration) -> pd.DataFrame:
    filtered = filter_trajectory(demo.recorded, world.rate_hz, FILTER)
    return tool_in_object(filtered, world.lab.T_object_tracking, world.lab.T_body_tool)


def _aligned(world: World, demo: Demonstration, ft: pd.DataFrame | None = None) -> tuple:
    mesh = Mesh(*world.objects[TRAINING_OBJECT])
    export = demo.wrench if ft is None else ft
    tool, raw = _tool(world, demo), demo.recorded
    trusted = tracked(tool["t"].to_numpy(), raw["t"].to_numpy(), raw["valid"].to_numpy())
    lab = world.lab
    return align_wrench(export, tool, mesh, lab.foam, lab.T_tool_sensor, FILTER.cutoff_hz, trusted)


def test_a_force_along_the_sensors_axis_is_a_torque_about_the_tcp_beside_it() -> None:
    T_tool_sensor = np.eye(4)
    T_tool_sensor[:3, :3] = np.diag([1.0, -1.0, -1.0])  # the sensor's z points away from the face
    T_tool_sensor[:3, 3] = (0.01, 0.0, -0.04)
    wrench = np.array([[0.0, 0.0, 10.0, 0.0, 0.0, 0.0]])  # 10 N along the sensor's z
    in_tool = wrench_in_tool(wrench, T_tool_sensor)[0]
    np.testing.assert_allclose(in_tool[:3], [0.0, 0.0, -10.0])
    np.testing.assert_allclose(in_tool[3:], np.cross([0.01, 0.0, -0.04], [0.0, 0.0, -10.0]))


def test_the_sensors_clock_is_found_within_2_ms_and_its_force_is_the_persons(
    small_world: World,
) -> None:
    for demo in small_world.demos:
        table, found = _aligned(small_world, demo)
        # measured: 0.03-1.8 ms over 12 trials
        assert abs(found.clock_offset - demo.ft_clock_offset) < 0.002
        assert found.correlation > 0.99
        assert found.foam_modulus == pytest.approx(small_world.lab.foam_modulus, rel=0.03)
        T = poses_from_table(_tool(small_world, demo), "tool")
        pressing = -table["fz"].to_numpy()  # the tool's z is into the surface
        truth = np.interp(table["t"], demo.truth["t"], demo.truth["f_n"])
        pressed = truth > 3.0
        # the bias and the sponge's weight at the hover's orientation are removed: what is left
        # is its weight turning with the sponge (0.34 N) and the 12 Hz filter's lag at the steps
        error = np.abs(pressing[pressed] - truth[pressed])
        assert np.median(error) < 0.3 and len(T) == len(table)


def test_the_clocks_are_aligned_by_tracked_samples_not_those_filled_in_over_a_gap() -> None:
    t_raw = np.arange(100) / 100.0
    valid = np.ones(100, dtype=bool)
    valid[[10, 40, 41, 42, 43]] = False  # a single occluded frame, and a gap of four
    t = np.arange(50) / 50.0
    kept = tracked(t, t_raw, valid)
    np.testing.assert_array_equal(np.flatnonzero(~kept), [20, 21])  # 0.40 and 0.42 s
    assert tracked(t, t_raw, np.ones(100, dtype=bool)).all()


def test_the_contact_frame_sees_the_sponge_pressed_along_its_z_and_rubbed_along_its_x() -> None:
    wrench = np.array([[-5.0, 0.0, -12.0, 0.0, 0.0, 0.0]])  # the surface's push on the sponge
    yaw = np.deg2rad(30.0)
    R = np.array(
        [[np.cos(yaw), -np.sin(yaw), 0.0], [np.sin(yaw), np.cos(yaw), 0.0], [0.0, 0.0, 1.0]]
    )
    np.testing.assert_allclose(contact_forces(wrench, R[None]), [[12.0, 5.0]])


def test_an_export_started_after_the_sponge_touched_is_refused(small_world: World) -> None:
    demo = small_world.demos[0]
    late = demo.wrench[demo.wrench["t"] > demo.ft_clock_offset + demo.t_touch + 0.01]
    with pytest.raises(InputFormatError, match=r"before the contact .* unloaded"):
        _aligned(small_world, demo, late.reset_index(drop=True))


def test_an_export_that_never_presses_is_refused(small_world: World) -> None:
    demo = small_world.demos[0]
    idle = demo.wrench.copy()
    idle[list(WRENCH_COLUMNS)] = np.random.default_rng(0).normal(0.0, 0.05, (len(idle), 6))
    with pytest.raises(InputFormatError, match="never presses"):
        _aligned(small_world, demo, idle)


def test_an_export_that_ends_before_the_sponge_leaves_is_refused(small_world: World) -> None:
    demo = small_world.demos[0]
    early = demo.wrench[demo.wrench["t"] < demo.ft_clock_offset + demo.t_leave - 0.3]
    with pytest.raises(InputFormatError, match="not all of the contact"):
        _aligned(small_world, demo, early.reset_index(drop=True))
