"""The model verbs of the command line: train, condition, evaluate-model."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from prosip.cli import main
from prosip.io.sidecar import sidecar_path
from prosip.io.tables import read_table, read_table_with_meta, write_table
from prosip.tables.columns import pose_columns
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


@pytest.fixture(scope="module")
def models(features: Path) -> list[Path]:
    out = []
    for series in ("all", "S1", "S2"):
        model = features.parent / f"{series}.npz"
        assert (
            main(
                [
                    "train",
                    "--features",
                    str(features),
                    "--series",
                    series,
                    "--out",
                    str(model),
                    "--settings",
                    FAST,
                ]
            )
            == 0
        )
        out.append(model)
    return out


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


def test_condition_writes_the_aggregated_motion_with_weights_and_tool_poses(
    models: list[Path], tmp_path: Path
) -> None:
    out = tmp_path / "motion.parquet"
    assert (
        main(
            [
                "condition",
                "--models",
                *map(str, models),
                "--path",
                str(_path(tmp_path)),
                "--out",
                str(out),
            ]
        )
        == 0
    )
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


def test_condition_refuses_a_truncated_model_file_naming_it(
    models: list[Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    broken = tmp_path / "S1.npz"
    broken.write_bytes(models[1].read_bytes()[:100])
    sidecar_path(broken).write_bytes(sidecar_path(models[1]).read_bytes())
    out = tmp_path / "motion.parquet"
    code = main(
        [
            "condition",
            "--models",
            str(models[0]),
            str(broken),
            str(models[2]),
            "--path",
            str(_path(tmp_path)),
            "--out",
            str(out),
        ]
    )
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
    assert set(scores["method"]) == {"prosip", "promp_time", "kernel_regression"}
    assert set(scores["series"]) == {"S1", "S2"}
    assert scores["rmse_xi"].notna().all()


def _condition(models: list[Path], path: Path, out: Path, *extra: str) -> int:
    return main(
        ["condition", "--models", *map(str, models), "--path", str(path), "--out", str(out), *extra]
    )


def test_condition_weighs_the_declared_series_against_the_combined_model(
    models: list[Path], tmp_path: Path
) -> None:
    out = tmp_path / "motion.parquet"
    assert _condition(models, _path(tmp_path), out) == 0  # conditioning.aggregation: intent
    columns = ["w_0", "w_1", "w_2", "in_range_0", "extrapolated"]
    motion, meta = read_table_with_meta(out, TableKind.MOTION, ConditionedMeta.from_json, columns)
    assert meta.aggregation == "intent" and meta.used == ("all", "S1")
    assert (meta.path_file, meta.series, meta.snap_distances) == (
        PATH_META.path_file,
        ("S1", "S2"),
        (),
    )
    assert (motion["w_2"] == 0.0).all()
    np.testing.assert_allclose(motion["w_0"] + motion["w_1"], 1.0)
    assert _condition(models, _path(tmp_path), out, "--aggregation", "paper") == 0
    _, meta = read_table_with_meta(out, TableKind.MOTION, ConditionedMeta.from_json)
    assert meta.used == ("all", "S1", "S2")


def test_condition_refuses_a_path_meant_for_a_series_the_models_lack(
    models: list[Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _path(tmp_path)
    table = read_table(path)
    write_table(table.assign(series="no_such_style"), path, PATH_META)
    out = tmp_path / "motion.parquet"
    assert _condition(models, path, out) == 1
    err = capsys.readouterr().err
    assert "'no_such_style', which the models do not have (they have S1, S2)" in err
    assert str(path) in err and not out.exists()


def test_condition_warns_when_most_of_the_path_lies_outside_every_range(
    models: list[Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _path(tmp_path)
    table = read_table(path)
    write_table(table.assign(kappa1=5.0, kappa2=5.0), path, PATH_META)
    out = tmp_path / "motion.parquet"
    assert _condition(models, path, out) == 0
    assert "warning: 100% of the path lies outside the training range" in capsys.readouterr().err
    motion, meta = read_table_with_meta(
        out, TableKind.MOTION, ConditionedMeta.from_json, ["extrapolated"]
    )
    assert motion["extrapolated"].all() and meta.extrapolated_fraction == 1.0


def test_predict_constant_gives_the_series_mean_everywhere(tmp_path: Path, features: Path) -> None:
    out = tmp_path / "constant.parquet"
    code = main(
        [
            "predict-constant",
            "--features",
            str(features),
            "--path",
            str(_path(tmp_path)),
            "--out",
            str(out),
        ]
    )
    assert code == 0
    motion, meta = read_table_with_meta(
        out, TableKind.MOTION, motion_meta_from_json, ["d_x", "q_z", "tool_px"]
    )
    frame = read_table(features)
    np.testing.assert_allclose(motion["d_z"], frame.loc[frame["series"] == "S1", "d_z"].mean())
    assert meta == PATH_META  # a baseline's motion carries its path's metadata
