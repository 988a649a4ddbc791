"""The recording verbs of the command line: record-dataset and record-path (after plan and
simulate --run-out) write recordings the rerun-sdk reads back, report-page writes a page that
opens in headless Chromium with the CSV files' numbers; and their refusals of bad input."""

from __future__ import annotations

import base64
import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from prosip.cli import main
from prosip.geometry.curvature import Curvature
from prosip.io.curvature import write_curvature
from prosip.io.mesh import write_mesh
from prosip.io.tables import read_table, read_table_with_meta, write_table
from prosip.project.description import dict_from_pose
from prosip.project.folders import ResultsFolder
from prosip.tables.columns import XI_COLUMNS
from prosip.tables.metadata import ConditionedMeta, Conditioning, RunMeta
from prosip.tables.poses import table_from_poses
from prosip.tables.schemas import TableKind
from tests.dataset.shapes import plane_grid
from tests.viz.chromium import chromium_or_skip, load_page
from tests.viz.examples import demo_trial, read_recording, verify

POSE = {"position": [0.0, 0.0, 0.0], "quaternion_wxyz": [1.0, 0.0, 0.0, 0.0]}
T_ROBOT_PLATE = np.eye(4)
T_ROBOT_PLATE[:3, 3] = [0.55, 0.0, 0.0]
TRIALS = [("ltr", "t00", 200), ("ltr", "t01", 180), ("rtl", "t00", 160)]


