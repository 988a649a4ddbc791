"""The test of a closed mesh shared by the sink and rabbit tests."""

from __future__ import annotations

import numpy as np
import trimesh
from numpy.typing import NDArray

Mesh = tuple[NDArray[np.float64], NDArray[np.int64]]
"""vertices (V, 3) [m] and faces (F, 3) vertex ids."""


def assert_closed_single_outward(vertices: NDArray[np.float64], faces: NDArray[np.int64]) -> None:
    """Watertight, consistently wound, one component, positive volume, genus 0."""
    mesh = trimesh.Trimesh(vertices, faces, process=False)
    assert mesh.is_watertight
    assert mesh.is_winding_consistent
    assert mesh.volume > 0.0
    assert mesh.euler_number == 2
    assert len(mesh.split(only_watertight=False)) == 1
