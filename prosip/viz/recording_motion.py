"""The generated motion in a path recording (paper Fig. 6, 7, 8): the object, the annotated
path and its contact frames, the generated tool frames with their uncertainty, the sponge
along the motion, xi and the sub-model weights along the path, and the out-of-range flags.

Entities (``/world/object`` is the object frame O, placed in the robot base frame R):

- ``/world/object/mesh`` (static); ``path`` (magenta, lifted 3 mm out of the surface, above
  the tool path) and ``path_frames`` (contact frames C, x red, y green, z blue, every few
  millimetres), static;
  ``tool_path`` (yellow), ``tool_frames`` and ``uncertainty`` (the ellipsoids of two standard
  deviations of the TCP position, in C's axes, at the same points), static. The generated TCP
  is pressed into the surface (its d_z, the pressing depth, is a few millimetres): the tool
  path, its frames and ellipsoids are drawn where the sponge's face meets the surface, the TCP
  moved back out along C's z by its pressing depth and lifted :data:`LIFT` more, so that they
  show with the opaque mesh;
- ``/world/object/tool``: the generated TCP on ``s`` and ``t`` (``t``: when the planned
  trajectory passes that path point), with ``tool/model_sponge`` (green) and
  ``contact_point`` (magenta);
- ``/motion/position`` (d_x, d_y, d_z [mm]) and ``/motion/rotation`` (the rotation vector of
  (q_x, q_y, q_z) about C's axes, r_x, r_y, r_z [deg]), with ``.../upper`` and ``.../lower``
  at plus and minus one standard deviation; ``/motion/weights`` (w_k); ``/motion/in_range``
  (1 where the path's features lie in sub-model k's training range) and
  ``/motion/extrapolated``, where the motion table has them.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
import rerun as rr
from numpy.typing import NDArray

from prosip.geometry.mesh import Mesh
from prosip.tables.columns import XI_COLUMNS
from prosip.tables.poses import poses_from_table
from prosip.viz.archetypes import (
    frame_arrows,
    mesh_archetype,
    positions,
    quaternions_xyzw,
    spaced,
    sponge_box,
    transform_columns,
)
from prosip.viz.colours import ANNOTATED_PATH, SPONGE, TOOL_PATH, indexed_colours
from prosip.viz.signals import send_series
from prosip.viz.timelines import time_columns

__all__ = [
    "LIFT",
    "MODEL_SPONGE",
    "MOTION",
    "OBJECT",
    "PATH_FRAMES",
    "TOOL",
    "TOOL_FRAMES",
    "on_surface",
    "path_times",
    "record_motion",
    "rotation_vector_degrees",
    "submodel_labels",
]

OBJECT = "/world/object"
PATH_FRAMES = f"{OBJECT}/path_frames"
TOOL_FRAMES = f"{OBJECT}/tool_frames"
TOOL = "/world/object/tool"
MODEL_SPONGE = f"{TOOL}/model_sponge"
"""The model's sponge on the generated TCP (green)."""
MOTION = "/motion"
LIFT = 0.001
"""How far the annotated path and the tool path are drawn out of the surface [m]."""

_FRAME_SPACING = 0.01  # static frames every this along the path [m]
_AXES = 0.015  # their axis length [m]
_SIGMAS = 2.0  # the uncertainty ellipsoids' half-axes in standard deviations
_BAND = 120  # alpha of the plus / minus one standard deviation lines


