"""A new surface path as a table with the dataset's feature and frame columns (paper V-C).

The path (a polyline on the surface, e.g. geodesics through picked vertices) is resampled at a
fixed arc-length spacing and put through the same frame and feature computations as the
demonstrations, so that a path retracing a demonstration gets that demonstration's features.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.dataset.features import surface_features
from prosip.dataset.projection import contact_frames, path_tangents
from prosip.errors import ConfigError
from prosip.geometry.curvature import Curvature
from prosip.geometry.mesh import Mesh, SurfacePoints
from prosip.geometry.polyline import arc_length, resample
from prosip.settings import Settings, setting
from prosip.tables.poses import table_from_poses

__all__ = ["PathsConfig", "path_frames", "path_table"]


@dataclass(frozen=True)
class PathsConfig(Settings):
    """How a new surface path is sampled.

    Attributes:
        spacing: largest arc length between consecutive points of the path table [m].
        snap_tolerance: a path file's picked point is snapped to the closest point of the
            surface if it lies within this of it, else refused [m].
    """

    spacing: float = setting(0.001, low=0.0001, doc="point spacing along a new path [m]")
    snap_tolerance: float = setting(
        0.005,
        low=0,
        low_open=True,
        doc=(
            "a path file's picked point must lie this close to the surface of its object, to "
            "whose closest point it is snapped [m]"
        ),
    )


def path_table(
    mesh: Mesh,
    curvature: Curvature,
    points: NDArray[np.float64],
    spacing: float,
    window: float,
    half_width: float,
) -> pd.DataFrame:
    """The path's points with contact frames and features.

    Args:
        mesh, curvature: the object and its per-vertex curvature.
        points: (n, 3) the path on the surface, in order [m].
        spacing: largest arc length between consecutive output points [m].
        window: arc length over which the path tangent is taken [m] (as in the dataset).
        half_width: the sponge's half-width [m] (as in the dataset).

    Returns:
        ``point`` (0..m-1), ``s`` (0..1), the features of
        :func:`prosip.dataset.features.surface_features`, the contact frame
        ``eta_px..eta_qz`` (position on the surface), ``face`` and ``bary_0..2``.

    Raises:
        ConfigError: the path is shorter than the tangent window.
    """
    surface, tangents, T = path_frames(mesh, points, spacing, window)
    s = arc_length(surface.points)
    table = pd.concat(
        [
            pd.DataFrame({"point": np.arange(len(s)), "s": s / s[-1]}),
            surface_features(mesh, curvature, surface, tangents, half_width),
            table_from_poses(T, "eta"),
        ],
        axis=1,
    )
    table["face"] = surface.face_ids
    table[["bary_0", "bary_1", "bary_2"]] = surface.bary
    return table


def path_frames(
    mesh: Mesh, points: NDArray[np.float64], spacing: float, window: float
) -> tuple[SurfacePoints, NDArray[np.float64], NDArray[np.float64]]:
    """The path resampled on the surface, its tangents (m, 3) and its contact frames
    T_object_contact (m, 4, 4), as the dataset's projection makes them.

    Args:
        mesh: the object.
        points: (n, 3) the path on the surface, in order [m].
        spacing: largest arc length between consecutive output points [m].
        window: arc length over which the path tangent is taken [m].

    Raises:
        ConfigError: the path is shorter than the tangent window.
    """
    length = arc_length(np.asarray(points, dtype=float))[-1]
    if length < window:
        raise ConfigError(
            f"the path is {length * 1000:.2f} mm long, shorter than the tangent window of "
            f"{window * 1000:.2f} mm"
        )
    surface = mesh.closest_points(resample(points, spacing))
    tangents = path_tangents(surface.points, window)
    T = np.tile(np.eye(4), (len(tangents), 1, 1))
    T[:, :3, :3] = contact_frames(mesh.normals_at(surface), tangents)
    T[:, :3, 3] = surface.points
    return surface, tangents, T
