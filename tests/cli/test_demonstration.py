"""``prosip demonstration``: every dataset stage of a trial in one process, the same bytes as
the stage verbs one after the other.

Each table records its provenance, whose inputs are named by the paths given on the command
line (``prosip demonstration`` names each stage's input by its path in ``--out-dir``, as the
stage verb would be given it). So both are run with the same relative paths, each in a folder
of its own whose ``demo`` and ``sink_a.npz`` link to the chain's dataset and curvature file.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import shlex
from pathlib import Path

import pytest

from prosip.cli import common, main
from prosip.project import objects
from prosip.project.description import DatasetDescription, read_description
from prosip.project.folders import TRIAL_STAGES
from tests.chain import SERIES, TRIALS, Chain, ok

EXPORT = f"demo/demos/{SERIES}/{TRIALS[0]}.csv"
DATASET = "demo/dataset.yaml"
SURFACE = "sink_a.npz"


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _folder(chain: Chain, folder: Path) -> Path:
    """``folder`` with links to the chain's dataset and curvature file."""
    folder.mkdir()
    (folder / "demo").symlink_to(chain.data, target_is_directory=True)
    (folder / SURFACE).symlink_to(chain.surface)
    return folder


def _demonstration(source: str, series: str, out: str) -> list[str]:
    return [
        "demonstration", source, "--dataset", DATASET, "--series", series, "--trial", TRIALS[0],
        "--surface", SURFACE, "--out-dir", out,
    ]  # fmt: skip


