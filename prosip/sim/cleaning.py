"""The cleaned surface (paper VI-B.3), measured on the surface itself, and the faces near a path.

The surface near the path is covered by area-uniform samples (:func:`cleaning_samples`: every
face bisected until no edge exceeds the spacing, each piece's centroid standing for its area),
so the cleaned area does not depend on how the object is tessellated. A sample counts as
cleaned at a time step when it lies inside the rectangle of the sponge's cleaning face (in the
face's x-y), within a small tolerance of that face's plane, and in a cell of the face that
presses: the pad collides as a grid of cells (:class:`~prosip.sim.scene.SceneConfig`
``pad_spheres``), and :func:`cell_pressures` turns the simulation's contact forces into the
pressure of each cell. A sponge that hovers, or rests on one corner, cleans only where it
presses. :func:`cleaning_steps` says at which step each sample was first cleaned (the
recordings show the cleaned surface growing); :func:`in_band` is the band as wide as the
sponge along the path, against which the cleaned fraction is measured.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree

from prosip.errors import ConfigError, InputFormatError
from prosip.geometry.mesh import Mesh, closest_points_on_triangles
from prosip.geometry.polyline import arc_length, resample
from prosip.geometry.sampling import SurfaceSamples, area_samples

__all__ = [
    "NEVER_CLEANED",
    "cell_pressures",
    "cleaning_samples",
    "cleaning_steps",
    "faces_near_path",
    "in_band",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]

# (step, sample) pairs tested at once: bounds the (pairs, 3) work arrays to a few MB
_CHUNK = 262144
# consecutive groups of steps that share one ball query (the sponge moves a few mm in them)
_STEPS = 16

NEVER_CLEANED = -1
"""The step :func:`cleaning_steps` gives a sample the sponge never cleaned."""


def cleaning_samples(mesh: Mesh, face_ids: ArrayLike, spacing: float) -> SurfaceSamples:
    """Area-uniform samples of the faces ``face_ids`` (c,) of ``mesh``, no piece longer than
    ``spacing`` [m] (:func:`prosip.geometry.sampling.area_samples`); their ``face_ids`` are the
    mesh's."""
    ids = np.asarray(face_ids, dtype=np.int64)
    if len(ids) == 0:
        empty = np.zeros((0, 3))
        return SurfaceSamples(empty, empty, np.zeros(0), np.zeros(0, dtype=np.int64))
    samples = area_samples(Mesh(mesh.vertices, mesh.faces[ids]), spacing)
    return SurfaceSamples(samples.points, samples.normals, samples.areas, ids[samples.face_ids])


def cell_pressures(
    T_robot_pad: ArrayLike,
    contact_steps: ArrayLike,
    contact_points: ArrayLike,
    contact_forces: ArrayLike,
    sponge_size: tuple[float, float],
    cells: tuple[int, int],
) -> FloatArray:
    """The pressure on each cell of the pad's face at each step, from the sponge's contacts.

    Args:
        T_robot_pad: (k, 4, 4) poses of the (compressed) pad's face in R at k steps.
        contact_steps: (c,) the step of each of the sponge's contacts.
        contact_points: (c, 3) where each touched the object, in R [m].
        contact_forces: (c,) its normal force [N].
        sponge_size: the face's length along its x and width along its y [m].
        cells: the grid of cells along x and y.

    Returns:
        (k, cells[0], cells[1]) the force on each cell over its area [Pa]; a contact is the
        cell's whose column of the face it lies in (a contact beyond the face's edge, the
        nearest cell's).
    """
    T = np.asarray(T_robot_pad, dtype=np.float64)
    step = np.asarray(contact_steps, dtype=np.int64)
    points = np.asarray(contact_points, dtype=np.float64).reshape(-1, 3)
    force = np.asarray(contact_forces, dtype=np.float64)
    size = np.asarray(sponge_size, dtype=np.float64)
    grid = np.asarray(cells, dtype=np.int64)
    local = np.einsum("nji,nj->ni", T[step, :3, :3], points - T[step, :3, 3])[:, :2]
    cell = _cell(local, size, grid)
    pressure = np.zeros((len(T), int(grid[0]), int(grid[1])))
    np.add.at(pressure, (step, cell[:, 0], cell[:, 1]), force)
    return pressure / float(np.prod(size / grid))


