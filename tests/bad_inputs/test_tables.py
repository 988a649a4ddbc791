"""Broken tables between the stages: features to ``train``, path to ``generate``, motion to
``plan``, trajectory to ``simulate``, trial rows to ``dataset`` and projected rows to
``features``."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from prosip.io.sidecar import sidecar_path
from prosip.io.tables import read_table_with_meta, write_table
from prosip.tables.poses import poses_from_table
from prosip.tables.schemas import TableKind
from tests.bad_inputs.conftest import assert_refused, run
from tests.chain import FAST_TRAINING, SERIES, TRIALS, Chain
from tests.stored_meta import StoredMeta

Mutation = Callable[[pd.DataFrame], pd.DataFrame]


def _scaled(column: str, factor: float) -> Mutation:
    return lambda table: table.assign(**{column: table[column] * factor})


def _entry(column: str, value: float, row: int = 3) -> Mutation:
    def mutate(table: pd.DataFrame) -> pd.DataFrame:
        table = table.copy()
        table[column] = table[column].astype(float)
        table.loc[row, column] = value
        return table

    return mutate


def _zero_quaternion(prefix: str, row: int = 3) -> Mutation:
    def mutate(table: pd.DataFrame) -> pd.DataFrame:
        table = table.copy()
        table.loc[row, [f"{prefix}q{a}" for a in "wxyz"]] = 0.0
        return table

    return mutate


def _write(table: pd.DataFrame, meta: StoredMeta, path: Path) -> Path:
    write_table(table, path, meta)
    return path


def _broken(source: Path, kind: TableKind, folder: Path, mutate: Mutation) -> Path:
    table, meta = read_table_with_meta(source, kind, StoredMeta.from_json)
    return _write(mutate(table), meta, folder / source.name)


FEATURES: list[tuple[str, Mutation, str]] = [
    ("no_kappa1", lambda t: t.drop(columns="kappa1"), r"missing column\(s\) kappa1"),
    ("xi_in_millimetres", _scaled("d_z", 1000.0), r"column 'd_z' .* outside \[-0.1, 0.1\] m"),
    ("phi_in_degrees", _scaled("phi", 180 / np.pi), r"column 'phi' .* outside \[0, 1.5708\] rad"),
    ("nan_curvature", _entry("kappa1", np.nan), r"column 'kappa1' .* row 3: nan is not a finite"),
    ("inf_position", _entry("d_x", np.inf), r"column 'd_x' .* row 3: inf is not a finite"),
    ("text_in_xi", lambda t: t.assign(d_x=t["d_x"].astype(str)),
     r"column 'd_x' .* holds \w+ values; it must hold float"),
    ("zero_contact_quaternion", _zero_quaternion("eta_"),
     r"eta_qw, eta_qx, eta_qy, eta_qz .* norm 0"),
    ("no_rows", lambda t: t.iloc[:0], r"the dataset table has no rows"),
]  # fmt: skip


@pytest.mark.parametrize(
    ("mutate", "fault"), [v[1:] for v in FEATURES], ids=[v[0] for v in FEATURES]
)
def test_a_broken_features_table_is_refused_by_train(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str], mutate: Mutation, fault: str
) -> None:
    broken = _broken(chain.features, TableKind.FEATURES, tmp_path, mutate)
    out = tmp_path / "all.npz"
    argv = ["train", "--features", str(broken), "--series", "all", "--out", str(out)]
    argv += ["--settings", FAST_TRAINING]
    assert_refused(run(argv, capsys), "train", broken, fault, [out, sidecar_path(out)])


PATH: list[tuple[str, Mutation, str]] = [
    ("contact_points_in_millimetres", _scaled("eta_px", 1000.0),
     r"column 'eta_px' .* outside \[-5, 5\] m"),
    ("nan_phi", _entry("phi", np.nan), r"column 'phi' .* nan is not a finite"),
    ("zero_contact_quaternion", _zero_quaternion("eta_"), r"norm 0"),
    ("no_rows", lambda t: t.iloc[:0], r"the path table has no rows"),
    ("no_series", lambda t: t.drop(columns="series"), r"missing column\(s\) series"),
]  # fmt: skip


@pytest.mark.parametrize(("mutate", "fault"), [v[1:] for v in PATH], ids=[v[0] for v in PATH])
def test_a_broken_path_table_is_refused_by_generate(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str], mutate: Mutation, fault: str
) -> None:
    broken = _broken(chain.path, TableKind.PATH, tmp_path, mutate)
    out = tmp_path / "motion.parquet"
    argv = ["generate", "--method", "prosip", "--models", *map(str, chain.models)]
    argv += ["--path", str(broken), "--out", str(out)]
    assert_refused(run(argv, capsys), "generate", broken, fault, [out])


MOTION: list[tuple[str, Mutation, str]] = [
    ("tool_in_millimetres", _scaled("tool_pz", 1000.0), r"column 'tool_pz' .* outside \[-5, 5\] m"),
    ("zero_tool_quaternion", _zero_quaternion("tool_"),
     r"tool_qw, tool_qx, tool_qy, tool_qz .* norm 0"),
    ("nan_tool_position", _entry("tool_px", np.nan), r"column 'tool_px' .* nan is not a finite"),
    ("no_rows", lambda t: t.iloc[:0], r"the motion table has no rows"),
    ("one_row", lambda t: t.iloc[:1], r"the motion has 1 row\(s\): a wipe along a path needs two"),
    ("tool_5_cm_into_the_object", lambda t: _pushed_in(t, 0.05),
     r"row 1: the tool's face lies 5\d\.\d mm inside the object .* deeper than the sponge's 30 mm"),
]  # fmt: skip


def _pushed_in(motion: pd.DataFrame, depth: float) -> pd.DataFrame:
    """The motion with the tool moved ``depth`` [m] further into the object, along each
    contact frame's z."""
    pushed = motion.copy()
    into = poses_from_table(motion, "eta")[:, :3, 2]
    for k, axis in enumerate("xyz"):
        pushed[f"tool_p{axis}"] = motion[f"tool_p{axis}"] + depth * into[:, k]
    return pushed


