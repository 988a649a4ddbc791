"""What every verb shares: its registration, its settings, its messages and progress bars."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Iterable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

from prosip.errors import ConfigError, InputFormatError, ProsipError
from prosip.settings import Settings, settings_from_dict

if TYPE_CHECKING:
    from tqdm import tqdm

    from prosip.geometry.mesh import Mesh
    from prosip.project.description import DatasetDescription
    from prosip.project.objects import ObjectMesh
    from prosip.tables.metadata import ObjectTrialMeta
    from prosip.tables.provenance import Provenance

__all__ = [
    "SETTINGS_OPTION",
    "Outcome",
    "Verb",
    "add_object",
    "add_settings",
    "check_same_mesh",
    "description_file",
    "loaded_object_mesh",
    "log",
    "made_by",
    "naming_file",
    "object_mesh_of",
    "progress_bar",
    "settings",
    "settings_json",
]

S = TypeVar("S", bound=Settings)


@dataclass(frozen=True)
class Verb:
    """One ``prosip <verb>``: its name, one-line help, arguments and handler."""

    name: str
    help: str
    arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], None]


@dataclass(frozen=True)
class Outcome:
    """How a verb ended.

    Attributes:
        verb: the verb's name.
        status: its exit status (0: done).
        error: the one line it printed on stderr, None when done.
        refused: the verb refused its input or its task (a :class:`ProsipError`, a file that
            vanished): what a workflow may record and go on from; False for a fault of
            prosip itself or an interruption.
    """

    verb: str
    status: int
    error: str | None = None
    refused: bool = False


def log(message: str) -> None:
    """A line for the verb's log (stderr)."""
    print(message, file=sys.stderr, flush=True)


def add_settings(parser: argparse.ArgumentParser, *sections: str) -> None:
    """The ``--settings`` option: a JSON object with the verb's sections of ``config.yaml``."""
    names = ", ".join(sections)
    parser.add_argument(
        "--settings",
        metavar="JSON",
        help=f"JSON object with the config.yaml section(s) {names}, e.g. "
        f"'{{\"{sections[0]}\": {{...}}}}'; what it leaves out takes the defaults",
    )
    parser.set_defaults(settings_sections=sections)


def settings(args: argparse.Namespace, section: str, cls: type[S]) -> S:
    """The typed settings of one section of the verb's ``--settings``.

    Raises:
        ConfigError: the JSON is malformed or not an object, or has a section the verb does
            not take; SettingError (a ConfigError) for a bad key or value in the section.
    """
    with naming_file(SETTINGS_OPTION):
        return settings_from_dict(cls, settings_json(args).get(section, {}), section)


SETTINGS_OPTION = "--settings"
"""What settings errors name as their file."""


def settings_json(args: argparse.Namespace, taker: str = "this verb") -> dict[str, Any]:
    """The verb's ``--settings`` as plain values by section.

    Args:
        args: the parsed arguments; ``args.settings_sections`` are the sections it takes.
        taker: what takes the settings, for the message ("method 'constant'").

    Raises:
        ConfigError: the JSON is malformed or not an object, or has a section not taken.
    """
    text = args.settings or "{}"
    try:
        values = json.loads(text)
    except json.JSONDecodeError as error:
        raise ConfigError(f"is not valid JSON: {error}", path=SETTINGS_OPTION) from error
    if not isinstance(values, dict):
        raise ConfigError(f"must be a JSON object of sections, got {text!r}", path=SETTINGS_OPTION)
    known = args.settings_sections
    unknown = [key for key in values if key not in known]
    if unknown:
        raise ConfigError(
            f"has section {unknown[0]!r}, which {taker} does not take "
            f"(it takes {', '.join(known) or 'none'})",
            path=SETTINGS_OPTION,
        )
    return values


def add_object(parser: argparse.ArgumentParser) -> None:
    """The ``--dataset`` and ``--object`` options of a verb that works on an object's mesh."""
    parser.add_argument("--dataset", required=True, help="dataset.yaml or its folder")
    parser.add_argument("--object", required=True, help="the object (its mesh and units)")


def description_file(dataset: str | Path) -> Path:
    """The dataset.yaml a verb's ``--dataset`` (the file or its folder) names, as given."""
    path = Path(dataset)
    return path / "dataset.yaml" if path.is_dir() else path


def made_by(
    stage: str,
    inputs: Iterable[str | Path],
    settings: Mapping[str, Settings] | None = None,
    **arguments: Any,
) -> Provenance:
    """The provenance of what ``stage`` wrote from ``inputs`` (paths as given on the command
    line) with ``settings`` (by config.yaml section) and the verb's other ``arguments``; call
    it once the inputs are read."""
    from prosip.io.provenance import make_provenance

    return make_provenance(stage, settings, inputs, arguments)


def object_mesh_of(args: argparse.Namespace) -> Mesh:
    """The mesh of the verb's ``--object``, in metres and repaired, as the stages use it."""
    from prosip.project.description import read_description

    return loaded_object_mesh(read_description(args.dataset), args.object).mesh


_LOADED: dict[tuple[str, int, int, float], ObjectMesh] = {}
"""The object meshes loaded by this process, by their file (path, size, modification time) and
scale."""


def loaded_object_mesh(description: DatasetDescription, obj: str) -> ObjectMesh:
    """:func:`prosip.project.objects.object_mesh`, loaded once a process for the same file:
    the verbs of a ``prosip batch`` (a series' trials, a path's stages) share the mesh and its
    ray-casting scene. Its repair is logged the first time only."""
    from prosip.project.objects import object_mesh

    path = description.mesh_path(obj)
    try:
        stat = path.stat()
    except OSError:
        return object_mesh(description, obj)  # its own error names the file
    key = (str(path.resolve()), stat.st_size, stat.st_mtime_ns, description.object_scales[obj])
    if key not in _LOADED:
        _LOADED[key] = object_mesh(description, obj)
    return _LOADED[key]


def check_same_mesh(meta: ObjectTrialMeta, fingerprint: str, path: str | Path, obj: str) -> None:
    """Refuse a table computed on another mesh than the one of ``--object``.

    Raises:
        InputFormatError: naming the table, both objects and both fingerprints.
    """
    if meta.mesh != fingerprint:
        raise InputFormatError(
            f"was computed on the mesh of object {meta.object!r} (fingerprint "
            f"{meta.mesh}), not on that of {obj!r} (fingerprint {fingerprint}): give the object "
            "it was made with, or run the stages again for this one",
            path=path,
        )


@contextmanager
def naming_file(path: str | Path) -> Iterator[None]:
    """Errors raised inside the block that name no file name ``path``."""
    try:
        yield
    except ProsipError as error:
        raise error.located(path) from error


@contextmanager
def progress_bar(description: str, unit: str, total: float | None = None) -> Iterator[tqdm[Any]]:
    """A progress bar on stderr (hidden when stderr is not a terminal, as in a log file)."""
    from tqdm import tqdm

    with tqdm(desc=description, unit=unit, total=total, disable=None) as bar:
        yield bar
