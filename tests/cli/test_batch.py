"""``prosip batch``: several verbs in one process write the bytes each writes on its own, and
the first that fails ends the batch, naming it."""

from __future__ import annotations

import hashlib
import json
import shlex
from pathlib import Path

import pytest

from prosip.cli import main
from prosip.tables.provenance import PROVENANCE_KEY
from tests.chain import Chain


def _predictions(chain: Chain, out: Path) -> list[list[str]]:
    on_path = ["--features", str(chain.features), "--path", str(chain.path)]
    return [
        ["generate", "--method", "constant", *on_path, "--out", str(out / "constant.parquet")],
        [
            "generate",
            "--method",
            "kernel_regression",
            *on_path,
            "--out",
            str(out / "kernel.parquet"),
        ],
    ]


def _batch(commands: list[list[str]]) -> list[str]:
    return ["batch", *(a for c in commands for a in ("-c", shlex.join(c)))]


def _digests(folder: Path) -> dict[str, str]:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in folder.iterdir()}


def test_a_batch_writes_the_bytes_its_verbs_write_one_by_one(chain: Chain, tmp_path: Path) -> None:
    alone, batched = tmp_path / "alone", tmp_path / "batched"
    alone.mkdir(), batched.mkdir()
    for command in _predictions(chain, alone):
        assert main(command) == 0
    assert main(_batch(_predictions(chain, batched))) == 0
    assert _digests(batched) == _digests(alone) and len(_digests(alone)) == 2


def test_the_first_failing_command_ends_the_batch_naming_it(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    missing = ["generate", "--method", "constant", "--features", str(tmp_path / "none.parquet"),
               "--path", str(chain.path), "--out", str(tmp_path / "never.parquet")]  # fmt: skip
    first, last = _predictions(chain, tmp_path)
    assert main(_batch([first, missing, last])) == 1
    err = capsys.readouterr().err.splitlines()
    assert f"prosip generate: error: {tmp_path / 'none.parquet'}: file not found" in err
    assert err[-1] == (
        "prosip batch: error: command 2 of 3 (prosip generate) failed with status 1; "
        "the 1 after it did not run"
    )
    assert (tmp_path / "constant.parquet").is_file()
    assert not (tmp_path / "kernel.parquet").exists() and not (tmp_path / "never.parquet").exists()


@pytest.mark.parametrize("command", ["", "batch -c 'info x'", "info 'unclosed"])
def test_a_command_that_is_no_verb_is_refused_before_any_runs(
    chain: Chain, tmp_path: Path, command: str, capsys: pytest.CaptureFixture[str]
) -> None:
    first = shlex.join(_predictions(chain, tmp_path)[0])
    assert main(["batch", "-c", first, "-c", command]) == 1
    assert capsys.readouterr().err.count("\n") == 1
    assert not (tmp_path / "constant.parquet").exists()


def _refused(chain: Chain, tmp_path: Path) -> list[str]:
    return ["generate", "--method", "constant", "--features", str(tmp_path / "none.parquet"),
            "--path", str(chain.path), "--out", str(tmp_path / "never.parquet")]  # fmt: skip


def test_a_refusal_with_a_failure_record_is_recorded_and_what_was_left_unrun_is_removed(
    chain: Chain, tmp_path: Path
) -> None:
    first, last = _predictions(chain, tmp_path)
    stale = tmp_path / "kernel.parquet"
    stale.write_bytes(b"an earlier run's")
    record = tmp_path / "failure.json"
    labels = ["--label", "object=sink_a", "--label", "path=inner_rim"]
    batch = [*_batch([first, _refused(chain, tmp_path), last]), "--failure-record", str(record)]
    assert main([*batch, *labels]) == 0
    written = json.loads(record.read_text())
    assert (written["object"], written["path"], written["failed_verb"]) == (
        "sink_a",
        "inner_rim",
        "generate",
    )
    assert written["failure"] == (
        f"prosip generate: error: {tmp_path / 'none.parquet'}: file not found"
    )
    assert written[PROVENANCE_KEY]["stage"] == "batch"
    assert (tmp_path / "constant.parquet").is_file() and not stale.exists()


def test_a_fault_of_prosip_is_no_refusal_and_still_ends_the_batch(
    chain: Chain, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import prosip.cli.model as verbs

    def broken(*_: object, **__: object) -> None:
        raise ZeroDivisionError("a bug")

    monkeypatch.setattr(verbs, "made_by", broken)
    record = tmp_path / "failure.json"
    first = _predictions(chain, tmp_path)[0]
    assert main([*_batch([first]), "--failure-record", str(record)]) == 1
    assert not record.exists()


def test_a_tried_command_that_is_refused_lets_the_batch_go_on(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    first, last = _predictions(chain, tmp_path)
    tried = ["-t", shlex.join(_refused(chain, tmp_path))]
    assert main([*_batch([first]), *tried, *_batch([last])[1:]]) == 0
    assert (tmp_path / "constant.parquet").is_file() and (tmp_path / "kernel.parquet").is_file()
    assert "prosip batch: warning: command 2 (prosip generate) was refused; going on" in (
        capsys.readouterr().err
    )


@pytest.mark.parametrize("label", ["object", "=sink_a"])
def test_a_label_that_is_no_key_and_value_is_refused_before_any_runs(
    chain: Chain, tmp_path: Path, label: str, capsys: pytest.CaptureFixture[str]
) -> None:
    first = _predictions(chain, tmp_path)[0]
    record = ["--failure-record", str(tmp_path / "f.json")]
    assert main([*_batch([first]), *record, "--label", label]) == 1
    assert "labels must be KEY=VALUE" in capsys.readouterr().err
    assert not (tmp_path / "constant.parquet").exists()