def cleaning_steps(
    points: ArrayLike,
    T_robot_pad: ArrayLike,
    pressure: ArrayLike,
    sponge_size: tuple[float, float],
    tolerance: float = 0.002,
    min_pressure: float = 50.0,
    resolution: float = 0.0005,
    compression: ArrayLike | None = None,
) -> IntArray:
    """The step at which the sponge first cleaned each sample of the surface.

    Consecutive steps over which the face moves less than ``resolution`` (its centre, and its
    corners about it) are tested as one: at the pose of the first of them, a cell pressing if
    it pressed at any of them. The pad moves a few hundredths of a millimetre a step, so this
    tests a few times fewer steps, each sample's verdict decided within ``resolution`` of the
    face's edge and its first step within the group.

    Args:
        points: (S, 3) surface samples in R [m].
        T_robot_pad: (k, 4, 4) poses of the pad's face in R at k steps; the face's centre, x-y
            in its plane, z along its normal (into the object).
        pressure: (k, nx, ny) pressure on the face's cells at each step [Pa]
            (:func:`cell_pressures`).
        sponge_size: length along the face's x and width along its y [m].
        tolerance: largest distance of a cleaned sample from the face's plane [m].
        min_pressure: a cell cleans when its pressure is at least this [Pa].
        resolution: [m], >= 0 (0: every step on its own).
        compression: (k, nx, ny) how far each cell's foam is pressed back from the face's
            plane at each step [m], >= 0, the face's z looking into the object (None: the face
            is a plane). A pressing cell then cleans from its pressed face (less
            ``tolerance``) up to the uncompressed plane: the foam of a cell whose column
            presses an edge wraps it, touching whatever of the surface lies inside its
            uncompressed volume.

    Returns:
        (S,) per sample the index into the k steps of the first step at which it counts as
        cleaned, :data:`NEVER_CLEANED` for a sample the sponge never cleaned.
    """
    p = np.asarray(points, dtype=np.float64)
    T = np.asarray(T_robot_pad, dtype=np.float64)
    pressed = np.asarray(pressure, dtype=np.float64) >= min_pressure
    _check_cleaning_input(p, T, pressed, sponge_size, tolerance)
    depth = np.zeros(pressed.shape) if compression is None else np.asarray(compression, np.float64)
    if depth.shape != pressed.shape:
        raise InputFormatError(
            f"the compression must be {pressed.shape} like the pressure, got {depth.shape}"
        )
    size = np.asarray(sponge_size, dtype=np.float64)
    # A sample inside the rectangle and the slab the pressed cells span is within this of the
    # face centre.
    slab = tolerance + float(np.clip(depth, 0.0, None).max(initial=0.0))
    reach = float(np.hypot(np.linalg.norm(size / 2), slab))
    steps, pressed = _grouped(T, pressed, reach, resolution)
    depth = depth[steps]
    first = np.full(len(p), len(T), dtype=np.int64)  # later than every step
    if len(steps) == 0 or len(p) == 0:
        return np.full(len(p), NEVER_CLEANED, dtype=np.int64)
    tree = cKDTree(p)
    # A block of consecutive groups at a time, in order: one ball query for the block (around
    # its mean centre, widened by its spread) lists the samples any of its poses may clean;
    # those cleaned in an earlier block are dropped (their first step is known, and the sponge
    # stays over a sample for hundreds of steps), and so are those that lie outside every
    # pose's slab by a bound from the middle pose's; every pose tests the rest.
    for block in range(0, len(steps), _STEPS):
        rows = np.arange(block, min(block + _STEPS, len(steps)))
        poses = T[steps[rows]]
        middle = poses[len(poses) // 2]
        spread = float(np.linalg.norm(poses[:, :3, 3] - middle[:3, 3], axis=1).max())
        tilt = float(np.linalg.norm(poses[:, :3, 2] - middle[:3, 2], axis=1).max())
        near = np.asarray(tree.query_ball_point(middle[:3, 3], reach + spread), dtype=np.int64)
        near = near[first[near] == len(T)]
        height = np.abs((p[near] - middle[:3, 3]) @ middle[:3, 2])
        near = near[height <= slab + spread + 2.0 * reach * tilt]
        row = np.repeat(rows, len(near))
        sample = np.tile(near, len(rows))
        for start in range(0, len(row), _CHUNK):
            r, c = row[start : start + _CHUNK], sample[start : start + _CHUNK]
            done = _pressed_under(p[c], T[steps[r]], pressed, depth, r, size, tolerance)
            np.minimum.at(first, c[done], steps[r[done]])
    first[first == len(T)] = NEVER_CLEANED
    return first


def _grouped(
    T: FloatArray, pressed: BoolArray, reach: float, resolution: float
) -> tuple[IntArray, BoolArray]:
    """The groups of :func:`cleaning_steps`: (g,) the first step of each, and (g, nx, ny)
    whether each cell pressed at any of its steps; steps at which no cell presses are left
    out."""
    if not resolution >= 0:
        raise ConfigError(f"the cleaning's resolution is {resolution}; it must be >= 0 [m]")
    # how far a step moves the face's centre, plus how far it turns a point at its reach
    # (the largest column change of the rotation bounds the turn's chord over its radius)
    moved = np.linalg.norm(np.diff(T[:, :3, 3], axis=0), axis=1) + reach * np.linalg.norm(
        np.diff(T[:, :3, :3], axis=0), axis=(1, 2)
    )
    travelled = np.concatenate([[0.0], np.cumsum(moved)])
    acting = np.flatnonzero(pressed.any(axis=(1, 2)))
    if len(acting) == 0:
        return acting.astype(np.int64), pressed[:0]
    if resolution == 0:
        return acting.astype(np.int64), pressed[acting]
    # within one group the face travels less than the resolution, so no two of its poses
    # differ by more
    key = np.floor(travelled[acting] / resolution)
    starts = np.flatnonzero(np.concatenate([[True], key[1:] != key[:-1]]))
    merged = np.logical_or.reduceat(pressed[acting], starts, axis=0)
    return acting[starts].astype(np.int64), merged


def _pressed_under(
    points: FloatArray,
    T: FloatArray,
    pressed: BoolArray,
    depth: FloatArray,
    rows: IntArray,
    size: FloatArray,
    tolerance: float,
) -> BoolArray:
    """(q,) whether each sample (points (q, 3)) lies in the rectangle of the face at T
    (q, 4, 4), in a cell that presses (pressed (g, nx, ny), at rows (q,) of it), within
    ``tolerance`` of that cell's pressed face (``depth`` (g, nx, ny) behind the plane) or
    between it and the plane."""
    local = np.einsum("qji,qj->qi", T[:, :3, :3], points - T[:, :3, 3])
    cell = _cell(local[:, :2], size, np.asarray(pressed.shape[1:]))
    face = -depth[rows, cell[:, 0], cell[:, 1]]
    height = local[:, 2]
    inside = (
        (height >= face - tolerance)
        & (height <= np.maximum(face + tolerance, 0.0))
        & (np.abs(local[:, :2]) <= size / 2).all(axis=1)
    )
    return inside & pressed[rows, cell[:, 0], cell[:, 1]]


def _cell(local: FloatArray, size: FloatArray, grid: IntArray) -> IntArray:
    """(q, 2) the cell of the face's grid (grid (2,) cells over size (2,) [m]) that each point
    at local (q, 2) face coordinates [m] lies in; a point beyond the face's edge, the nearest."""
    cell: IntArray = np.clip(np.floor((local / size + 0.5) * grid).astype(np.int64), 0, grid - 1)
    return cell


def in_band(points: ArrayLike, path_points: ArrayLike, half_width: float) -> BoolArray:
    """Whether each point lies in the band ``half_width`` either side of the path, between its
    ends (the half-discs beyond the ends are not in it).

    Args:
        points: (S, 3) [m].
        path_points: (n, 3) the path's polyline in the frame of ``points`` [m], n >= 2 and of
            non-zero length.
        half_width: [m], > 0.

    Returns:
        (S,) bool.
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    path = _checked_path(path_points)
    if len(path) < 2 or arc_length(path)[-1] == 0:
        raise InputFormatError("a band needs a path of two points or more and non-zero length")
    if not half_width > 0:
        raise ConfigError(f"the band's half-width is {half_width}; it must be > 0 [m]")
    # fine enough that the distance to the nearest point is the distance to the polyline to
    # well under a millimetre at the band's edge
    dense = resample(path, min(0.0005, 0.02 * half_width))
    # a point farther than the half-width is out whatever its nearest point (inf, len(dense)),
    # and the tree stops looking for it early
    distance, nearest = cKDTree(dense).query(p, distance_upper_bound=2.0 * half_width)
    before = (nearest == 0) & (np.einsum("ij,j->i", p - dense[0], dense[1] - dense[0]) < 0)
    after = (nearest == len(dense) - 1) & (
        np.einsum("ij,j->i", p - dense[-1], dense[-1] - dense[-2]) > 0
    )
    inside: BoolArray = (distance <= half_width) & ~before & ~after
    return inside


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
    path = _checked_path(path_points)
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


def _checked_path(path_points: ArrayLike) -> FloatArray:
    """The path (n, 3), n >= 1, finite."""
    path = np.asarray(path_points, dtype=np.float64)
    if path.ndim != 2 or path.shape[1] != 3 or len(path) == 0:
        raise InputFormatError(f"path_points must be (n, 3) with n >= 1, got {path.shape}")
    if not np.isfinite(path).all():
        bad = np.flatnonzero(~np.isfinite(path).all(axis=1))[0]
        raise InputFormatError(f"path_points must be finite; point {bad} is {path[bad]}")
    return path


def _check_cleaning_input(
    p: FloatArray,
    T: FloatArray,
    pressed: BoolArray,
    sponge_size: tuple[float, float],
    tolerance: float,
) -> None:
    if p.ndim != 2 or p.shape[1] != 3:
        raise InputFormatError(f"expected surface samples (S, 3), got {p.shape}")
    if T.ndim != 3 or T.shape[1:] != (4, 4) or pressed.ndim != 3 or len(pressed) != len(T):
        raise InputFormatError(
            f"expected pad face poses (k, 4, 4) and cell pressures (k, nx, ny), got {T.shape} "
            f"and {pressed.shape}"
        )
    if len(sponge_size) != 2 or not all(s > 0 for s in sponge_size):
        raise ConfigError(f"sponge_size is {sponge_size!r}; it must be two lengths > 0 [m]")
    if not tolerance >= 0:
        raise ConfigError(f"the plane tolerance is {tolerance}; it must be >= 0 [m]")
