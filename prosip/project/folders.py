"""Where every file of a dataset and of its results lives.

``data/<ds>/``: ``dataset.yaml``, the meshes it names, ``demos/<series>/<trial>.csv``,
``paths/<object>/<path>.yaml`` and, for the demo world, ``truth/<series>/<trial>.parquet``.
``results/<ds>/``: every output of the workflow (see :class:`ResultsFolder`). The Snakemake
rules and the CLI take their file names from here; the methods accept Snakemake wildcards
(``"{series}"``) as well as names.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

__all__ = ["FORCE_EXPORT_SUFFIX", "RESULTS_ROOT", "TRIAL_STAGES", "DataFolder", "ResultsFolder"]

FORCE_EXPORT_SUFFIX = ".ft.csv"
"""A trial's force/torque export is named for it: ``<trial>.ft.csv`` beside ``<trial>.csv``."""

RESULTS_ROOT = Path("results")
"""The results of dataset ``data/<ds>`` go to ``results/<ds>`` (relative to the workflow)."""

TRIAL_STAGES = ("raw", "filtered", "tool", "segmented", "projected", "features")
"""The tables of a trial's folder, in the order the dataset stages make them (a tracking
export's ``raw`` table; a raw pose table, such as the demo world's truth, starts the chain
itself and has none in the folder)."""


@dataclass(frozen=True)
class DataFolder:
    """A dataset folder ``data/<ds>``: the user's input files."""

    root: Path

    @property
    def name(self) -> str:
        """The dataset's short name: its folder's name, also that of its results folder."""
        return self.root.name

    @property
    def description(self) -> Path:
        return self.root / "dataset.yaml"

    def mesh(self, obj: str) -> Path:
        """Where ``prosip synth`` puts an object's mesh (a user's dataset.yaml names its own)."""
        return self.root / "objects" / f"{obj}.ply"

    def tracking_export(self, series: str, trial: str) -> Path:
        return self.root / "demos" / series / f"{trial}.csv"

    def tracking_exports(self) -> list[Path]:
        """Every ``demos/<series>/<trial>.csv``, sorted (not the force/torque exports)."""
        exports = (self.root / "demos").glob("*/*.csv")
        return sorted(p for p in exports if not p.name.endswith(FORCE_EXPORT_SUFFIX))

    def force_export(self, series: str, trial: str) -> Path:
        """A trial's force/torque export (optional): ``demos/<series>/<trial>.ft.csv``."""
        return self.root / "demos" / series / f"{trial}{FORCE_EXPORT_SUFFIX}"

    @property
    def truth_folder(self) -> Path:
        return self.root / "truth"

    def truth(self, series: str, trial: str) -> Path:
        """The noise-free poses of a demo-world trial."""
        return self.truth_folder / series / f"{trial}.parquet"

    def path_file(self, obj: str, path: str) -> Path:
        return self.root / "paths" / obj / f"{path}.yaml"

    def path_files(self) -> list[Path]:
        """Every ``paths/<object>/<path>.yaml``, sorted."""
        return sorted((self.root / "paths").glob("*/*.yaml"))


@dataclass(frozen=True)
class ResultsFolder:
    """The results of a dataset, ``results/<ds>``."""

    root: Path

    @classmethod
    def of(cls, data: DataFolder) -> ResultsFolder:
        return cls(RESULTS_ROOT / data.name)

    def series(self, stream: str, series: str) -> Path:
        """The folder of a series' trial folders; ``stream`` is ``demos`` or, in the demo world,
        ``reference`` (noise-free poses)."""
        return self.root / stream / series

    def trial(self, stream: str, series: str, trial: str, stage: str) -> Path:
        """A trial's table after a dataset stage (one of :data:`TRIAL_STAGES`)."""
        return self.series(stream, series) / trial / f"{stage}.parquet"

    def curvature(self, obj: str) -> Path:
        return self.root / "objects" / obj / "curvature.npz"

    def features(self, stream: str = "demos") -> Path:
        """The dataset (all trials' features), or the reference stream's."""
        folder = "dataset" if stream == "demos" else stream
        return self.root / folder / "features.parquet"

    def by_trial(self, stream: str = "demos") -> Path:
        """The dataset (or the reference stream's) as a hive-partitioned Parquet dataset:
        ``by_trial/series=<series>/trial=<trial>/part-0.parquet`` beside the single file."""
        return self.features(stream).parent / "by_trial"

    @property
    def reference_check(self) -> Path:
        return self.root / "dataset" / "reference_check.json"

    def model(self, name: str, kind: str = "models") -> Path:
        """A sub-model file (``.npz``, its ``.json`` sidecar beside it); ``kind`` is
        ``models`` (ProSIP) or ``models_promp`` (the time-indexed ProMP)."""
        return self.root / kind / f"{name}.npz"

    def path_table(self, obj: str, path: str) -> Path:
        return self.root / "paths" / obj / f"{path}.parquet"

    def motion(self, obj: str, path: str, method: str = "prosip") -> Path:
        """A generated motion: ProSIP's, or a baseline's (``promp_time``, ...)."""
        suffix = "" if method == "prosip" else f".{method}"
        return self.root / "motions" / obj / f"{path}{suffix}.parquet"

    def model_evaluation(self, series: str) -> Path:
        """The leave-one-trial-out rows of a series' held-out trials (``evaluate-model``)."""
        return self.root / "model_evaluation" / f"{series}.csv"

    def evaluation(self, obj: str, path: str) -> Path:
        return self.root / "evaluation" / obj / f"{path}.csv"

    def trajectory(self, obj: str, path: str) -> Path:
        return self.root / "trajectories" / obj / f"{path}.parquet"

    def validation(self, obj: str, path: str) -> Path:
        return self.root / "validation" / obj / f"{path}.json"

    def simulation_run(self, obj: str, path: str) -> Path:
        """What the validation's simulation did at every step (``prosip simulate --run-out``)."""
        return self.root / "validation" / obj / f"{path}.run.parquet"

    @property
    def dataset_recording(self) -> Path:
        """The Rerun recording of the demonstrations (``prosip record-dataset``)."""
        return self.root / "recordings" / "dataset.rrd"

    def recording(self, obj: str, path: str) -> Path:
        """The Rerun recording of a path's motion, plan and simulation (``prosip record-path``)."""
        return self.root / "recordings" / obj / f"{path}.rrd"

    def picture(self, obj: str, path: str) -> Path:
        """A picture of a path's recording, halfway through (``prosip snapshot``), for the
        report page."""
        return self.root / "recordings" / obj / f"{path}.png"

    def report(self, name: str) -> Path:
        return self.root / "report" / name

    def log(self, rule: str, pattern: str) -> Path:
        return self.root / "logs" / rule / f"{pattern}.log"

    def benchmark(self, rule: str, pattern: str) -> Path:
        return self.root / "benchmarks" / rule / f"{pattern}.tsv"