def record_motion(
    stream: rr.RecordingStream,
    mesh: Mesh,
    T_robot_object: NDArray[np.float64],
    motion: pd.DataFrame,
    t: NDArray[np.float64],
    labels: Sequence[str],
    sponge_size: tuple[float, float, float],
) -> None:
    """Log the generated motion into ``stream``.

    Args:
        stream: the recording.
        mesh: the object in O.
        T_robot_object: (4, 4) the pose of O in R.
        motion: the motion table (n points): ``s``, ``eta_*``, xi and ``var_*``, ``tool_*``,
            ``w_k`` and, if it has them, ``in_range_k`` and ``extrapolated``.
        t: (n,) the planned trajectory's time at each path point [s] (:func:`path_times`).
        labels: the name of each sub-model k, in order.
        sponge_size: (3,) the sponge box [m].
    """
    stream.log(
        OBJECT,
        rr.Transform3D(translation=T_robot_object[:3, 3], mat3x3=T_robot_object[:3, :3]),
        static=True,
    )
    stream.log(f"{OBJECT}/mesh", mesh_archetype(mesh), static=True)
    _record_paths(stream, motion)
    indexes = time_columns(t=t, s=motion["s"])
    stream.log(TOOL, rr.TransformAxes3D(2 * _AXES), static=True)
    stream.log(MODEL_SPONGE, sponge_box(sponge_size, SPONGE), static=True)
    stream.send_columns(TOOL, indexes=indexes, columns=transform_columns(motion, "tool"))
    point = f"{OBJECT}/contact_point"
    stream.log(point, rr.Points3D.from_fields(colors=[ANNOTATED_PATH], radii=[0.002]), static=True)
    columns = rr.Points3D.columns(positions=positions(motion, "eta"))
    stream.send_columns(point, indexes=indexes, columns=columns)
    _record_xi(stream, motion, indexes)
    _record_weights(stream, motion, indexes, labels)


def path_times(trajectory: pd.DataFrame, n_points: int) -> NDArray[np.float64]:
    """(n_points,) the time [s] at which a trajectory (``t``, ``segment``, ``path_point``)
    passes each path point: interpolated along its path segment (segment 1)."""
    on_path = trajectory["segment"].to_numpy() == 1
    point = trajectory["path_point"].to_numpy(dtype=np.float64)[on_path]
    t = trajectory["t"].to_numpy(dtype=np.float64)[on_path]
    return np.interp(np.arange(n_points, dtype=np.float64), point, t)


def submodel_labels(motion: pd.DataFrame, series: Sequence[str]) -> list[str]:
    """The label of each sub-model k of a motion's ``w_k`` columns: k = 0 is the combined
    model, k >= 1 the series in the order the motion's metadata lists them."""
    count = sum(1 for c in motion.columns if c.startswith("w_") and c[2:].isdigit())
    names = ["all", *series]
    return [f"k = {k} ({names[k]})" if k < len(names) else f"k = {k}" for k in range(count)]


def on_surface(motion: pd.DataFrame, prefix: str, lift: float) -> NDArray[np.float64]:
    """(n, 3) [m] the positions ``<prefix>_p*`` of a motion (n rows) moved out of the surface:
    back along each contact frame's z (into the surface) by their depth below the contact
    point ``eta`` (none if above it), then ``lift`` [m] further out.

    The annotated path itself (``prefix="eta"``, depth 0) is lifted by ``lift``; the generated
    TCP, pressed d_z into the surface, comes back to where the sponge's face meets it.
    """
    T = poses_from_table(motion, "eta")
    z_contact = T[:, :3, 2]  # C's z, into the surface
    p = positions(motion, prefix)
    depth = np.maximum(np.einsum("ij,ij->i", p - T[:, :3, 3], z_contact), 0.0)
    return np.asarray(p - (depth + lift)[:, None] * z_contact, dtype=np.float64)


def _record_paths(stream: rr.RecordingStream, motion: pd.DataFrame) -> None:
    """The annotated path and the tool path, with frames and uncertainty every few mm, drawn
    out of the surface (:func:`on_surface`)."""
    # the annotated path above the tool path: on an edge in range the two nearly coincide,
    # and the path is what a reviewer looks for first
    eta = on_surface(motion, "eta", 3.0 * LIFT)
    tool = on_surface(motion, "tool", 2.0 * LIFT)
    stream.log(
        f"{OBJECT}/path", rr.LineStrips3D([eta], colors=[ANNOTATED_PATH], radii=LIFT), static=True
    )
    stream.log(
        f"{OBJECT}/tool_path",
        rr.LineStrips3D([tool], colors=[TOOL_PATH], radii=0.5 * LIFT),
        static=True,
    )
    every = spaced(eta, _FRAME_SPACING)
    stream.log(PATH_FRAMES, frame_arrows(motion.iloc[every], "eta", _AXES), static=True)
    shown = motion.iloc[every].copy()
    shown[["tool_px", "tool_py", "tool_pz"]] = tool[every]
    stream.log(TOOL_FRAMES, frame_arrows(shown, "tool", _AXES), static=True)
    sd = np.sqrt(motion[[f"var_{c}" for c in XI_COLUMNS[:3]]].to_numpy(dtype=np.float64))
    ellipsoids = rr.Ellipsoids3D(
        centers=tool[every],
        half_sizes=_SIGMAS * sd[every],
        quaternions=quaternions_xyzw(motion.iloc[every], "eta"),
        colors=[(*TOOL_PATH[:3], 90)],
        fill_mode="solid",
    )
    stream.log(f"{OBJECT}/uncertainty", ellipsoids, static=True)