@pytest.mark.parametrize(("mutate", "fault"), [v[1:] for v in MOTION], ids=[v[0] for v in MOTION])
def test_a_broken_motion_table_is_refused_by_plan(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str], mutate: Mutation, fault: str
) -> None:
    broken = _broken(chain.motion, TableKind.MOTION, tmp_path, mutate)
    _assert_plan_refuses(chain, broken, capsys, fault)


def _assert_plan_refuses(
    chain: Chain, motion: Path, capsys: pytest.CaptureFixture[str], fault: str
) -> None:
    out = motion.parent / "trajectory.parquet"
    argv = ["plan", "--dataset", str(chain.description), "--motion", str(motion)]
    argv += ["--out", str(out), "--settings", '{"robot": {"tcp_speed": 0.05}}']
    assert_refused(run(argv, capsys), "plan", motion, fault, [out])


def _backwards_time(table: pd.DataFrame) -> pd.DataFrame:
    table = table.copy()
    table.loc[10, "t"] = table.loc[9, "t"]
    return table


TRAJECTORY: list[tuple[str, Mutation, str]] = [
    ("nan_joint", _entry("q_3", np.nan), r"column 'q_3' .* row 3: nan is not a finite"),
    ("joints_in_degrees", _scaled("q_4", 180 / np.pi), r"column 'q_4' .* outside"),
    ("time_that_stalls", _backwards_time, r"column 't' .* row 10: .* must rise strictly"),
    ("no_rows", lambda t: t.iloc[:0], r"the trajectory table has no rows"),
]  # fmt: skip


@pytest.mark.parametrize(
    ("mutate", "fault"), [v[1:] for v in TRAJECTORY], ids=[v[0] for v in TRAJECTORY]
)
def test_a_broken_trajectory_is_refused_by_simulate(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str], mutate: Mutation, fault: str
) -> None:
    broken = _broken(chain.trajectory, TableKind.TRAJECTORY, tmp_path, mutate)
    _assert_simulate_refuses(chain, broken, capsys, fault)


def _assert_simulate_refuses(
    chain: Chain, trajectory: Path, capsys: pytest.CaptureFixture[str], fault: str
) -> None:
    out, run_out = trajectory.parent / "sim.json", trajectory.parent / "run.parquet"
    argv = ["simulate", "--dataset", str(chain.description), "--object", "sink_a"]
    argv += ["--trajectory", str(trajectory), "--out", str(out), "--run-out", str(run_out)]
    assert_refused(run(argv, capsys), "simulate", trajectory, fault, [out, run_out])


