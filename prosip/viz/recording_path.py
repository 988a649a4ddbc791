"""A path's recording (``results/<ds>/recordings/<object>/<path>.rrd``): the generated motion
(:mod:`prosip.viz.recording_motion`), the robot executing its plan
(:mod:`prosip.viz.recording_robot`) and the simulation of it
(:mod:`prosip.viz.recording_simulation`), in the robot base frame R (``/world``, z up).

Every sample is on both timelines: ``t``, the trajectory's time (a path point at the time the
plan passes it), and ``s``, the path position (the approach at 0, the retreat at 1). The
default blueprint shows the scene, the cleaned surface growing, and the plots of the motion,
the joints against their limits and the simulation, playing ``t``; its main 3D view looks at
the annotated path from the robot's side, close enough that the path spans about half of the
view's width (:func:`path_camera`), beside an overview of the whole robot and object.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
import rerun as rr
import rerun.blueprint as rrb
from numpy.typing import NDArray

from prosip.geometry.mesh import Mesh
from prosip.robot.platform import Platform
from prosip.tables.columns import joint_columns
from prosip.viz.archetypes import positions
from prosip.viz.recording_motion import (
    MODEL_SPONGE,
    MOTION,
    PATH_FRAMES,
    TOOL,
    TOOL_FRAMES,
    path_times,
    record_motion,
)
from prosip.viz.recording_robot import LIMITS, ROBOT_ENTITY, record_robot
from prosip.viz.recording_simulation import (
    CLEANED_SURFACE,
    PAD,
    SIMULATED_SPONGE,
    SIMULATION,
    record_simulation,
)
from prosip.viz.timelines import PATH_POSITION, S_STEPS, TIME

__all__ = [
    "CLEANED_VIEW",
    "MAIN_VIEW",
    "OVERVIEW_VIEW",
    "Camera",
    "PathRecording",
    "path_blueprint",
    "path_camera",
    "record_path",
    "robot_base_position",
]

WORLD = "/world"
ABOUT = "/about"

MAIN_VIEW = "path close-up: magenta path, yellow tool path, green model sponge, orange simulated"
"""The name of the main 3D view (``prosip snapshot``'s default view)."""
OVERVIEW_VIEW = "robot and object"
CLEANED_VIEW = "cleaned surface (cyan) so far"

FOV_Y = math.radians(55.0)
"""The Rerun viewer's vertical field of view of a 3D view [rad]."""
ASPECT = 2.0
"""The main 3D view's width over its height in the default layout (about 1000 by 480 pixels
in a 1920 by 1080 viewer)."""
ELEVATION = math.radians(40.0)
"""How far above the horizontal the main view looks down on the path [rad]."""
MIN_DISTANCE = 0.15
"""The closest the main view's eye comes to the path's centre [m] (a short path still shows
the sponge around it)."""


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


@dataclass(frozen=True)
class Camera:
    """A 3D view's eye, in the robot base frame R (z up).

    Attributes:
        position: (3,) where the eye is [m].
        look_target: (3,) the point it looks at [m].
    """

    position: NDArray[np.float64]
    look_target: NDArray[np.float64]

    def eye_controls(self) -> rrb.EyeControls3D:
        """The blueprint's eye controls of this camera, z up."""
        return rrb.EyeControls3D(
            position=self.position.tolist(), look_target=self.look_target.tolist(), eye_up=(0, 0, 1)
        )


def path_camera(
    points: NDArray[np.float64],
    base: NDArray[np.float64],
    *,
    fill: float = 0.5,
    fov_y: float = FOV_Y,
    aspect: float = ASPECT,
    elevation: float = ELEVATION,
    min_distance: float = MIN_DISTANCE,
) -> Camera:
    """The eye that frames a path from the robot's side.

    The eye looks at the centre of the path's bounding box, from the side of the robot base
    (along the horizontal direction from the centre to the base; from -x if the base is
    straight above or below it), ``elevation`` above the horizontal, from the least distance
    at which, in perspective, every point of the path lies within ``fill`` of the view's
    half-width and half-height from its centre, but no closer than ``min_distance``.

    Args:
        points: (n, 3) the path in R [m], n >= 1.
        base: (3,) the robot base's position in R [m].
        fill: the fraction of the view the path may take, across and up.
        fov_y: the view's vertical field of view [rad].
        aspect: the view's width over its height.
        elevation: the eye's angle above the horizontal, seen from the path's centre [rad].
        min_distance: the least distance from the eye to the path's centre [m].

    Returns:
        The camera; its distance to the centre is max(min_distance, max_i(max(|r_i| / (fill
        aspect tan(fov_y / 2)), |u_i| / (fill tan(fov_y / 2))) - f_i)), (r_i, u_i, f_i) each
        point's offset from the centre along the view's right, up and forward axes.
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    centre = 0.5 * (p.min(axis=0) + p.max(axis=0))
    toward = np.asarray(base, dtype=np.float64) - centre
    toward[2] = 0.0
    length = float(np.linalg.norm(toward))
    toward = toward / length if length > 1e-9 else np.array([-1.0, 0.0, 0.0])
    back = math.cos(elevation) * toward + np.array([0.0, 0.0, math.sin(elevation)])
    forward = -back
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    # in perspective, a point at offset o from the centre lies within the framed part of the
    # view once the eye is at least max(|o.right| / a, |o.up| / b) - o.forward away
    offset = p - centre
    tan_y = math.tan(0.5 * fov_y)
    across = np.abs(offset @ right) / (fill * aspect * tan_y)
    along = np.abs(offset @ up) / (fill * tan_y)
    distance = max(float(np.max(np.maximum(across, along) - offset @ forward)), min_distance)
    return Camera(centre + distance * back, centre)


def robot_base_position(trajectory: pd.DataFrame) -> NDArray[np.float64]:
    """(3,) [m] where the robot stands in R while it cleans the path: its two linear axes'
    mean position (the first two joints, ``q_*``) over the trajectory's path segment (all of it
    if it has none), on the floor (z = 0)."""
    on_path = trajectory["segment"].to_numpy() == 1 if "segment" in trajectory else None
    rows = trajectory[on_path] if on_path is not None and on_path.any() else trajectory
    axes = rows[joint_columns("q")[:2]].to_numpy(dtype=np.float64)
    return np.array([*axes.mean(axis=0), 0.0])


def _path_in_robot(recording: PathRecording) -> NDArray[np.float64]:
    """(n, 3) the annotated path in R [m]."""
    eta = positions(recording.motion, "eta")
    T = np.asarray(recording.T_robot_object, dtype=np.float64)
    return np.asarray(eta @ T[:3, :3].T + T[:3, 3], dtype=np.float64)


def path_blueprint(recording: PathRecording) -> rrb.Blueprint:
    """The default layout of a path's recording: the close-up of the path (its camera from
    :func:`path_camera`), the overview and the cleaned surface (the close-up's camera), and
    the plots."""
    camera = path_camera(_path_in_robot(recording), robot_base_position(recording.trajectory))
    growing = [
        rrb.VisibleTimeRange(
            timeline,
            start=rrb.TimeRangeBoundary.infinite(),
            end=rrb.TimeRangeBoundary.cursor_relative(),
        )
        for timeline in (TIME, PATH_POSITION)
    ]
    scene = ["+ /world/**", f"- {CLEANED_SURFACE}"]
    # the arm would stand between the eye and the path, and the frames' x arrows lie on it
    # the sponges as outlines here, so that the path under them shows in its own colour
    outline = rr.Boxes3D.from_fields(fill_mode="majorwireframe")
    close_up = rrb.Spatial3DView(
        origin=WORLD,
        contents=[*scene, f"- {ROBOT_ENTITY}/**", f"- {TOOL_FRAMES}", f"- {PATH_FRAMES}"],
        name=MAIN_VIEW,
        eye_controls=camera.eye_controls(),
        overrides={MODEL_SPONGE: outline, SIMULATED_SPONGE: outline},
    )
    overview = rrb.Spatial3DView(origin=WORLD, contents=scene, name=OVERVIEW_VIEW)
    cleaned = rrb.Spatial3DView(
        origin=WORLD,
        contents=["+ /world/object/**", f"- {TOOL}/**", f"+ {PAD}/**"],
        name=CLEANED_VIEW,
        time_ranges=growing,
        eye_controls=camera.eye_controls(),
    )
    joints = f"all {len(recording.platform.moving)} joints, colours in 'about'"
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(close_up, rrb.Horizontal(overview, cleaned), row_shares=[3, 2]),
            rrb.Tabs(
                _plots(
                    "motion along the path",
                    (
                        f"{MOTION}/position",
                        "tool position in C (mean +- sd) [mm]: d_x red, d_y green, d_z blue",
                        None,
                        False,
                    ),
                    (
                        f"{MOTION}/rotation",
                        "tool rotation vector about C's axes [deg]: r_x red, r_y green, r_z blue",
                        None,
                        False,
                    ),
                    (f"{MOTION}/weights", "sub-model weights w_k", _UNIT, True),
                    (f"{MOTION}/in_range", "in sub-model k's training range (1)", _UNIT, True),
                ),
                _plots(
                    "joints / limits",
                    (f"{LIMITS}/velocity", f"joint velocity / limit ({joints})", None, False),
                    (
                        f"{LIMITS}/acceleration",
                        f"joint acceleration / limit ({joints})",
                        None,
                        False,
                    ),
                    (f"{LIMITS}/torque", f"joint torque / limit ({joints})", None, False),
                ),
                _plots(
                    "simulation",
                    (f"{SIMULATION}/force", "normal force [N]", None, True),
                    (f"{SIMULATION}/contact", "contact with the object (1)", _UNIT, True),
                    (f"{SIMULATION}/cleaned_area", "cleaned area [cm^2]", None, True),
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


_Plot = tuple[str, str, tuple[float, float] | None, bool]
"""A time-series view: its origin, its title, its vertical range (None: automatic) and whether
it shows its legend (not where the title, or the recording's "about", names the colours: a
legend of nine series covers the data)."""


def _plots(name: str, *views: _Plot) -> rrb.Vertical:
    """A column of time-series views, legends in the top right corner."""
    return rrb.Vertical(
        *(
            rrb.TimeSeriesView(
                origin=origin,
                name=title,
                axis_y=None if limits is None else rrb.ScalarAxis(range=limits),
                plot_legend=rrb.PlotLegend(corner="RightTop", visible=legend),
            )
            for origin, title, limits, legend in views
        ),
        name=name,
    )


def _path_position(trajectory: pd.DataFrame, s_points: NDArray[np.float64]) -> NDArray[np.float64]:
    """(m,) the path position of each trajectory sample: its fractional path point's s (the
    approach at the path's start, the retreat at its end)."""
    point = trajectory["path_point"].to_numpy(dtype=np.float64)
    return np.interp(point, np.arange(len(s_points), dtype=np.float64), s_points)


_PALETTE_NAMES = (
    "blue", "orange", "green", "red", "purple", "brown", "pink", "grey", "olive", "cyan"
)  # fmt: skip
"""The names of :func:`~prosip.viz.colours.indexed_colours`' colours (matplotlib's tab10)."""


def _joint_colours(platform: Platform) -> str:
    """Which colour is which joint in the joint plots, in words."""
    names = [joint.name for joint in platform.moving]
    pairs = (f"`{n}` {_PALETTE_NAMES[k % len(_PALETTE_NAMES)]}" for k, n in enumerate(names))
    return f"all {len(names)} joints: " + ", ".join(pairs)


def _about(recording: PathRecording) -> str:
    """The recording's legend, in Markdown."""
    duration = float(np.ptp(recording.trajectory["t"].to_numpy(dtype=np.float64)))
    cleaned = 1e4 * float(recording.run["cleaned_area_m2"].iloc[-1]) if len(recording.run) else 0.0
    return f"""# `{recording.obj}` / `{recording.path}` (dataset `{recording.dataset}`)

{len(recording.motion)} path points, a {duration:.1f} s trajectory, {cleaned:.0f} cm^2 cleaned
in the simulation.

**Scene** (robot base frame R; the close-up looks at the path from the robot's side, the
overview shows the whole robot and object; the close-up hides the arm, which would stand
between the eye and the path, the frames' arrows and the robot's sponge, and draws the other
sponges as outlines, so that the path shows): the object; **magenta**, the annotated path (3 mm
above the surface) and its contact frames C (x red along the path, y green, z blue into the
surface); **yellow**, the generated tool path, its frames and its uncertainty (ellipsoids of
two standard deviations of the TCP position), drawn where the sponge's face meets the surface
(the generated TCP itself is pressed a few mm into it).

Three sponges overlap:
- **green** (`tool/model_sponge`), the model's: on the generated TCP;
- **grey outline** (the robot's `sponge` link), the robot's collision shape: where the
  planned joints put it;
- **orange** (`simulation/pad/simulated_sponge`), the simulated one: where the physics put it.

**cyan** dots, the surface the simulated sponge cleaned (where its face pressed).

**Plots**: xi along the path with plus / minus one standard deviation (position [mm],
rotation as a rotation vector about C's axes [deg]), the sub-models' weights (paper Fig. 7, 8)
and training-range flags; every joint's velocity, acceleration and torque as a fraction of its
limit (grey: +-1), {_joint_colours(recording.platform)}; the simulated normal force, contacts
and cleaned area.

**Timelines**: `t`, the trajectory's time [s]; `s`, the position along the path in
{S_STEPS:,} steps from 0 (start) to 1 (end).
"""