@pytest.fixture(scope="module")
def stage_verbs(chain: Chain, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A folder where the stage verbs made the first trial's tables, in ``trial/``."""
    folder = _folder(chain, tmp_path_factory.mktemp("stages") / "run")
    raw, filtered, tool, segmented, projected, features = (
        f"trial/{s}.parquet" for s in TRIAL_STAGES
    )
    on_sink = ["--dataset", DATASET, "--object", "sink_a"]
    with contextlib.chdir(folder):
        ok("read-tracking", EXPORT, "--out", raw)
        ok("filter", raw, "--out", filtered)
        ok("transform", filtered, "--dataset", DATASET, "--series", SERIES, "--out", tool)
        ok("segment", tool, *on_sink, "--out", segmented)
        ok("project", segmented, *on_sink, "--out", projected)
        ok("features", projected, *on_sink, "--surface", SURFACE, "--series", SERIES,
           "--trial", TRIALS[0], "--out", features)  # fmt: skip
    return folder


def test_one_process_writes_the_tables_of_the_stage_verbs_byte_for_byte(
    chain: Chain, stage_verbs: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(_folder(chain, tmp_path / "run"))
    assert main(_demonstration(EXPORT, SERIES, "trial")) == 0
    for stage in TRIAL_STAGES:
        ours, theirs = Path("trial", f"{stage}.parquet"), stage_verbs / "trial" / f"{stage}.parquet"
        assert _digest(ours) == _digest(theirs), stage


def test_a_batch_of_trials_loads_the_mesh_once_and_writes_the_bytes_of_each_run_alone(
    chain: Chain, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    loads: list[str] = []
    load = objects.object_mesh

    def counted(description: DatasetDescription, obj: str) -> objects.ObjectMesh:
        loads.append(obj)
        return load(description, obj)

    monkeypatch.setattr(objects, "object_mesh", counted)
    commands = [_demonstration(EXPORT, SERIES, out) for out in ("one", "two")]
    digests: list[dict[tuple[str, str], str]] = []
    for name, runs in (
        ("alone", commands),
        ("batch", [["batch", *(a for c in commands for a in ("-c", shlex.join(c)))]]),
    ):
        monkeypatch.chdir(_folder(chain, tmp_path / name))
        loads.clear()
        for argv in runs:
            monkeypatch.setattr(common, "_LOADED", {})  # a process of its own
            assert main(argv) == 0
        assert len(loads) == len(runs), name
        digests.append(
            {(o, s): _digest(Path(o, f"{s}.parquet")) for o in ("one", "two") for s in TRIAL_STAGES}
        )
    assert digests[0] == digests[1]


def test_a_mesh_file_that_changed_is_loaded_again(
    chain: Chain, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(_folder(chain, tmp_path / "run"))
    monkeypatch.setattr(common, "_LOADED", {})
    description = read_description(DATASET)
    first = common.loaded_object_mesh(description, "sink_a")
    assert common.loaded_object_mesh(description, "sink_a") is first
    mesh_file = description.mesh_path("sink_a")
    stat = mesh_file.stat()
    os.utime(mesh_file, ns=(stat.st_atime_ns, stat.st_mtime_ns + 1))
    try:
        again = common.loaded_object_mesh(description, "sink_a")
    finally:
        os.utime(mesh_file, ns=(stat.st_atime_ns, stat.st_mtime_ns))
    assert again is not first
    assert again.mesh.fingerprint == first.mesh.fingerprint


def test_a_raw_table_as_input_runs_the_stages_after_it(
    chain: Chain, stage_verbs: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(_folder(chain, tmp_path / "run"))
    Path("trial").mkdir()
    raw = Path("trial/raw.parquet")
    raw.write_bytes((stage_verbs / raw).read_bytes())
    assert main(_demonstration(str(raw), SERIES, "trial")) == 0
    assert _digest(raw) == _digest(stage_verbs / raw)
    assert _digest(Path("trial/features.parquet")) == _digest(
        stage_verbs / "trial/features.parquet"
    )


def test_the_reference_in_the_same_process_is_the_reference_of_a_process_of_its_own(
    chain: Chain, stage_verbs: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    truth = Path("truth/raw.parquet")
    digests = []
    for name, argv in (
        ("both", [*_demonstration(EXPORT, SERIES, "trial"), "--reference", str(truth),
                  "--reference-dir", "reference"]),
        ("alone", _demonstration(str(truth), SERIES, "reference")),
    ):  # fmt: skip
        monkeypatch.chdir(_folder(chain, tmp_path / name))
        truth.parent.mkdir()
        truth.write_bytes((stage_verbs / "trial/raw.parquet").read_bytes())
        assert main(argv) == 0
        digests.append([_digest(Path("reference", f"{s}.parquet")) for s in TRIAL_STAGES[1:]])
    assert digests[0] == digests[1]
    assert Path(tmp_path, "both/trial/features.parquet").is_file()


def test_a_reference_without_its_folder_is_refused_before_anything_is_written(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "trial"
    argv = [*_demonstration(str(chain.export()), SERIES, str(out)), "--reference", "t.parquet"]
    argv[argv.index(DATASET)] = str(chain.description)
    argv[argv.index(SURFACE)] = str(chain.surface)
    assert main(argv) == 1
    assert "--reference and --reference-dir go together" in capsys.readouterr().err
    assert not out.exists()


def test_a_missing_reference_is_refused_before_anything_is_written(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out, truth = tmp_path / "trial", tmp_path / "truth.parquet"
    argv = [*_demonstration(str(chain.export()), SERIES, str(out)), "--reference", str(truth),
            "--reference-dir", str(tmp_path / "reference")]  # fmt: skip
    argv[argv.index(DATASET)] = str(chain.description)
    argv[argv.index(SURFACE)] = str(chain.surface)
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{truth}: file not found" in err
    assert not out.exists() and not (tmp_path / "reference").exists()


def test_an_unknown_series_is_refused_before_anything_is_written(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "trial"
    argv = _demonstration(str(chain.export()), "mopping", str(out))
    argv[argv.index(DATASET)] = str(chain.description)
    argv[argv.index(SURFACE)] = str(chain.surface)
    assert main(argv) == 1
    assert "series 'mopping' is not in the dataset" in capsys.readouterr().err
    assert not out.exists()
