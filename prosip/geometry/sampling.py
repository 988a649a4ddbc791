"""Area-uniform sample points of a mesh surface, whatever its tessellation.

Every face is bisected at its longest edge until no edge exceeds the spacing, and each piece
gives its centroid, carrying its area and its face's normal: a large CAD face gets as many
samples per square millimetre as the small faces of a scan, and a sliver only as many as its
length needs. :func:`thinned` merges samples closer than a spacing, so that a fine mesh does not
give many more samples per area than a coarse one: together the two make a sample cloud whose
density is set by the spacing alone, which is what the measures at the sponge's scale
(curvature, cleaned area) need to be the same for the same surface.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from prosip.errors import MeshError
from prosip.geometry.mesh import Mesh

__all__ = ["SurfaceSamples", "area_samples", "merged", "thinned"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

# A spacing this small against the mesh would make more samples than fit in memory.
_MAX_SAMPLES = 20_000_000
# Lengths within this relative difference are equal (rounding, not geometry, tells them apart).
_TIE = 1e-9
# The merge radii are this much under the spacing, an irrational ratio: a mesh of round sizes
# (5 mm faces), bisected in halves, has samples exactly a round spacing apart, a tie that
# rounding breaks one way at home and the other after a rigid motion.
_OFF_GRID = 1.0 - 1.0 / (1000.0 * np.e)
# Samples merged into one face the same way within this (cos 60 deg): the two sides of a thin
# wall and the faces of a sharp edge stay apart.
_SAME_FACING = 0.5


@dataclass(frozen=True)
class SurfaceSamples:
    """Points spread over a surface, each standing for a patch of it.

    Attributes:
        points: (n, 3) positions on the surface [m].
        normals: (n, 3) unit outward normals of the faces they lie on.
        areas: (n,) the area each stands for [m^2]; they sum to the surface's area.
        face_ids: (n,) the face each lies on (after :func:`thinned`, the face of the sample
            its cluster grew from).
    """

    points: FloatArray
    normals: FloatArray
    areas: FloatArray
    face_ids: IntArray


def area_samples(mesh: Mesh, spacing: float) -> SurfaceSamples:
    """The centroids of the faces of non-zero area, bisected until no edge exceeds ``spacing``
    [m].

    Raises:
        MeshError: the spacing is not positive, or would make more than 20 million samples.
    """
    if not (np.isfinite(spacing) and spacing > 0):
        raise MeshError(f"the sample spacing must be positive and finite, got {spacing} m")
    faces = np.flatnonzero(mesh.face_areas > 0.0)
    expected = int(np.ceil((mesh.face_areas.sum() / spacing**2) * 4 + len(faces)))
    if expected > _MAX_SAMPLES:
        raise MeshError(
            f"a sample spacing of {spacing * 1e3:g} mm makes about {expected} samples on this "
            f"mesh (extent {mesh.extent:.3g} m), more than {_MAX_SAMPLES}: is it in metres?"
        )
    done: list[tuple[FloatArray, IntArray]] = []
    corners, owner = mesh.corners[faces], faces
    while len(corners):
        edges = np.linalg.norm(corners - np.roll(corners, -1, axis=1), axis=2)  # edge k: k, k+1
        # Edges of equal length (a grid's bisected squares have them) differ by rounding, and
        # differently after a rigid motion: the first of those within 1e-9 of the longest is cut.
        longest_length = edges.max(axis=1)
        longest = np.argmax(edges >= longest_length[:, None] * (1.0 - _TIE), axis=1)
        split = longest_length > spacing * (1.0 + _TIE)
        done.append((corners[~split], owner[~split]))
        corners, owner, longest = corners[split], owner[split], longest[split]
        # Corners rolled so that the longest edge runs 0-1; both halves share its midpoint.
        rows = np.arange(len(corners))[:, None]
        c = corners[rows, (longest[:, None] + np.arange(3)) % 3]
        mid = 0.5 * (c[:, 0] + c[:, 1])
        corners = np.concatenate(
            [np.stack([c[:, 0], mid, c[:, 2]], 1), np.stack([mid, c[:, 1], c[:, 2]], 1)]
        )
        owner = np.concatenate([owner, owner])
    pieces = np.concatenate([c for c, _ in done])
    face_ids = np.concatenate([f for _, f in done])
    areas = 0.5 * np.linalg.norm(
        np.cross(pieces[:, 1] - pieces[:, 0], pieces[:, 2] - pieces[:, 0]), axis=1
    )
    return SurfaceSamples(pieces.mean(axis=1), mesh.face_normals[face_ids], areas, face_ids)


def thinned(samples: SurfaceSamples, spacing: float) -> SurfaceSamples:
    """Samples merged within ``spacing`` [m] (:func:`merged`), in three passes of growing
    radius (a quarter, half and all of it), so that each finds only a few neighbours a sample
    on however fine a mesh."""
    for radius in (0.25 * spacing, 0.5 * spacing, spacing):
        samples = merged(samples, radius * _OFF_GRID)
    return samples


def merged(samples: SurfaceSamples, spacing: float) -> SurfaceSamples:
    """Samples merged into clusters of radius ``spacing`` [m], keeping areas and facing.

    Two samples are neighbours when they lie within ``spacing`` and their normals within 60
    degrees. The cluster seeds are an independent set of that graph (each round takes every
    undecided sample whose rank, a fixed shuffle of the sample numbers, is the lowest among its
    undecided neighbours); every other sample joins the seed next to it of the lowest rank. A
    cluster becomes one sample at its area-weighted mean position with its area-weighted mean
    normal and summed area. The clusters depend on distances and the order of the faces only,
    so a moved mesh gives the moved samples (a grid of cells would not), unless two samples lie
    exactly the spacing apart, a tie that rounding breaks either way.
    """
    p, n, a = samples.points, samples.normals, samples.areas
    pairs = cKDTree(p).query_pairs(spacing, output_type="ndarray")
    pairs = pairs[np.einsum("ij,ij->i", n[pairs[:, 0]], n[pairs[:, 1]]) > _SAME_FACING]
    i, j = np.concatenate([pairs[:, 0], pairs[:, 1]]), np.concatenate([pairs[:, 1], pairs[:, 0]])
    count = len(p)
    # A fixed shuffle of the sample numbers: a few rounds decide all (in mesh order, a ring
    # of faces would be decided one sample a round).
    rank = np.random.default_rng(0).permutation(count)
    undecided = np.ones(count, dtype=bool)
    seed = np.zeros(count, dtype=bool)
    while undecided.any():
        live = undecided[i] & undecided[j]
        lowest = np.full(count, count, dtype=np.int64)
        np.minimum.at(lowest, i[live], rank[j[live]])
        new = undecided & (rank < lowest)
        seed |= new
        undecided &= ~new
        undecided[j[new[i]]] = False
    # Every other sample joins its neighbouring seed of the lowest rank.
    joined = np.where(seed, rank, count)
    by_seed = seed[j] & ~seed[i]
    np.minimum.at(joined, i[by_seed], rank[j[by_seed]])
    by_rank = np.argsort(rank)
    seeds, group = np.unique(by_rank[joined], return_inverse=True)
    merge = sp.csr_array((a, (group, np.arange(count))), shape=(len(seeds), count))
    area = np.asarray(merge @ np.ones(count))
    points = np.asarray(merge @ p) / area[:, None]
    normals = np.asarray(merge @ n)
    normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-300)
    return SurfaceSamples(points, normals, area, samples.face_ids[seeds])
