"""Scalar signals in a recording: a series sent as one column, and a piecewise-constant one
(a flag, a running total) sent only where it changes and drawn as steps."""

from __future__ import annotations

import numpy as np
import rerun as rr
from numpy.typing import ArrayLike, NDArray

from prosip.viz.colours import Colour
from prosip.viz.timelines import time_columns

__all__ = ["send_series", "send_steps"]


def send_series(
    stream: rr.RecordingStream,
    entity: str,
    values: ArrayLike,
    indexes: list[rr.TimeColumn],
    lines: rr.SeriesLines,
) -> None:
    """Values (n,) or (n, k) (k series) at the n rows of ``indexes``, styled by ``lines``."""
    stream.log(entity, lines, static=True)
    scalars = np.asarray(values, dtype=np.float64)
    stream.send_columns(entity, indexes=indexes, columns=rr.Scalars.columns(scalars=scalars))


def send_steps(
    stream: rr.RecordingStream,
    entity: str,
    values: ArrayLike,
    name: str,
    t: NDArray[np.float64],
    s: NDArray[np.float64] | None = None,
    colour: Colour | None = None,
) -> None:
    """A piecewise-constant signal (n,) called ``name`` at times t (n,) [s] (and path
    positions s (n,)), logged at its first sample, where it changes, and at its last sample."""
    v = np.asarray(values, dtype=np.float64)
    changes = np.unique(np.r_[0, np.flatnonzero(np.diff(v)) + 1, len(v) - 1])
    colours = None if colour is None else [colour]
    lines = rr.SeriesLines(names=[name], colors=colours, interpolation_mode="StepAfter")
    stream.log(entity, lines, static=True)
    indexes = time_columns(t=t[changes], s=None if s is None else s[changes])
    stream.send_columns(entity, indexes=indexes, columns=rr.Scalars.columns(scalars=v[changes]))
