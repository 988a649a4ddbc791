"""A foam sponge pressed face-first onto a surface: how far each column of its face is
compressed, the force that makes, and the depth that makes a given force.

The foam is a bed of independent columns (a Winkler foundation): a column of the face's area
``A`` compressed by ``c`` of the sponge's thickness ``h`` pushes back with ``E A c / h``
(``E``: the foam's compressive modulus), along the sponge's thickness. Where the surface lies
under each column is found once per pose, by a ray along the tool's z from behind the sponge
(:func:`surface_offsets`); pressing the sponge deeper along its own z moves every column along
its ray, so the force at any depth follows from those offsets without another ray
(:func:`pressing_force`, :func:`depth_for_force`). Over a flat face every column presses; over a
rounded edge only a strip along it, so the same depth presses less there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosip.geometry.mesh import Mesh

__all__ = [
    "Foam",
    "column_compression",
    "depth_for_force",
    "pressed_volume",
    "pressing_force",
    "pressure_centre",
    "surface_offsets",
]

FloatArray = NDArray[np.float64]

# Rays start this far behind the sponge's back face: a surface already through the whole
# sponge is still met in front of the ray's origin.
_BEHIND = 0.01
_BISECTIONS = 48


@dataclass(frozen=True)
class Foam:
    """A box sponge of foam whose face (tool z = 0, z pointing out of the face) presses.

    Attributes:
        size: (3,) length (tool x), width (y), thickness (z) [m].
        modulus: the foam's compressive modulus [Pa] (kitchen sponges: about 10-100 kPa).
        cell: the side of the face's square columns [m].
    """

    size: tuple[float, float, float]
    modulus: float
    cell: float = 0.005

    @property
    def thickness(self) -> float:
        """[m]"""
        return self.size[2]

    @property
    def cells(self) -> FloatArray:
        """(m, 2) centres of the face's columns in the tool x-y plane [m]."""
        axes = [
            (np.arange(k) + 0.5) / k * length - 0.5 * length
            for k, length in zip(self.grid, self.size[:2], strict=True)
        ]
        return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 2)

    @property
    def grid(self) -> tuple[int, int]:
        """How many columns the face has along its x and its y; :attr:`cells` runs over them
        x-major."""
        nx, ny = (max(1, round(length / self.cell)) for length in self.size[:2])
        return nx, ny

    @property
    def cell_area(self) -> float:
        """The face area of one column [m^2]."""
        return self.size[0] * self.size[1] / len(self.cells)

    @property
    def flat_stiffness(self) -> float:
        """Force per depth of the whole face pressed flat [N/m]: ``E A / h``."""
        return self.modulus * self.size[0] * self.size[1] / self.thickness


def surface_offsets(mesh: Mesh, T_object_tool: ArrayLike, foam: Foam) -> FloatArray:
    """(n, m) how far along the tool's z the surface lies from each column's face point of
    each pose (n, 4, 4) [m]: negative where the surface is already inside the sponge, ``inf``
    where no surface is under the column."""
    T = np.asarray(T_object_tool, dtype=np.float64).reshape(-1, 4, 4)
    local = np.zeros((len(foam.cells), 3))
    local[:, :2] = foam.cells
    points = np.einsum("nij,mj->nmi", T[:, :3, :3], local) + T[:, None, :3, 3]
    z = np.broadcast_to(T[:, None, :3, 2], points.shape)
    back = foam.thickness + _BEHIND
    distance, _ = mesh.cast_rays((points - back * z).reshape(-1, 3), z.reshape(-1, 3))
    return distance.reshape(points.shape[:2]) - back


def column_compression(offsets: ArrayLike, foam: Foam, depth: ArrayLike = 0.0) -> FloatArray:
    """(n, m) how far each column is compressed [m], with the sponge moved ``depth`` (n,) [m]
    further along its z than the poses its ``offsets`` (n, m) were found at."""
    shift = np.asarray(depth, dtype=np.float64).reshape(-1, 1)
    compression: FloatArray = np.clip(shift - np.asarray(offsets, np.float64), 0.0, foam.thickness)
    return compression


def pressed_volume(offsets: ArrayLike, foam: Foam, depth: ArrayLike = 0.0) -> FloatArray:
    """(n,) the volume of foam compressed [m^3], with the sponge moved ``depth`` [m] further
    along its z than the poses its ``offsets`` (n, m) were found at."""
    c = column_compression(offsets, foam, depth)
    volume: FloatArray = c.sum(axis=1) * foam.cell_area
    return volume


def pressing_force(offsets: ArrayLike, foam: Foam, depth: ArrayLike = 0.0) -> FloatArray:
    """(n,) the force the pressed foam pushes back with [N], along the tool's -z."""
    return pressed_volume(offsets, foam, depth) * foam.modulus / foam.thickness


def depth_for_force(offsets: ArrayLike, foam: Foam, force: ArrayLike) -> FloatArray:
    """(n,) how far along its z [m] the sponge must be moved from the poses of ``offsets``
    (n, m) to press with ``force`` (n,) [N]; the force grows with depth, so this is its
    inverse, found by bisection between the first touch and the whole sponge compressed. A
    force above what the whole face compressed makes gives that depth; where no surface is
    under the face the depth is NaN."""
    s = np.asarray(offsets, dtype=np.float64)
    target = np.broadcast_to(np.asarray(force, dtype=np.float64), (len(s),))
    seen = np.isfinite(s)
    low = np.where(seen, s, np.inf).min(axis=1)
    high = np.where(seen, s, -np.inf).max(axis=1) + foam.thickness
    missing = ~seen.any(axis=1)
    low, high = np.where(missing, 0.0, low), np.where(missing, 0.0, high)
    for _ in range(_BISECTIONS):
        middle = 0.5 * (low + high)
        below = pressing_force(s, foam, middle) < target
        low, high = np.where(below, middle, low), np.where(below, high, middle)
    depth: FloatArray = np.where(missing, np.nan, 0.5 * (low + high))
    return depth


def pressure_centre(offsets: ArrayLike, foam: Foam) -> FloatArray:
    """(n, 2) where the pressed foam's force acts on the face, in the tool x-y plane [m]: the
    columns' centres weighted by their compression (NaN where nothing presses)."""
    c = column_compression(offsets, foam)
    total = c.sum(axis=1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        centre: FloatArray = (c @ foam.cells) / total
    return centre
