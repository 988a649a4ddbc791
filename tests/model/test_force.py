"""The normal force learned with xi: the model's output vector gains a component, conditioning
on a path gives a force profile with its variance, the baselines predict it too, and a model
without force is what it was."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from prosip.errors import ModelError
from prosip.model.aggregation import generate
from prosip.model.baselines import (
    fit_constant,
    fit_kernel_regression,
    predict_constant,
    predict_kernel_regression,
)
from prosip.model.config import ModelConfig
from prosip.model.data import XI_COLUMNS, training_data
from prosip.model.evaluation import score
from prosip.model.prosip import ProSIPModel, train
from prosip.model.record import load_model, load_submodel, save_submodel
from tests.model.synthetic_demos import FAST, synthetic_frame


def pressing(mean_curvature: np.ndarray) -> np.ndarray:
    """The force of the synthetic person [N]: 20 N flat, lighter the sharper the surface."""
    return 20.0 / (1.0 + 1.5 * mean_curvature)


def with_force(frame: pd.DataFrame, seed: int) -> pd.DataFrame:
    """The table with ``f_n``: :func:`pressing` of its mean curvature, a per-trial factor and
    0.3 N of noise."""
    rng = np.random.default_rng(seed)
    mean = frame[["kappa1", "kappa2"]].mean(axis=1).to_numpy()
    trial_factor = frame.groupby(["series", "trial"])["t"].transform(
        lambda t: rng.normal(1.0, 0.05)
    )
    force = pressing(mean) * trial_factor.to_numpy() + rng.normal(0.0, 0.3, len(frame))
    return frame.assign(f_n=force)


@pytest.fixture(scope="module")
def frame() -> pd.DataFrame:
    return with_force(synthetic_frame(seed=3, trials_per_series=(5, 5)), seed=4)


@pytest.fixture(scope="module")
def model(frame: pd.DataFrame) -> ProSIPModel:
    return train(frame, FAST)


def path_of(frame: pd.DataFrame) -> pd.DataFrame:
    """One trial's rows as a path (the series it was made in)."""
    first = frame[(frame["series"] == "S1") & (frame["trial"] == "T1")]
    return first.reset_index(drop=True)


def test_the_force_is_learned_as_a_seventh_output_and_conditioned_on_a_path(
    frame: pd.DataFrame, model: ProSIPModel
) -> None:
    assert model.outputs == (*XI_COLUMNS, "f_n")
    assert all(sub.params.sigma_y.shape == (8,) for sub in model.submodels)
    path = path_of(frame)
    motion = generate(model, path, aggregation="intent", series=str(path["series"].iloc[0]))
    assert motion.xi.shape == (len(path), 7) and motion.cov.shape == (len(path), 7, 7)
    truth = pressing(path[["kappa1", "kappa2"]].mean(axis=1).to_numpy())
    # measured: 0.23 N median off the noise-free force, within the trials' spread (5 %: ~0.7 N)
    assert np.median(np.abs(motion.xi[:, 6] - truth)) < 0.6
    assert np.ptp(motion.xi[:, 6]) > 3.0  # a profile, not a constant
    variance = motion.cov[:, 6, 6]
    assert np.all(variance > 0.0) and np.median(np.sqrt(variance)) < 2.0  # measured 0.70 N


def test_the_baselines_predict_the_force_too(frame: pd.DataFrame, model: ProSIPModel) -> None:
    path = path_of(frame)
    series = str(path["series"].iloc[0])
    constant = predict_constant(fit_constant(frame, series), len(path))
    kernel = predict_kernel_regression(fit_kernel_regression(frame, FAST.feature_map), path)
    prosip = generate(model, path, aggregation="intent", series=series)
    truth = path[[*XI_COLUMNS, "f_n"]].to_numpy()
    rmse = {
        name: score(truth, xi, cov)["rmse_f_n"]
        for name, (xi, cov) in {
            "constant": (constant.xi, constant.cov),
            "kernel": (kernel.xi, kernel.cov),
            "prosip": (prosip.xi, prosip.cov),
        }.items()
    }
    assert constant.xi.shape[1] == kernel.xi.shape[1] == 7
    # the force varies with the surface: the constant's mean misses it by its spread (measured
    # RMSE: constant 1.49 N, kernel regression 0.63 N, ProSIP 0.56 N)
    assert rmse["prosip"] < 0.5 * rmse["constant"] and rmse["kernel"] < 0.5 * rmse["constant"]


def test_a_model_learned_without_force_predicts_xi_alone() -> None:
    model = train(synthetic_frame(seed=3, trials_per_series=(3, 3)), FAST)
    assert model.outputs == XI_COLUMNS
    assert all(sub.params.sigma_y.shape == (7,) for sub in model.submodels)


def test_the_sub_model_files_keep_the_force_and_refuse_a_mix(
    model: ProSIPModel, tmp_path: Path
) -> None:
    files = [save_submodel(sub, tmp_path / f"{k}.npz") for k, sub in enumerate(model.submodels)]
    assert load_submodel(files[1]).summary.outputs == model.outputs
    plain = train(synthetic_frame(seed=3, trials_per_series=(3, 3)), FAST)
    mixed = save_submodel(plain.submodels[1], tmp_path / "plain_1.npz")
    with pytest.raises(ModelError, match="predict different outputs"):
        load_model([files[0], mixed, files[2]])


def with_ramps(frame: pd.DataFrame, samples: int) -> pd.DataFrame:
    """Each trial of the table with a touchdown and a lift-off: ``samples`` rows at its first
    (and last) row's curvature and pose, the force ramping from 0 N to that row's force."""
    trials = []
    for _, trial in frame.groupby(["series", "trial"], sort=False):
        ramp = np.linspace(0.0, 1.0, samples, endpoint=False)
        first = trial.iloc[[0] * samples].assign(f_n=trial["f_n"].iloc[0] * ramp)
        last = trial.iloc[[-1] * samples].assign(f_n=trial["f_n"].iloc[-1] * ramp[::-1])
        trials.append(pd.concat([first, trial, last]))
    return pd.concat(trials, ignore_index=True)


def test_a_trials_touchdown_and_lift_off_are_left_out_of_training(frame: pd.DataFrame) -> None:
    ramped = with_ramps(frame, samples=30)
    data = training_data(ramped, ModelConfig().feature_map)
    # The rows pressed in place at each end go, and with them the rows within 1 mm of the
    # trials' ends (the synthetic contact point moves 0.3 m over s = 0..1, a few rows a mm)
    assert len(frame) - 0.05 * len(frame) < data.n_points < len(frame)
    assert data.y[:, 6].min() > 0.5 * np.median(data.y[:, 6])
    # without a force, nothing is left out
    plain = ramped.drop(columns="f_n")
    assert training_data(plain, ModelConfig().feature_map).n_points == len(ramped)


def test_the_force_learned_at_a_paths_ends_is_the_wiping_force_not_the_touchdown(
    frame: pd.DataFrame,
) -> None:
    model = train(with_ramps(frame, samples=40), FAST)
    path = path_of(frame)
    motion = generate(model, path, aggregation="intent", series=str(path["series"].iloc[0]))
    ends = [0, len(path) - 1]
    truth = pressing(path[["kappa1", "kappa2"]].mean(axis=1).to_numpy())[ends]
    # measured: 0.31 N and 0.13 N off, as without ramps; with the ramps learned, 4.1 and 3.6 N low
    assert np.abs(motion.xi[ends, 6] - truth).max() < 0.8
