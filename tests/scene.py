"""An object mesh with its curvature, moved rigidly: the scene of the invariance tests."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from prosip.geometry.curvature import Curvature, SurfaceConfig, principal_curvatures
from prosip.geometry.mesh import Mesh
from prosip.geometry.remeshing import submesh
from prosip.geometry.rotations import transform_points

__all__ = ["HALF_WIDTH", "Scene", "front_of"]

HALF_WIDTH = 0.03  # the demo sponge's [m]


def front_of(mesh: Mesh, depth: float = 0.12, half_length: float = 0.2) -> Mesh:
    """The faces of a sink (its front at -y, its centre line x = 0) within ``depth`` [m] of its
    frontmost point and ``half_length`` [m] of the centre line: the scene of strokes along the
    front edge near its centre, its deck, inner rim and outer wall included, in a quarter of
    the sink's area (the sponge estimator samples the area it is given)."""
    centres = mesh.vertices[mesh.faces].mean(axis=1)
    front = mesh.vertices[:, 1].min()
    near = (centres[:, 1] < front + depth) & (np.abs(centres[:, 0]) < half_length)
    return submesh(mesh, np.flatnonzero(near))


@dataclass(frozen=True)
class Scene:
    """An object mesh with its per-vertex curvature."""

    mesh: Mesh
    curvature: Curvature

    @classmethod
    def of(cls, mesh: Mesh) -> Scene:
        """The scene of ``mesh``, its curvature computed once."""
        return cls(mesh, principal_curvatures(mesh, SurfaceConfig(), HALF_WIDTH))

    def moved(self, M: NDArray[np.float64]) -> Scene:
        """The same object with its vertices moved by M (4, 4), the curvature recomputed."""
        return Scene.of(Mesh(transform_points(M, self.mesh.vertices), self.mesh.faces))
