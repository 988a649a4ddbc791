"""The paper's claim on the demo world: a ProSIP does not depend on how fast the person moved,
the time-indexed ProMP does."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pandas as pd
import pytest

from prosip.dataset.reference import xi_errors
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
) -> tuple[float, float]:
    """How much each sub-model's conditioned motion on a training path moves between the two
    speeds: the largest over the sub-models of the median change along the path, in position
    [mm] and rotation [deg]. (The aggregate also reweights the sub-models by their likelihoods,
    which a different number of samples per trial shifts; the sub-models are the learned model.)
    """
    uniform = frames[0]
    path = uniform[uniform["trial"] == uniform["trial"].iloc[0]].iloc[::5]
    path = path[path["series"] == path["series"].iloc[0]]
    before, after = (generate(fit(frame, ModelConfig()), path).means for frame in frames)
    changes = [xi_errors(a, b) for a, b in zip(before, after, strict=True)]
    position = max(float(np.median(p)) for p, _ in changes) * 1e3
    rotation = max(float(np.median(r)) for _, r in changes)
    return position, float(np.rad2deg(rotation))


def test_prosip_trained_at_another_speed_gives_the_same_model_while_the_promp_changes(
    speeds: tuple[pd.DataFrame, pd.DataFrame],
) -> None:
    prosip = _change(train, speeds)
    promp = _change(fit_promp, speeds)
    # (the demo world of issue 10 varies its edge along the path: 0.31 deg measured; read at
    # the sponge's scale, 0.14 mm and 0.13 deg, against the ProMP's 0.46 mm and 2.0 deg)
    assert prosip[0] < 0.2 and prosip[1] < 0.4, (prosip, promp)
    assert promp[0] > 3.0 * prosip[0], (prosip, promp)
    assert promp[1] > 3.0 * prosip[1], (prosip, promp)
