"""The feature table as model arrays: observations y, features x and trial segments.

The table has one row per sample with columns ``series``, ``trial``, xi = ``d_x, d_y, d_z``
[m] and ``q_x, q_y, q_z`` (vector part of a unit quaternion, w >= 0), where the demonstrations
carry it the normal force ``f_n`` [N] (learned with xi, as the paper says further signals are:
the model's outputs are xi and the force), the context ``phi``
[rad], the principal curvatures in the scale of the feature map (``kappa1, kappa2`` normalised
by the object, or ``kappa1_tool, kappa2_tool`` times the sponge's half-width) and the time ``t``
[s] since the trial's first sample. A path table has the curvatures and ``phi`` per point and
optionally its arc length ``s`` (0..1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.errors import ModelError
from prosip.model.config import FeatureMap
from prosip.tables.columns import XI_COLUMNS

__all__ = [
    "CONTEXT_COLUMNS",
    "FEATURE_NAMES",
    "FORCE_OUTPUT",
    "N_XI",
    "TOUCHDOWN_TRAVEL",
    "XI_COLUMNS",
    "Y_COLUMNS",
    "TrainingData",
    "context_mask",
    "output_columns",
    "path_features",
    "path_observation",
    "path_uncertainty",
    "training_data",
]

CONTEXT_COLUMNS: tuple[str, ...] = ("phi",)
Y_COLUMNS: tuple[str, ...] = XI_COLUMNS + CONTEXT_COLUMNS
"""The observation of a model learned without force."""
N_XI = len(XI_COLUMNS)
FORCE_OUTPUT = "f_n"
"""The force a model learns with xi, where the demonstrations carry it [N]."""

FEATURE_NAMES: dict[str, tuple[str, ...]] = {
    "mean": ("mean curvature",),
    "k1k2": ("kappa1", "kappa2"),
    "phase": ("phase",),
}

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]


@dataclass(frozen=True)
class TrainingData:
    """Trials as arrays; rows are grouped by series, then by trial.

    Attributes:
        x: (n, H) features of every point.
        y: (n, D + 1) observations: the outputs [d (m), q_vec (-), and f_n (N) where the table
            has it], then phi (rad).
        starts: (J,) first row of each trial.
        trial_series: (J,) index into ``series`` of each trial.
        series: (N,) series names, sorted.
        trials: (J,) trial names.
        feature_names: (H,) names of the columns of x.
        outputs: (D,) names of the outputs, the first columns of y.
    """

    x: FloatArray
    y: FloatArray
    starts: IntArray
    trial_series: IntArray
    series: tuple[str, ...]
    trials: tuple[str, ...]
    feature_names: tuple[str, ...]
    outputs: tuple[str, ...] = XI_COLUMNS

    @property
    def n_points(self) -> int:
        """Number of data points n."""
        return len(self.y)

    @property
    def n_trials(self) -> int:
        """Number of trials J."""
        return len(self.starts)

    def select(self, series_index: int) -> TrainingData:
        """The trials of one series (its rows are contiguous)."""
        chosen = np.flatnonzero(self.trial_series == series_index)
        ends = np.append(self.starts[1:], self.n_points)
        first, last = self.starts[chosen[0]], ends[chosen[-1]]
        return TrainingData(
            x=self.x[first:last],
            y=self.y[first:last],
            starts=self.starts[chosen] - first,
            trial_series=np.zeros(len(chosen), dtype=np.intp),
            series=(self.series[series_index],),
            trials=tuple(self.trials[j] for j in chosen),
            feature_names=self.feature_names,
            outputs=self.outputs,
        )


def output_columns(frame: pd.DataFrame) -> tuple[str, ...]:
    """What a model learns from a feature table: xi, and the normal force where it has one."""
    return XI_COLUMNS + ((FORCE_OUTPUT,) if FORCE_OUTPUT in frame.columns else ())


def training_data(frame: pd.DataFrame, features: FeatureMap) -> TrainingData:
    """Validate the feature table and turn it into arrays of the ``features`` it maps to;
    with a force, each trial without its touchdown and lift-off (:data:`TOUCHDOWN_TRAVEL`).

    Raises:
        ModelError: a column is missing (with a force, the contact point ``eta_p*`` too), a
            value is not finite, the table is empty, a series has fewer than 2 trials, or
            (phase) a trial has no duration.
    """
    sources = features.columns
    outputs = output_columns(frame)
    y_columns = [*outputs, *CONTEXT_COLUMNS]
    contact = _CONTACT_POINT if FORCE_OUTPUT in outputs else []
    _require_columns(frame, ["series", "trial", *y_columns, *sources, *contact], "feature table")
    if frame.empty:
        raise ModelError("the feature table has no rows; training needs at least 2 trials")
    _require_finite(frame, [*y_columns, *sources, *contact], "feature table")
    series_codes, series_names = pd.factorize(frame["series"].astype(str), sort=True)
    trial_codes, trial_names = pd.factorize(frame["trial"].astype(str), sort=True)
    key = series_codes.astype(np.int64) * len(trial_names) + trial_codes
    order = np.argsort(key, kind="stable")
    key = key[order]
    starts = _starts(key)
    if contact:
        wiping = _wiping(frame[contact].to_numpy(dtype=float)[order], starts)
        order, key = order[wiping], key[wiping]
        starts = _starts(key)
    trial_series = (key[starts] // len(trial_names)).astype(np.intp)
    series = tuple(str(s) for s in series_names)
    _require_two_trials(series, trial_series)
    trials = tuple(str(trial_names[k % len(trial_names)]) for k in key[starts])
    sorted_frame = frame[[*dict.fromkeys([*y_columns, *sources])]].iloc[order]
    if features.kind == "phase":
        labels = [
            f"trial '{t}' of series '{series[k]}'"
            for t, k in zip(trials, trial_series, strict=True)
        ]
        x = _phase(sorted_frame["t"].to_numpy(dtype=float), starts, labels)
    else:
        x = _curvature_features(sorted_frame, features)
    return TrainingData(
        x=x,
        y=sorted_frame[y_columns].to_numpy(dtype=float),
        starts=starts,
        trial_series=trial_series,
        series=series,
        trials=trials,
        feature_names=FEATURE_NAMES[features.kind],
        outputs=outputs,
    )


TOUCHDOWN_TRAVEL = 0.001
"""[m] Where a trial has a force, its rows before the contact point first lies this far from
where the sponge touched down, and after it last does from where it lifted off, are left out
of training. There the person presses the sponge on in place (or lets go): the force ramps from
0 N and the face sinks in at the path's first (or last) point. Learned, the ramp would pull the
force and the depth learned at the curvature of the path's ends far below the wipe's (a
tenth of the demo's rows, 3 N at the front edges' ends). The robot's controller makes its own
touchdown (``simulation.controller.force.touchdown_rate``)."""

_CONTACT_POINT = ["eta_px", "eta_py", "eta_pz"]


def _starts(key: IntArray) -> IntArray:
    """(J,) the first row of each run of equal trial keys (n,)."""
    return np.flatnonzero(np.r_[True, key[1:] != key[:-1]])


def _wiping(points: FloatArray, starts: IntArray) -> NDArray[np.bool_]:
    """(n,) the rows of each trial (from ``starts``, (J,)) from the first whose contact point
    (n, 3) [m] lies :data:`TOUCHDOWN_TRAVEL` from the trial's first to the last that lies so far
    from its last; all of a trial that never moves so far."""
    keep = np.ones(len(points), dtype=bool)
    for first, end in zip(starts, np.r_[starts[1:], len(points)], strict=True):
        trial = points[first:end]
        left = np.linalg.norm(trial - trial[0], axis=1) > TOUCHDOWN_TRAVEL
        before = np.linalg.norm(trial - trial[-1], axis=1) > TOUCHDOWN_TRAVEL
        if left.any() and before.any():
            keep[first:end] = False
            keep[first + np.argmax(left) : end - np.argmax(before[::-1])] = True
    return keep


def path_features(path: pd.DataFrame, features: FeatureMap) -> FloatArray:
    """Features of every path point: (N_p, H).

    A path has no time, so the phase of the time-indexed baseline is the path's arc length
    ``s`` (0..1) when given, else the point index spread evenly over 0..1: a robot runs the
    path at constant speed.
    """
    if features.kind != "phase":
        _require_columns(path, features.columns, "path table")
        _require_finite(path, features.columns, "path table")
        return _curvature_features(path, features)
    if "s" not in path.columns:
        return np.linspace(0.0, 1.0, len(path))[:, None]
    _require_finite(path, ["s"], "path table")
    return path["s"].to_numpy(dtype=float)[:, None]


def path_observation(path: pd.DataFrame, n_outputs: int = N_XI) -> FloatArray:
    """The path's observation vectors: (N_p, D + 1), the ``n_outputs`` D outputs unknown
    (NaN), phi from the path [rad]."""
    _require_columns(path, list(CONTEXT_COLUMNS), "path table")
    _require_finite(path, list(CONTEXT_COLUMNS), "path table")
    y = np.full((len(path), n_outputs + len(CONTEXT_COLUMNS)), np.nan)
    y[:, n_outputs:] = path[list(CONTEXT_COLUMNS)].to_numpy(dtype=float)
    return y


def context_mask(n_outputs: int = N_XI) -> NDArray[np.bool_]:
    """(D + 1,) the observed entries of y on a path: the context rows (phi), as in paper V-C."""
    return np.arange(n_outputs + len(CONTEXT_COLUMNS)) >= n_outputs


def path_uncertainty(eps_p: tuple[float, ...], outputs: tuple[str, ...]) -> FloatArray:
    """(D + 1,) the path uncertainty of eq. 10 for a model of these ``outputs``: the setting's
    (7,) entries of xi and phi, and none for the force (the path says nothing of it)."""
    eps = np.asarray(eps_p, dtype=float)
    force = np.zeros(len(outputs) - N_XI)
    return np.concatenate([eps[:N_XI], force, eps[N_XI:]])


def _curvature_features(frame: pd.DataFrame, features: FeatureMap) -> FloatArray:
    kappa = frame[features.columns].to_numpy(dtype=float)
    return kappa.mean(axis=1, keepdims=True) if features.kind == "mean" else kappa


def _phase(t: FloatArray, starts: IntArray, labels: list[str]) -> FloatArray:
    """(n, 1) time normalised to 0..1 within each trial; t: (n,) [s], rows grouped by trial."""
    t0 = np.minimum.reduceat(t, starts)
    duration = np.maximum.reduceat(t, starts) - t0
    if np.any(duration <= 0):
        raise ModelError(
            f"{labels[int(np.argmax(duration <= 0))]} has no duration (t is constant); the "
            "phase feature needs t to grow along every trial"
        )
    counts = np.diff(np.append(starts, len(t)))
    phase: FloatArray = (t - np.repeat(t0, counts)) / np.repeat(duration, counts)
    return phase[:, None]


def _require_columns(frame: pd.DataFrame, columns: list[str], what: str) -> None:
    missing = [c for c in columns if c not in frame.columns]
    if missing:
        raise ModelError(
            f"the {what} lacks column(s) {missing}; it needs {columns}, has {list(frame.columns)}"
        )


def _require_finite(frame: pd.DataFrame, columns: list[str], what: str) -> None:
    for column in columns:
        values = frame[column].to_numpy(dtype=float)
        bad = ~np.isfinite(values)
        if bad.any():
            row = int(np.argmax(bad))
            where = f"row {row}"
            if {"series", "trial"} <= set(frame.columns):
                where += (
                    f" (series '{frame['series'].iloc[row]}', trial '{frame['trial'].iloc[row]}')"
                )
            raise ModelError(
                f"column '{column}' of the {what} has {int(bad.sum())} NaN/infinite value(s), "
                f"first at {where}; every value must be finite"
            )


def _require_two_trials(series: tuple[str, ...], trial_series: IntArray) -> None:
    counts = np.bincount(trial_series, minlength=len(series))
    few = [f"'{s}' ({n})" for s, n in zip(series, counts, strict=True) if n < 2]
    if few:
        raise ModelError(
            f"series {', '.join(few)} of the feature table have fewer than 2 trials; a sub-model "
            "learns the spread between trials and needs at least 2"
        )
