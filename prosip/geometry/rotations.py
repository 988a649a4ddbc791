"""Quaternions and rigid transforms.

Conventions (DESIGN.md): quaternions are scalar-first ``(w, x, y, z)`` inside the package, unit
norm, and sign-continuous along a trajectory; a pose ``T_a_b`` is the 4x4 homogeneous transform
of frame b in frame a (it maps b coordinates to a coordinates).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial.transform import Rotation

__all__ = [
    "angle_between_matrices",
    "angle_between_quats",
    "canonical_quat",
    "continuous_quats",
    "invert_transform",
    "matrix_from_quat",
    "pq_from_transform",
    "quat_from_matrix",
    "quat_multiply",
    "transform_from_pq",
    "transform_points",
]

FloatArray = NDArray[np.float64]


def matrix_from_quat(q: ArrayLike) -> FloatArray:
    """Rotation matrices from quaternions.

    Args:
        q: (..., 4) scalar-first quaternions; normalised here.

    Returns:
        (..., 3, 3) rotation matrices.
    """
    q = np.asarray(q, dtype=float)
    flat = q.reshape(-1, 4)
    return Rotation.from_quat(flat, scalar_first=True).as_matrix().reshape(*q.shape[:-1], 3, 3)


def quat_from_matrix(R: ArrayLike) -> FloatArray:
    """Scalar-first unit quaternions with ``w >= 0`` from rotation matrices.

    Args:
        R: (..., 3, 3) rotation matrices.

    Returns:
        (..., 4) quaternions ``(w, x, y, z)``.
    """
    R = np.asarray(R, dtype=float)
    flat = R.reshape(-1, 3, 3)
    q = Rotation.from_matrix(flat).as_quat(scalar_first=True)
    return canonical_quat(q).reshape(*R.shape[:-2], 4)


def canonical_quat(q: ArrayLike) -> FloatArray:
    """The sign of each quaternion chosen so that ``w >= 0``.

    Args:
        q: (..., 4) scalar-first quaternions.
    """
    q = np.array(q, dtype=float)
    return np.where(q[..., :1] < 0.0, -q, q)


def continuous_quats(q: ArrayLike) -> FloatArray:
    """Flip signs along a sequence so that neighbouring quaternions have a positive dot product.

    Filtering or interpolating quaternion components is only meaningful on such a sequence.

    Args:
        q: (n, 4) scalar-first quaternions.

    Returns:
        (n, 4) the same rotations, sign-continuous; the first keeps its sign.
    """
    q = np.array(q, dtype=float)
    if len(q) < 2:
        return q
    dots = np.einsum("ij,ij->i", q[1:], q[:-1])
    flips = np.concatenate([[1.0], np.cumprod(np.where(dots < 0.0, -1.0, 1.0))])
    return q * flips[:, None]


def quat_multiply(a: ArrayLike, b: ArrayLike) -> FloatArray:
    """Hamilton product ``a * b`` (rotation b first, then a) of scalar-first quaternions.

    Args:
        a, b: (..., 4) broadcastable quaternions.
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    aw, ax, ay, az = np.moveaxis(a, -1, 0)
    bw, bx, by, bz = np.moveaxis(b, -1, 0)
    return np.stack(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ],
        axis=-1,
    )


def angle_between_quats(a: ArrayLike, b: ArrayLike) -> FloatArray:
    """Rotation angle [rad] of ``a^-1 b``, in [0, pi].

    Args:
        a, b: (..., 4) broadcastable unit quaternions (either sign).
    """
    qa = np.asarray(a, dtype=float)
    qb = np.asarray(b, dtype=float)
    dot = np.abs(np.sum(qa * qb, axis=-1)) / (
        np.linalg.norm(qa, axis=-1) * np.linalg.norm(qb, axis=-1)
    )
    return 2.0 * np.arccos(np.clip(dot, 0.0, 1.0))


def angle_between_matrices(A: ArrayLike, B: ArrayLike) -> FloatArray:
    """Rotation angle [rad] of ``A^T B``, in [0, pi], for (..., 3, 3) rotation matrices."""
    relative = np.swapaxes(np.asarray(A, dtype=float), -1, -2) @ np.asarray(B, dtype=float)
    cosine = (np.trace(relative, axis1=-2, axis2=-1) - 1.0) / 2.0
    return np.asarray(np.arccos(np.clip(cosine, -1.0, 1.0)), dtype=np.float64)


def transform_from_pq(p: ArrayLike, q: ArrayLike) -> FloatArray:
    """Homogeneous transforms from positions and quaternions.

    Args:
        p: (..., 3) translations [m].
        q: (..., 4) scalar-first quaternions.

    Returns:
        (..., 4, 4) transforms.
    """
    p = np.asarray(p, dtype=float)
    R = matrix_from_quat(q)
    T = np.zeros((*R.shape[:-2], 4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = p
    T[..., 3, 3] = 1.0
    return T


def pq_from_transform(T: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Positions [m] (..., 3) and quaternions (..., 4), ``w >= 0``, of transforms (..., 4, 4)."""
    T = np.asarray(T, dtype=float)
    return T[..., :3, 3].copy(), quat_from_matrix(T[..., :3, :3])


def invert_transform(T: ArrayLike) -> FloatArray:
    """Inverse of rigid transforms (..., 4, 4): ``T_b_a`` from ``T_a_b``."""
    T = np.asarray(T, dtype=float)
    R_t = np.swapaxes(T[..., :3, :3], -1, -2)
    out = np.zeros_like(T)
    out[..., :3, :3] = R_t
    out[..., :3, 3] = -np.einsum("...ij,...j->...i", R_t, T[..., :3, 3])
    out[..., 3, 3] = 1.0
    return out


def transform_points(T: ArrayLike, points: ArrayLike) -> FloatArray:
    """Apply a transform (4, 4) (or one per point, (n, 4, 4)) to points (n, 3) [m]."""
    T = np.asarray(T, dtype=float)
    points = np.asarray(points, dtype=float)
    return np.einsum("...ij,...j->...i", T[..., :3, :3], points) + T[..., :3, 3]