@pytest.fixture
def lab(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A dataset folder ``data/lab`` whose plate stands 0.55 m in front of the robot, 0.104 m
    up, and the results of its dataset stages in ``results/lab`` (the working folder)."""
    monkeypatch.chdir(tmp_path)
    data = tmp_path / "data/lab"
    description = {
        "name": "lab",
        "rigid_body": "sponge",
        "training_object": "plate",
        "tool": {"sponge_size": [0.09, 0.06, 0.03], "T_body_tool": POSE},
        "sessions": {"s": {"T_object_tracking": POSE}},
        "objects": {"plate": "objects/plate.ply"},
        "series": {name: {"object": "plate", "session": "s"} for name in ("ltr", "rtl")},
        "robot": {"objects": {"plate": dict_from_pose(T_ROBOT_PLATE)}},
    }
    data.mkdir(parents=True)
    (data / "dataset.yaml").write_text(yaml.safe_dump(description))
    plate = plane_grid(half_size=0.08, cells=32)
    write_mesh(
        data / "objects/plate.ply", plate.vertices + np.array([0.0, 0.0, 0.104]), plate.faces
    )
    results = ResultsFolder(Path("results/lab"))
    x = plate.vertices[:, 0]
    axis = np.tile([1.0, 0.0, 0.0], (len(x), 1))
    write_curvature(results.curvature("plate"), Curvature(20 * x, -5 * x, axis, axis[:, ::-1]))
    features = []
    for k, (series, name, n) in enumerate(TRIALS):
        trial = demo_trial(series, name, n, seed=k)
        write_table(trial.raw, results.trial("demos", series, name, "raw"))
        write_table(trial.segmented, results.trial("demos", series, name, "segmented"))
        features.append(trial.features.assign(object="plate"))
    write_table(pd.concat(features, ignore_index=True), results.features())
    return tmp_path


def _record_dataset(trials: list[tuple[str, str, int]], out: str) -> int:
    results = ResultsFolder(Path("results/lab"))
    folders = [str(results.trial("demos", s, t, "raw").parent) for s, t, _ in trials]
    return main(
        [
            "record-dataset", "--dataset", "data/lab", "--object", "plate",
            "--curvature", str(results.curvature("plate")), "--features", str(results.features()),
            "--trials", *folders, "--out", out,
        ]
    )  # fmt: skip


def test_record_dataset_writes_every_trial_s_contact_points(lab: Path) -> None:
    out = "results/lab/recordings/dataset.rrd"
    assert _record_dataset(TRIALS, out) == 0
    assert verify(Path(out)).returncode == 0
    contents = read_recording(Path(out))
    assert contents.recording_ids == ["lab/dataset"] and contents.blueprints == 1
    features = read_table("results/lab/dataset/features.parquet")
    for (series, trial), rows in features.groupby(["series", "trial"]):
        assert contents.rows[f"/world/demos/{series}/{trial}/contact_points"] == len(rows)


def test_record_dataset_of_a_trial_the_dataset_lacks_names_it_and_writes_nothing(
    lab: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    stray = ResultsFolder(Path("results/lab")).trial("demos", "rtl", "t09", "raw")
    stray.parent.mkdir(parents=True)
    out = "results/lab/recordings/dataset.rrd"
    assert _record_dataset([*TRIALS, ("rtl", "t09", 0)], out) == 1
    assert "series 'rtl', trial 't09'" in capsys.readouterr().err
    assert not Path(out).exists()


def _stroke_motion(path: Path) -> Path:
    """A 40 mm stroke along y at z = 0.1 m, the tool pointing down, 4 mm into the plate."""
    n = 41
    T = np.repeat(np.eye(4)[None], n, axis=0)
    T[:, :3, :3] = np.diag([-1.0, 1.0, -1.0])
    T[:, 1, 3] = np.linspace(-0.02, 0.02, n)
    T[:, 2, 3] = 0.1
    eta = T.copy()
    eta[:, 2, 3] += 0.004
    table = pd.concat(
        [
            pd.DataFrame({"object": "plate", "path": "stroke", "point": np.arange(n)}),
            pd.DataFrame({"s": np.linspace(0.0, 1.0, n)}),
            table_from_poses(eta, "eta"),
            table_from_poses(T, "tool"),
        ],
        axis=1,
    )
    for column in XI_COLUMNS:
        table[column] = 0.004 if column == "d_z" else 0.0
        table[f"var_{column}"] = 1e-8
    table["w_0"], table["w_1"] = 0.7, 0.3
    conditioning = Conditioning(
        series=("ltr",), aggregation="intent", used=("all", "ltr"), features="mean",
        curvature="tool", in_range_fraction=(1.0, 1.0), extrapolated_fraction=0.0,
    )  # fmt: skip
    meta = ConditionedMeta("paths/plate/stroke.yaml", (), conditioning)
    write_table(table, path, meta)
    return path


def test_plan_simulate_and_record_path_play_back_the_stroke(lab: Path) -> None:
    common = ["--dataset", "data/lab"]
    motion = _stroke_motion(Path("motion.parquet"))
    speed = '{"robot": {"tcp_speed": 0.02}}'
    plan = ["plan", *common, "--motion", str(motion), "--out", "trajectory.parquet"]
    assert main([*plan, "--settings", speed]) == 0
    simulate = ["simulate", *common, "--object", "plate", "--trajectory", "trajectory.parquet"]
    assert main([*simulate, "--out", "stroke.json", "--run-out", "stroke.run.parquet"]) == 0
    run, cleaned = read_table_with_meta("stroke.run.parquet", TableKind.RUN, RunMeta.from_json)
    metrics = json.loads(Path("stroke.json").read_text())
    assert len(run) == metrics["steps"]
    assert (cleaned.object, cleaned.path, cleaned.trajectory) == (
        "plate", "trajectory", "trajectory.parquet"
    )  # fmt: skip
    assert len(cleaned.cleaned_points) == len(cleaned.cleaned_steps) > 0
    assert metrics["cleaned_area_m2"] > 0
    assert run["cleaned_area_m2"].iloc[-1] == pytest.approx(metrics["cleaned_area_m2"])
    out = Path("results/lab/recordings/plate/stroke.rrd")
    record = ["record-path", *common, "--object", "plate", "--motion", str(motion)]
    record += ["--trajectory", "trajectory.parquet", "--simulation", "stroke.run.parquet"]
    assert main([*record, "--out", str(out)]) == 0
    assert verify(out).returncode == 0
    contents = read_recording(out)
    trajectory = read_table("trajectory.parquet")
    assert contents.recording_ids == ["lab/plate/stroke"]
    assert {n for e, n in contents.rows.items() if "/joints/" in e} == {len(trajectory)}
    assert contents.rows["/world/object/tool"] == 41
    assert contents.rows["/simulation/force"] == len(run)


PNG = base64.b64decode(
    "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8z8BQDwAEhQGAhKmMIQAAAABJRU5ErkJggg=="
)


def _report_files(report: Path) -> list[Path]:
    """Report tables as the report verbs write them (%.4g), with their kinds of cells."""
    rng = np.random.default_rng(12)
    report.mkdir(parents=True, exist_ok=True)
    tables = {
        "model_evaluation": pd.DataFrame(
            {"method": ["prosip", "promp_time"], "series": "ltr", "n_trials": [12, 12],
             "log_lik": rng.normal(20, 5, 2), "rmse_xi": rng.uniform(0, 0.05, 2)}
        ),
        "validation": pd.DataFrame(
            {"object": ["plate", "plate"], "path": ["stroke", "back"],
             "contact_fraction": [1.0, 0.9812], "mean_force_n": rng.uniform(0.5, 2, 2),
             "cleaned_area_m2": rng.uniform(0.001, 0.01, 2), "shortfall": ["", "tcp_speed"]}
        ),
    }  # fmt: skip
    files = []
    for name, table in tables.items():
        file = report / f"{name}.csv"
        table.to_csv(file, index=False, float_format="%.4g")
        files.append(file)
    return files


def test_report_page_opens_in_chromium_with_the_csv_numbers_and_recording_commands(
    lab: Path,
) -> None:
    report = Path("results/lab/report")
    tables = _report_files(report)
    (report / "dataset.png").write_bytes(PNG)
    recording = Path("results/lab/recordings/plate/stroke.rrd")
    recording.parent.mkdir(parents=True)
    recording.write_bytes(b"\0" * 2_500_000)
    page = report / "index.html"
    args = ["report-page", "--name", "lab", "--features", "results/lab/dataset/features.parquet"]
    args += ["--tables", *map(str, tables), "--figures", str(report / "dataset.png")]
    assert main([*args, "--recordings", str(recording), "--out", str(page)]) == 0
    loaded = load_page(chromium_or_skip(), page)
    assert loaded.problems == []
    shown = {t["section"]: t for t in loaded.tables}
    for file in tables:
        csv = pd.read_csv(file, dtype=str, keep_default_na=False)
        table = shown[file.stem.replace("_", "-")]
        assert table["header"] == list(csv.columns)
        assert table["rows"] == csv.to_numpy().tolist()
        numbers = pd.read_csv(file).select_dtypes("number")
        cells = pd.DataFrame(table["rows"], columns=table["header"])[numbers.columns]
        np.testing.assert_array_equal(cells.astype(float).to_numpy(), numbers.to_numpy())
    assert shown["dataset"]["rows"][-1] == [
        "all",
        "plate",
        "3",
        str(sum(n // 2 - 1 for *_, n in TRIALS)),
        "not learned: no force/torque exports",
    ]
    assert shown["recordings"]["rows"] == [
        ["plate / stroke", "rerun results/lab/recordings/plate/stroke.rrd", "2.5"]
    ]


def test_report_page_takes_at_most_one_dataset(
    lab: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    features = "results/lab/dataset/features.parquet"
    out = Path("index.html")
    assert (
        main(["report-page", "--name", "lab", "--features", features, features, "--out", str(out)])
        == 1
    )
    assert "--features takes one dataset" in capsys.readouterr().err
    assert not out.exists()


def test_report_page_shows_each_path_s_picture_beside_its_recording_or_says_there_is_none(
    lab: Path,
) -> None:
    # a path that failed has neither recording nor picture: the page says so and is written
    recordings = [Path(f"results/lab/recordings/plate/{p}.rrd") for p in ("stroke", "back")]
    recordings[0].parent.mkdir(parents=True)
    for file in recordings:
        file.write_bytes(b"\0" * 1000)
    picture = Path("pictures/plate/stroke.png")
    picture.parent.mkdir(parents=True)
    picture.write_bytes(PNG)
    page = Path("index.html")
    failed = "results/lab/recordings/plate/failed.rrd"
    args = ["report-page", "--name", "lab", "--recordings", *map(str, recordings), failed]
    args += ["--pictures", str(picture), "pictures/plate/back.png", "--models-from", "lab2"]
    assert main([*args, "--out", str(page)]) == 0
    text = page.read_text(encoding="utf-8")
    cards = text.split('<figure class="card">')[1:]
    assert [c[c.index("<b>") + 3 : c.index("</b>")] for c in cards] == [
        "plate / stroke", "plate / back", "plate / failed"
    ]  # fmt: skip
    assert f"data:image/png;base64,{base64.b64encode(PNG).decode()}" in cards[0]
    assert "<code>rerun results/lab/recordings/plate/stroke.rrd</code>" in cards[0]
    assert "no picture" in cards[1] and "no picture" not in cards[0]
    assert "no picture" in cards[2] and "no recording" in cards[2] and "<code>" not in cards[2]
    assert "The models of this run came from lab2" in text
    assert load_page(chromium_or_skip(), page).problems == []
