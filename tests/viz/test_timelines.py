"""The recordings' timelines: the time in seconds and the path position in steps."""

from __future__ import annotations

import numpy as np

from prosip.viz.timelines import S_STEPS, s_steps, time_columns


def test_the_path_position_counts_its_steps_from_start_to_end() -> None:
    assert s_steps([0.0, 0.5, 1.0]).tolist() == [0, S_STEPS // 2, S_STEPS]
    assert s_steps([0.33333]).tolist() == [round(0.33333 * S_STEPS)]


def test_index_columns_are_made_for_the_timelines_given() -> None:
    t = np.array([0.0, 0.002])
    assert [c.timeline_name() for c in time_columns(t=t)] == ["t"]
    assert [c.timeline_name() for c in time_columns(t=t, s=[0.0, 1.0])] == ["t", "s"]
    assert time_columns() == []
