"""``prosip batch``: several verbs in one process write the bytes each writes on its own, and
the first that fails ends the batch, naming it."""

from __future__ import annotations

import hashlib
import shlex
from pathlib import Path

import pytest

from prosip.cli import main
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
