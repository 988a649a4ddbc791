"""A path's recording (``results/<ds>/recordings/<object>/<path>.rrd``): the generated motion
(:mod:`prosip.viz.recording_motion`), the robot executing its plan
(:mod:`prosip.viz.recording_robot`) and the simulation of it
(:mod:`prosip.viz.recording_simulation`), in the robot base frame R (``/world``, z up).

Every sample is on both timelines: ``t``, the trajectory's time (a path point at the time the
plan passes it), and ``s``, the path position (the approach at 0, the retreat at 1). The
default blueprint shows the scene, the cleaned surface growing, and the plots of the motion,
the joints against their limits and the simulation, playing ``t``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
import rerun as rr
import rerun.blueprint as rrb
from numpy.typing import NDArray

from prosip.geometry.mesh import Mesh
from prosip.robot.platform import Platform
from prosip.viz.recording_motion import MOTION, TOOL, path_times, record_motion
from prosip.viz.recording_robot import LIMITS, record_robot
from prosip.viz.recording_simulation import CLEANED_SURFACE, PAD, SIMULATION, record_simulation
from prosip.viz.timelines import PATH_POSITION, S_STEPS, TIME

__all__ = ["PathRecording", "path_blueprint", "record_path"]

WORLD = "/world"
ABOUT = "/about"


@dataclass(frozen=True)
class PathRecording:
    """What a path's recording shows.

    Attributes:
        dataset, obj, path: the names of the dataset, the object and the path.
        mesh: the object in its frame O.
        T_robot_object: (4, 4) the pose of O in R.
        motion: the generated motion (``prosip generate``).
        labels: the name of each sub-model k of the motion.
        trajectory: the planned trajectory (``prosip plan``).
        platform: the robot.
        run: the simulation's steps (``prosip simulate --run-out``).
        cleaned: the cleaned surface's points (m, 3) in O [m] and the step of ``run`` at which
            each was first cleaned.
        sponge_size: (3,) the sponge box [m].
    """

    dataset: str
    obj: str
    path: str
    mesh: Mesh
    T_robot_object: NDArray[np.float64]
    motion: pd.DataFrame
    labels: Sequence[str]
    trajectory: pd.DataFrame
    platform: Platform
    run: pd.DataFrame
    cleaned: tuple[Sequence[Sequence[float]], Sequence[int]]
    sponge_size: tuple[float, float, float]


def record_path(stream: rr.RecordingStream, recording: PathRecording) -> None:
    """Log a path's recording into ``stream`` (see the module's docstring)."""
    stream.log(WORLD, rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    motion, trajectory = recording.motion, recording.trajectory
    t_points = path_times(trajectory, len(motion))
    record_motion(
        stream,
        recording.mesh,
        recording.T_robot_object,
        motion,
        t_points,
        recording.labels,
        recording.sponge_size,
    )
    s_trajectory = _path_position(trajectory, motion["s"].to_numpy(dtype=np.float64))
    record_robot(stream, recording.platform, trajectory, s_trajectory)
    s_run = np.interp(
        recording.run["t"].to_numpy(dtype=np.float64),
        trajectory["t"].to_numpy(dtype=np.float64),
        s_trajectory,
    )
    record_simulation(stream, recording.run, s_run, recording.cleaned, recording.sponge_size)
    stream.log(ABOUT, rr.TextDocument(_about(recording), media_type="text/markdown"), static=True)


def path_blueprint() -> rrb.Blueprint:
    """The default layout of a path's recording."""
    growing = [
        rrb.VisibleTimeRange(
            timeline,
            start=rrb.TimeRangeBoundary.infinite(),
            end=rrb.TimeRangeBoundary.cursor_relative(),
        )
        for timeline in (TIME, PATH_POSITION)
    ]
    scene = rrb.Spatial3DView(
        origin=WORLD, contents=["+ /world/**", f"- {CLEANED_SURFACE}"], name="robot cleaning"
    )
    cleaned = rrb.Spatial3DView(
        origin=WORLD,
        contents=["+ /world/object/**", f"- {TOOL}/**", f"+ {PAD}/**"],
        name="cleaned surface (cyan) so far",
        time_ranges=growing,
    )
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(scene, cleaned, row_shares=[3, 2]),
            rrb.Tabs(
                _plots(
                    "motion along the path",
                    (f"{MOTION}/position", "tool position in C (mean +- sd) [mm]", None),
                    (f"{MOTION}/rotation", "tool rotation in C, quaternion vector [-]", None),
                    (f"{MOTION}/weights", "sub-model weights w_k", _UNIT),
                    (f"{MOTION}/in_range", "in sub-model k's training range (1)", _UNIT),
                ),
                _plots(
                    "joints / limits",
                    (f"{LIMITS}/velocity", "joint velocity / limit", None),
                    (f"{LIMITS}/acceleration", "joint acceleration / limit", None),
                    (f"{LIMITS}/torque", "joint torque / limit", None),
                ),
                _plots(
                    "simulation",
                    (f"{SIMULATION}/force", "normal force [N]", None),
                    (f"{SIMULATION}/contact", "contact with the object (1)", _UNIT),
                    (f"{SIMULATION}/cleaned_area", "cleaned area [cm^2]", None),
                ),
                rrb.TextDocumentView(origin=ABOUT, name="about"),
            ),
            column_shares=[3, 2],
        ),
        rrb.TimePanel(timeline=TIME),
        rrb.SelectionPanel(state="collapsed"),
    )


