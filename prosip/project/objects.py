"""An object's mesh as the stages use it: read from its file, in metres, welded, repaired, and
with the map from the file's vertex ids to the mesh's.

A mesh whose size is implausible for its declared units (a bounding-box diagonal under 2 cm or
over 5 m, :data:`PLAUSIBLE_DIAGONAL`) is refused with the unit that would make it plausible.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from prosip.errors import ConfigError, MeshError
from prosip.geometry.mesh import Mesh
from prosip.geometry.repair import MeshReport, repair_mesh, weld
from prosip.io.mesh import read_mesh
from prosip.project.description import UNITS, DatasetDescription

__all__ = ["PLAUSIBLE_DIAGONAL", "ObjectMesh", "load_mesh", "object_mesh"]

IntArray = NDArray[np.int64]

PLAUSIBLE_DIAGONAL = (0.02, 5.0)
"""Smallest and largest bounding-box diagonal [m] of an object a sponge can clean."""

_log = logging.getLogger(__name__)


@dataclass(frozen=True)
class ObjectMesh:
    """A mesh as the stages use it, and where its vertices come from in the file.

    Attributes:
        mesh: the mesh in metres, welded and repaired.
        vertex_of: (V_file,) the mesh's id of every vertex of the file (-1 if the repair
            dropped it); a PLY or OBJ file's ids are its own, an STL's one per triangle corner.
        report: what the repair found in the (welded) file mesh.
        path: the file.
    """

    mesh: Mesh
    vertex_of: IntArray
    report: MeshReport
    path: Path

    def vertices(self, file_ids: IntArray) -> IntArray:
        """The mesh's ids of vertices given by the file's ids.

        Raises:
            ConfigError: an id is out of the file's range or names a vertex the repair dropped.
        """
        ids = np.asarray(file_ids, dtype=np.int64)
        outside = (ids < 0) | (ids >= len(self.vertex_of))
        if outside.any():
            raise ConfigError(
                f"vertex id {int(ids[outside][0])} is out of range: {self.path} has "
                f"{len(self.vertex_of)} vertices (0..{len(self.vertex_of) - 1})"
            )
        mapped = self.vertex_of[ids]
        if (mapped < 0).any():
            raise ConfigError(
                f"vertex id {int(ids[mapped < 0][0])} of {self.path} is on no face that the "
                "repair kept (an unreferenced vertex or a stray triangle): pick another"
            )
        return mapped


def load_mesh(path: str | Path, scale: float = 1.0) -> ObjectMesh:
    """The mesh of a ``.ply``, ``.obj`` or ``.stl`` file whose unit is ``scale`` metres.

    Vertices at equal positions are welded (OBJ and STL files repeat them), then duplicate,
    degenerate and stray faces and the vertices left unused are dropped (logged as a warning).

    Raises:
        MeshError: naming the file: unreadable (see :func:`prosip.io.mesh.read_mesh`), of an
            implausible size for its unit, or beyond repair.
    """
    path = Path(path)
    raw_vertices, raw_faces = read_mesh(path)
    _check_size(raw_vertices, scale, path)
    vertices, faces, welded_of = weld(raw_vertices * scale, raw_faces)
    try:
        repaired = repair_mesh(vertices, faces)
    except MeshError as error:
        raise error.located(path) from error
    if repaired.changed:
        _log.warning("%s: repaired: %s", path, "; ".join(repaired.report.lines()))
    vertex_of = np.where(welded_of >= 0, repaired.vertex_of[welded_of], -1)
    return ObjectMesh(Mesh(repaired.vertices, repaired.faces), vertex_of, repaired.report, path)


def object_mesh(description: DatasetDescription, obj: str) -> ObjectMesh:
    """The mesh of one of the dataset's objects, in the units dataset.yaml declares.

    Raises:
        ConfigError: the dataset has no such object.
        MeshError: the mesh file is bad.
    """
    return load_mesh(description.mesh_path(obj), description.object_scales[obj])


def _check_size(vertices: NDArray[np.float64], scale: float, path: Path) -> None:
    """Refuse a mesh whose bounding-box diagonal in metres is implausible, suggesting units."""
    diagonal = float(np.linalg.norm(np.ptp(vertices, axis=0)))
    low, high = PLAUSIBLE_DIAGONAL
    if low <= diagonal * scale <= high:
        return
    plausible = [unit for unit, metres in UNITS.items() if low <= diagonal * metres <= high]
    hint = f"; in {' or '.join(plausible)} it would be" if plausible else ""
    raise MeshError(
        f"the mesh's bounding-box diagonal is {diagonal * scale:.4g} m in the declared units "
        f"({scale:g} m per unit), not between {low:g} and {high:g} m as an object to clean"
        f"{hint}: set the object's units (m, cm, mm) or scale in dataset.yaml",
        path=path,
    )
