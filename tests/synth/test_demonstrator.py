"""The simulated demonstrator: trial structure, determinism, and that projecting its noise-free
motion gives back the contact path it followed."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from prosip.dataset.projection import ProjectionConfig, project
from prosip.dataset.segmentation import SegmentationConfig, segment
from prosip.errors import SettingError
from prosip.geometry.mesh import Mesh
from prosip.synth.demonstrator import DemoConfig, demonstrate, true_curvature
from prosip.synth.policy import SERIES
from prosip.synth.sink import SINK_A
from prosip.synth.world import TRAINING_OBJECT, World

RATE = 240.0


def test_every_trial_starts_and_ends_in_free_space_and_touches_once(small_world: World) -> None:
    for demo in small_world.demos:
        contact = demo.truth["contact"].to_numpy()
        assert not contact[:10].any() and not contact[-10:].any()
        assert np.count_nonzero(np.diff(contact.astype(int)) != 0) == 2
        # 2-3 s of wiping at 0.15-0.25 m/s between 0.7 s of hovering and approaching and as
        # much of leaving (measured: 0.64-0.73 in contact)
        assert 0.55 < contact.mean() < 0.82
        assert demo.t_touch < demo.t_leave


def test_recorded_poses_are_noisy_occluded_versions_of_the_truth(small_world: World) -> None:
    for demo in small_world.demos:
        rec, truth = demo.recorded, demo.truth
        valid = rec["valid"].to_numpy()
        assert 0.97 < valid.mean() < 1.0
        assert rec.loc[~valid, ["px", "qw"]].isna().all().all()
        error = (
            rec.loc[valid, ["px", "py", "pz"]] - truth.loc[valid, ["px", "py", "pz"]]
        ).to_numpy()
        assert 0.0001 < error.std() < 0.0002


def test_demonstrations_are_deterministic_for_a_seed(small_world: World) -> None:
    mesh = Mesh(*small_world.objects[TRAINING_OBJECT])
    curvature = true_curvature(mesh, small_world.lab.half_width)
    config = DemoConfig(trials=(1, 0, 0, 0))
    first, second = (
        demonstrate(mesh, curvature, SINK_A, SERIES, small_world.lab, config, seed=11)
        for _ in range(2)
    )
    pd.testing.assert_frame_equal(first[0].recorded, second[0].recorded)
    other = demonstrate(mesh, curvature, SINK_A, SERIES, small_world.lab, config, seed=12)
    assert not np.allclose(
        first[0].truth["tool_px"].iloc[:100], other[0].truth["tool_px"].iloc[:100]
    )


def test_trial_counts_that_do_not_match_the_series_are_refused(small_world: World) -> None:
    mesh = Mesh(*small_world.objects[TRAINING_OBJECT])
    curvature = true_curvature(mesh, small_world.lab.half_width)
    config = DemoConfig(trials=(12, 11))
    with pytest.raises(SettingError, match=r"DemoConfig\.trials is \(12, 11\); it must have 4"):
        demonstrate(mesh, curvature, SINK_A, SERIES, small_world.lab, config, seed=0)


def test_series_differ_in_direction_and_by_tens_of_degrees_at_most() -> None:
    directions = {s.direction for s in SERIES}
    yaws = np.rad2deg([s.yaw for s in SERIES])
    assert directions == {-1, 1}
    assert len({(s.direction, s.yaw) for s in SERIES}) == 4
    assert np.ptp(yaws) <= 30.0


@pytest.mark.parametrize("index", range(4))
def test_projecting_the_noise_free_motion_gives_back_the_followed_path(
    small_world: World, index: int
) -> None:
    mesh = Mesh(*small_world.objects[TRAINING_OBJECT])
    truth = small_world.demos[index].truth
    tool = truth[["t"] + [c for c in truth.columns if c.startswith("tool_")]].assign(part=0)
    projected = project(segment(tool, mesh, RATE, SegmentationConfig()), mesh, ProjectionConfig())
    aimed = truth.loc[projected["sample"], ["path_px", "path_py", "path_pz"]].to_numpy()
    on_path = np.isfinite(aimed).all(axis=1)
    found = projected[["eta_px", "eta_py", "eta_pz"]].to_numpy()
    error = np.linalg.norm(found[on_path] - aimed[on_path], axis=1)
    # the rest is pressing in and lifting off, 0.1 s each (measured: 0.86-0.91 on the path)
    assert on_path.mean() > 0.8
    assert np.median(error) < 0.0003
    assert np.percentile(error, 95) < 0.001


def test_the_sensor_reads_the_persons_force_on_its_own_clock_with_a_bias(
    small_world: World,
) -> None:
    """The force/torque export: 1 kHz on a clock of its own, the pressing force (the tool's -z
    is the sensor's +z) within the person's 5-25 N in contact, and unloaded readings before."""
    for demo in small_world.demos:
        wrench, truth = demo.wrench, demo.truth
        t = wrench["t"].to_numpy()
        np.testing.assert_allclose(np.diff(t), 1e-3, atol=1e-9)
        assert t[0] == pytest.approx(demo.ft_clock_offset - 0.1, abs=1e-3)
        pressing = truth.loc[truth["contact"], "f_n"].to_numpy()
        assert 5.0 < np.median(pressing) < 25.0 and pressing.max() <= 25.0 + 1e-6
        before = wrench[t < demo.ft_clock_offset + demo.t_touch - 0.05]
        loaded = np.interp(demo.ft_clock_offset + truth["t"], t, wrench["fz"])[truth["contact"]]
        assert np.median(loaded) - before["fz"].mean() == pytest.approx(np.median(pressing), 0.05)
