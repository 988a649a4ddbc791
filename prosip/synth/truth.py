"""The truth on a new path: the demonstrator's noise-free motion along it, in the style of a
series, run through the same projection and feature stages as the demonstrations."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.dataset.features import trial_features
from prosip.dataset.projection import ProjectionConfig, project
from prosip.dataset.reference import summary, xi_errors
from prosip.geometry.curvature import Curvature
from prosip.geometry.mesh import Mesh
from prosip.geometry.polyline import arc_length
from prosip.geometry.pressing import Foam, column_compression, surface_offsets
from prosip.sim.cleaning import (
    NEVER_CLEANED,
    cleaning_samples,
    cleaning_steps,
    in_band,
)
from prosip.sim.validation import ValidationConfig, faces_in_reach
from prosip.synth.demonstrator import sponge_on_path
from prosip.synth.policy import SeriesStyle
from prosip.tables.columns import XI_COLUMNS
from prosip.tables.metadata import MOSTLY_EXTRAPOLATED
from prosip.tables.poses import table_from_poses
from prosip.tables.xi import transform_from_xi

__all__ = [
    "PersonOnPath",
    "extrapolation_flags",
    "force_errors",
    "motion_errors",
    "observed_xi",
    "person_band_cleaned",
    "person_on_path",
    "true_xi",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class PersonOnPath:
    """The demonstrator cleaning along a path, noise-free, as the motion capture records it.

    Attributes:
        s: (k,) arc length along the path of each recorded sample [m].
        T_object_tool: (k, 4, 4) the sponge's pose at each, in O [m].
        force: (k,) the normal force the person presses with there [N].
        rate_hz: the recording's rate [Hz].
    """

    s: FloatArray
    T_object_tool: FloatArray
    force: FloatArray
    rate_hz: float


def person_on_path(
    mesh: Mesh,
    curvature: Curvature,
    path_points: FloatArray,
    style: SeriesStyle,
    foam: Foam,
    rate_hz: float = 200.0,
    speed: float = 0.2,
) -> PersonOnPath:
    """The person, with the sponge ``foam``, following the path's points (n, 3) at ``speed``
    [m/s] in the style of a series, recorded at ``rate_hz`` [Hz] as the demonstrations are."""
    s = arc_length(path_points)
    dense_s = np.arange(0.0, s[-1], speed / rate_hz)
    dense = np.column_stack([np.interp(dense_s, s, path_points[:, k]) for k in range(3)])
    surface = mesh.closest_points(dense)
    T_oc, xi, force = sponge_on_path(mesh, curvature, surface, style, foam)
    return PersonOnPath(dense_s, T_oc @ transform_from_xi(xi), force, rate_hz)


def true_xi(
    mesh: Mesh,
    curvature: Curvature,
    path_points: FloatArray,
    style: SeriesStyle,
    foam: Foam,
    projection: ProjectionConfig | None = None,
    rate_hz: float = 200.0,
    speed: float = 0.2,
) -> tuple[FloatArray, FloatArray]:
    """xi (n, 6) the dataset stages find when the person cleans along the path's points (n, 3),
    and the normal force (n,) [N] the person presses with there (:func:`person_on_path`,
    :func:`observed_xi`)."""
    person = person_on_path(mesh, curvature, path_points, style, foam, rate_hz, speed)
    return observed_xi(person, mesh, curvature, path_points, foam, projection)


def observed_xi(
    person: PersonOnPath,
    mesh: Mesh,
    curvature: Curvature,
    path_points: FloatArray,
    foam: Foam,
    projection: ProjectionConfig | None = None,
) -> tuple[FloatArray, FloatArray]:
    """xi (n, 6) and the normal force (n,) [N] of the person's recording projected with the
    dataset's ``projection`` settings (defaults if None), interpolated back at the path's
    points (n, 3) by arc length."""
    tool = table_from_poses(person.T_object_tool, "tool")
    tool.insert(0, "t", np.arange(len(tool)) / person.rate_hz)
    tool.insert(0, "part", 0)
    tool["phase"] = 0
    projected = project(tool, mesh, projection or ProjectionConfig())
    features = trial_features(projected, mesh, curvature, 0.5 * foam.size[1])
    found_s = person.s[features["sample"].to_numpy()]
    s = arc_length(path_points)
    xi = np.column_stack([np.interp(s, found_s, features[c]) for c in XI_COLUMNS])
    return xi, np.interp(s, found_s, person.force[features["sample"].to_numpy()])


def person_band_cleaned(
    person: PersonOnPath,
    mesh: Mesh,
    path_points: FloatArray,
    foam: Foam,
    config: ValidationConfig | None = None,
) -> float:
    """The fraction of the band as wide as the sponge along the path (n, 3) that the person's
    sponge cleans, by the simulation's rule (:func:`prosip.sim.cleaning.cleaning_steps`, with
    ``config``'s spacing, tolerance and pressure, the defaults if None): a column of the foam
    cleans where it presses, from its pressed face up to its uncompressed one.

    The robot's ``sponge_band_cleaned_fraction`` is measured the same way, so the two say how
    much of that band imitation can be expected to clean.
    """
    config = config or ValidationConfig()
    faces = faces_in_reach(mesh, path_points, foam.size, config)
    samples = cleaning_samples(mesh, faces, config.clean_spacing)
    band = in_band(samples.points, path_points, 0.5 * foam.size[1])
    grid = (len(person.s), *foam.grid)
    compression = column_compression(surface_offsets(mesh, person.T_object_tool, foam), foam)
    steps = cleaning_steps(
        samples.points,
        person.T_object_tool,
        (foam.modulus / foam.thickness * compression).reshape(grid),
        (foam.size[0], foam.size[1]),
        config.clean_tolerance,
        config.clean_pressure,
        compression=compression.reshape(grid),
    )
    area = float(samples.areas[band].sum())
    return float(samples.areas[band & (steps != NEVER_CLEANED)].sum()) / area if area else 0.0


def force_errors(force: FloatArray | None, truth: FloatArray) -> dict[str, float]:
    """How far a motion's normal force (n,) [N] (None: it has none) is from the person's (n,):
    ``force_mean_n, true_force_mean_n, force_err_median_n, force_err_p95_n`` (NaN without)."""
    error = np.full(len(truth), np.nan) if force is None else np.abs(force - truth)
    return {
        "force_mean_n": float(np.mean(force)) if force is not None else float("nan"),
        "true_force_mean_n": float(np.mean(truth)),
        **summary(error, "force_err", 1.0, "_n"),
    }


def motion_errors(xi: FloatArray, truth: FloatArray, path_points: FloatArray) -> dict[str, float]:
    """How far a generated motion xi (n, 6) is from the truth (n, 6) along a path (n, 3).

    Returns:
        ``pos_err_median_mm, pos_err_p95_mm, rot_err_median_deg, rot_err_p95_deg``, and
        ``smoothness``: the largest change of the xi position between consecutive points per
        mm of path [mm/mm], with ``smoothness_rot_deg_per_mm`` the same for the rotation.
    """
    position, rotation = xi_errors(xi, truth)
    step = np.maximum(np.diff(arc_length(path_points)) * 1e3, 1e-12)
    moved, turned = xi_errors(xi[1:], xi[:-1])
    return {
        **summary(position, "pos_err", 1e3, "_mm"),
        **summary(np.rad2deg(rotation), "rot_err", 1.0, "_deg"),
        "smoothness": float(np.max(moved * 1e3 / step)),
        "smoothness_rot_deg_per_mm": float(np.max(np.rad2deg(turned) / step)),
    }


def extrapolation_flags(rows: pd.DataFrame) -> pd.DataFrame:
    """The evaluation rows of one path with ``out_of_range`` filled in and ``extrapolated``.

    Args:
        rows: a row per method with ``method`` and ``out_of_range`` (the fraction of the path
            outside the training range of the sub-models a ProSIP motion used; empty for the
            baselines, which flag nothing).

    Returns:
        The rows with the baselines' ``out_of_range`` taken from the default ``prosip`` motion,
        and ``extrapolated``: whether that motion lies mostly outside
        (:data:`prosip.tables.metadata.MOSTLY_EXTRAPOLATED`).
    """
    out = rows.copy()
    default = out.loc[out["method"] == "prosip", "out_of_range"]
    fraction = float(default.iloc[0]) if len(default) and pd.notna(default.iloc[0]) else 0.0
    out["out_of_range"] = out["out_of_range"].astype(float).fillna(fraction)
    position = int(out.columns.get_loc("out_of_range")) + 1  # type: ignore[arg-type]
    out.insert(position, "extrapolated", fraction > MOSTLY_EXTRAPOLATED)
    return out
