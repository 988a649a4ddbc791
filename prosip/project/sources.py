"""Where a run's models come from: the dataset's own demonstrations, another dataset's (whose
dataset and training rules then run first), or a folder of sub-model files."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from prosip.errors import ConfigError
from prosip.io.sidecar import sidecar_path
from prosip.project.layout import Layout

__all__ = ["COMBINED", "ModelSource", "model_names", "model_source"]

COMBINED = "all"
"""The name of the combined sub-model k = 0."""


@dataclass(frozen=True)
class ModelSource:
    """The models of a run.

    Attributes:
        layout: the dataset they are trained on, or None for a folder of model files.
        folder: that folder, or None.
        names: the sub-models: ``all`` (k = 0), then the series, sorted.
    """

    layout: Layout | None
    folder: Path | None
    names: list[str]

    def files(self, kind: str = "models") -> list[Path]:
        """The sub-model files (``kind``: see :meth:`ResultsFolder.model`; a folder has only
        the one kind it holds)."""
        if self.layout is None:
            assert self.folder is not None
            return [self.folder / f"{name}.npz" for name in self.names]
        return [self.layout.results.model(name, kind) for name in self.names]

    @property
    def features(self) -> list[Path]:
        """The demonstrations' features (none for a folder of model files)."""
        return [] if self.layout is None else [self.layout.results.features()]


def model_names(folder: Path) -> list[str]:
    """The sub-models of a folder of model files: ``all``, then the others sorted.

    Raises:
        ConfigError: the folder is missing, or holds no ``all.npz`` with its sidecar.
    """
    if not folder.is_dir():
        raise ConfigError(
            f"is not a folder of sub-model files (<name>.npz + {sidecar_path('<name>.npz')})",
            path=folder,
        )
    names = sorted(p.stem for p in folder.glob("*.npz") if sidecar_path(p).is_file())
    if COMBINED not in names:
        combined = Path(f"{COMBINED}.npz")
        raise ConfigError(
            f"holds no combined sub-model {combined} (with {sidecar_path(combined)} beside it); "
            f"found: {', '.join(names) or 'none'}",
            path=folder,
        )
    return [COMBINED, *(n for n in names if n != COMBINED)]


def model_source(
    models_from: str | None, layout: Layout, dataset_layout: Callable[[str], Layout | None]
) -> ModelSource:
    """The models of a run on ``layout``.

    Args:
        models_from: None (train on the run's dataset), a dataset folder, or a folder of
            sub-model files.
        layout: the run's dataset.
        dataset_layout: the layout of a folder if it is a dataset (the demo world's is planned
            before it exists), else None.

    Raises:
        ConfigError: training on a dataset without tracking exports, a source dataset whose
            results would share the run's results folder, or a bad models folder.
    """
    source = layout if models_from is None else dataset_layout(models_from)
    if source is None:
        assert models_from is not None
        folder = Path(models_from)
        return ModelSource(None, folder, model_names(folder))
    if not source.trials:
        raise ConfigError(
            "has no tracking exports (demos/<series>/<trial>.csv) to train on: set `models` in "
            "the config to a folder of sub-model files or to another dataset (README, your own "
            "data)",
            path=source.data.root,
        )
    if source is not layout and source.data.name == layout.data.name:
        raise ConfigError(
            f"and {source.data.root} would share results/{layout.data.name}: rename one",
            path=layout.data.root,
        )
    return ModelSource(source, None, [COMBINED, *sorted(source.series_objects)])
