"""An object mesh with its curvature, moved rigidly: the scene of the invariance tests."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from prosip.geometry.curvature import Curvature, SurfaceConfig, principal_curvatures
from prosip.geometry.mesh import Mesh
from prosip.geometry.rotations import transform_points

__all__ = ["HALF_WIDTH", "Scene"]

HALF_WIDTH = 0.03  # the demo sponge's [m]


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
