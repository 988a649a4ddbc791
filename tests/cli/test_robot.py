"""The robot verbs of the command line: plan, simulate, report-validation, and their refusals
of bad input."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from prosip.cli import main
from prosip.io.mesh import write_mesh
from prosip.io.tables import read_table, read_table_with_meta, write_table
from prosip.project.description import dict_from_pose
from prosip.project.pathfile import format_path_spec
from prosip.robot.trajectory import PATH, RETREAT
from prosip.tables.metadata import PathMeta, TrajectoryMeta
from prosip.tables.poses import table_from_poses
from prosip.tables.schemas import TableKind
from tests.dataset.shapes import plane_grid

POSE = {"position": [0.0, 0.0, 0.0], "quaternion_wxyz": [1.0, 0.0, 0.0, 0.0]}
T_ROBOT_OBJECT = np.eye(4)
T_ROBOT_OBJECT[:3, 3] = [0.55, 0.0, 0.0]


@pytest.fixture
def dataset(tmp_path: Path) -> Path:
    """A dataset whose object 'plate' stands 0.55 m in front of the robot; 'far' is not placed."""
    description = {
        "name": "lab",
        "rigid_body": "sponge",
        "training_object": "plate",
        "tool": {"sponge_size": [0.09, 0.06, 0.03], "T_body_tool": POSE},
        "sessions": {"s": {"T_object_tracking": POSE}},
        "objects": {"plate": "objects/plate.ply", "far": "objects/far.ply"},
        "series": {"ltr": {"object": "plate", "session": "s"}},
        "robot": {"objects": {"plate": dict_from_pose(T_ROBOT_OBJECT)}},
    }
    (tmp_path / "dataset.yaml").write_text(yaml.safe_dump(description))
    plate = plane_grid(half_size=0.08, cells=64)  # 2.5 mm cells, its normal +z
    write_mesh(
        tmp_path / "objects/plate.ply", plate.vertices + np.array([0.0, 0.0, 0.104]), plate.faces
    )
    return tmp_path


PATH_META = PathMeta("paths/plate/stroke.yaml", "ltr", ())
"""The metadata of the test motions: those of a path, as a baseline's motion has."""


def _motion(
    tmp_path: Path, obj: str = "plate", reach: float = 0.0, force: float | None = None
) -> Path:
    """A 40 mm stroke along y, tool pointing down at z = 0.1 m, 4 mm into the plate above,
    pressing with ``force`` [N] (None: no f_n)."""
    n = 41
    T = np.repeat(np.eye(4)[None], n, axis=0)
    T[:, :3, :3] = np.diag([-1.0, 1.0, -1.0])
    T[:, 1, 3] = np.linspace(-0.02, 0.02, n)
    T[:, 2, 3] = 0.1
    T[-5:, 0, 3] += reach
    eta = T.copy()  # the contact frame: its z into the plate, like the tool's
    eta[:, 2, 3] += 0.004
    table = pd.concat([table_from_poses(eta, "eta"), table_from_poses(T, "tool")], axis=1)
    table = table.assign(object=obj, **({} if force is None else {"f_n": force}))
    out = tmp_path / f"{obj}_motion.parquet"
    write_table(table, out, PATH_META)
    return out


SPEED = '{"robot": {"tcp_speed": 0.02}}'


def _plan(dataset: Path, motion: Path, out: Path, *extra: str) -> int:
    args = ["plan", "--dataset", str(dataset), "--motion", str(motion), "--out", str(out)]
    return main([*args, *extra])


def test_plan_carries_the_motion_s_force_and_contact_normal_into_the_trajectory(
    dataset: Path,
) -> None:
    out = dataset / "pressed.parquet"
    assert _plan(dataset, _motion(dataset, force=12.0), out, "--settings", SPEED) == 0
    table = read_table(out)
    retreat = table["segment"] == RETREAT
    assert (table.loc[~retreat, "f_n"] == 12.0).all() and (table.loc[retreat, "f_n"] == 0.0).all()
    # the contact frame's z looks into the plate: the normal out of it is +z
    np.testing.assert_allclose(
        table[["eta_nx", "eta_ny", "eta_nz"]], [[0.0, 0.0, 1.0]] * len(table)
    )
    plain = dataset / "plain.parquet"
    assert _plan(dataset, _motion(dataset), plain, "--settings", SPEED) == 0
    assert "f_n" not in read_table(plain)


def test_plan_writes_a_trajectory_at_the_configured_speed(dataset: Path) -> None:
    out = dataset / "trajectory.parquet"
    assert _plan(dataset, _motion(dataset), out, "--settings", SPEED) == 0
    table, meta = read_table_with_meta(out, TableKind.TRAJECTORY, TrajectoryMeta.from_json)
    on_path = table["segment"] == PATH
    # 40 mm at 20 mm/s: 2 s, a little more to speed up and slow down
    assert 2.0 < np.ptp(table.loc[on_path, "t"]) < 2.4
    np.testing.assert_allclose(table.loc[on_path, "tcp_px"], 0.55, atol=1e-4)
    assert meta.object == "plate" and meta.tcp_speed == 0.02 and meta.rate_hz == 500.0
    assert meta.motion == PATH_META  # the motion's metadata, carried on
    assert max(meta.limit_ratios.values()) <= 1.0


