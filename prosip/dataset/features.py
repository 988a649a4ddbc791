"""Features of every interaction sample (paper IV-A.5 and IV-B).

- ``xi = [d, q_vec]``: the TCP pose in the contact frame C, position [m] and the vector part of
  its unit quaternion (``w >= 0``).
- ``kappa1, kappa2``: the maximum and minimum principal curvature the sponge meets at the
  contact point (the maximum: the largest within ``surface.edge_reach`` across the edge,
  :func:`prosip.geometry.curvature.curvature_at`), normalised by the object's minimum and
  maximum principal curvature to [0, 1] (the paper's);
  ``kappa1_tool, kappa2_tool``: the same curvatures times the sponge's half-width, which is the
  same for the same physical edge on any object (1: the edge's radius is the half-width).
- ``phi``: the angle between the path tangent and the maximum principal direction [rad], an
  angle between lines, in [0, pi/2].
- ``f_n, f_t`` (with a force/torque export): the normal force the sponge presses with and the
  force along the surface [N], in the contact frame (:mod:`prosip.dataset.forces`), and
  ``ft_clock_offset``, the sensor clock's time at the tracking's zero [s].
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.dataset.forces import contact_forces
from prosip.geometry.curvature import Curvature, curvature_at, normalise_curvature
from prosip.geometry.mesh import Mesh, SurfacePoints
from prosip.tables.columns import CURVATURE_COLUMNS, FORCE_COLUMNS, WRENCH_COLUMNS, XI_COLUMNS
from prosip.tables.poses import poses_from_table
from prosip.tables.xi import xi_from_transforms

__all__ = [
    "context_angle",
    "dataset_rows",
    "surface_features",
    "trial_features",
]

FloatArray = NDArray[np.float64]


def context_angle(tangents: FloatArray, d_max: FloatArray) -> FloatArray:
    """(n,) angle [rad] in [0, pi/2] between path tangents and maximum principal directions."""
    t = tangents / np.linalg.norm(tangents, axis=1, keepdims=True)
    cos = np.abs(np.einsum("ij,ij->i", t, d_max))
    return np.arccos(np.clip(cos, 0.0, 1.0))


def surface_features(
    mesh: Mesh,
    curvature: Curvature,
    surface: SurfacePoints,
    tangents: FloatArray,
    half_width: float,
) -> pd.DataFrame:
    """``kappa1, kappa2, phi, kappa1_tool, kappa2_tool`` at surface points with the given path
    tangents (n, 3), for a sponge of half-width ``half_width`` [m]."""
    at = curvature_at(mesh, curvature, surface)
    bounds = curvature.bounds
    object_scale, tool_scale = CURVATURE_COLUMNS["object"], CURVATURE_COLUMNS["tool"]
    return pd.DataFrame(
        {
            object_scale[0]: normalise_curvature(at.k_max, bounds),
            object_scale[1]: normalise_curvature(at.k_min, bounds),
            "phi": context_angle(tangents, at.d_max),
            tool_scale[0]: at.k_max * half_width,
            tool_scale[1]: at.k_min * half_width,
        }
    )


def trial_features(
    projected: pd.DataFrame,
    mesh: Mesh,
    curvature: Curvature,
    half_width: float,
    wrench: tuple[pd.DataFrame, float] | None = None,
) -> pd.DataFrame:
    """The dataset rows of one trial's projected table.

    Args:
        projected: output of :func:`prosip.dataset.projection.project`.
        mesh, curvature: the object and its per-vertex curvature.
        half_width: the sponge's half-width [m].
        wrench: the sensor's wrench at every sample of the segmented table (its ``fx..tz``
            rows in the tool frame, :func:`prosip.dataset.forces.align_wrench`) and the clock
            offset it was aligned by [s]; None without a force/torque export.

    Returns:
        ``sample, part, phase, t, s``, xi ``d_x..q_z``, ``kappa1, kappa2, phi,
        kappa1_tool, kappa2_tool``, the contact frame ``eta_*``, and with a wrench ``f_n, f_t``
        [N] and ``ft_clock_offset`` [s].
    """
    T_oc = poses_from_table(projected, "eta")
    T_ot = poses_from_table(projected, "tool")
    xi = xi_from_transforms(T_oc, T_ot)
    surface = SurfacePoints(
        T_oc[:, :3, 3],
        projected["face"].to_numpy(dtype=np.int64),
        projected[["bary_0", "bary_1", "bary_2"]].to_numpy(dtype=float),
    )
    feats = surface_features(mesh, curvature, surface, T_oc[:, :3, 0], half_width)
    keep = ["sample", "part", "phase", "t", "s"]
    eta = [c for c in projected.columns if c.startswith("eta_")]
    rows = pd.concat(
        [
            projected[keep].reset_index(drop=True),
            pd.DataFrame(xi, columns=list(XI_COLUMNS)),
            feats,
            projected[eta].reset_index(drop=True),
        ],
        axis=1,
    )
    if wrench is not None:
        table, offset = wrench
        at = table[list(WRENCH_COLUMNS)].to_numpy(dtype=float)[projected["sample"].to_numpy()]
        R_ct = np.einsum("nji,njk->nik", T_oc[:, :3, :3], T_ot[:, :3, :3])
        rows[list(FORCE_COLUMNS)] = contact_forces(at, R_ct)
        rows["ft_clock_offset"] = offset
    return rows


def dataset_rows(features: pd.DataFrame, series: str, trial: str, obj: str) -> pd.DataFrame:
    """A trial's feature table as rows of the dataset: ``series`` and ``trial`` first, the
    ``object`` last. A recording with several interaction phases gives one trial per phase,
    named ``<trial>-<phase>``."""
    rows = features.copy()
    several = rows["phase"].nunique() > 1
    rows.insert(0, "trial", [f"{trial}-{p}" if several else trial for p in rows["phase"]])
    rows.insert(0, "series", series)
    rows["object"] = obj
    return rows
