"""The same surface with other faces: fewer (quadric decimation) or more (midpoint subdivision),
or a part of it (some of its faces).

What a user's CAD export or a scan is against the demo world's fine meshes; the resolution
benchmark and tests use these to check that no answer depends on the tessellation, on the part
of an object near a path when the rest would only cost time.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from prosip.errors import MeshError
from prosip.geometry.mesh import Mesh

__all__ = ["coarsened", "decimated", "subdivided", "submesh"]

_PATCH_AREA = 1e-4
"""[m^2] Open3D's quadric error of a merge is about the squared distance it moves the surface
times the area of the faces it touches (measured: 1e-12 moved a sink's surface by 0.19 mm
where its faces were a few mm across); the first bound :func:`coarsened` tries is the
tolerance squared over a patch of a square centimetre, then smaller ones."""
_BOUNDARY_WEIGHT = 1e3
"""Holds a part's open border in place while its inside is merged (at 1 the border of a sink's
part near a path moved by 0.7 mm at a bound that moved its inside 0.2 mm)."""
_TRIES = 4


def _open3d_mesh(mesh: Mesh) -> Any:
    from prosip.geometry._open3d import o3d

    return o3d.geometry.TriangleMesh(
        o3d.utility.Vector3dVector(mesh.vertices), o3d.utility.Vector3iVector(mesh.faces)
    )


def _from_open3d(m: Any) -> Mesh:
    return Mesh(np.asarray(m.vertices), np.asarray(m.triangles))


def decimated(mesh: Mesh, faces: int) -> Mesh:
    """Open3D's quadric error decimation of ``mesh`` to about ``faces`` faces (>= 4).

    Raises:
        MeshError: fewer than 4 faces asked for.
    """
    if faces < 4:
        raise MeshError(f"a mesh decimated to {faces} faces is no surface: ask for 4 or more")
    return _from_open3d(_open3d_mesh(mesh).simplify_quadric_decimation(int(faces)))


def coarsened(mesh: Mesh, tolerance: float) -> Mesh:
    """The same surface with as few faces as keep it within ``tolerance`` [m] of ``mesh``.

    Open3D's quadric error decimation, its border held, with an error bound lowered by 4 at a
    time until the result lies within ``tolerance`` of ``mesh`` both ways (``mesh``'s vertices
    from the result, the result's face centres from ``mesh``). Where the surface is flat,
    faces merge into a few large ones; where it curves, they stay as small as the tolerance
    needs, whatever the tessellation they came in. ``mesh`` itself if no bound tried is close
    enough.
    """
    bound = tolerance**2 * _PATCH_AREA
    for _ in range(_TRIES):
        merged = _open3d_mesh(mesh).simplify_quadric_decimation(1, bound, _BOUNDARY_WEIGHT)
        result = _from_open3d(merged.remove_unreferenced_vertices())
        if len(result.faces) and _deviation(mesh, result) <= tolerance:
            return result
        bound /= 4.0
    return mesh


def _deviation(mesh: Mesh, other: Mesh) -> float:
    """The larger of how far ``mesh``'s vertices lie from ``other`` and ``other``'s face
    centres from ``mesh`` [m]."""
    there = other.closest_points(mesh.vertices).points - mesh.vertices
    centres = other.corners.mean(axis=1)
    back = mesh.closest_points(centres).points - centres
    return float(max(np.linalg.norm(there, axis=1).max(), np.linalg.norm(back, axis=1).max()))


def subdivided(mesh: Mesh) -> Mesh:
    """One midpoint subdivision of ``mesh``: every face split in 4, the same surface."""
    return _from_open3d(_open3d_mesh(mesh).subdivide_midpoint(1))


def submesh(mesh: Mesh, face_ids: ArrayLike) -> Mesh:
    """The faces ``face_ids`` (k,) of ``mesh`` and the vertices they use, renumbered in their
    order.

    Raises:
        MeshError: no face, or an id outside the mesh's faces.
    """
    ids = np.unique(np.asarray(face_ids, dtype=np.int64))
    if len(ids) == 0 or ids[0] < 0 or ids[-1] >= len(mesh.faces):
        raise MeshError(
            f"a part of a mesh of {len(mesh.faces)} faces needs face ids among them, got "
            f"{len(ids)} ids" + (f" in {ids[0]}..{ids[-1]}" if len(ids) else "")
        )
    used, faces = np.unique(mesh.faces[ids], return_inverse=True)
    return Mesh(mesh.vertices[used], faces.reshape(-1, 3))
