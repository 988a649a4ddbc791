"""The demo world as a whole: its objects, series and size."""

from __future__ import annotations

import numpy as np
import pytest

from prosip.synth.demonstrator import DemoConfig
from prosip.synth.world import OBJECT_NAMES, World, build_world, demo_layout, describe


@pytest.fixture(scope="module")
def full_world() -> World:
    return build_world(DemoConfig(), seed=7)


def test_default_world_has_four_series_and_45_trials(full_world: World) -> None:
    series = {d.series for d in full_world.demos}
    assert len(series) == 4
    assert len(full_world.demos) == 45


def test_default_world_has_about_37k_frames_at_240_hz_and_enough_interaction(
    full_world: World,
) -> None:
    """At 0.15-0.25 m/s a trial wipes its 0.3-0.4 m in 2-3 s (measured: 37,089 frames,
    20,740 interaction samples at the dataset's 200 Hz)."""
    frames = sum(len(d.truth) for d in full_world.demos)
    interaction_s = sum(d.t_leave - d.t_touch for d in full_world.demos)
    assert 30_000 < frames < 45_000
    assert interaction_s * 200.0 > 18_000


def test_layout_names_what_the_world_builds(full_world: World) -> None:
    layout = demo_layout("data/demo", DemoConfig().trials)
    assert layout.objects == list(full_world.objects) == OBJECT_NAMES
    assert layout.trials == [(d.series, d.trial) for d in full_world.demos]
    assert set(layout.series_objects) == {d.series for d in full_world.demos}
    assert set(layout.transfers) <= set(layout.paths)


def test_twisted_sinks_keep_the_ids_of_the_originals(full_world: World) -> None:
    for name in ("sink_a", "sink_b"):
        vertices, faces = full_world.objects[name]
        twisted_vertices, twisted_faces = full_world.objects[f"{name}_twisted"]
        np.testing.assert_array_equal(faces, twisted_faces)
        assert twisted_vertices.shape == vertices.shape
        assert np.abs(twisted_vertices - vertices).max() > 0.05


def test_description_calibration_is_not_the_identity(full_world: World) -> None:
    description = describe(full_world)
    pose = description["sessions"]["lab_session_1"]["T_object_tracking"]
    assert np.linalg.norm(pose["position"]) > 0.5
    assert abs(pose["quaternion_wxyz"][0]) < 0.99
    assert description["generator"] == "prosip synth"
    assert set(description["objects"]) == set(OBJECT_NAMES)