def test_plan_without_a_speed_or_features_is_refused(
    dataset: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = dataset / "trajectory.parquet"
    assert _plan(dataset, _motion(dataset), out) == 1
    assert "tcp_speed" in capsys.readouterr().err
    assert not out.exists()


def test_plan_of_an_object_the_dataset_does_not_place_names_it(
    dataset: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = dataset / "trajectory.parquet"
    code = _plan(dataset, _motion(dataset, "far"), out, "--settings", SPEED)
    assert code == 1
    err = capsys.readouterr().err
    assert "dataset.yaml" in err and "'far'" in err
    assert not out.exists()


def test_plan_of_an_unreachable_motion_names_the_pose_and_writes_nothing(
    dataset: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = dataset / "trajectory.parquet"
    motion = _motion(dataset, reach=3.0)
    assert _plan(dataset, motion, out, "--settings", SPEED) == 1
    # 20 approach poses, then the stroke's point 36 is the first one 3 m away
    assert "path index 56" in capsys.readouterr().err
    assert not out.exists()


def test_simulate_presses_the_sponge_on_the_plate_and_cleans_the_band(
    dataset: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    trajectory = dataset / "stroke.parquet"
    assert _plan(dataset, _motion(dataset), trajectory, "--settings", SPEED) == 0
    out = dataset / "validation/stroke.json"
    args = ["--dataset", str(dataset), "--object", "plate"]
    args += ["--trajectory", str(trajectory)]
    assert main(["simulate", *args, "--out", str(out)]) == 0
    metrics = json.loads(out.read_text())
    assert metrics["object"] == "plate" and metrics["path"] == "stroke"
    # every path point under the pressing face as the pad passes it, but the last one, where
    # the pad lifts off (measured 0.9955)
    assert metrics["contact_fraction"] > 0.99
    assert metrics["mount_collisions"] == 0 and metrics["link_collisions"] == 0
    # pressed 4 mm through the 300 N/m impedance in series with the 1500 N/m pad
    assert 0.7 < metrics["mean_force_n"] < 1.3
    assert metrics["band_cleaned_fraction"] > 0.9
    assert metrics["realtime_factor"] > 0
    table = dataset / "validation.csv"
    markdown = dataset / "validation.md"
    report = ["report-validation", str(out), "--out", str(table), "--markdown", str(markdown)]
    assert main(report) == 0
    row = pd.read_csv(table, keep_default_na=False).iloc[0]
    assert row["path"] == "stroke"
    assert row["contact_fraction"] == pytest.approx(metrics["contact_fraction"], abs=1e-4)
    assert row["shortfall"] == ""
    assert "| plate" in markdown.read_text()


def test_simulate_of_a_trajectory_without_joint_columns_writes_nothing(
    dataset: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = dataset / "bad.parquet"
    write_table(pd.DataFrame({"t": [0.0, 0.002]}), bad)
    out = dataset / "v.json"
    args = ["--dataset", str(dataset), "--object", "plate"]
    args += ["--trajectory", str(bad)]
    assert main(["simulate", *args, "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert "bad.parquet" in err and "segment" in err
    assert not out.exists()


def test_place_proposes_a_pose_that_reaches_the_path_and_check_names_misses(
    dataset: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path_file = dataset / "paths/plate/stroke.yaml"
    path_file.parent.mkdir(parents=True, exist_ok=True)
    path_file.write_text(
        format_path_spec("front", points=[[-0.03, 0.0, 0.104], [0.03, 0.0, 0.104]])
    )
    assert main(["place", "--dataset", str(dataset), "--object", "plate"]) == 0
    captured = capsys.readouterr()
    proposed = yaml.safe_load(captured.out)["robot"]["objects"]["plate"]
    assert "reaches every point of its 1 path(s)" in captured.err
    np.testing.assert_allclose(np.linalg.norm(proposed["quaternion_wxyz"]), 1.0, rtol=1e-9)
    description = yaml.safe_load((dataset / "dataset.yaml").read_text())
    description["robot"]["objects"]["plate"]["position"] = [3.0, 0.0, 0.0]
    (dataset / "dataset.yaml").write_text(yaml.safe_dump(description))
    assert main(["place", "--dataset", str(dataset), "--object", "plate", "--check"]) == 1
    err = capsys.readouterr().err
    assert "path stroke: out of reach at checked points [0, 1, 2" in err
    assert "prosip place without --check" in err.replace("`", "")
