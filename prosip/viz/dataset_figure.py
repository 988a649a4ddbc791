"""A one-page picture of a dataset (cf. paper Fig. 5): where the contact paths run on the object,
and how the tool pose in the contact frame varies with the surface and along the path."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

__all__ = ["dataset_figure"]


def _each_trial(dataset: pd.DataFrame, step: int) -> list[tuple[str, pd.DataFrame]]:
    return [(str(key[0]), rows.iloc[::step]) for key, rows in dataset.groupby(["series", "trial"])]


def dataset_figure(dataset: pd.DataFrame, max_points: int = 40_000) -> Figure:
    """Four panels: contact paths from above, the same from the side, pressing depth against
    mean curvature, and the rotation about the normal along the path; colours are series.

    Args:
        dataset: the features table (``series, trial, s``, xi, ``kappa1, kappa2``, ``eta_*``).
        max_points: points drawn in all (the table is thinned evenly).
    """
    step = max(1, len(dataset) // max_points)
    names = sorted(dataset["series"].unique())
    colour = {name: plt.get_cmap("tab10")(k) for k, name in enumerate(names)}
    fig, ax = plt.subplots(2, 2, figsize=(13, 9), constrained_layout=True)
    for name, rows in _each_trial(dataset, step):
        c = colour[name]
        ax[0, 0].plot(rows["eta_px"], rows["eta_py"], color=c, lw=0.6, alpha=0.7)
        ax[0, 1].plot(rows["eta_py"], rows["eta_pz"], ".", color=c, ms=0.8, alpha=0.4)
        mean_curvature = 0.5 * (rows["kappa1"] + rows["kappa2"])
        ax[1, 0].plot(mean_curvature, rows["d_z"] * 1e3, ".", color=c, ms=0.8, alpha=0.4)
        yaw = np.rad2deg(2.0 * np.arcsin(np.clip(rows["q_z"], -1.0, 1.0)))
        ax[1, 1].plot(rows["s"], yaw, color=c, lw=0.6, alpha=0.7)
    for name in names:
        ax[0, 0].plot([], [], color=colour[name], label=name)
    ax[0, 0].legend(fontsize=8, loc="best")
    labels = [
        ("contact paths from above", "x [m]", "y [m]"),
        ("contact points seen from the side", "y [m]", "z [m]"),
        ("pressing depth vs mean normalised curvature", "(kappa1 + kappa2) / 2", "d_z [mm]"),
        ("rotation about the normal along the path", "s", "yaw [deg]"),
    ]
    for axis, (title, xlabel, ylabel) in zip(ax.flat, labels, strict=True):
        axis.set(title=title, xlabel=xlabel, ylabel=ylabel)
        axis.grid(alpha=0.3)
    ax[0, 0].set_aspect("equal", adjustable="datalim")
    ax[0, 1].set_aspect("equal", adjustable="datalim")
    trials = dataset.groupby(["series", "trial"]).ngroups
    fig.suptitle(f"{len(dataset):,} interaction samples, {trials} trials, {len(names)} series")
    return fig