def test_the_same_trial_twice_is_refused_by_dataset(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    trial = chain.stage("features", TRIALS[1])
    out = tmp_path / "features.parquet"
    argv = ["dataset", str(chain.stage("features")), str(trial), str(trial), "--out", str(out)]
    fault = rf"holds trial '{TRIALS[1]}' of series '{SERIES}', which {trial} holds too"
    assert_refused(run(argv, capsys), "dataset", trial, fault, [out])


def test_a_projected_trial_is_refused_with_another_objects_mesh(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    fault = r"was computed on the mesh of object 'sink_a' .* not on that of 'sink_b'"
    _assert_features_refuse(chain, chain.stage("projected"), "sink_b", tmp_path, capsys, fault)


def _assert_features_refuse(
    chain: Chain,
    projected: Path,
    obj: str,
    folder: Path,
    capsys: pytest.CaptureFixture[str],
    fault: str,
) -> None:
    out = folder / "features.parquet"
    argv = ["features", str(projected), "--dataset", str(chain.description), "--object", obj]
    argv += ["--surface", str(chain.surface), "--series", SERIES, "--trial", TRIALS[0]]
    argv += ["--out", str(out)]
    assert_refused(run(argv, capsys), "features", projected, fault, [out])


def test_a_curvature_file_of_another_mesh_is_refused_by_features(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    other = tmp_path / "sink_b.npz"
    code = run(["surface", "--dataset", str(chain.description), "--object", "sink_a_twisted",
                "--out", str(other)], capsys).code  # fmt: skip
    assert code == 0
    out = tmp_path / "features.parquet"
    argv = ["features", str(chain.stage("projected")), "--dataset", str(chain.description)]
    argv += ["--object", "sink_a", "--surface", str(other), "--series", SERIES]
    argv += ["--trial", TRIALS[0], "--out", str(out)]
    assert_refused(run(argv, capsys), "features", other, r"made for another mesh", [out])


@pytest.mark.parametrize(
    ("content", "fault"),
    [
        (b"", r"is empty \(0 bytes\), not a Parquet table"),
        (b"t,x\n0,1\n", r"is not a Parquet table \(no Parquet magic"),
    ],
    ids=["empty_file", "csv_named_parquet"],
)
def test_a_file_that_is_no_parquet_table_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], content: bytes, fault: str
) -> None:
    table = tmp_path / "raw.parquet"
    table.write_bytes(content)
    out = tmp_path / "filtered.parquet"
    assert_refused(
        run(["filter", str(table), "--out", str(out)], capsys), "filter", table, fault, [out]
    )


def test_a_trial_without_curvatures_is_refused_by_dataset(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    broken = _broken(
        chain.stage("features"), TableKind.FEATURES, tmp_path, lambda t: t.drop(columns="kappa1")
    )
    out = tmp_path / "dataset.parquet"
    argv = ["dataset", str(broken), str(chain.stage("features", TRIALS[1])), "--out", str(out)]
    assert_refused(run(argv, capsys), "dataset", broken, r"missing column\(s\) kappa1", [out])


def _with_meta(source: Path, kind: TableKind, folder: Path, **changes: object) -> Path:
    """A copy of ``source`` in ``folder`` whose metadata has ``changes`` (None: key removed)."""
    table, meta = read_table_with_meta(source, kind, StoredMeta.from_json)
    return _write(table, meta.edited(**changes), folder / source.name)


def test_a_projected_trial_that_does_not_name_its_mesh_is_refused_by_features(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    projected = _with_meta(chain.stage("projected"), TableKind.PROJECTED, tmp_path, mesh=None)
    fault = r": its prosip metadata lacks the key 'mesh'$"
    _assert_features_refuse(chain, projected, "sink_a", tmp_path, capsys, fault)


def test_a_trajectory_whose_rate_is_text_is_refused_by_simulate_naming_the_key(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    broken = _with_meta(chain.trajectory, TableKind.TRAJECTORY, tmp_path, rate_hz="500 Hz")
    fault = r": its prosip metadata 'rate_hz' is '500 Hz'; it must be a number$"
    _assert_simulate_refuses(chain, broken, capsys, fault)


def test_a_motion_without_its_path_file_is_refused_by_plan_naming_the_key(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    broken = _with_meta(chain.motion, TableKind.MOTION, tmp_path, path_file=None)
    fault = r": its prosip metadata lacks the key 'path_file'$"
    _assert_plan_refuses(chain, broken, capsys, fault)
