"""The check that a broken input is refused as a user needs it: one line naming the file and
the fault, exit status 1, no traceback, no output left behind (the inputs: tests/chain.py)."""

from __future__ import annotations

import re
import subprocess
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from prosip.cli import main
from prosip.io.record import read_record, write_record
from prosip.model.record import SUBMODEL_FORMAT


@dataclass(frozen=True)
class Refusal:
    """What a verb printed and returned."""

    code: int
    lines: list[str]

    @property
    def last(self) -> str:
        return self.lines[-1] if self.lines else ""


def run(argv: Sequence[str], capsys: pytest.CaptureFixture[str]) -> Refusal:
    """Run a verb in this process; its exit status and the lines of its stderr."""
    code = main(list(argv))
    return Refusal(code, [line for line in capsys.readouterr().err.splitlines() if line.strip()])


def run_apart(argv: Sequence[str], timeout: float = 300.0) -> Refusal:
    """Run a verb in a process of its own: a crash in native code (a segmentation fault) or a
    hang shows as such instead of taking the test session with it."""
    command = [sys.executable, "-m", "prosip.cli", *argv]
    result = subprocess.run(command, capture_output=True, text=True, timeout=timeout, check=False)
    return Refusal(result.returncode, [line for line in result.stderr.splitlines() if line.strip()])


def assert_refused(
    result: Refusal, verb: str, file: Path | str, fault: str, outputs: Sequence[Path] = ()
) -> None:
    """The verb refused its input as a user needs it: exit status 1, no traceback, the last
    line ``prosip <verb>: error: <file>...: <fault>`` (``fault`` a regular expression), and
    none of ``outputs`` (nor a temporary file beside them) left behind."""
    text = "\n".join(result.lines)
    print("MSG:", result.last)
    assert result.code == 1, text
    assert "Traceback" not in text and "internal error" not in text, text
    assert result.last.startswith(f"prosip {verb}: error: {file}"), text
    assert re.search(fault, result.last), text
    for out in outputs:
        assert not out.exists(), f"{out} was left behind"
        if out.parent.is_dir():
            assert not list(out.parent.glob(f".{out.name}.*")), f"a temporary {out} was left"


Tamper = Callable[[dict[str, np.ndarray], dict[str, Any]], None]
"""An edit of a sub-model's arrays and description, in place."""


def rewrite_submodel(npz: Path, tamper: Tamper) -> None:
    """Write the sub-model file ``npz`` again after ``tamper``, with a valid checksum: as
    another program (or a bug of ours) would write it, so that the values must be refused."""
    meta, arrays = read_record(npz, SUBMODEL_FORMAT)
    arrays = {name: np.array(value) for name, value in arrays.items()}
    written = ("format", "format_version", "prosip_version", "arrays")  # write_record's own
    meta = {k: v for k, v in meta.items() if k not in written}
    tamper(arrays, meta)
    write_record(npz, SUBMODEL_FORMAT, arrays, meta)
