"""Projection of the interaction phase onto the surface (paper IV-A.4).

Per sample, the contact point is where the surface comes closest to the sponge's face: the
centroid of the face-neighbourhood hits whose gap lies within a thin band of the smallest gap,
weighted smoothly by how deep in the band they are. On a flat patch that is the TCP's foot point;
over a rounded edge it is the line where the face is tangent to the edge, so how far the sponge
is tilted over the edge shows up as where on the edge the contact path runs. The contact path is
then smoothed along its arc length (not in time: a demonstration twice as fast would be smoothed
over twice the distance and turn its contact frames by degrees) and reprojected onto the mesh,
and the contact frame C is built at every
point: z along the surface normal pointing into the object (the direction the sponge presses, so
that a sponge lying flat on the surface has the identity pose in C), x along the path tangent.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.dataset.contact import FaceGaps, FacePattern, face_gaps, face_pattern
from prosip.dataset.filtering import lowpass
from prosip.errors import InputFormatError
from prosip.geometry.mesh import Mesh, SurfacePoints
from prosip.geometry.polyline import arc_length
from prosip.settings import Settings, setting
from prosip.tables.columns import pose_columns
from prosip.tables.poses import poses_from_table, table_from_poses

__all__ = [
    "ProjectionConfig",
    "contact_frames",
    "contact_points",
    "path_tangents",
    "project",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class ProjectionConfig(Settings):
    """Settings of the projection stage.

    Attributes:
        radius, spacing: the face neighbourhood [m].
        band: gap band above the smallest gap whose hits make up the contact point [m].
        smoothing_length: cut-off wavelength of the zero-phase smoothing of the contact path
            along its arc length [m]: wiggles shorter than this are removed (5 mm: what a 4 Hz
            cut-off in time removes at the demonstrations' 20 mm/s).
        tangent_window: arc length over which the path tangent is taken [m].
    """

    radius: float = setting(0.02, low=0, low_open=True, doc="face neighbourhood radius [m]")
    spacing: float = setting(0.0015, low=0.0001, doc="neighbourhood sample spacing [m]")
    band: float = setting(0.001, low=0, low_open=True, doc="gap band forming the contact point [m]")
    smoothing_length: float = setting(
        0.005,
        low=0,
        low_open=True,
        doc="cut-off wavelength of the contact path smoothing along its arc length [m]",
    )
    tangent_window: float = setting(
        0.006, low=0, low_open=True, doc="arc length of the tangent chord [m]"
    )


def contact_points(
    gaps: FaceGaps, pattern: FacePattern, band: float, flat_curvature: float = 2.0
) -> FloatArray:
    """(n, 2) where on the face (TCP x-y plane) [m] the face is tangent to the surface.

    A quadratic ``h(x) = a + b.x + x.H.x / 2`` is fitted (weighted least squares) to the gaps of
    the face points within ``band`` of the smallest gap; the contact point is its minimum
    ``x = -H^-1 b``, with the inverse regularised by ``flat_curvature`` [1/m] so that along a
    direction in which the surface is flat (no minimum) it stays under the TCP. Fitting,
    rather than averaging the closest points, keeps the result unbiased by how the disc
    clips the band when the TCP is off the tangent line.

    Raises:
        InputFormatError: a pose has no surface under its face.
    """
    hit = np.isfinite(gaps.h)
    missing = np.flatnonzero(~hit.any(axis=1))
    if len(missing):
        raise InputFormatError(f"sample {missing[0]} in contact has no surface under the face")
    h = np.where(hit, gaps.h, 0.0)
    excess = h - gaps.distance[:, None]
    w = np.where(hit, np.clip(1.0 - excess / band, 0.0, None) ** 2, 0.0)
    x, y = pattern.xy.T
    design = np.column_stack([np.ones_like(x), x, y, x * x, x * y, y * y])
    normal = np.einsum("nm,mi,mj->nij", w, design, design)
    rhs = np.einsum("nm,mi,nm->ni", w, design, h)
    # A ridge relative to each unknown's own scale keeps the fit defined when the band holds
    # fewer points than unknowns, without biasing the well-determined ones.
    normal += 1e-10 * np.einsum("nii->ni", normal)[:, :, None] * np.eye(6)
    c = np.linalg.solve(normal, rhs[..., None])[..., 0]
    b = c[:, 1:3]
    H = np.stack([np.stack([2 * c[:, 3], c[:, 4]], -1), np.stack([c[:, 4], 2 * c[:, 5]], -1)], -2)
    lam, vec = np.linalg.eigh(H)
    # Tikhonov-regularised inverse: 1/lam where curved, a smooth fade to 0 where flat.
    inv = np.clip(lam, 0.0, None) / (lam**2 + flat_curvature**2)
    along = np.einsum("nki,nk->ni", vec, b)
    return -np.einsum("nki,ni->nk", vec, inv * along)


def path_tangents(points: FloatArray, window: float) -> FloatArray:
    """(n, 3) unit tangents: the chord between the points half a window before and after.

    Taking the chord over an arc-length window rather than neighbouring samples keeps the
    tangent defined while the contact point stands still (the sponge being pressed in).

    Raises:
        InputFormatError: the path is shorter than the window.
    """
    s = arc_length(points)
    if s[-1] < window:
        raise InputFormatError(
            f"the contact path is {s[-1] * 1000:.2f} mm long, shorter than the tangent window "
            f"of {window * 1000:.2f} mm"
        )
    centre = np.clip(s, window / 2, s[-1] - window / 2)
    ahead = np.column_stack([np.interp(centre + window / 2, s, points[:, k]) for k in range(3)])
    behind = np.column_stack([np.interp(centre - window / 2, s, points[:, k]) for k in range(3)])
    chord = ahead - behind
    return chord / np.linalg.norm(chord, axis=1, keepdims=True)


def contact_frames(normals: FloatArray, tangents: FloatArray) -> FloatArray:
    """(n, 3, 3) rotations of C in O: z = -normal (into the object), x = tangent in the plane.

    Args:
        normals: (n, 3) outward unit normals.
        tangents: (n, 3) path directions (need not lie in the tangent plane).
    """
    z = -normals
    x = tangents - np.einsum("ij,ij->i", tangents, z)[:, None] * z
    x /= np.linalg.norm(x, axis=1, keepdims=True)
    y = np.cross(z, x)
    return np.stack([x, y, z], axis=2)


def _project_phase(
    mesh: Mesh, T_object_tool: FloatArray, config: ProjectionConfig
) -> tuple[SurfacePoints, FloatArray]:
    pattern = face_pattern(config.radius, config.spacing)
    gaps = face_gaps(mesh, T_object_tool, pattern)
    xy = contact_points(gaps, pattern, config.band)
    # The tangent point lies on the face plane, level with the closest gap: close enough to the
    # surface for the reprojection below to find the right point.
    local = np.column_stack([xy, gaps.distance])
    raw = np.einsum("nij,nj->ni", T_object_tool[:, :3, :3], local) + T_object_tool[:, :3, 3]
    raw = mesh.closest_points(raw).points
    surface = mesh.closest_points(smooth_along_path(raw, config.smoothing_length))
    tangents = path_tangents(surface.points, config.tangent_window)
    return surface, contact_frames(mesh.normals_at(surface), tangents)


# Samples per cut-off wavelength of the arc-length grid the path is smoothed on.
_GRID_PER_WAVELENGTH = 20


def smooth_along_path(points: FloatArray, wavelength: float) -> FloatArray:
    """A zero-phase low-pass of a path over its arc length, at the points' own arc lengths.

    The path is interpolated on an even arc-length grid, filtered there (second-order
    Butterworth, cut-off 1 / ``wavelength``) and read back where each point was: how fast the
    path was followed, or where it paused, does not change the result.

    Args:
        points: (n, 3) the path [m], in order.
        wavelength: the cut-off wavelength [m].

    Returns:
        (n, 3) the smoothed points [m].
    """
    s = arc_length(points)
    if s[-1] <= 0.0:
        return points.copy()
    step = wavelength / _GRID_PER_WAVELENGTH
    grid = np.linspace(0.0, s[-1], max(2, int(np.ceil(s[-1] / step)) + 1))
    # Points that did not move (a pause) share an arc length; np.interp takes the last.
    even = np.column_stack([np.interp(grid, s, points[:, k]) for k in range(3)])
    rate = (len(grid) - 1) / s[-1]
    smooth = lowpass(even, rate, 1.0 / wavelength, order=2)
    return np.column_stack([np.interp(s, grid, smooth[:, k]) for k in range(3)])


def project(segmented: pd.DataFrame, mesh: Mesh, config: ProjectionConfig) -> pd.DataFrame:
    """Contact path and frames of every interaction sample.

    Args:
        segmented: table with ``part, t, tool_*, phase`` (phase -1 = free motion).
        mesh: the object.
        config: the stage settings.

    Returns:
        The interaction rows only, with ``sample`` (row in the input), ``part, phase, t,
        tool_*``, the contact frame ``eta_px..eta_qz`` (C in O, position = contact point),
        ``s`` (arc length along the phase's path, 0..1), ``face`` and ``bary_0..2`` (where the
        contact point lies on the mesh).
    """
    rows = segmented.index[segmented["phase"] >= 0]
    if len(rows) == 0:
        raise InputFormatError("no interaction phase: the sponge never touches the object")
    tables = []
    for _, phase in segmented.loc[rows].groupby("phase", sort=True):
        surface, R = _project_phase(mesh, poses_from_table(phase, "tool"), config)
        T = np.zeros((len(phase), 4, 4))
        T[:, :3, :3], T[:, :3, 3], T[:, 3, 3] = R, surface.points, 1.0
        s = arc_length(surface.points)
        out = phase[["part", "phase", "t", *pose_columns("tool")]].reset_index(names="sample")
        out = pd.concat([out, table_from_poses(T, "eta")], axis=1)
        out["s"] = s / s[-1]
        out["face"] = surface.face_ids
        out[["bary_0", "bary_1", "bary_2"]] = surface.bary
        tables.append(out)
    return pd.concat(tables, ignore_index=True)
