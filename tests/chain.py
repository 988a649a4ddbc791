"""A small valid chain of every verb's inputs, made by the verbs themselves (the ``chain``
fixture of tests/conftest.py builds it once a session).

The demo world is generated with one or two trials per series; its training sink is replaced
by a coarse mesh of the same shape, so that every stage on it takes a second or two. The verbs
run in the chain's folder, so that the tables' provenance names their inputs relative to it
(``demo/demos/<series>/<trial>.csv``), as a workflow run's names them relative to its folder.
"""

from __future__ import annotations

import contextlib
import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from prosip.cli import main
from prosip.io.mesh import write_mesh
from prosip.project.folders import TRIAL_STAGES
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
            ``features.parquet`` (and ``by_trial/``, partitioned), ``models/``,
            ``path.parquet``, ``motion.parquet``, ``trajectory.parquet``.
    """

    data: Path
    results: Path

    @property
    def description(self) -> Path:
        return self.data / "dataset.yaml"

    def export(self, trial: str = TRIALS[0]) -> Path:
        return self.data / "demos" / SERIES / f"{trial}.csv"

    def force_export(self, trial: str = TRIALS[0]) -> Path:
        return self.data / "demos" / SERIES / f"{trial}.ft.csv"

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
    def by_trial(self) -> Path:
        return self.results / "by_trial"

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


def build_chain(root: Path) -> Chain:
    """The small valid chain in ``root`` (about a minute to build)."""
    with contextlib.chdir(root):
        return _build_chain(root)


def _build_chain(root: Path) -> Chain:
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
            str(made.stage(name, trial)) for name in TRIAL_STAGES
        )
        ok("read-tracking", str(made.export(trial)), "--out", raw)
        ok("filter", raw, "--out", filtered)
        ok("transform", filtered, *dataset, "--series", SERIES, "--out", tool)
        ok("segment", tool, *on_sink, "--out", segmented)
        ok("project", segmented, *on_sink, "--out", projected)
        wrench = str(made.stage("wrench", trial))
        ok("forces", segmented, *on_sink, "--ft", str(made.force_export(trial)), "--raw", raw,
           "--out", wrench)  # fmt: skip
        ok("features", projected, *on_sink, "--surface", str(made.surface), "--series", SERIES,
           "--trial", trial, "--wrench", wrench, "--out", features)  # fmt: skip
    ok("dataset", *(str(made.stage("features", t)) for t in TRIALS), "--out", str(made.features),
       "--by-trial", str(made.by_trial))  # fmt: skip
    for model, series in zip(made.models, ("all", SERIES), strict=True):
        ok("train", "--features", str(made.features), "--series", series, "--out", str(model),
           "--settings", FAST_TRAINING)  # fmt: skip
    ok("annotate", *dataset, "--path-file", str(made.path_file), "--surface", str(made.surface),
       "--out", str(made.path))  # fmt: skip
    ok("generate", "--method", "prosip", "--models", *map(str, made.models), "--path",
       str(made.path), "--out", str(made.motion))  # fmt: skip
    ok("plan", *dataset, "--motion", str(made.motion), "--out", str(made.trajectory),
       "--settings", '{"robot": {"tcp_speed": 0.05}}')  # fmt: skip
    ok("simulate", *on_sink, "--trajectory", str(made.trajectory), "--out", str(made.simulation),
       "--run-out", str(made.simulation_run))  # fmt: skip
    ok("evaluate", *dataset, "--path-file", str(made.path_file), "--path", str(made.path),
       "--motion", f"prosip={made.motion}",
       "--out", str(made.evaluation))  # fmt: skip
    return made