_UNIT = (-0.05, 1.05)
"""The vertical range of a plot of flags or weights."""


def _plots(name: str, *views: tuple[str, str, tuple[float, float] | None]) -> rrb.Vertical:
    """A column of time-series views (origin, title, vertical range or None: automatic)."""
    return rrb.Vertical(
        *(
            rrb.TimeSeriesView(
                origin=origin,
                name=title,
                axis_y=None if limits is None else rrb.ScalarAxis(range=limits),
            )
            for origin, title, limits in views
        ),
        name=name,
    )


def _path_position(trajectory: pd.DataFrame, s_points: NDArray[np.float64]) -> NDArray[np.float64]:
    """(m,) the path position of each trajectory sample: its fractional path point's s (the
    approach at the path's start, the retreat at its end)."""
    point = trajectory["path_point"].to_numpy(dtype=np.float64)
    return np.interp(point, np.arange(len(s_points), dtype=np.float64), s_points)


def _about(recording: PathRecording) -> str:
    """The recording's legend, in Markdown."""
    duration = float(np.ptp(recording.trajectory["t"].to_numpy(dtype=np.float64)))
    cleaned = 1e4 * float(recording.run["cleaned_area_m2"].iloc[-1]) if len(recording.run) else 0.0
    return f"""# `{recording.obj}` / `{recording.path}` (dataset `{recording.dataset}`)

{len(recording.motion)} path points, a {duration:.1f} s trajectory, {cleaned:.0f} cm^2 cleaned
in the simulation.

**Scene** (robot base frame R): the object; white, the annotated path and its contact frames
C (x red along the path, y green, z blue into the surface); yellow, the generated tool path,
its frames and its uncertainty (ellipsoids of two standard deviations of the TCP position);
green, the sponge on the generated TCP; the robot (its collision shapes) on the planned
joints; orange, the simulated sponge; cyan dots, the surface the simulated sponge cleaned
(where its face pressed).

**Plots**: xi along the path with plus / minus one standard deviation, the sub-models'
weights (paper Fig. 7, 8) and training-range flags; every joint's velocity, acceleration and
torque as a fraction of its limit; the simulated normal force, contacts and cleaned area.

**Timelines**: `t`, the trajectory's time [s]; `s`, the position along the path in
{S_STEPS:,} steps from 0 (start) to 1 (end).
"""
