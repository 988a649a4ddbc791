"""What a workflow run covers: the objects, series, trials and paths of a dataset folder."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from prosip.errors import ConfigError
from prosip.project.description import read_description
from prosip.project.folders import DataFolder, ResultsFolder
from prosip.project.pathfile import find_path_specs

__all__ = ["Layout", "discover_layout"]


@dataclass(frozen=True)
class Layout:
    """What a workflow run covers.

    Attributes:
        data: the dataset folder.
        objects: object names.
        object_files: mesh file of each object.
        series_objects: the object each series was demonstrated on.
        trials: (series, trial) of every tracking export.
        forces: the trials of :attr:`trials` that have a force/torque export.
        paths: (object, path) of every new surface path.
        transfers: (object, path) of the path each transferred path is taken from.
    """

    data: DataFolder
    objects: list[str]
    object_files: dict[str, Path]
    series_objects: dict[str, str]
    trials: list[tuple[str, str]]
    paths: list[tuple[str, str]]
    transfers: dict[tuple[str, str], tuple[str, str]]
    forces: frozenset[tuple[str, str]] = frozenset()

    @property
    def results(self) -> ResultsFolder:
        return ResultsFolder.of(self.data)

    @property
    def series(self) -> list[str]:
        """The series that have tracking exports, in the order of :attr:`trials`."""
        return list(dict.fromkeys(s for s, _ in self.trials))

    def series_trials(self, series: str) -> list[str]:
        """The trials of a series, in the order of :attr:`trials`."""
        return [t for s, t in self.trials if s == series]


def discover_layout(root: str | Path) -> Layout:
    """The layout of a dataset folder that holds its files (``dataset.yaml``, exports, paths).
    A dataset of objects and paths only has no tracking exports (its models come from
    elsewhere, :mod:`prosip.project.sources`).

    Raises:
        ConfigError: dataset.yaml is invalid, or ``demos/`` has a folder that is not a series.
    """
    data = DataFolder(Path(root))
    description = read_description(data.description)
    files = data.tracking_exports()
    unknown = sorted({f.parent.name for f in files} - set(description.series))
    demos = data.root / "demos"
    if unknown:
        raise ConfigError(
            f"demos/ has folder(s) {', '.join(unknown)} that dataset.yaml does not list as series "
            f"({', '.join(description.series)})",
            path=demos,
        )
    specs = find_path_specs(data)
    trials = [(f.parent.name, f.stem) for f in files]
    return Layout(
        data=data,
        objects=list(description.objects),
        object_files=dict(description.objects),
        series_objects={name: s.object for name, s in description.series.items()},
        trials=trials,
        paths=[spec.key for spec in specs],
        transfers={spec.key: spec.transfer for spec in specs if spec.transfer},
        forces=frozenset(trial for trial in trials if data.force_export(*trial).is_file()),
    )
