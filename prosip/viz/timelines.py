"""The two timelines of every recording: time and the position along the path.

``t`` is a duration [s]: a demonstration's sample time, or a trajectory's (and its
simulation's) time. ``s`` is the position along a contact path, 0 at its start and 1 at its
end (the tables' ``s``); Rerun's timelines count in integers, so ``s`` counts
:data:`S_STEPS` steps from 0 to 1 (5000 is halfway).
"""

from __future__ import annotations

import numpy as np
import rerun as rr
from numpy.typing import ArrayLike, NDArray

__all__ = ["PATH_POSITION", "S_STEPS", "TIME", "s_steps", "time_columns"]

TIME = "t"
PATH_POSITION = "s"
S_STEPS = 10_000
"""Steps of the ``s`` timeline from the start of a path (0) to its end (1)."""


def s_steps(s: ArrayLike) -> NDArray[np.int64]:
    """(n,) the ``s`` timeline's steps of path positions s (n,) in 0..1."""
    return np.asarray(np.round(np.asarray(s, dtype=np.float64) * S_STEPS), dtype=np.int64)


def time_columns(t: ArrayLike | None = None, s: ArrayLike | None = None) -> list[rr.TimeColumn]:
    """The index columns of ``send_columns`` for samples at times t (n,) [s] and/or path
    positions s (n,) in 0..1."""
    columns = []
    if t is not None:
        columns.append(rr.TimeColumn(TIME, duration=np.asarray(t, dtype=np.float64)))
    if s is not None:
        columns.append(rr.TimeColumn(PATH_POSITION, sequence=s_steps(s)))
    return columns
