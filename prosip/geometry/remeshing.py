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

__all__ = ["decimated", "subdivided", "submesh"]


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
