"""Path files ``data/<ds>/paths/<object>/<path>.yaml``: where on an object a skill is to be
executed, and in which demonstration style.

A path is given as the points it runs through (in the object frame and the object's units, as
in the mesh file), as the vertex ids it runs through (the file's own ids, as a mesh viewer
shows them), or as the path ``<object>/<path>`` of another object with the same vertex and face
ids (a distorted copy), to be transferred from there::

    description: front edge of sink_a, left to right   # optional
    series: front_edge_ltr
    points: [[-0.1, -0.21, 0.17], [0.1, -0.21, 0.17]]  # or: vertices: [1203, 5512, 9034]
                                                       # or: transfer: sink_a/front_edge_ltr
    follow: ridge                                      # optional: geodesic (default) or ridge

Between its points or vertices a path runs along geodesics, the shortest way over the surface,
or with ``follow: ridge`` along the crest of the edge they lie on
(:mod:`prosip.geometry.ridge`); a transferred path runs as its source does.

This module only parses and writes the files; turning a spec into points on a mesh is the
geometry layer's job (:mod:`prosip.geometry.geodesic`, :mod:`prosip.geometry.ridge`).
"""

from __future__ import annotations

import operator
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, SupportsIndex

import jsonschema
import yaml

from prosip.errors import ConfigError
from prosip.io.yamlfile import package_schema, read_yaml, validate
from prosip.project.folders import DataFolder

__all__ = [
    "PathSpec",
    "find_path_specs",
    "format_path_spec",
    "read_path_spec",
    "transfer_source",
]

# The default ``follow``: the shortest way over the surface between the picks.
_GEODESIC = "geodesic"

_SCHEMA = package_schema("prosip.project", "path")

# The clear wordings of the two rules whose jsonschema messages ("... is valid under each of
# ...", "... should not be valid under ...") do not say what to do: the schema's oneOf, and its
# one not (a transferred path with a follow of its own).
_EXACTLY_ONE = (
    "give exactly one of 'points' ([[x, y, z], ...] on the object), 'vertices' (picked vertex "
    "ids) or 'transfer' (<object>/<path>)"
)
_FOLLOWS_SOURCE = (
    "a transferred path runs as its source does: give 'follow' in the source's path file, not here"
)


def _message(err: jsonschema.ValidationError) -> str:
    if err.validator == "oneOf":
        return _EXACTLY_ONE
    return _FOLLOWS_SOURCE if err.validator == "not" else err.message


@dataclass(frozen=True)
class PathSpec:
    """A parsed and checked path file.

    Attributes:
        name: the path's name (the file name without ``.yaml``).
        object: the object the path is on (the name of the file's folder).
        file: the path file.
        series: the demonstration style the path is meant to be cleaned in.
        description: free text ("" if the file has none).
        vertices: the picked vertex ids in order (the file's ids), or None.
        points: (k, 3) the picked points in order, in the object frame and the mesh file's
            units, or None.
        transfer: (object, path) of the path to transfer from, or None.
        follow: how the path runs between its picks: ``geodesic`` (the shortest way) or
            ``ridge`` (along the crest of the edge they lie on); ``geodesic`` for a transfer.
    """

    name: str
    object: str
    file: Path
    series: str
    description: str
    vertices: tuple[int, ...] | None
    points: tuple[tuple[float, float, float], ...] | None
    transfer: tuple[str, str] | None
    follow: str = _GEODESIC

    @property
    def key(self) -> tuple[str, str]:
        """(object, name), the form in which other paths' ``transfer`` names this one."""
        return self.object, self.name


class _Dumper(yaml.SafeDumper):
    """Block style for the mapping, flow style for lists: the vertex ids on one line."""


def _flow_list(dumper: yaml.SafeDumper, data: list[Any]) -> yaml.Node:
    """A list as a flow sequence ``[a, b, c]``."""
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=True)


_Dumper.add_representer(list, _flow_list)


