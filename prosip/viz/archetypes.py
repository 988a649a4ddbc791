"""Rerun archetypes from prosip's tables and meshes: poses as transforms or arrow triads,
polylines split where a flag changes, a mesh, the sponge box.

A pose in a table is the seven columns ``<prefix>_px .. <prefix>_qz`` (scalar-first
quaternion); Rerun wants its quaternions x, y, z, w.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
import rerun as rr
from numpy.typing import ArrayLike, NDArray
from scipy.spatial.transform import Rotation

from prosip.geometry.mesh import Mesh
from prosip.viz.colours import MESH, Colour

__all__ = [
    "AXIS_COLOURS",
    "frame_arrows",
    "mesh_archetype",
    "positions",
    "quaternions_xyzw",
    "runs",
    "spaced",
    "sponge_box",
    "transform_columns",
]

FloatArray = NDArray[np.float64]

AXIS_COLOURS = np.array([[230, 60, 60, 255], [60, 200, 60, 255], [70, 110, 255, 255]])
"""The colours of a frame's x, y, z axes: red, green, blue."""


def positions(table: pd.DataFrame, prefix: str) -> FloatArray:
    """(n, 3) the positions ``<prefix>_px, _py, _pz`` of a table (``px ..`` for prefix "") [m]."""
    return table[_names(prefix, ("px", "py", "pz"))].to_numpy(dtype=np.float64)


def quaternions_xyzw(table: pd.DataFrame, prefix: str) -> FloatArray:
    """(n, 4) the quaternions ``<prefix>_qx, _qy, _qz, _qw`` of a table, as Rerun orders them."""
    return table[_names(prefix, ("qx", "qy", "qz", "qw"))].to_numpy(dtype=np.float64)


def _names(prefix: str, suffixes: Sequence[str]) -> list[str]:
    return [f"{prefix}_{s}" if prefix else s for s in suffixes]


def transform_columns(table: pd.DataFrame, prefix: str) -> rr.ComponentColumnList:
    """The poses ``<prefix>_*`` of a table's n rows as ``Transform3D`` columns (n rows)."""
    return rr.Transform3D.columns(
        translation=positions(table, prefix), quaternion=quaternions_xyzw(table, prefix)
    )


def frame_arrows(
    table: pd.DataFrame, prefix: str, length: float, axis_colours: ArrayLike = AXIS_COLOURS
) -> rr.Arrows3D:
    """Arrow triads of the poses ``<prefix>_*`` of a table (3 arrows a row), ``length`` [m],
    the x, y and z arrows in the three colours (3, 4) ``axis_colours``."""
    origin = positions(table, prefix)
    R = Rotation.from_quat(quaternions_xyzw(table, prefix)).as_matrix()  # (n, 3, 3)
    vectors = length * np.transpose(R, (0, 2, 1)).reshape(-1, 3)  # columns of R: x, y, z
    return rr.Arrows3D(
        origins=np.repeat(origin, 3, axis=0),
        vectors=vectors,
        colors=np.tile(np.asarray(axis_colours), (len(origin), 1)),
        radii=0.04 * length,
    )


def spaced(points: NDArray[np.float64], spacing: float) -> NDArray[np.int64]:
    """Indices of points along a polyline (n, 3) about ``spacing`` [m] apart, both ends
    included."""
    if len(points) < 2:
        return np.arange(len(points), dtype=np.int64)
    length = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))]
    marks = np.arange(0.0, length[-1] + 1e-12, spacing)
    ids = np.unique(np.r_[np.searchsorted(length, marks), len(points) - 1])
    return np.asarray(ids[ids < len(points)], dtype=np.int64)


def runs(flags: ArrayLike) -> list[slice]:
    """The runs of equal consecutive values of ``flags`` (n,), as slices; a polyline split at
    them changes colour where the flag changes (each run keeps its neighbour's first point, so
    that the strips join)."""
    values = np.asarray(flags)
    if len(values) == 0:
        return []
    starts = np.flatnonzero(np.r_[True, values[1:] != values[:-1]])
    ends = np.r_[starts[1:] + 1, len(values)]
    return [slice(int(a), int(b)) for a, b in zip(starts, ends, strict=True)]


def mesh_archetype(mesh: Mesh, vertex_colours: NDArray[np.uint8] | None = None) -> rr.Mesh3D:
    """A mesh with its vertex normals, coloured per vertex (V, 4) or plain grey."""
    return rr.Mesh3D(
        vertex_positions=np.asarray(mesh.vertices, dtype=np.float32),
        triangle_indices=np.asarray(mesh.faces, dtype=np.uint32),
        vertex_normals=np.asarray(mesh.vertex_normals, dtype=np.float32),
        vertex_colors=vertex_colours,
        albedo_factor=MESH if vertex_colours is None else None,
    )


def sponge_box(size: Sequence[float], colour: Colour) -> rr.Boxes3D:
    """The sponge in its TCP frame: a box of ``size`` (3,) [m] behind the cleaning face, whose
    centre is the TCP and whose normal is the TCP's z."""
    half = 0.5 * np.asarray(size, dtype=np.float64)
    return rr.Boxes3D(
        half_sizes=[half], centers=[[0.0, 0.0, -half[2]]], colors=[colour], fill_mode="solid"
    )
