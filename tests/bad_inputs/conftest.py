"""A small valid chain of every verb's inputs, built once, and the check that a broken input is
refused as a user needs it: one line naming the file and the fault, exit status 1, no
traceback, no output left behind.

The demo world is generated with one or two trials per series; its training sink is replaced
by a coarse mesh of the same shape, so that every stage on it takes a second or two.
"""

from __future__ import annotations

import dataclasses
import re
import shutil
import subprocess
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from prosip.cli import main
from prosip.io.mesh import write_mesh
from prosip.project.pathfile import format_path_spec
from prosip.synth.sink import make_sink, sink_profile, sink_surface_point
from prosip.synth.world import SINKS

FAST_TRAINING = '{"model": {"curvature": "object", "mle_max_iter": 30, "map_max_iter": 5}}'
SERIES = "front_edge_ltr"
TRIALS = ("trial_00", "trial_01")
COARSE = {"n_theta": 200, "fine_spacing": 0.003, "coarse_spacing": 0.01}


@dataclass(frozen=True)
class Chain:
    """Every input of the verbs, made by the verbs themselves from a small demo world.

    Attributes:
        data: the dataset folder (dataset.yaml, objects/, demos/, paths/).
        results: the results of the chain: ``<series>/<trial>/<stage>.parquet``, ``sink_a.npz``,
            ``features.parquet``, ``models/``, ``path.parquet``, ``motion.parquet``,
            ``trajectory.parquet``.
    """

    data: Path
    results: Path

    @property
    def description(self) -> Path:
        return self.data / "dataset.yaml"

    def export(self, trial: str = TRIALS[0]) -> Path:
        return self.data / "demos" / SERIES / f"{trial}.csv"

    def stage(self, name: str, trial: str = TRIALS[0]) -> Path:
        return self.trial(trial) / f"{name}.parquet"

    def trial(self, trial: str = TRIALS[0]) -> Path:
        """The folder of a trial's stage tables, ``<series>/<trial>`` as the workflow's."""
        return self.results / SERIES / trial

    @property
    def surface(self) -> Path:
        return self.results / "sink_a.npz"

    @property
    def features(self) -> Path:
        return self.results / "features.parquet"

    @property
    def models(self) -> list[Path]:
        return [self.results / "models" / f"{name}.npz" for name in ("all", SERIES)]

    @property
    def path_file(self) -> Path:
        return self.data / "paths" / "sink_a" / "corner.yaml"

    @property
    def path(self) -> Path:
        return self.results / "path.parquet"

    @property
    def motion(self) -> Path:
        return self.results / "motion.parquet"

    @property
    def trajectory(self) -> Path:
        return self.results / "trajectory.parquet"

    @property
    def simulation(self) -> Path:
        return self.results / "simulation.json"

    @property
    def simulation_run(self) -> Path:
        return self.results / "simulation.run.parquet"

    @property
    def evaluation(self) -> Path:
        return self.results / "evaluation.csv"


def ok(*argv: str) -> None:
    """Run a verb that must succeed."""
    code = main(list(argv))
    assert code == 0, f"prosip {' '.join(argv)} failed"


def _coarse_training_sink(data: Path) -> None:
    """sink_a as a coarse mesh of the same shape, and a path by points round its corner."""
    spec = dataclasses.replace(SINKS["sink_a"], **COARSE)
    write_mesh(data / "objects" / "sink_a.ply", *make_sink(spec))
    start, end = sink_profile(spec).parts["front_edge"]
    theta = np.deg2rad([200.0, 215.0, 230.0])
    points = sink_surface_point(spec, theta, np.full(3, start + 0.5 * (end - start)))
    data.joinpath("paths", "sink_a", "corner.yaml").write_text(
        format_path_spec(SERIES, points=points.round(6)), encoding="utf-8"
    )


@pytest.fixture(scope="session")
def chain(tmp_path_factory: pytest.TempPathFactory) -> Chain:
    """The small valid chain (about a minute to build)."""
    root = tmp_path_factory.mktemp("chain")
    data, results = root / "demo", root / "results"
    ok("synth", str(data), "--settings", '{"synth": {"trials": [2, 1, 1, 1]}}')
    ok("synth-paths", str(data))
    _coarse_training_sink(data)
    made = Chain(data, results)
    dataset = ["--dataset", str(data)]
    on_sink = [*dataset, "--object", "sink_a"]
    ok("surface", *on_sink, "--out", str(made.surface))
    for trial in TRIALS:
        raw, filtered, tool, segmented, projected, features = (
            str(made.stage(name, trial))
            for name in ("raw", "filtered", "tool", "segmented", "projected", "features")
        )
        ok("read-tracking", str(made.export(trial)), "--out", raw)
        ok("filter", raw, "--out", filtered)
        ok("transform", filtered, *dataset, "--series", SERIES, "--out", tool)
        ok("segment", tool, *on_sink, "--out", segmented)
        ok("project", segmented, *on_sink, "--out", projected)
        ok("features", projected, *on_sink, "--surface", str(made.surface), "--series", SERIES,
           "--trial", trial, "--out", features)  # fmt: skip
    ok("dataset", *(str(made.stage("features", t)) for t in TRIALS), "--out", str(made.features))
    for model, series in zip(made.models, ("all", SERIES), strict=True):
        ok("train", "--features", str(made.features), "--series", series, "--out", str(model),
           "--settings", FAST_TRAINING)  # fmt: skip
    ok("annotate", *dataset, "--path-file", str(made.path_file), "--surface", str(made.surface),
       "--out", str(made.path))  # fmt: skip
    ok("condition", "--models", *map(str, made.models), "--path", str(made.path),
       "--out", str(made.motion))  # fmt: skip
    ok("plan", *dataset, "--motion", str(made.motion), "--out", str(made.trajectory),
       "--settings", '{"robot": {"tcp_speed": 0.05}}')  # fmt: skip
    ok("simulate", *on_sink, "--trajectory", str(made.trajectory), "--out", str(made.simulation),
       "--run-out", str(made.simulation_run))  # fmt: skip
    ok("evaluate", *dataset, "--path-file", str(made.path_file), "--path", str(made.path),
       "--surface", str(made.surface), "--motion", f"prosip={made.motion}",
       "--out", str(made.evaluation))  # fmt: skip
    return made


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


def broken_copy(source: Path, folder: Path, name: str | None = None) -> Path:
    """A copy of ``source`` in ``folder`` to break."""
    folder.mkdir(parents=True, exist_ok=True)
    copy = folder / (name or source.name)
    shutil.copyfile(source, copy)
    return copy
