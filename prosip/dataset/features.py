"""Features of every interaction sample (paper IV-A.5 and IV-B).

- ``xi = [d, q_vec]``: the TCP pose in the contact frame C, position [m] and the vector part of
  its unit quaternion (``w >= 0``).
- ``kappa1, kappa2``: the maximum and minimum principal curvature at the contact point,
  normalised by the object's minimum and maximum principal curvature to [0, 1].
- ``phi``: the angle between the path tangent and the maximum principal direction [rad], an
  angle between lines, in [0, pi/2].
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.dataset.columns import XI_COLUMNS
from prosip.dataset.transform import poses_from_table
from prosip.geometry.curvature import Curvature, curvature_at, normalise_curvature
from prosip.geometry.mesh import Mesh, SurfacePoints
from prosip.geometry.rotations import invert_transform, pq_from_transform, transform_from_pq

__all__ = [
    "context_angle",
    "surface_features",
    "tool_in_contact",
    "transform_from_xi",
    "trial_features",
]

FloatArray = NDArray[np.float64]


def tool_in_contact(T_object_contact: FloatArray, T_object_tool: FloatArray) -> FloatArray:
    """(n, 6) xi: TCP position [m] and quaternion vector part in C, from (n, 4, 4) poses in O."""
    d, q = pq_from_transform(invert_transform(T_object_contact) @ T_object_tool)
    return np.hstack([d, q[:, 1:]])


def transform_from_xi(xi: FloatArray) -> FloatArray:
    """(n, 4, 4) T_contact_tool from xi (n, 6); the quaternion's w is rebuilt as
    ``sqrt(1 - |q_vec|^2)`` (``|q_vec|`` clipped to 1)."""
    q_vec = np.asarray(xi, dtype=float)[:, 3:]
    w = np.sqrt(np.clip(1.0 - np.sum(q_vec**2, axis=1), 0.0, None))
    return transform_from_pq(np.asarray(xi, dtype=float)[:, :3], np.column_stack([w, q_vec]))


def context_angle(tangents: FloatArray, d_max: FloatArray) -> FloatArray:
    """(n,) angle [rad] in [0, pi/2] between path tangents and maximum principal directions."""
    t = tangents / np.linalg.norm(tangents, axis=1, keepdims=True)
    cos = np.abs(np.einsum("ij,ij->i", t, d_max))
    return np.arccos(np.clip(cos, 0.0, 1.0))


def surface_features(
    mesh: Mesh, curvature: Curvature, surface: SurfacePoints, tangents: FloatArray
) -> pd.DataFrame:
    """``kappa1, kappa2, phi`` at surface points with the given path tangents (n, 3)."""
    at = curvature_at(mesh, curvature, surface)
    bounds = curvature.bounds
    return pd.DataFrame(
        {
            "kappa1": normalise_curvature(at.k_max, bounds),
            "kappa2": normalise_curvature(at.k_min, bounds),
            "phi": context_angle(tangents, at.d_max),
        }
    )


def trial_features(projected: pd.DataFrame, mesh: Mesh, curvature: Curvature) -> pd.DataFrame:
    """The dataset rows of one trial's projected table.

    Args:
        projected: output of :func:`prosip.dataset.projection.project`.
        mesh, curvature: the object and its per-vertex curvature.

    Returns:
        ``sample, part, phase, t, s``, xi ``d_x..q_z``, ``kappa1, kappa2, phi`` and the
        contact frame ``eta_*``.
    """
    T_oc = poses_from_table(projected, "eta")
    xi = tool_in_contact(T_oc, poses_from_table(projected, "tool"))
    surface = SurfacePoints(
        T_oc[:, :3, 3],
        projected["face"].to_numpy(dtype=np.int64),
        projected[["bary_0", "bary_1", "bary_2"]].to_numpy(dtype=float),
    )
    feats = surface_features(mesh, curvature, surface, T_oc[:, :3, 0])
    keep = ["sample", "part", "phase", "t", "s"]
    eta = [c for c in projected.columns if c.startswith("eta_")]
    return pd.concat(
        [
            projected[keep].reset_index(drop=True),
            pd.DataFrame(xi, columns=list(XI_COLUMNS)),
            feats,
            projected[eta].reset_index(drop=True),
        ],
        axis=1,
    )
