"""The file layout of a dataset folder, as the workflow plans it (DESIGN.md, data contract).

``data/<ds>/dataset.yaml``, ``objects/<object>.{ply,obj,stl}``, ``demos/<series>/<trial>.csv``.
For the demo world the layout is known before the folder is generated.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from prosip.errors import ConfigError
from prosip.io.description import read_description
from prosip.io.pathfile import find_path_specs

__all__ = ["Layout", "dataset_layout"]


@dataclass(frozen=True)
class Layout:
    """What a workflow run covers.

    Attributes:
        name: results folder name (``results/<name>``): the dataset folder's name.
        objects: object names.
        object_files: mesh file of each object, relative to the dataset folder.
        series_objects: the object each series was demonstrated on.
        trials: (series, trial) of every tracking export.
        paths: (object, path) of every new surface path (``paths/<object>/<path>.yaml``).
    """

    name: str
    objects: list[str]
    object_files: dict[str, str]
    series_objects: dict[str, str]
    trials: list[tuple[str, str]]
    paths: list[tuple[str, str]]


def _generated(root: Path, trials: list[int]) -> Layout:
    from prosip.synth.paths import DEMO_PATHS
    from prosip.synth.world import demo_layout

    objects, series, pairs = demo_layout(trials)
    paths = [(obj, name) for obj, name, _, _ in DEMO_PATHS]
    return Layout(
        root.name, objects, {o: f"objects/{o}.ply" for o in objects}, series, pairs, paths
    )


def _discovered(root: Path) -> Layout:
    description = read_description(root)
    demos = root / "demos"
    files = sorted(demos.glob("*/*.csv"))
    unknown = sorted({f.parent.name for f in files} - set(description.series))
    if unknown:
        raise ConfigError(
            f"demos/ has folder(s) {', '.join(unknown)} that dataset.yaml does not list as series "
            f"({', '.join(description.series)})",
            path=demos,
        )
    if not files:
        raise ConfigError(
            "no tracking exports found (expected demos/<series>/<trial>.csv)", path=demos
        )
    return Layout(
        root.name,
        list(description.objects),
        {o: str(p.relative_to(root)) for o, p in description.objects.items()},
        {name: s.object for name, s in description.series.items()},
        [(f.parent.name, f.stem) for f in files],
        [spec.key for spec in find_path_specs(root)],
    )


def dataset_layout(dataset: str | Path, generated_trials: list[int] | None) -> Layout:
    """The layout of a dataset folder.

    Args:
        dataset: the folder.
        generated_trials: trials per series when the folder is the demo world that
            ``prosip synth`` will generate; None for a folder that already holds a dataset.
    """
    root = Path(dataset)
    return _generated(root, generated_trials) if generated_trials is not None else _discovered(root)
