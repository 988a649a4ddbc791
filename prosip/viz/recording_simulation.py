"""The simulated execution in a path recording (paper VI-B.3): where the physics put the sponge,
the contact force, the contacts, and the cleaned surface growing over time.

Entities, on ``t`` and ``s``:

- ``/world/simulation/pad``: the simulated pad's face in R, with ``pad/simulated_sponge``
  (orange: where the physics put the sponge, beside the model's green one);
- ``/world/object/cleaned``: the cleaned surface (cyan dots, paper Fig. 6, one a 2 mm cube),
  each logged once, at the step at which it was first cleaned: a view whose visible time range
  runs from the start to the cursor shows the cleaned surface grow;
- ``/simulation/force``: the sponge's normal force [N]; ``/simulation/contact/<part>``: 1 while
  the sponge, the mounting plate or another link touches the object; ``/simulation/cleaned_area``
  the area cleaned so far [cm^2] (both logged where they change, drawn as steps).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
import rerun as rr
from numpy.typing import NDArray

from prosip.viz.archetypes import sponge_box, transform_columns
from prosip.viz.colours import CLEANED, SIMULATED_PAD
from prosip.viz.recording_motion import OBJECT
from prosip.viz.signals import send_series, send_steps
from prosip.viz.timelines import time_columns

__all__ = ["CLEANED_SURFACE", "PAD", "SIMULATED_SPONGE", "SIMULATION", "record_simulation"]

PAD = "/world/simulation/pad"
SIMULATED_SPONGE = f"{PAD}/simulated_sponge"
"""The simulated sponge (orange)."""
CLEANED_SURFACE = f"{OBJECT}/cleaned"
SIMULATION = "/simulation"
_CONTACTS = (("sponge", "sponge_contact"), ("mount", "mount_contact"), ("link", "link_contact"))


def record_simulation(
    stream: rr.RecordingStream,
    run: pd.DataFrame,
    s: NDArray[np.float64],
    cleaned: tuple[Sequence[Sequence[float]], Sequence[int]],
    sponge_size: tuple[float, float, float],
) -> None:
    """Log the simulation run into ``stream``.

    Args:
        stream: the recording.
        run: the run table (n steps, ``prosip simulate --run-out``): ``t``, ``pad_*``,
            ``normal_force``, ``cleaned_area_m2`` and the contact flags, and the
            ``force_command`` it was force-controlled with if any.
        s: (n,) the path position at each step.
        cleaned: the cleaned surface's points (m, 3) in O [m] and the step at which each was
            first cleaned (:class:`~prosip.tables.metadata.RunMeta`).
        sponge_size: (3,) the sponge box [m].
    """
    t = run["t"].to_numpy(dtype=np.float64)
    indexes = time_columns(t=t, s=s)
    stream.log(SIMULATED_SPONGE, sponge_box(sponge_size, SIMULATED_PAD), static=True)
    stream.send_columns(PAD, indexes=indexes, columns=transform_columns(run, "pad"))
    force = run["normal_force"].to_numpy(dtype=np.float64)
    names = ["normal force [N]"]
    if "force_command" in run and run["force_command"].any():  # force-controlled
        force = np.column_stack([force, run["force_command"].to_numpy(dtype=np.float64)])
        names.append("force commanded [N]")
    send_series(stream, f"{SIMULATION}/force", force, indexes, rr.SeriesLines(names=names))
    for part, column in _CONTACTS:
        if column in run:
            flags = run[column].to_numpy(dtype=np.float64)
            send_steps(stream, f"{SIMULATION}/contact/{part}", flags, part, t, s)
    total = 1e4 * run["cleaned_area_m2"].to_numpy(dtype=np.float64)
    send_steps(stream, f"{SIMULATION}/cleaned_area", total, "cleaned [cm^2]", t, s, CLEANED)
    points = np.asarray(cleaned[0], dtype=np.float64).reshape(-1, 3)
    step = np.asarray(cleaned[1], dtype=np.int64)
    order = np.argsort(step, kind="stable")
    _record_cleaned(stream, points[order], step[order], t, s)


def _record_cleaned(
    stream: rr.RecordingStream,
    points: NDArray[np.float64],
    step: NDArray[np.int64],
    t: NDArray[np.float64],
    s: NDArray[np.float64],
) -> None:
    """Each cleaned point (m, 3), once, at the step (sorted) at which it was first cleaned."""
    dots = rr.Points3D.from_fields(colors=[CLEANED], radii=[0.0008])
    stream.log(CLEANED_SURFACE, dots, static=True)
    if len(points) == 0:
        return
    steps, counts = np.unique(step, return_counts=True)
    columns = rr.Points3D.columns(positions=points).partition(counts)
    stream.send_columns(
        CLEANED_SURFACE, indexes=time_columns(t=t[steps], s=s[steps]), columns=columns
    )
