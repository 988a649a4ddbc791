"""The cleaned surface (paper VI-B.3) and the faces near a path.

A face counts as cleaned when, at some time step with the sponge in contact, all three of its
vertices lie inside the rectangle of the sponge's cleaning face (in the face's x-y) and within a
small tolerance of that face's plane. Both tests run on arrays: a k-d tree on the face centroids
keeps only the faces near the sponge at each step. :func:`cleaning_steps` says at which step
each face was first cleaned (the recordings show the cleaned surface growing);
:func:`cleaned_faces` is the set of faces it ever cleaned.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree

from prosip.errors import ConfigError, InputFormatError
from prosip.geometry.mesh import closest_points_on_triangles
from prosip.geometry.polyline import arc_length, resample

__all__ = ["NEVER_CLEANED", "cleaned_faces", "cleaning_steps", "faces_near_path"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]

# (step, face) pairs tested at once: bounds the (pairs, 3, 3) work arrays to a few MB
_CHUNK = 65536
# consecutive time steps that share one ball query (the sponge moves about 1 mm in them)
_STEPS = 16

NEVER_CLEANED = -1
"""The step :func:`cleaning_steps` gives a face the sponge never cleaned."""


def cleaned_faces(
    vertices: ArrayLike,
    faces: ArrayLike,
    T_robot_face: ArrayLike,
    in_contact: ArrayLike,
    sponge_size: tuple[float, float],
    tolerance: float = 0.002,
) -> IntArray:
    """Ids of the faces the sponge cleaned.

    Args:
        vertices: (V, 3) mesh vertices in R [m].
        faces: (F, 3) vertex ids.
        T_robot_face: (k, 4, 4) poses of the (compressed) sponge face in R at k time steps;
            the face's centre, x-y in its plane, z along its normal.
        in_contact: (k,) whether the sponge touches the object at each step.
        sponge_size: length along the face's x and width along its y [m].
        tolerance: largest distance of a vertex from the face plane [m].

    Returns:
        (c,) sorted ids of the cleaned faces.
    """
    steps = cleaning_steps(vertices, faces, T_robot_face, in_contact, sponge_size, tolerance)
    return np.flatnonzero(steps != NEVER_CLEANED).astype(np.int64)


def cleaning_steps(
    vertices: ArrayLike,
    faces: ArrayLike,
    T_robot_face: ArrayLike,
    in_contact: ArrayLike,
    sponge_size: tuple[float, float],
    tolerance: float = 0.002,
) -> IntArray:
    """The step at which the sponge first cleaned each face.

    Args: as :func:`cleaned_faces`.

    Returns:
        (F,) per face the index into the k steps of the first step at which it counts as
        cleaned, :data:`NEVER_CLEANED` for a face the sponge never cleaned.
    """
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    T = np.asarray(T_robot_face, dtype=np.float64)
    contact = np.asarray(in_contact, dtype=bool)
    _check_cleaning_input(v, f, T, contact, sponge_size, tolerance)
    touching = np.flatnonzero(contact)  # the steps of the poses kept
    T = T[contact]
    half = 0.5 * np.asarray(sponge_size, dtype=np.float64)
    if len(T) == 0:
        return np.full(len(f), NEVER_CLEANED, dtype=np.int64)
    first = np.full(len(f), len(contact), dtype=np.int64)  # later than every step
    # A face inside the rectangle and the tolerance slab has its centroid within this distance
    # of the face centre.
    reach = float(np.hypot(np.linalg.norm(half), tolerance))
    corners = v[f]
    centroids = corners.mean(axis=1)
    tree = cKDTree(centroids)
    # A block of consecutive steps at a time, in order: one ball query for the block (around
    # its mean centre, widened by its spread) lists the faces any of its steps may clean, those
    # cleaned in an earlier block are dropped (their first step is known, and the sponge stays
    # over a face for hundreds of steps), and every step of the block tests the rest.
    for block in range(0, len(T), _STEPS):
        centres = T[block : block + _STEPS, :3, 3]
        middle = centres.mean(axis=0)
        spread = float(np.linalg.norm(centres - middle, axis=1).max())
        near = np.asarray(tree.query_ball_point(middle, reach + spread), dtype=np.int64)
        near = near[first[near] == len(contact)]
        step = np.repeat(np.arange(block, block + len(centres)), len(near))
        face = np.tile(near, len(centres))
        for start in range(0, len(step), _CHUNK):
            s, c = step[start : start + _CHUNK], face[start : start + _CHUNK]
            done = _inside(corners[c], centroids[c], T[s], half, tolerance)
            np.minimum.at(first, c[done], touching[s[done]])
    first[first == len(contact)] = NEVER_CLEANED
    return first


def _inside(
    corners: FloatArray, centroids: FloatArray, T: FloatArray, half: FloatArray, tolerance: float
) -> BoolArray:
    """(p,) whether each face (corners (p, 3, 3), centroids (p, 3)) lies inside the rectangle
    and slab of the sponge face at T (p, 4, 4)."""
    # a face in the slab has its centroid in it: on a curved surface most of the ball is not,
    # and is dropped here, cheaply
    near = np.abs(np.einsum("pj,pj->p", centroids - T[:, :3, 3], T[:, :3, 2])) <= tolerance
    done = np.zeros(len(T), dtype=bool)
    corners, T = corners[near], T[near]
    # corner positions in the sponge face frame: (p - origin) R
    local = (corners - T[:, None, :3, 3]) @ T[:, :3, :3]
    inside = (np.abs(local[..., :2]) <= half).all(axis=2) & (np.abs(local[..., 2]) <= tolerance)
    done[near] = inside.all(axis=1)
    return done


def faces_near_path(
    vertices: ArrayLike, faces: ArrayLike, path_points: ArrayLike, distance: float
) -> IntArray:
    """Ids of the faces within ``distance`` of a path.

    The path is the polyline through ``path_points``; it is sampled finer than a tenth of
    ``distance`` so that the distance to the polyline is met to that precision.

    Args:
        vertices: (V, 3) mesh vertices [m].
        faces: (F, 3) vertex ids.
        path_points: (n, 3) finite path points in the frame of ``vertices`` [m], n >= 1.
        distance: largest distance of a face from the path [m], > 0.

    Returns:
        (c,) sorted face ids.
    """
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    path = np.asarray(path_points, dtype=np.float64)
    if path.ndim != 2 or path.shape[1] != 3 or len(path) == 0:
        raise InputFormatError(f"path_points must be (n, 3) with n >= 1, got {path.shape}")
    if not np.isfinite(path).all():
        bad = np.flatnonzero(~np.isfinite(path).all(axis=1))[0]
        raise InputFormatError(f"path_points must be finite; point {bad} is {path[bad]}")
    if not distance > 0:
        raise ConfigError(f"the distance from the path is {distance}; it must be > 0 [m]")
    spacing = 0.1 * distance
    samples = _densified(path, spacing)
    corners = v[f]
    centroids = corners.mean(axis=1)
    # every point of a face lies within its largest centroid-corner distance of the centroid
    radius = np.linalg.norm(corners - centroids[:, None, :], axis=2).max(axis=1)
    tree = cKDTree(samples)
    gap, _ = tree.query(centroids)
    # the centroid is on the face and the sample on the path: gap bounds the distance above;
    # no point of the face is nearer the polyline than gap - radius - spacing / 2
    near: BoolArray = np.asarray(gap <= distance)
    unsure = np.flatnonzero(~near & (gap - radius - 0.5 * spacing <= distance))
    face, sample = _pairs(tree.query_ball_point(centroids[unsure], radius[unsure] + distance))
    face = unsure[face]
    for start in range(0, len(face), _CHUNK):
        c, p = face[start : start + _CHUNK], sample[start : start + _CHUNK]
        closest, _ = closest_points_on_triangles(
            samples[p], corners[c, 0], corners[c, 1], corners[c, 2]
        )
        hit = np.linalg.norm(closest - samples[p], axis=1) <= distance
        near[c[hit]] = True
    return np.flatnonzero(near).astype(np.int64)


def _pairs(neighbours: NDArray[np.object_]) -> tuple[IntArray, IntArray]:
    """Flatten the ragged lists of a k-d tree ball query into (query, neighbour) index pairs."""
    lengths = np.fromiter((len(n) for n in neighbours), dtype=np.int64, count=len(neighbours))
    query = np.repeat(np.arange(len(neighbours), dtype=np.int64), lengths)
    if lengths.sum() == 0:
        return query, np.zeros(0, dtype=np.int64)
    return query, np.concatenate([np.asarray(n, dtype=np.int64) for n in neighbours if len(n)])


def _densified(path: FloatArray, spacing: float) -> FloatArray:
    """(m, 3) points along the polyline ``path``, consecutive ones no further than ``spacing``
    apart along it, at equal steps: a path of many short steps (a trajectory's samples) gives
    no more points than its length needs."""
    if arc_length(path)[-1] == 0:
        return path[:1]
    return resample(path, spacing)


def _check_cleaning_input(
    v: FloatArray,
    f: IntArray,
    T: FloatArray,
    contact: BoolArray,
    sponge_size: tuple[float, float],
    tolerance: float,
) -> None:
    if v.ndim != 2 or v.shape[1] != 3 or f.ndim != 2 or f.shape[1] != 3:
        raise InputFormatError(
            f"expected vertices (V, 3) and faces (F, 3), got {v.shape} and {f.shape}"
        )
    if T.ndim != 3 or T.shape[1:] != (4, 4) or contact.shape != (len(T),):
        raise InputFormatError(
            f"expected sponge face poses (k, 4, 4) and contact flags (k,), got {T.shape} and "
            f"{contact.shape}"
        )
    if len(sponge_size) != 2 or not all(s > 0 for s in sponge_size):
        raise ConfigError(f"sponge_size is {sponge_size!r}; it must be two lengths > 0 [m]")
    if not tolerance >= 0:
        raise ConfigError(f"the plane tolerance is {tolerance}; it must be >= 0 [m]")
