"""Per-vertex curvature of an object, cached between workflow stages as ``.npz``."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from prosip.errors import MeshError
from prosip.geometry.curvature import Curvature
from prosip.io.atomic import atomic_path

__all__ = ["read_curvature", "write_curvature"]

_FIELDS = ("k_max", "k_min", "d_max", "d_min")


def write_curvature(path: str | Path, curvature: Curvature) -> None:
    """Write the four per-vertex arrays of ``curvature`` atomically."""
    with atomic_path(path) as tmp, tmp.open("wb") as fh:
        np.savez(
            fh,
            quantile=curvature.quantile,
            **{name: getattr(curvature, name) for name in _FIELDS},
        )


def read_curvature(path: str | Path, n_vertices: int) -> Curvature:
    """Read a curvature file and check it belongs to a mesh of ``n_vertices`` vertices.

    Raises:
        MeshError: the file is missing, malformed, or made for another mesh.
    """
    path = Path(path)
    try:
        with np.load(path) as data:
            arrays = {name: np.asarray(data[name], dtype=np.float64) for name in _FIELDS}
            quantile = float(data["quantile"])
    except (OSError, KeyError, ValueError) as err:
        raise MeshError(f"not a curvature file ({err})", path=path) from err
    if any(len(a) != n_vertices for a in arrays.values()):
        raise MeshError(
            f"curvature for {len(arrays['k_max'])} vertices, but the mesh has {n_vertices}: "
            "recompute it for this mesh",
            path=path,
        )
    return Curvature(**arrays, quantile=quantile)
