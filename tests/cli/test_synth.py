"""``prosip synth``: the demo world never replaces a folder it did not make, and bad settings
end in one line."""

from __future__ import annotations

from pathlib import Path

import pytest

from prosip.cli import main


def _run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    code = main(argv)
    return code, capsys.readouterr().err


def test_synth_refuses_to_overwrite_a_folder_it_did_not_make(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    mine = tmp_path / "mylab"
    (mine / "demos").mkdir(parents=True)
    (mine / "demos" / "take.csv").write_text("precious")
    code, err = _run(
        ["synth", str(mine), "--settings", '{"synth": {"trials": [1, 1, 1, 1]}}'], capsys
    )
    assert code == 1 and "refusing to overwrite" in err
    assert (mine / "demos" / "take.csv").read_text() == "precious"


def test_synth_refuses_trial_counts_that_do_not_match_the_series(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "demo"
    code, err = _run(["synth", str(out), "--settings", '{"synth": {"trials": [1, 1]}}'], capsys)
    assert code == 1 and "synth.trials is [1, 1]; it must have 4 counts" in err
    assert not out.exists()
