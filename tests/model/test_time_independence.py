"""The paper's claim on the demo world: a ProSIP does not depend on how fast the person moved,
the time-indexed ProMP does."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pandas as pd
import pytest

from prosip.dataset.columns import XI_COLUMNS
from prosip.model.aggregation import generate
from prosip.model.baselines import fit_promp
from prosip.model.config import ModelConfig
from prosip.model.prosip import ProSIPModel, train
from prosip.synth.demonstrator import DemoConfig
from prosip.synth.world import build_world
from tests.conftest import dataset_of


def _replayed_at_another_speed(trial: pd.DataFrame) -> pd.DataFrame:
    """The trial replayed with a speed varying threefold (slow at both ends, fast in the
    middle): sample k of n shows the pose at u(k/n), u(v) = v - 0.5 sin(2 pi v) / (2 pi)."""
    v = np.linspace(0.0, 1.0, len(trial))
    u = v - 0.5 * np.sin(2 * np.pi * v) / (2 * np.pi)
    return trial.iloc[np.round(u * (len(trial) - 1)).astype(int)].assign(t=trial["t"].to_numpy())


@pytest.fixture(scope="module")
def speeds() -> tuple[pd.DataFrame, pd.DataFrame]:
    world = build_world(DemoConfig(trials=(3, 3, 3, 3)), seed=21)
    dataset = dataset_of(world, {(d.series, d.trial): d.truth for d in world.demos})
    slowed = pd.concat(
        [_replayed_at_another_speed(rows) for _, rows in dataset.groupby(["series", "trial"])],
        ignore_index=True,
    )
    return dataset, slowed


def _change(
    fit: Callable[[pd.DataFrame, ModelConfig], ProSIPModel],
    frames: tuple[pd.DataFrame, pd.DataFrame],
) -> float:
    """Median change of the generated xi along a training path between the two speeds, in
    units of each component's spread in the data (the largest over the components)."""
    uniform = frames[0]
    path = uniform[uniform["trial"] == uniform["trial"].iloc[0]].iloc[::5]
    path = path[path["series"] == path["series"].iloc[0]]
    spread = uniform[list(XI_COLUMNS)].std().to_numpy()
    before, after = (generate(fit(frame, ModelConfig()), path).xi for frame in frames)
    return float((np.median(np.abs(before - after), axis=0) / spread).max())


def test_prosip_trained_at_another_speed_gives_the_same_motion_while_the_promp_changes(
    speeds: tuple[pd.DataFrame, pd.DataFrame],
) -> None:
    prosip = _change(train, speeds)
    promp = _change(fit_promp, speeds)
    assert prosip < 0.1, (prosip, promp)
    assert promp > 0.2, (prosip, promp)
    assert promp > 4.0 * prosip, (prosip, promp)
