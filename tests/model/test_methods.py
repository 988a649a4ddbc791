"""The motion methods' registry: every method by the name its motion files and the tables use,
what each is trained from, and the sub-models each refuses."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from prosip.errors import ConfigError, ModelError
from prosip.model.aggregation import ConditioningConfig, generate
from prosip.model.baselines import fit_promp
from prosip.model.methods import (
    METHODS,
    FeaturesTable,
    MethodSettings,
    SubModelFiles,
    held_out_methods,
    method_named,
)
from prosip.model.prosip import ProSIPModel, train
from prosip.model.record import save_submodel
from tests.model.synthetic_demos import FAST, path_table, synthetic_frame


@pytest.fixture(scope="module")
def frame() -> pd.DataFrame:
    return synthetic_frame(seed=3, trials_per_series=(3, 3), n_points=60)


def _saved(model: ProSIPModel, folder: Path) -> list[Path]:
    folder.mkdir()
    return [save_submodel(sub, folder / f"{sub.index}.npz") for sub in model.submodels]


def test_the_registry_holds_every_method_by_the_name_of_its_motion_files() -> None:
    assert list(METHODS) == [
        "prosip",
        "prosip-object-paper",
        "prosip-object-intent",
        "prosip-tool-paper",
        "prosip-tool-intent",
        "promp_time",
        "kernel_regression",
        "constant",
    ]
    assert all(method.name == name for name, method in METHODS.items())
    assert [m.name for m in held_out_methods()] == [
        "prosip",
        "promp_time",
        "kernel_regression",
        "constant",
    ]


def test_each_method_says_what_it_is_trained_from_and_which_settings_it_takes() -> None:
    taken = {name: (method.trained_from, method.sections) for name, method in METHODS.items()}
    assert taken["prosip"] == (SubModelFiles(), ("conditioning",))
    assert taken["prosip-object-paper"] == (SubModelFiles(curvature="object"), ())
    assert taken["promp_time"] == (SubModelFiles(time_indexed=True), ("conditioning",))
    assert taken["kernel_regression"] == (FeaturesTable(), ("model", "evaluation"))
    assert taken["constant"] == (FeaturesTable(), ())


@pytest.mark.parametrize(
    ("name", "configured", "folder"),
    [
        ("prosip", "tool", "models"),
        ("prosip-tool-paper", "tool", "models"),
        ("prosip-object-intent", "tool", "models_object"),
        ("prosip-object-intent", "object", "models"),
        ("prosip-tool-intent", "object", "models_tool"),
        ("promp_time", "object", "models_promp"),
    ],
)
def test_a_method_of_sub_models_names_the_results_folder_they_are_in(
    name: str, configured: str, folder: str
) -> None:
    trained_from = METHODS[name].trained_from
    assert isinstance(trained_from, SubModelFiles)
    assert trained_from.folder(configured) == folder  # type: ignore[arg-type]


def test_an_unknown_method_is_a_config_error_listing_the_registered_ones() -> None:
    with pytest.raises(ConfigError, match=r"no method 'gpr'; the methods are prosip, "):
        method_named("gpr")


def test_a_variant_fits_its_own_curvature_scale_and_aggregation(frame: pd.DataFrame) -> None:
    path = path_table(30)
    settings = MethodSettings(model=FAST, conditioning=ConditioningConfig(aggregation="intent"))
    motion = METHODS["prosip-tool-paper"].fit(frame, settings).generate(path)
    tool = dataclasses.replace(FAST, curvature="tool")
    expected = generate(train(frame, tool), path, aggregation="paper", series="S1")
    np.testing.assert_array_equal(motion.xi, expected.xi)
    assert motion.conditioning is not None
    assert (motion.conditioning.curvature, motion.conditioning.aggregation) == ("tool", "paper")


def test_the_promp_fitted_on_a_table_is_the_time_indexed_training(frame: pd.DataFrame) -> None:
    path = path_table(30)
    settings = MethodSettings(model=FAST, conditioning=ConditioningConfig(aggregation="paper"))
    motion = METHODS["promp_time"].fit(frame, settings).generate(path, observation_noise=True)
    expected = generate(fit_promp(frame, FAST), path, observation_noise=True, series="S1")
    np.testing.assert_array_equal(motion.cov, expected.cov)
    assert motion.conditioning is not None and motion.conditioning.features == "phase"


def test_prosip_and_the_promp_refuse_each_others_sub_models_naming_the_files(
    frame: pd.DataFrame, tmp_path: Path
) -> None:
    promp = _saved(fit_promp(frame, FAST), tmp_path / "promp")
    prosip = _saved(train(frame, FAST), tmp_path / "prosip")
    with pytest.raises(ModelError, match=r"time-indexed ProMP's sub-models .* promp_time") as e:
        METHODS["prosip"].load(promp, MethodSettings())
    assert str(promp[2]) in str(e.value)
    with pytest.raises(ModelError, match=r"of the 'mean' features, not the time-indexed"):
        METHODS["promp_time"].load(prosip, MethodSettings())
    with pytest.raises(ModelError, match=r"'prosip-tool-intent' needs sub-models of the tool"):
        METHODS["prosip-tool-intent"].load(prosip, MethodSettings())


def test_a_method_of_the_features_table_refuses_sub_model_files() -> None:
    with pytest.raises(ConfigError, match="'constant' is fitted on the features table"):
        METHODS["constant"].load([Path("all.npz")], MethodSettings())


def test_the_constant_refuses_a_path_that_declares_no_series(frame: pd.DataFrame) -> None:
    generator = METHODS["constant"].fit(frame, MethodSettings())
    assert generator.generate(path_table(5)).xi.shape == (5, 6)
    with pytest.raises(ModelError, match="declares no series"):
        generator.generate(path_table(5).drop(columns="series"))


def test_settings_from_sections_name_the_section_and_key() -> None:
    settings = MethodSettings.from_sections({"evaluation": {"kernel": {"bandwidth": 0.5}}})
    assert settings.evaluation.kernel.bandwidth == 0.5 and settings.model == MethodSettings().model
    with pytest.raises(ConfigError, match=r"evaluation.kernel.bandwidth is -1"):
        MethodSettings.from_sections({"evaluation": {"kernel": {"bandwidth": -1}}})
    with pytest.raises(ConfigError, match=r"no settings section 'robot'"):
        MethodSettings.from_sections({"robot": {}})
