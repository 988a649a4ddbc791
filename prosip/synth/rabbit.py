"""The demo world's blobby rabbit: a smooth union of ellipsoids, meshed by marching cubes.

Object frame O: metres, z up, head towards +x, symmetric about the sagittal plane y = 0, flat
soles on the floor plane z = 0.

The implicit field (negative inside) is sampled exactly only in a narrow band around its zero
set, meshed by marching cubes, relaxed by one smoothing step and projected back onto the exact
iso-surface, so that the surface is smooth rather than terraced.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import reduce
from typing import Protocol

import numpy as np
from numpy.typing import NDArray
from scipy import sparse
from skimage.measure import marching_cubes

__all__ = ["make_rabbit"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass(frozen=True)
class _Blob:
    """An ellipsoid of the rabbit in the nominal rabbit frame [m].

    Its local z axis is first pitched about +y by ``pitch`` [rad] (positive leans it towards
    -x, backwards), then rolled about +x by ``roll`` [rad] (negative tilts it towards +y).
    """

    centre: tuple[float, float, float]
    semi_axes: tuple[float, float, float]
    pitch: float = 0.0
    roll: float = 0.0

    def rotation(self) -> FloatArray:
        """(3, 3) rotation from the blob's local axes to the rabbit frame."""
        cp, sp = math.cos(self.pitch), math.sin(self.pitch)
        cr, sr = math.cos(self.roll), math.sin(self.roll)
        about_y = np.array([[cp, 0.0, -sp], [0.0, 1.0, 0.0], [sp, 0.0, cp]])
        about_x = np.array([[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]])
        return about_x @ about_y

    def half_extent(self) -> FloatArray:
        """(3,) half-sizes [m] of the blob's axis-aligned bounding box."""
        return np.linalg.norm(self.rotation() * np.asarray(self.semi_axes), axis=1)

    def mirrored(self) -> _Blob:
        """The same blob reflected in the rabbit's sagittal plane y = 0."""
        x, y, z = self.centre
        return _Blob((x, -y, z), self.semi_axes, self.pitch, -self.roll)

    def distance(self, points: FloatArray) -> FloatArray:
        """Approximate signed distance (n,) [m] of points (n, 3) [m], negative inside.

        The bound k0 (k0 - 1) / k1 of Quilez is exact on the surface and along the axes and
        smooth near the surface, which is all that meshing and Newton projection need.
        """
        local = (points - np.asarray(self.centre)) @ self.rotation()
        semi = np.asarray(self.semi_axes)
        k0 = np.sqrt(np.einsum("ij,ij->i", local / semi, local / semi))
        k1 = np.sqrt(np.einsum("ij,ij->i", local / semi**2, local / semi**2))
        # At the centre k0 / k1 is 0 / 0 (its limits lie between the semi-axes): the true
        # distance there, -min(semi), keeps the sign right.
        ratio = np.divide(k0, k1, out=np.full_like(k0, semi.min()), where=k1 > 0.0)
        return ratio * (k0 - 1.0)


class _Field(Protocol):
    """An implicit function: values (n,) [m] at points (n, 3) [m], negative inside."""

    def __call__(self, points: FloatArray, /) -> FloatArray: ...


# The nominal rabbit (x forward, head at +x) is about 0.26 m long; make_rabbit scales it.
_RABBIT_BLEND = 0.012
_RABBIT_FLOOR = 0.008
_RABBIT_FLOOR_BLEND = 0.004
_EAR_HALF_LENGTH = 0.05
# Coarse-grid factor of the narrow-band sampling, and the band half-width in coarse cells: the
# field changes by about its distance, so trilinear values off by less than a coarse cell
# diagonal (sqrt 3 cells) still have the right sign outside the band.
_COARSE_FACTOR = 3
_BAND_CELLS = 2.5


