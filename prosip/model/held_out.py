"""Leave one trial out: every registered method that is scored held out
(:func:`prosip.model.methods.held_out_methods`) is trained on all other trials and predicts
the held-out trial from its features and context only, as on a new path; the scores are
:func:`prosip.model.evaluation.score`'s.

ProSIP and the ProMP are conditioned with the paper's aggregation (every sub-model weighed by
its likelihood) and the covariance of a new demonstration. Leaving out a trial of one series
keeps the other series' data as it is, so their sub-models are trained once.
"""

from __future__ import annotations

import pandas as pd
from tqdm import tqdm

from prosip.errors import ModelError
from prosip.model.aggregation import ConditioningConfig
from prosip.model.config import ModelConfig
from prosip.model.data import output_columns
from prosip.model.evaluation import EvaluationConfig, score
from prosip.model.methods import MethodSettings, held_out_methods
from prosip.model.prosip import SubModel

__all__ = ["leave_one_trial_out"]


def leave_one_trial_out(
    frame: pd.DataFrame,
    config: ModelConfig | None = None,
    evaluation: EvaluationConfig | None = None,
    *,
    series: str | None = None,
    progress: bool = False,
) -> pd.DataFrame:
    """Hold out every trial in turn (of ``series`` only, if given: the series' parts run in
    parallel and give the rows of the whole) and score every held-out method on it.

    Args:
        frame: the feature table (see :mod:`prosip.model.data`).
        config: ProSIP settings (the ProMP uses them with the phase feature).
        evaluation: the point stride and the kernel-regression settings.
        series: hold out the trials of this series only (the others still train).
        progress: show a progress bar over the held-out trials (on stderr).

    Returns:
        one row per held-out trial and method (in registry order): method, series, trial,
        n_points, log_lik, rmse_xi, rmse_d, rmse_q, rmse_f_n (NaN without a force).

    Raises:
        ModelError: a series has fewer than 3 trials (2 must remain to train on), or the
            table is bad.
    """
    evaluation = evaluation or EvaluationConfig()
    settings = MethodSettings(
        model=config or ModelConfig(),
        conditioning=ConditioningConfig(aggregation="paper"),
        evaluation=evaluation,
    )
    trials = _held_out_trials(frame, series)
    outputs = list(output_columns(frame))
    methods = held_out_methods()
    rows = []
    trained: dict[str, SubModel] = {}  # the other series' sub-models, trained once
    held_out = tqdm(trials.itertuples(index=False), total=len(trials), disable=not progress)
    for name, trial in held_out:
        held = (frame["series"].astype(str) == name) & (frame["trial"].astype(str) == trial)
        rest, test = frame[~held], frame[held].iloc[:: evaluation.point_stride]
        truth = test[outputs].to_numpy(dtype=float)
        for method in methods:
            motion = method.fit(rest, settings, trained).generate(test, observation_noise=True)
            rows.append(
                {"method": method.name, "series": name, "trial": trial, "n_points": len(test)}
                | score(truth, motion.xi, motion.cov)
            )
    return pd.DataFrame(rows)


def _held_out_trials(frame: pd.DataFrame, series: str | None) -> pd.DataFrame:
    """The (series, trial) pairs to hold out: every trial, or those of ``series``.

    Raises:
        ModelError: a series has fewer than 3 trials, or ``series`` is not in the table.
    """
    trials = frame[["series", "trial"]].astype(str).drop_duplicates()
    counts = trials.groupby("series").size()
    few = counts[counts < 3]
    if len(few):
        listed = ", ".join(f"'{s}' ({n})" for s, n in few.items())
        raise ModelError(
            f"series {listed} have fewer than 3 trials; leaving one out must keep 2 to train on"
        )
    if series is None:
        return trials
    if series not in set(trials["series"]):
        known = ", ".join(dict.fromkeys(trials["series"]))
        raise ModelError(f"no series {series!r} in the feature table (it has {known})")
    return trials[trials["series"] == series]
