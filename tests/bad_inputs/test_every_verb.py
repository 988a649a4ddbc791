"""Every verb, given a missing, an empty or a garbage file or a folder for each of its inputs,
or an output it cannot write (its folder is a file, or read-only): one line naming the file,
exit status 1, no traceback, nothing written."""

from __future__ import annotations

import os
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

from prosip.io.sidecar import sidecar_path
from tests.bad_inputs.conftest import assert_refused, run
from tests.chain import SERIES, TRIALS, Chain


@dataclass(frozen=True)
class In:
    """An input file of a verb: a chain attribute (``stage:<name>`` for a trial's table,
    ``models:<k>`` for a model file), written after ``prefix`` in its argument."""

    of: str
    prefix: str = ""

    def path(self, chain: Chain) -> Path:
        kind, _, detail = self.of.partition(":")
        if kind == "stage":
            return chain.stage(detail)
        if kind == "models":
            return chain.models[int(detail)]
        value = getattr(chain, kind)
        return Path(value() if callable(value) else value)


@dataclass(frozen=True)
class Out:
    """An output of a verb, by file name."""

    name: str


Token = str | In | Out
D = In("description")
ON = ["--object", "sink_a"]

VERBS: dict[str, list[Token]] = {
    "synth": [Out("world")],
    "read-tracking": [In("export"), "--out", Out("raw.parquet")],
    "filter": [In("stage:raw"), "--out", Out("filtered.parquet")],
    "transform": [In("stage:filtered"), "--dataset", D, "--series", SERIES, "--out",
                  Out("tool.parquet")],
    "segment": [In("stage:tool"), "--dataset", D, *ON, "--out", Out("segmented.parquet")],
    "project": [In("stage:segmented"), "--dataset", D, *ON, "--out", Out("projected.parquet")],
    "forces": [In("stage:segmented"), "--ft", In("force_export"), "--raw", In("stage:raw"),
               "--dataset", D, *ON, "--out", Out("wrench.parquet")],
    "surface": ["--dataset", D, *ON, "--out", Out("curvature.npz")],
    "features": [In("stage:projected"), "--dataset", D, *ON, "--surface", In("surface"),
                 "--series", SERIES, "--trial", TRIALS[0], "--wrench", In("stage:wrench"),
                 "--out", Out("features.parquet")],
    "dataset": [In("stage:features"), "--out", Out("dataset.parquet")],
    "check-reference": ["--features", In("features"), "--reference", In("features"),
                        "--dataset", D, "--out", Out("check.json")],
    "train": ["--features", In("features"), "--series", "all", "--out", Out("all.npz")],
    "generate --method prosip": ["--models", In("models:0"), In("models:1"), "--path",
                                 In("path"), "--out", Out("motion.parquet")],
    "generate --method kernel_regression": ["--features", In("features"), "--path", In("path"),
                                            "--out", Out("kernel.parquet")],
    "generate --method constant": ["--features", In("features"), "--path", In("path"), "--out",
                                   Out("constant.parquet")],
    "evaluate-model": ["--features", In("features"), "--out", Out("evaluation.csv")],
    "annotate": ["--dataset", D, "--path-file", In("path_file"), "--surface", In("surface"),
                 "--out", Out("path.parquet")],
    "evaluate": ["--dataset", D, "--path-file", In("path_file"), "--path", In("path"),
                 "--motion", In("motion", "prosip="), "--out", Out("errors.csv")],
    "place": ["--dataset", D, *ON],
    "plan": ["--dataset", D, "--motion", In("motion"), "--models", In("models:0"), "--out",
             Out("trajectory.parquet")],
    "simulate": ["--dataset", D, *ON, "--trajectory", In("trajectory"), "--out",
                 Out("sim.json"), "--run-out", Out("run.parquet")],
    "report-generalization": [In("evaluation"), "--out", Out("g.csv"), "--markdown",
                              Out("g.md")],
    "report-validation": [In("simulation"), "--out", Out("v.csv"), "--markdown", Out("v.md")],
    "figure-dataset": [In("features"), "--out", Out("dataset.png")],
    "figure-motions": ["--motions", In("motion"), "--labels", "sink_a", "--xi-out",
                       Out("xi.png"), "--weights-out", Out("weights.png")],
    "record-dataset": ["--dataset", D, *ON, "--curvature", In("surface"), "--features",
                       In("features"), "--trials", In("trial"), "--out", Out("dataset.rrd")],
    "record-path": ["--dataset", D, *ON, "--motion", In("motion"), "--trajectory",
                    In("trajectory"), "--simulation", In("simulation_run"), "--out",
                    Out("path.rrd")],
    "report-page": ["--name", "demo", "--features", In("features"), "--tables",
                    In("evaluation"), "--out", Out("index.html")],
}  # fmt: skip
"""Each verb's arguments on the chain's valid files (``generate`` once a method of each kind:
the key is the verb and its leading options)."""