def _rabbit_blobs(rng: np.random.Generator) -> list[_Blob]:
    """The rabbit's ellipsoids; head size, ear length, lean and spread drawn from ``rng``."""
    head = rng.uniform(0.92, 1.08)
    ear_half = _EAR_HALF_LENGTH * rng.uniform(0.85, 1.15)
    lean, spread = rng.uniform(0.15, 0.35), rng.uniform(0.12, 0.30)
    ear_shape = _Blob((0.0, 0.0, 0.0), (0.013, 0.007, ear_half), pitch=lean, roll=-spread)
    # The ear grows from a base inside the top of the head whatever its lean and spread.
    base = np.array([0.07, 0.018, 0.135 + 0.035 * head])
    centre = base + 0.85 * ear_half * ear_shape.rotation()[:, 2]
    paired = [
        _Blob((centre[0], centre[1], centre[2]), ear_shape.semi_axes, lean, -spread),
        _Blob((-0.035, 0.035, 0.055), (0.055, 0.035, 0.05)),  # haunch
        _Blob((0.06, 0.026, 0.02), (0.032, 0.014, 0.02)),  # front paw
        _Blob((-0.01, 0.052, 0.016), (0.06, 0.02, 0.016)),  # hind foot
    ]
    single = [
        _Blob((0.0, 0.0, 0.075), (0.085, 0.062, 0.068)),  # body
        _Blob((0.085, 0.0, 0.135), (0.05 * head, 0.04 * head, 0.042 * head)),  # head
        _Blob((0.085 + 0.04 * head, 0.0, 0.128), (0.02, 0.022, 0.02)),  # snout
        _Blob((-0.095, 0.0, 0.085), (0.022, 0.022, 0.022)),  # tail
    ]
    return single + paired + [blob.mirrored() for blob in paired]


def _smooth_min(a: FloatArray, b: FloatArray, k: float) -> FloatArray:
    """Polynomial smooth minimum (C1) of two fields, blending over a width ``k`` [m]."""
    h = np.maximum(k - np.abs(a - b), 0.0) / k
    return np.minimum(a, b) - 0.25 * k * h * h


def _rabbit_field(points: FloatArray, blobs: list[_Blob]) -> FloatArray:
    """Implicit function (n,) [m] of the nominal rabbit at points (n, 3) [m], negative inside."""
    distances = (blob.distance(points) for blob in blobs)
    union = reduce(lambda f, g: _smooth_min(f, g, _RABBIT_BLEND), distances)
    # Intersecting with the half-space above a floor plane gives flat soles to stand on.
    return -_smooth_min(-union, points[:, 2] - _RABBIT_FLOOR, _RABBIT_FLOOR_BLEND)


def _sample_grid(field: _Field, origin: FloatArray, shape: IntArray, spacing: float) -> FloatArray:
    """Field values of the grid ``origin + spacing * index`` with the given (3,) shape."""
    index = np.indices(tuple(shape)).reshape(3, -1).T
    return field(origin + spacing * index).reshape(tuple(shape))


def _linear_upsampling(n_fine: int, n_coarse: int, factor: int) -> FloatArray:
    """(n_fine, n_coarse) weights of linear interpolation from every ``factor``-th sample."""
    t = np.arange(n_fine) / factor
    left = np.minimum(np.floor(t).astype(np.int64), n_coarse - 2)
    weight = t - left
    rows = np.arange(n_fine)
    matrix = np.zeros((n_fine, n_coarse))
    matrix[rows, left] = 1.0 - weight
    matrix[rows, left + 1] = weight
    return matrix