def rotation_vector_degrees(
    q_vector: NDArray[np.float64], sd: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The rotation vector [deg] (n, 3) of unit quaternions given by their vector parts
    q_vector (n, 3) [-] (w = sqrt(1 - |q|^2) >= 0), and the standard deviations sd (n, 3) [-]
    of those parts carried over to it [deg] (scaled by the rotation angle over |q|, which is 2
    for small rotations)."""
    q = np.asarray(q_vector, dtype=np.float64)
    norm = np.linalg.norm(q, axis=1)
    w = np.sqrt(np.clip(1.0 - norm**2, 0.0, 1.0))
    angle = 2.0 * np.arctan2(norm, w)  # [rad]
    scale = np.where(norm > 1e-12, angle / np.where(norm > 1e-12, norm, 1.0), 2.0)
    degrees = np.degrees(scale)[:, None]
    return degrees * q, degrees * np.asarray(sd, dtype=np.float64)


def _record_xi(
    stream: rr.RecordingStream, motion: pd.DataFrame, indexes: list[rr.TimeColumn]
) -> None:
    """xi along the path, its position in mm and its rotation as a rotation vector in degrees,
    with plus / minus one standard deviation."""
    colours = [(230, 60, 60, 255), (60, 200, 60, 255), (70, 110, 255, 255)]
    position = 1e3 * motion[list(XI_COLUMNS[:3])].to_numpy(dtype=np.float64)
    position_sd = 1e3 * np.sqrt(
        motion[[f"var_{c}" for c in XI_COLUMNS[:3]]].to_numpy(dtype=np.float64)
    )
    rotation, rotation_sd = rotation_vector_degrees(
        motion[list(XI_COLUMNS[3:])].to_numpy(dtype=np.float64),
        np.sqrt(motion[[f"var_{c}" for c in XI_COLUMNS[3:]]].to_numpy(dtype=np.float64)),
    )
    for name, names, mean, sd in (
        ("position", XI_COLUMNS[:3], position, position_sd),
        ("rotation", ("r_x", "r_y", "r_z"), rotation, rotation_sd),
    ):
        entity = f"{MOTION}/{name}"
        for path, values, alpha, suffix in (
            (entity, mean, 255, ""),
            (f"{entity}/upper", mean + sd, _BAND, " + sd"),
            (f"{entity}/lower", mean - sd, _BAND, " - sd"),
        ):
            lines = rr.SeriesLines(
                colors=[(*c[:3], alpha) for c in colours],
                names=[f"{c}{suffix}" for c in names],
                widths=2.0 if not suffix else 1.0,
            )
            send_series(stream, path, values, indexes, lines)


def _record_weights(
    stream: rr.RecordingStream,
    motion: pd.DataFrame,
    indexes: list[rr.TimeColumn],
    labels: Sequence[str],
) -> None:
    """The sub-model weights, and the training-range flags where the motion has them."""
    palette = indexed_colours(len(labels))
    weights = [f"w_{k}" for k in range(len(labels))]
    flags = [f"in_range_{k}" for k in range(len(labels))]
    for entity, columns in ((f"{MOTION}/weights", weights), (f"{MOTION}/in_range", flags)):
        if all(c in motion for c in columns):
            lines = rr.SeriesLines(colors=palette, names=list(labels))
            send_series(stream, entity, motion[columns].to_numpy(dtype=np.float64), indexes, lines)
    if "extrapolated" in motion:
        values = motion["extrapolated"].to_numpy(dtype=np.float64)
        lines = rr.SeriesLines(names=["extrapolated"])
        send_series(stream, f"{MOTION}/extrapolated", values, indexes, lines)