FAULTS = ("missing", "empty", "garbage", "folder")
GARBAGE = b"\x00\x9c\xff garbage \x89PNG\r\n\x1a\n" * 40


def _input_cases() -> Iterator[tuple[str, int, str]]:
    for verb, tokens in VERBS.items():
        for slot, token in enumerate(tokens):
            if isinstance(token, In) and token.of != "trial":
                yield from ((verb, slot, fault) for fault in FAULTS)


def _broken(source: Path, fault: str, folder: Path, model: bool) -> Path:
    """A broken stand-in for ``source``: missing, empty, garbage or a folder, under the same
    name (a model keeps a copy of its sidecar; dataset.yaml is alone in its folder)."""
    broken = folder / fault / source.name
    broken.parent.mkdir(parents=True)
    if fault == "folder":
        broken.mkdir()
    elif fault == "empty":
        broken.write_bytes(b"")
    elif fault == "garbage":
        broken.write_bytes(GARBAGE)
    if fault in ("empty", "garbage") and model:
        sidecar_path(broken).write_bytes(sidecar_path(source).read_bytes())
    return broken


def _argv(chain: Chain, verb: str, out: Path, replace: dict[int, str] | None = None) -> list[str]:
    argv = verb.split()
    for slot, token in enumerate(VERBS[verb]):
        if replace and slot in replace:
            argv.append(replace[slot])
        elif isinstance(token, In):
            argv.append(f"{token.prefix}{token.path(chain)}")
        elif isinstance(token, Out):
            argv.append(str(out / token.name))
        else:
            argv.append(token)
    return argv


def _outputs(verb: str, out: Path) -> list[Path]:
    return [out / token.name for token in VERBS[verb] if isinstance(token, Out)]


@pytest.mark.parametrize(("verb", "slot", "fault"), list(_input_cases()))
def test_a_verb_given_a_broken_input_names_it_in_one_line(
    chain: Chain,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    verb: str,
    slot: int,
    fault: str,
) -> None:
    token = VERBS[verb][slot]
    assert isinstance(token, In)
    # A model file is a pair: a missing pair is named by its sidecar, read first.
    model = token.of.startswith("models")
    broken = _broken(token.path(chain), fault, tmp_path, model)
    out = tmp_path / "out"
    result = run(_argv(chain, verb, out, {slot: f"{token.prefix}{broken}"}), capsys)
    named = sidecar_path(broken) if model and fault in ("missing", "folder") else broken
    assert_refused(result, verb.split()[0], named, r".", _outputs(verb, out))


def _read_only_folder(tmp_path: Path) -> Path:
    """A folder this process cannot write in: a read-only copy's permissions do not hold for
    root (as in CI), the kernel's /sys does."""
    if os.geteuid() == 0:
        return Path("/sys/prosip-output")
    folder = tmp_path / "read-only"
    folder.mkdir()
    folder.chmod(0o555)
    return folder


@pytest.mark.parametrize(
    "verb", [v for v, tokens in VERBS.items() if any(isinstance(t, Out) for t in tokens)]
)
@pytest.mark.parametrize("where", ["parent_is_a_file", "read_only_folder"])
def test_a_verb_that_cannot_write_its_output_says_so_before_any_work(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str], verb: str, where: str
) -> None:
    if where == "parent_is_a_file":
        (tmp_path / "a_file").write_text("not a folder", encoding="utf-8")
        out = tmp_path / "a_file" / "out"
    else:
        out = _read_only_folder(tmp_path)
    first = next(token for token in VERBS[verb] if isinstance(token, Out))
    result = run(_argv(chain, verb, out), capsys)
    refused = (result, verb.split()[0], out / first.name, r"cannot be written: ")
    assert_refused(*refused, _outputs(verb, out))