def _sample_narrow_band(
    field: _Field, origin: FloatArray, shape: IntArray, voxel: float
) -> FloatArray:
    """Field values on a grid of the given (3,) shape, exact only within a band of the surface.

    A coarse grid is interpolated everywhere, and only the cells near the surface are evaluated
    again: marching cubes needs exact values there and just the sign elsewhere.
    """
    coarse_shape = (shape - 1) // _COARSE_FACTOR + 2
    coarse = _sample_grid(field, origin, coarse_shape, _COARSE_FACTOR * voxel)
    weights = [
        _linear_upsampling(int(n), int(m), _COARSE_FACTOR)
        for n, m in zip(shape, coarse_shape, strict=True)
    ]
    volume: FloatArray = np.einsum("ai,bj,ck,ijk->abc", *weights, coarse, optimize=True)
    near = np.abs(volume) < _BAND_CELLS * _COARSE_FACTOR * voxel
    volume[near] = field(origin + voxel * np.argwhere(near))
    return volume


def _neighbour_mean(vertices: FloatArray, faces: IntArray) -> FloatArray:
    """(V, 3) mean of each vertex's edge neighbours (one uniform Laplacian smoothing step)."""
    edges = faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
    edges = np.concatenate([edges, edges[:, ::-1]])
    adjacency = sparse.csr_matrix(
        (np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(len(vertices), len(vertices))
    )
    # Every interior edge appears twice (once per side); binarise before averaging.
    adjacency.data[:] = 1.0
    degree = np.asarray(adjacency.sum(axis=1)).ravel()
    return np.asarray(adjacency @ vertices) / degree[:, None]


def _project_to_zero(points: FloatArray, field: _Field, step: float) -> FloatArray:
    """Three Newton steps from points (n, 3) [m] along the field gradient onto its zero set.

    The gradient is a forward difference of ``step`` [m]: its small error only slows the
    convergence, the fixed point stays exactly on the zero set.
    """
    offsets = step * np.eye(3)
    for _ in range(3):
        value = field(points)
        grad = np.column_stack([(field(points + e) - value) / step for e in offsets])
        points = points - (value / np.einsum("ij,ij->i", grad, grad))[:, None] * grad
    return points


def make_rabbit(
    seed: int = 0, length: float = 0.27, voxel: float = 0.002
) -> tuple[FloatArray, IntArray]:
    """A smooth blobby rabbit: body, haunches, head, snout, two ears, a tail and four feet.

    Meshed by marching cubes, then every vertex is projected onto the exact iso-surface, so the
    surface is smooth rather than terraced. Head towards +x, flat soles on z = 0.

    Args:
        seed: draws head size, ear length, lean and spread; the same seed gives the same mesh.
        length: nose-to-tail length [m].
        voxel: marching-cubes cell size [m]; the face count grows as (length / voxel)^2.

    Returns:
        vertices (V, 3) [m] and faces (F, 3) of a closed, outward-oriented single-component
        mesh.
    """
    blobs = _rabbit_blobs(np.random.default_rng(seed))
    centres = np.array([blob.centre for blob in blobs])
    reach = np.array([blob.half_extent() for blob in blobs])
    low, high = (centres - reach).min(axis=0), (centres + reach).max(axis=0)
    scale = length / (high[0] - low[0])

    def field(points: FloatArray) -> FloatArray:
        return scale * _rabbit_field(points / scale, blobs)

    # The smooth union reaches at most a quarter of the blend width beyond the blobs.
    margin = _RABBIT_BLEND * scale + 2.0 * voxel
    origin = low * scale - margin
    origin[2] = _RABBIT_FLOOR * scale - 2.0 * voxel
    shape = np.ceil((high * scale + margin - origin) / voxel).astype(np.int64) + 1
    volume = _sample_narrow_band(field, origin, shape, voxel)
    verts, faces, _, _ = marching_cubes(  # type: ignore[no-untyped-call]
        volume, 0.0, spacing=(voxel, voxel, voxel), allow_degenerate=False
    )
    faces = faces.astype(np.int64)
    # Marching cubes leaves slivers where the surface passes near grid points; one smoothing
    # step evens them out before the projection puts every vertex back on the surface.
    relaxed = _neighbour_mean(origin + verts, faces)
    vertices = _project_to_zero(relaxed, field, step=1e-3 * voxel)
    vertices[:, 2] -= vertices[:, 2].min()
    return vertices, faces
