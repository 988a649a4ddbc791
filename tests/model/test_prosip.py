"""Training the N + 1 sub-models from the feature table, and what a bad table raises."""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd
import pytest

from prosip.errors import ConfigError, ModelError, ProsipError
from prosip.model.config import ModelConfig
from prosip.model.prosip import ALL_SERIES, ProSIPModel, SubModel, train
from prosip.settings import dict_from_settings, settings_from_dict
from tests.model.synthetic_demos import FAST, synthetic_frame


@pytest.fixture(scope="module")
def frame() -> pd.DataFrame:
    """Three series of 3, 2 and 4 trials with 80 points each."""
    return synthetic_frame(seed=5, trials_per_series=(3, 2, 4), n_points=80)


def test_training_gives_the_combined_sub_model_and_one_per_series(frame: pd.DataFrame) -> None:
    model = train(frame, FAST)
    assert [sub.index for sub in model.submodels] == [0, 1, 2, 3]
    assert model.series == ("S1", "S2", "S3")
    assert model.submodels[0].name == ALL_SERIES
    assert [sub.summary.n_trials for sub in model.submodels] == [9, 3, 2, 4]
    assert [sub.summary.n_points for sub in model.submodels] == [720, 240, 160, 320]
    mean_curvature = frame[["kappa1", "kappa2"]].mean(axis=1)
    assert model.submodels[0].summary.feature_min == pytest.approx((mean_curvature.min(),))
    assert model.submodels[0].summary.feature_max == pytest.approx((mean_curvature.max(),))
    assert all(sub.basis.n_latent == 7 * FAST.n_basis for sub in model.submodels)


def test_a_sub_model_trained_before_on_the_same_data_is_taken_and_not_trained_again(
    frame: pd.DataFrame,
) -> None:
    trained: dict[str, SubModel] = {}
    full = train(frame, FAST, trained)
    assert len(trained) == 4
    one_less = frame[(frame["series"] != "S1") | (frame["trial"] != frame["trial"].iloc[0])]
    rest = train(one_less, FAST, trained)
    assert len(trained) == 6  # the combined and S1's are new, S2's and S3's are taken
    assert rest.submodels[2] is full.submodels[2] and rest.submodels[3] is full.submodels[3]
    assert rest.submodels[1].summary.n_trials == 2
    again = train(one_less, FAST)
    for taken, trained_again in zip(rest.submodels, again.submodels, strict=True):
        for name in ("mu_z", "sigma_z", "sigma_y"):
            assert np.array_equal(getattr(taken.params, name), getattr(trained_again.params, name))
    other = train(frame, dataclasses.replace(FAST, n_basis=FAST.n_basis + 1), trained)
    assert all(sub is not old for sub, old in zip(other.submodels, full.submodels, strict=True))


def test_each_sub_models_basis_spans_its_own_data(frame: pd.DataFrame) -> None:
    model = train(frame, dataclasses.replace(FAST, features="k1k2"))
    for sub in model.submodels:
        data = frame if sub.index == 0 else frame[frame["series"] == sub.name]
        kappa = data[["kappa1", "kappa2"]].to_numpy()
        np.testing.assert_allclose(sub.basis.centres[0, 0], kappa.min(axis=0))
        np.testing.assert_allclose(sub.basis.centres[0, -1], kappa.max(axis=0))
        np.testing.assert_allclose(sub.basis.widths[3, 2], FAST.width_scale * kappa.std(axis=0))


def test_rows_in_any_order_give_the_same_model(frame: pd.DataFrame) -> None:
    shuffled = frame.sample(frac=1.0, random_state=1)
    for ours, theirs in zip(
        train(frame, FAST).submodels, train(shuffled, FAST).submodels, strict=True
    ):
        np.testing.assert_allclose(ours.params.mu_z, theirs.params.mu_z, rtol=1e-6, atol=1e-9)
        np.testing.assert_allclose(ours.params.sigma_y, theirs.params.sigma_y, rtol=1e-6)


def test_a_table_missing_columns_is_a_model_error_naming_them(frame: pd.DataFrame) -> None:
    with pytest.raises(ModelError, match=r"lacks column\(s\) \['q_y', 'kappa2'\]") as caught:
        train(frame.drop(columns=["q_y", "kappa2"]), FAST)
    assert isinstance(caught.value, ProsipError)


def test_a_series_with_fewer_than_two_trials_is_a_model_error_naming_it(
    frame: pd.DataFrame,
) -> None:
    single = frame[~((frame["series"] == "S2") & (frame["trial"] == "T2"))]
    with pytest.raises(ModelError, match=r"series 'S2' \(1\) .* fewer than 2 trials"):
        train(single, FAST)


def test_nan_features_are_a_model_error_naming_the_column_and_trial(frame: pd.DataFrame) -> None:
    broken = frame.copy()
    broken.loc[broken.index[500], "kappa1"] = np.nan
    row = broken.iloc[500]
    with pytest.raises(
        ModelError,
        match=rf"'kappa1' .* 1 NaN.* row 500 \(series '{row['series']}', trial '{row['trial']}'\)",
    ):
        train(broken, FAST)


def test_a_constant_feature_is_a_model_error_naming_the_sub_model(frame: pd.DataFrame) -> None:
    flat = frame.assign(kappa1=0.4, kappa2=0.2)
    with pytest.raises(ModelError, match=r"sub-model 0 \('all'\): feature 'mean curvature'"):
        train(flat, FAST)


def test_a_phase_model_needs_trials_with_a_duration(frame: pd.DataFrame) -> None:
    frozen = frame.assign(t=np.where(frame["trial"] == "T1", 0.0, frame["t"]))
    with pytest.raises(ModelError, match="trial 'T1' of series 'S1' has no duration"):
        train(frozen, dataclasses.replace(FAST, features="phase"))


def test_an_empty_table_is_a_model_error(frame: pd.DataFrame) -> None:
    with pytest.raises(ModelError, match="no rows"):
        train(frame.iloc[:0], FAST)


def test_sub_models_must_be_indexed_0_to_n(frame: pd.DataFrame) -> None:
    model = train(frame, FAST)
    with pytest.raises(ModelError, match=r"indices are \[1, 2, 3\]"):
        ProSIPModel(submodels=model.submodels[1:])


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"features": "curvedness"}, "features is 'curvedness'"),
        ({"n_basis": 0}, "n_basis is 0"),
        ({"k0": 0.0}, "k0 is 0.0; it must be > 0"),
        ({"eps_p": (0.1, 0.2)}, "eps_p has 2 entries"),
        ({"tol": -1.0}, "must be >= 0"),
    ],
)
def test_bad_settings_are_a_config_error(change: dict[str, object], message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        ModelConfig(**change)  # type: ignore[arg-type]


def test_settings_survive_a_round_trip_through_plain_values() -> None:
    config = ModelConfig(features="k1k2", eps_p=(0.001,) * 6 + (0.02,), k0=3.0)
    assert settings_from_dict(ModelConfig, dict_from_settings(config), "model") == config
    with pytest.raises(ConfigError, match=r"model.colour is not a setting"):
        settings_from_dict(ModelConfig, {"colour": "red"}, "model")
