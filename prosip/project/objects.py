"""An object's mesh as the stages use it: read from its file and, for OBJ and STL, welded."""

from __future__ import annotations

import logging
from pathlib import Path

from prosip.errors import MeshError
from prosip.geometry.mesh import Mesh
from prosip.geometry.weld import weld
from prosip.io.mesh import read_mesh
from prosip.project.description import DatasetDescription

__all__ = ["load_mesh", "object_mesh"]

_log = logging.getLogger(__name__)


def load_mesh(path: str | Path) -> Mesh:
    """The mesh of a ``.ply``, ``.obj`` or ``.stl`` file.

    PLY ids are kept as written; OBJ and STL vertices are merged and zero-area faces dropped
    (logged as a warning), so their ids are prosip's own.

    Raises:
        MeshError: naming the file (see :func:`prosip.io.mesh.read_mesh`).
    """
    path = Path(path)
    vertices, faces = read_mesh(path)
    if path.suffix.lower() != ".ply":
        try:
            welded = weld(vertices, faces)
        except MeshError as error:
            raise MeshError(error.message, path=path) from error
        if welded.zero_area_faces:
            _log.warning("%s: removed %d zero-area faces", path, welded.zero_area_faces)
        vertices, faces = welded.vertices, welded.faces
    return Mesh(vertices, faces)


def object_mesh(description: DatasetDescription, obj: str) -> Mesh:
    """The mesh of one of the dataset's objects.

    Raises:
        ConfigError: the dataset has no such object.
        MeshError: the mesh file is bad.
    """
    return load_mesh(description.mesh_path(obj))
