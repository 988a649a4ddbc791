"""The model verbs of the command line: train, generate (every registered method), evaluate-model.

The numbers some tests hold the motions to are those 57650ce's verbs (``condition``,
``condition --aggregation``, ``predict-kernel``, ``predict-constant``) wrote from the same
sub-models and path, before ``generate`` replaced them."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from prosip.cli import main
from prosip.io.sidecar import sidecar_path
from prosip.io.tables import read_table, read_table_with_meta, write_table
from prosip.model.config import FeatureMap
from prosip.model.data import N_XI, TrainingData, path_features, path_observation, training_data
from prosip.model.methods import (
    METHODS,
    FeaturesTable,
    GeneratedMotion,
    Generator,
    Method,
    MethodSettings,
    SubModelFiles,
    registry,
)
from prosip.model.prosip import SubModel
from prosip.tables.columns import XI_COLUMNS, pose_columns
from prosip.tables.metadata import ConditionedMeta, PathMeta, motion_meta_from_json
from prosip.tables.schemas import TableKind
from tests.model.synthetic_demos import path_table, synthetic_frame

FAST = '{"model": {"curvature": "object", "mle_max_iter": 30, "map_max_iter": 5}}'
PATH_META = PathMeta("paths/edge/edge.yaml", "S1", ())


@pytest.fixture(scope="module")
def features(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("cli") / "features.parquet"
    write_table(synthetic_frame(seed=5, trials_per_series=(3, 3), n_points=80), path)
    return path


def _train(features: Path, folder: str, *options: str) -> list[Path]:
    """Sub-models all, S1, S2 of ``prosip train [options]`` in ``<features' folder>/folder``."""
    out = []
    for series in ("all", "S1", "S2"):
        model = features.parent / folder / f"{series}.npz"
        argv = ["train", *options, "--features", str(features), "--series", series]
        assert main([*argv, "--out", str(model), "--settings", FAST]) == 0
        out.append(model)
    return out


@pytest.fixture(scope="module")
def models(features: Path) -> list[Path]:
    """The sub-models of the object curvature scale (FAST's)."""
    return _train(features, "models")


@pytest.fixture(scope="module")
def folders(features: Path, models: list[Path]) -> dict[str, list[Path]]:
    """Every kind of sub-model files by its results folder (the object scale configured)."""
    return {
        "models": models,
        "models_tool": _train(features, "models_tool", "--curvature", "tool"),
        "models_promp": _train(features, "models_promp", "--time-indexed"),
    }


def _path(folder: Path) -> Path:
    table = path_table(40)
    identity = np.tile([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0], (len(table), 1))
    identity[:, 0] = np.linspace(0.0, 0.3, len(table))
    table[pose_columns("eta")] = identity
    table["series"] = "S1"
    path = folder / "path.parquet"
    write_table(table, path, PATH_META)
    return path


def test_trained_sub_models_are_written_with_their_sidecars(models: list[Path]) -> None:
    for model in models:
        assert model.is_file() and sidecar_path(model).is_file()


def test_generate_writes_the_aggregated_prosip_motion_with_weights_and_tool_poses(
    models: list[Path], tmp_path: Path
) -> None:
    out = tmp_path / "motion.parquet"
    assert _generate("prosip", models, _path(tmp_path), out) == 0
    columns = ["d_x", "q_z", "var_d_z", "w_0", "w_2", "mean_1_d_z", *pose_columns("tool")]
    motion = read_table(out, TableKind.MOTION, columns)
    weights = motion[["w_0", "w_1", "w_2"]].to_numpy()
    np.testing.assert_allclose(weights.sum(axis=1), 1.0)
    # With C at the identity orientation, T in O is the path point plus xi's position.
    np.testing.assert_allclose(motion["tool_px"], motion["eta_px"] + motion["d_x"], atol=1e-12)
    quat = motion[pose_columns("tool")[3:]].to_numpy()
    np.testing.assert_allclose(np.linalg.norm(quat, axis=1), 1.0)


