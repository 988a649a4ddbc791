"""The dataset recording (``results/<ds>/recordings/dataset.rrd``): every demonstration on the
training object, stage by stage (paper Section IV, Fig. 5).

Entities, in the object frame O (z up):

- ``/world/object``: the training object, its vertices coloured by mean curvature (static);
- per trial, under ``/world/demos/<series>/<trial>``: ``tracking`` (the session's
  calibration, static) with ``tracking/raw_path`` (the raw rigid-body positions as tracked,
  static) and ``tracking/rigid_body`` (its raw pose at every valid frame, on ``t``);
  ``tcp_path`` (the filtered TCP, grey while
  free, the series' colour in contact, static), ``tcp`` (its pose on ``t``) with ``tcp/sponge``
  (the sponge box); ``contact_path`` and ``contact_frames`` (frames C every 10 mm in the series'
  colour: x the colour, y lighter, z darker; static), ``contact_points`` and ``contact_frame``:
  one contact point and frame C per interaction sample, on ``t`` and ``s``;
- ``/segmentation/distance/<series>/<trial>``: the sponge face's distance from the surface
  [mm] on ``t``, and on ``s`` too within the interaction; ``/segmentation/contact/...``: 1 in
  contact, 0 free, on ``t`` (logged where it changes, drawn as steps);
- ``/about``: what the colours and timelines mean.

Every trial's samples are on its own sample time ``t`` (all trials start at 0), and its
interaction samples also on the path position ``s``, so that the trials can be compared
where they are on the edge. Temporal data goes in with ``send_columns``. The default blueprint
shows one series a tab, the first in front, so that a series' few trials are not lost among
all of them.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
import rerun as rr
import rerun.blueprint as rrb
from numpy.typing import NDArray

from prosip.geometry.curvature import Curvature
from prosip.geometry.mesh import Mesh
from prosip.viz.archetypes import (
    frame_arrows,
    mesh_archetype,
    positions,
    runs,
    spaced,
    sponge_box,
    transform_columns,
)
from prosip.viz.colours import (
    FREE_MOTION,
    RAW,
    Colour,
    curvature_colours,
    series_colours,
    shades,
)
from prosip.viz.signals import send_series, send_steps
from prosip.viz.timelines import S_STEPS, TIME, time_columns

__all__ = ["DatasetRecording", "DemoTrial", "dataset_blueprint", "record_dataset"]

WORLD = "/world"
DEMOS = "/world/demos"
DISTANCE = "/segmentation/distance"
CONTACT = "/segmentation/contact"
ABOUT = "/about"

_AXES = 0.03  # length of the drawn frame axes [m]
_FRAME_SPACING = 0.01  # the contact frames drawn for good are this far apart [m]
_TRANSLUCENT = 70  # alpha of a trial's sponge box


@dataclass(frozen=True)
class DemoTrial:
    """One demonstration as the dataset stages left it.

    Attributes:
        series, trial: its names.
        raw: the tracking export as read: ``t`` [s], ``px .. qz`` (the rigid body in the
            tracking frame) and ``valid``.
        segmented: the filtered TCP in O and its segmentation: ``t``, ``tool_px .. tool_qz``,
            ``distance`` [m] and ``contact``.
        features: its rows of the dataset: ``t``, ``s``, ``eta_px .. eta_qz`` (C in O).
        T_object_tracking: (4, 4) the calibration of its session.
    """

    series: str
    trial: str
    raw: pd.DataFrame
    segmented: pd.DataFrame
    features: pd.DataFrame
    T_object_tracking: NDArray[np.float64]


@dataclass(frozen=True)
class DatasetRecording:
    """What the dataset recording shows.

    Attributes:
        name: the dataset's name.
        mesh: the training object in O.
        curvature: its per-vertex curvature.
        trials: the demonstrations.
        sponge_size: (3,) the sponge box [m].
    """

    name: str
    mesh: Mesh
    curvature: Curvature
    trials: Sequence[DemoTrial]
    sponge_size: tuple[float, float, float]


def record_dataset(stream: rr.RecordingStream, dataset: DatasetRecording) -> None:
    """Log the dataset recording into ``stream`` (see the module's docstring)."""
    stream.log(WORLD, rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    colours = curvature_colours(dataset.curvature.k_max, dataset.curvature.k_min)
    stream.log(f"{WORLD}/object", mesh_archetype(dataset.mesh, colours), static=True)
    palette = series_colours(sorted({trial.series for trial in dataset.trials}))
    for trial in dataset.trials:
        root = f"{DEMOS}/{_part(trial.series)}/{_part(trial.trial)}"
        colour = palette[trial.series]
        _record_raw(stream, root, trial)
        _record_tcp(stream, root, trial, colour, dataset.sponge_size)
        _record_contact(stream, root, trial, colour)
        _record_segmentation(stream, trial, colour)
    stream.log(
        ABOUT, rr.TextDocument(_about(dataset, palette), media_type="text/markdown"), static=True
    )


def dataset_blueprint(series: Sequence[str]) -> rrb.Blueprint:
    """The default layout: a tab per series (the first shown), each the 3-D scene of its
    trials on the object beside their segmentation signals, playing ``t``; and the legend."""
    hidden = rrb.PlotLegend(visible=False)

    def tab(name: str) -> rrb.Horizontal:
        part = _part(name)
        return rrb.Horizontal(
            rrb.Spatial3DView(
                origin=WORLD,
                contents=[f"+ {WORLD}/object/**", f"+ {DEMOS}/{part}/**"],
                name=f"{name} on the training object",
            ),
            rrb.Vertical(
                rrb.TimeSeriesView(
                    origin=f"{DISTANCE}/{part}",
                    name=f"{name}: sponge face to surface [mm]",
                    plot_legend=hidden,
                ),
                rrb.TimeSeriesView(
                    origin=f"{CONTACT}/{part}",
                    name=f"{name}: in contact (1) or free (0)",
                    plot_legend=hidden,
                    axis_y=rrb.ScalarAxis(range=(-0.05, 1.05)),
                ),
            ),
            column_shares=[3, 2],
            name=name,
        )

    about = rrb.TextDocumentView(origin=ABOUT, name="about this recording")
    return rrb.Blueprint(
        rrb.Tabs(*(tab(name) for name in series), about, active_tab=0),
        rrb.TimePanel(timeline=TIME),
        rrb.SelectionPanel(state="collapsed"),
    )


def _record_raw(stream: rr.RecordingStream, root: str, trial: DemoTrial) -> None:
    """The rigid body as tracked, in the tracking frame placed by the session's calibration."""
    T = trial.T_object_tracking
    stream.log(
        f"{root}/tracking",
        rr.Transform3D(translation=T[:3, 3], mat3x3=T[:3, :3]),
        static=True,
    )
    raw = trial.raw[trial.raw["valid"].to_numpy(dtype=bool)] if "valid" in trial.raw else trial.raw
    points = raw[["px", "py", "pz"]].to_numpy(dtype=np.float64)
    strip = rr.LineStrips3D([points], colors=[RAW], radii=0.0004)
    stream.log(f"{root}/tracking/raw_path", strip, static=True)
    body = f"{root}/tracking/rigid_body"
    stream.log(body, rr.TransformAxes3D(_AXES), static=True)
    stream.send_columns(body, indexes=time_columns(t=raw["t"]), columns=transform_columns(raw, ""))


def _record_tcp(
    stream: rr.RecordingStream,
    root: str,
    trial: DemoTrial,
    colour: Colour,
    sponge_size: tuple[float, float, float],
) -> None:
    """The filtered TCP, its trace coloured by the segmentation, and the sponge it carries."""
    table = trial.segmented
    points = positions(table, "tool")
    contact = table["contact"].to_numpy(dtype=bool)
    pieces = runs(contact)
    stream.log(
        f"{root}/tcp_path",
        rr.LineStrips3D(
            [points[piece] for piece in pieces],
            colors=[colour if contact[piece.start] else FREE_MOTION for piece in pieces],
            radii=0.0005,
        ),
        static=True,
    )
    tcp = f"{root}/tcp"
    stream.log(tcp, rr.TransformAxes3D(_AXES), static=True)
    box = sponge_box(sponge_size, (*colour[:3], _TRANSLUCENT))
    stream.log(f"{tcp}/sponge", box, static=True)
    stream.send_columns(
        tcp, indexes=time_columns(t=table["t"]), columns=transform_columns(table, "tool")
    )


def _record_contact(
    stream: rr.RecordingStream, root: str, trial: DemoTrial, colour: Colour
) -> None:
    """One contact point and contact frame per interaction sample, and the contact path."""
    table = trial.features
    points = positions(table, "eta")
    phases = table["phase"].to_numpy() if "phase" in table else np.zeros(len(table))
    strips = [points[piece] for piece in runs(phases)]
    stream.log(
        f"{root}/contact_path", rr.LineStrips3D(strips, colors=[colour], radii=0.0006), static=True
    )
    every = table.iloc[spaced(points, _FRAME_SPACING)]
    triads = frame_arrows(every, "eta", 0.6 * _AXES, shades(colour))
    stream.log(f"{root}/contact_frames", triads, static=True)
    indexes = time_columns(t=table["t"], s=table["s"])
    entity = f"{root}/contact_points"
    stream.log(entity, rr.Points3D.from_fields(colors=[colour], radii=[0.002]), static=True)
    stream.send_columns(entity, indexes=indexes, columns=rr.Points3D.columns(positions=points))
    frame = f"{root}/contact_frame"
    stream.log(frame, rr.TransformAxes3D(0.5 * _AXES), static=True)
    stream.send_columns(frame, indexes=indexes, columns=transform_columns(table, "eta"))


def _record_segmentation(stream: rr.RecordingStream, trial: DemoTrial, colour: Colour) -> None:
    """The face-to-surface distance [mm] and the contact flag along the trial's time."""
    name = f"{_part(trial.series)}/{_part(trial.trial)}"
    label = f"{trial.series}/{trial.trial}"
    table = trial.segmented
    t = table["t"].to_numpy(dtype=np.float64)
    millimetres = 1e3 * table["distance"].to_numpy(dtype=np.float64)
    lines = rr.SeriesLines(colors=[colour], names=[label])
    # the samples within the interaction also on s, where trials compare along the edge
    t_s, s_s = (trial.features[k].to_numpy(dtype=np.float64) for k in ("t", "s"))
    on_path = (t >= t_s[0]) & (t <= t_s[-1]) if len(t_s) else np.zeros(len(t), dtype=bool)
    entity = f"{DISTANCE}/{name}"
    send_series(stream, entity, millimetres[~on_path], time_columns(t=t[~on_path]), lines)
    indexes = time_columns(t=t[on_path], s=np.interp(t[on_path], t_s, s_s))
    stream.send_columns(
        entity, indexes=indexes, columns=rr.Scalars.columns(scalars=millimetres[on_path])
    )
    contact = table["contact"].to_numpy(dtype=np.float64)
    send_steps(stream, f"{CONTACT}/{name}", contact, label, t, colour=colour)


def _about(dataset: DatasetRecording, palette: dict[str, Colour]) -> str:
    """The recording's legend, in Markdown."""
    trials = len(dataset.trials)
    samples = sum(len(trial.features) for trial in dataset.trials)
    series = "\n".join(f"- `{name}`: rgb{tuple(colour[:3])}" for name, colour in palette.items())
    return f"""# Dataset `{dataset.name}`

{trials} trials, {samples:,} interaction samples on the training object (object frame O).

**Object**: the mean curvature's magnitude, light grey where flat, dark on sharp edges.
**Per trial**: violet, the raw rigid-body positions; grey, the filtered TCP while free,
then in the series' colour while in contact; the sponge box on the TCP; the contact path, its
contact point and contact frame C (x along the path, z into the surface), and the frames
every 10 mm in the series' colour (x the colour, y lighter, z darker).

**Series colours**:
{series}

**Timelines**: `t`, each trial's sample time [s] (every trial starts at 0); `s`, the position
along the trial's contact path, in {S_STEPS:,} steps from 0 (start) to 1 (end).
"""


def _part(name: str) -> str:
    """A name as one part of an entity path."""
    return str(rr.escape_entity_path_part(name))
