"""Welding a triangle soup into a mesh: OBJ and STL files split vertices (per texture coordinate
or normal, or per triangle in STL), so the same point appears several times."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh
from numpy.typing import NDArray

from prosip.errors import MeshError

__all__ = ["Welded", "weld"]

# Vertices equal after rounding to this many decimals (in file units) are one vertex: OBJ and
# STL duplicates are bitwise copies, so a fine rounding joins them without touching detail.
_MERGE_DIGITS = 9
# Faces with twice their area below this fraction of the squared diagonal count as zero-area.
_ZERO_AREA = 1e-14


@dataclass(frozen=True)
class Welded:
    """A welded mesh.

    Attributes:
        vertices: (V, 3) positions, duplicates merged.
        faces: (F, 3) vertex ids, zero-area faces dropped.
        zero_area_faces: how many faces were dropped.
    """

    vertices: NDArray[np.float64]
    faces: NDArray[np.int64]
    zero_area_faces: int


def weld(vertices: NDArray[np.float64], faces: NDArray[np.int64]) -> Welded:
    """Merge duplicate vertices, then drop zero-area faces and the vertices left unused.

    Raises:
        MeshError: no face of non-zero area is left.
    """
    mesh = trimesh.Trimesh(vertices, faces, process=False)
    mesh.merge_vertices(merge_tex=True, merge_norm=True, digits_vertex=_MERGE_DIGITS)
    diagonal = float(np.linalg.norm(mesh.extents))
    triangles = mesh.vertices[mesh.faces]
    doubled_area = np.linalg.norm(
        np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0]), axis=1
    )
    keep = doubled_area > _ZERO_AREA * diagonal**2
    if not keep.all():
        mesh.update_faces(keep)
        mesh.remove_unreferenced_vertices()
    if len(mesh.faces) == 0:
        raise MeshError("the mesh has no faces of non-zero area")
    return Welded(
        np.asarray(mesh.vertices, dtype=np.float64),
        np.asarray(mesh.faces, dtype=np.int64),
        int((~keep).sum()),
    )