def read_path_spec(file: str | Path) -> PathSpec:
    """Read and validate one path file ``paths/<object>/<name>.yaml``.

    Raises:
        ConfigError: missing file, invalid YAML, a schema violation (with its location), or a
            transfer from the path's own object.
    """
    file = Path(file)
    raw = read_yaml(file, "path file", _SCHEMA, _message)
    obj = file.parent.name
    return PathSpec(
        name=file.stem,
        object=obj,
        file=file,
        series=raw["series"],
        description=raw.get("description", ""),
        vertices=tuple(int(v) for v in raw["vertices"]) if "vertices" in raw else None,
        points=tuple((float(x), float(y), float(z)) for x, y, z in raw["points"])
        if "points" in raw
        else None,
        transfer=_transfer_source(raw["transfer"], obj, file) if "transfer" in raw else None,
        follow=raw.get("follow", _GEODESIC),
    )


def _transfer_source(value: str, obj: str, file: Path) -> tuple[str, str]:
    """(object, path) of a schema-checked ``transfer`` value of a path on ``obj``.

    Raises:
        ConfigError: the source is on ``obj`` itself.
    """
    source_object, source_path = value.split("/")
    if source_object == obj:
        raise ConfigError(
            f"at transfer: {value!r} is on this path's own object {obj!r}; a path is "
            "transferred from another object with the same vertex and face ids",
            path=file,
        )
    return source_object, source_path


def find_path_specs(data: DataFolder) -> list[PathSpec]:
    """Every path file ``paths/<object>/*.yaml`` of a dataset, sorted by (object, name).

    A dataset without a ``paths`` folder has no paths.

    Raises:
        ConfigError: any of the files is invalid (see :func:`read_path_spec`).
    """
    return sorted((read_path_spec(f) for f in data.path_files()), key=lambda spec: spec.key)


def transfer_source(spec: PathSpec, data: DataFolder) -> PathSpec:
    """The path file that the transferred path ``spec`` comes from.

    Raises:
        ConfigError: ``spec`` is not transferred, the source has no path file, or the source
            is itself a transferred path.
    """
    if spec.transfer is None:
        raise ConfigError("is not a transferred path", path=spec.file)
    source_file = data.path_file(*spec.transfer)
    if not source_file.is_file():
        raise ConfigError(
            f"transfers from {'/'.join(spec.transfer)}, which has no path file", path=spec.file
        )
    source = read_path_spec(source_file)
    if source.transfer is not None:
        raise ConfigError(
            f"transfers from {source_file}, itself a transferred path", path=spec.file
        )
    return source


def format_path_spec(
    series: str,
    vertices: Iterable[SupportsIndex] | None = None,
    transfer: tuple[str, str] | None = None,
    description: str | None = None,
    points: Iterable[Iterable[float]] | None = None,
    follow: str = _GEODESIC,
) -> str:
    """The YAML text of a path file (what :func:`read_path_spec` reads back).

    Args:
        series: the demonstration style.
        vertices: picked vertex ids; give this, ``points`` or ``transfer``.
        transfer: (object, path) to transfer from.
        description: free text, left out if None.
        points: (k, 3) picked points in the object frame and the mesh file's units.
        follow: ``geodesic`` or ``ridge`` between the picks; written only if not the default.

    Raises:
        ConfigError: the content would not be a valid path file.
    """
    raw: dict[str, Any] = {}
    if description is not None:
        raw["description"] = description
    raw["series"] = series
    if vertices is not None:
        # The safe dumper cannot represent numpy integers; index() converts them but no floats.
        raw["vertices"] = [operator.index(v) for v in vertices]
    if points is not None:
        raw["points"] = [[float(x) for x in point] for point in points]
    if transfer is not None:
        raw["transfer"] = "/".join(transfer)
    if follow != _GEODESIC:
        raw["follow"] = follow
    validate(raw, _SCHEMA, None, _message)
    return yaml.dump(raw, Dumper=_Dumper, sort_keys=False, allow_unicode=True)