def test_train_refuses_a_table_missing_columns_and_writes_no_model(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    table = tmp_path / "bad.parquet"
    write_table(synthetic_frame(seed=1).drop(columns=["kappa2"]), table)
    out = tmp_path / "model.npz"
    train = ["train", "--features", str(table), "--series", "all", "--settings", FAST]
    assert main([*train, "--out", str(out)]) == 1
    assert "kappa2" in capsys.readouterr().err
    assert not out.exists() and not sidecar_path(out).exists()


def test_train_refuses_a_series_with_one_trial(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    table = tmp_path / "one.parquet"
    write_table(synthetic_frame(seed=1, trials_per_series=(1, 3)), table)
    assert (
        main(
            ["train", "--features", str(table), "--series", "S1", "--out", str(tmp_path / "m.npz")]
        )
        == 1
    )
    assert "S1" in capsys.readouterr().err


def test_generate_refuses_a_truncated_model_file_naming_it(
    models: list[Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    broken = tmp_path / "S1.npz"
    broken.write_bytes(models[1].read_bytes()[:100])
    sidecar_path(broken).write_bytes(sidecar_path(models[1]).read_bytes())
    out = tmp_path / "motion.parquet"
    code = _generate("prosip", [models[0], broken, models[2]], _path(tmp_path), out)
    assert code == 1 and str(broken) in capsys.readouterr().err
    assert not out.exists()


def test_evaluate_model_writes_a_row_per_method_and_series(tmp_path: Path) -> None:
    table = tmp_path / "features.parquet"
    write_table(synthetic_frame(seed=2, trials_per_series=(3, 3), n_points=60), table)
    out = tmp_path / "evaluation.csv"
    assert (
        main(
            [
                "evaluate-model",
                "--features",
                str(table),
                "--out",
                str(out),
                "--settings",
                FAST.removesuffix("}") + ', "evaluation": {"point_stride": 3}}',
            ]
        )
        == 0
    )
    scores = pd.read_csv(out)
    assert list(dict.fromkeys(scores["method"])) == [
        "prosip",
        "promp_time",
        "kernel_regression",
        "constant",
    ]
    assert set(scores["series"]) == {"S1", "S2"}
    assert scores["rmse_xi"].notna().all()


def _generate(method: str, models: list[Path], path: Path, out: Path, *extra: str) -> int:
    """``prosip generate`` of a method of sub-model files."""
    argv = ["generate", "--method", method, "--models", *map(str, models), "--path", str(path)]
    return main([*argv, "--out", str(out), *extra])


def _settings(method: str) -> list[str]:
    """FAST's ``--settings`` for a method that takes the ``model`` section, else none."""
    return ["--settings", FAST] if "model" in METHODS[method].sections else []


def _fitted(method: str, features: Path, path: Path, out: Path, *extra: str) -> int:
    """``prosip generate`` of a method fitted on the features table."""
    argv = ["generate", "--method", method, "--features", str(features), "--path", str(path)]
    return main([*argv, "--out", str(out), *extra])


def test_generate_weighs_the_declared_series_against_the_combined_model(
    models: list[Path], tmp_path: Path
) -> None:
    out = tmp_path / "motion.parquet"
    assert _generate("prosip", models, _path(tmp_path), out) == 0  # aggregation: intent
    columns = ["w_0", "w_1", "w_2", "in_range_0", "extrapolated"]
    motion, meta = read_table_with_meta(out, TableKind.MOTION, ConditionedMeta.from_json, columns)
    assert meta.conditioning.aggregation == "intent" and meta.conditioning.used == ("all", "S1")
    assert (meta.path_file, meta.conditioning.series, meta.snap_distances) == (
        PATH_META.path_file,
        ("S1", "S2"),
        (),
    )
    assert (motion["w_2"] == 0.0).all()
    np.testing.assert_allclose(motion["w_0"] + motion["w_1"], 1.0)
    paper = '{"conditioning": {"aggregation": "paper"}}'
    assert _generate("prosip", models, _path(tmp_path), out, "--settings", paper) == 0
    _, meta = read_table_with_meta(out, TableKind.MOTION, ConditionedMeta.from_json)
    assert meta.conditioning.used == ("all", "S1", "S2")


def test_generate_refuses_a_path_meant_for_a_series_the_models_lack(
    models: list[Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _path(tmp_path)
    table = read_table(path)
    write_table(table.assign(series="no_such_style"), path, PATH_META)
    out = tmp_path / "motion.parquet"
    assert _generate("prosip", models, path, out) == 1
    err = capsys.readouterr().err
    assert "'no_such_style', which the models do not have (they have S1, S2)" in err
    assert str(path) in err and not out.exists()


def test_generate_warns_when_most_of_the_path_lies_outside_every_range(
    models: list[Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _path(tmp_path)
    table = read_table(path)
    write_table(table.assign(kappa1=5.0, kappa2=5.0), path, PATH_META)
    out = tmp_path / "motion.parquet"
    assert _generate("prosip", models, path, out) == 0
    assert "warning: 100% of the path lies outside the training range" in capsys.readouterr().err
    motion, meta = read_table_with_meta(
        out, TableKind.MOTION, ConditionedMeta.from_json, ["extrapolated"]
    )
    assert motion["extrapolated"].all() and meta.conditioning.extrapolated_fraction == 1.0


def test_the_constant_method_gives_the_series_mean_everywhere(
    tmp_path: Path, features: Path
) -> None:
    out = tmp_path / "constant.parquet"
    assert _fitted("constant", features, _path(tmp_path), out) == 0
    motion, meta = read_table_with_meta(
        out, TableKind.MOTION, motion_meta_from_json, ["d_x", "q_z", "tool_px"]
    )
    frame = read_table(features)
    np.testing.assert_allclose(motion["d_z"], frame.loc[frame["series"] == "S1", "d_z"].mean())
    assert meta == PATH_META  # a baseline's motion carries its path's metadata


# d_z, q_z and var_d_z at path points 0, 20 and 39 (and the weights for ProSIP) as 57650ce's
# verbs wrote them on this module's sub-models and path.
OLD_VERBS: dict[str, dict[str, list[float]]] = {
    "prosip-object-paper": {  # condition --aggregation paper
        "d_z": [0.0018525090945035075, 0.0019553342316083124, 0.001547241444191773],
        "q_z": [0.017551983064210287, 0.017144519176674432, 0.01807255576174888],
        "var_d_z": [2.062584365019844e-06, 2.6323284131611538e-06, 2.4089778495581745e-06],
        "w_0": [0.03444382825408944, 0.05504794972734347, 0.034342489754060124],
        "w_2": [0.8963903228843861, 0.824406161815654, 0.8915815691645659],
    },
    "prosip-object-intent": {  # condition --aggregation intent
        "d_z": [0.004559350577728068, 0.004370179647798804, 0.004253063947874701],
        "q_z": [0.014051021186769683, 0.013089526381263733, 0.01310867091759762],
        "var_d_z": [3.946570196335058e-06, 3.7013690307785304e-06, 4.261649446683964e-06],
        "w_0": [0.3324383321420352, 0.31349590792332777, 0.3167587788296605],
        "w_2": [0.0, 0.0, 0.0],
    },
    "kernel_regression": {  # predict-kernel
        "d_z": [0.0034609470004878335, 0.003289794443085714, 0.003090664409115117],
        "q_z": [0.015143951900508504, 0.014845792114880968, 0.014839685764288579],
        "var_d_z": [5.088355159426978e-06, 4.794195444695469e-06, 5.161079317483821e-06],
    },
    "constant": {  # predict-constant
        "d_z": [0.004979840934600645] * 3,
        "q_z": [0.012476494474718092] * 3,
        "var_d_z": [2.9111957296235334e-06] * 3,
    },
}


@pytest.mark.parametrize("method", list(OLD_VERBS))
def test_generate_writes_the_numbers_the_replaced_verbs_wrote(
    method: str, models: list[Path], features: Path, tmp_path: Path
) -> None:
    out = tmp_path / "motion.parquet"
    if method.startswith("prosip"):
        assert _generate(method, models, _path(tmp_path), out) == 0
    else:
        assert _fitted(method, features, _path(tmp_path), out, *_settings(method)) == 0
    motion = read_table(out)
    for column, expected in OLD_VERBS[method].items():
        np.testing.assert_allclose(motion[column].to_numpy()[[0, 20, 39]], expected, rtol=1e-9)


def test_a_variant_refuses_sub_models_of_the_other_curvature_scale_naming_them(
    models: list[Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "motion.parquet"
    assert _generate("prosip-tool-paper", models, _path(tmp_path), out) == 1
    err = capsys.readouterr().err.strip()
    assert err == (
        "prosip generate: error: method 'prosip-tool-paper' needs sub-models of the tool "
        "curvature scale, these are of the object scale (prosip train --curvature tool makes "
        f"them) (files: {', '.join(map(str, models))})"
    )
    assert not out.exists()


@pytest.mark.parametrize(
    ("method", "inputs", "fault"),
    [
        ("prosip", [], "method 'prosip' is generated from the sub-model files of prosip "
         "train: give --models"),
        ("constant", [], "method 'constant' is generated from the features table of prosip "
         "dataset: give --features"),
        ("kernel_regression", ["--models"], "method 'kernel_regression' is generated from the "
         "features table of prosip dataset, not from --models: leave --models out"),
        ("promp_time", ["--features"], "method 'promp_time' is generated from the sub-model "
         "files of prosip train --time-indexed, not from --features: leave --features out"),
    ],
)  # fmt: skip
def test_generate_refuses_a_missing_or_an_extra_input_in_one_line(
    method: str,
    inputs: list[str],
    fault: str,
    models: list[Path],
    features: Path,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    given = {"--models": [str(m) for m in models], "--features": [str(features)]}
    needed = "--features" if method in ("constant", "kernel_regression") else "--models"
    argv = [a for name in inputs for a in (name, *given[name])]
    if inputs:
        argv += [needed, *given[needed]]
    out = tmp_path / "motion.parquet"
    path = ["--path", str(_path(tmp_path)), "--out", str(out)]
    assert main(["generate", "--method", method, *argv, *path]) == 1
    assert capsys.readouterr().err.splitlines() == [f"prosip generate: error: {fault}"]
    assert not out.exists()


@pytest.mark.parametrize(
    ("method", "given", "fault"),
    [
        ("constant", '{"model": {}}',
         "--settings: has section 'model', which method 'constant' does not take (it takes "
         "none)"),
        ("prosip", '{"evaluation": {}}',
         "--settings: has section 'evaluation', which method 'prosip' does not take (it takes "
         "conditioning)"),
        ("prosip", '{"conditioning": {"aggregation": "mean"}}',
         "--settings: conditioning.aggregation is 'mean'; it must be one of 'paper', 'intent'"),
    ],
)  # fmt: skip
def test_generate_refuses_settings_the_method_does_not_take(
    method: str,
    given: str,
    fault: str,
    models: list[Path],
    features: Path,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    inputs = (
        ["--features", str(features)] if method == "constant" else ["--models", *map(str, models)]
    )
    out = tmp_path / "motion.parquet"
    argv = ["generate", "--method", method, *inputs, "--path", str(_path(tmp_path))]
    assert main([*argv, "--out", str(out), "--settings", given]) == 1
    (line,) = capsys.readouterr().err.splitlines()
    assert line.startswith(f"prosip generate: error: {fault}") and not out.exists()


def test_generate_refuses_an_unknown_method_listing_the_registered_ones(
    models: list[Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert _generate("gpr", models, _path(tmp_path), tmp_path / "motion.parquet") == 1
    assert capsys.readouterr().err.strip() == (
        "prosip generate: error: no method 'gpr'; the methods are prosip, prosip-object-paper, "
        "prosip-object-intent, prosip-tool-paper, prosip-tool-intent, promp_time, "
        "kernel_regression, constant"
    )


def test_generate_help_lists_every_registered_method(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as done:
        main(["generate", "--help"])
    assert done.value.code == 0
    listed = [line.split(":")[0].strip() for line in capsys.readouterr().out.splitlines()
              if line.startswith("  ") and not line.startswith("   ")]  # fmt: skip
    assert set(METHODS) <= set(listed)


@pytest.mark.parametrize("name", list(METHODS))
def test_every_registered_method_round_trips_through_generate(
    name: str, folders: dict[str, list[Path]], features: Path, tmp_path: Path
) -> None:
    method, path, out = METHODS[name], _path(tmp_path), tmp_path / f"edge.{name}.parquet"
    settings = MethodSettings.from_sections(json.loads(FAST))
    if isinstance(method.trained_from, SubModelFiles):
        files = folders[method.trained_from.folder("object")]
        assert _generate(name, files, path, out) == 0
        expected = method.load(files, MethodSettings()).generate(read_table(path))
    else:
        assert _fitted(name, features, path, out, *_settings(name)) == 0
        generator = method.fit(read_table(features), settings)
        expected = generator.generate(read_table(path))
    motion, meta = read_table_with_meta(out, TableKind.MOTION, motion_meta_from_json)
    np.testing.assert_array_equal(motion[list(XI_COLUMNS)].to_numpy(), expected.xi)
    np.testing.assert_array_equal(motion["var_q_z"], expected.cov[:, 5, 5])
    if expected.conditioning is None:
        assert meta == PATH_META
    else:
        assert meta == ConditionedMeta.on(PATH_META, expected.conditioning)


@dataclass(frozen=True)
class NearestSample:
    """The README's example method's generator: the xi of the nearest training sample."""

    data: TrainingData
    features: FeatureMap

    def generate(self, path: pd.DataFrame, *, observation_noise: bool = False) -> GeneratedMotion:
        inputs = np.c_[self.data.x, self.data.y[:, N_XI:]]
        queries = np.c_[path_features(path, self.features), path_observation(path)[:, N_XI:]]
        nearest = np.argmin(((queries[:, None] - inputs[None]) ** 2).sum(axis=2), axis=1)
        cov = np.tile(np.eye(N_XI) * 1e-6, (len(path), 1, 1))
        return GeneratedMotion(self.data.y[nearest, :N_XI], cov, "the nearest samples")


class Nearest(Method):
    """The README's example: one class, and one line in the registry."""

    name, help = "nearest", "the xi of the nearest training sample"
    trained_from, sections, held_out = FeaturesTable(), ("model",), True

    def fit(
        self,
        features: pd.DataFrame,
        settings: MethodSettings,
        trained: dict[str, SubModel] | None = None,
    ) -> Generator:
        data = training_data(features, settings.model.feature_map)
        return NearestSample(data, settings.model.feature_map)


def test_a_method_added_to_the_registry_is_generated_by_its_name(
    features: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(registry, "METHODS", {**registry.METHODS, "nearest": Nearest()})
    out = tmp_path / "edge.nearest.parquet"
    assert _fitted("nearest", features, _path(tmp_path), out, "--settings", FAST) == 0
    motion = read_table(out, TableKind.MOTION)
    frame = read_table(features)
    # every generated pose is one of the demonstrated ones
    demonstrated = {tuple(row) for row in frame[list(XI_COLUMNS)].to_numpy()}
    assert {tuple(row) for row in motion[list(XI_COLUMNS)].to_numpy()} <= demonstrated
