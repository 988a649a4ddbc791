"""Figures of generated motions (cf. paper Fig. 7 and Fig. 8): the tool pose in the contact
frame along the path, and the weight of every sub-model along it, for several motions."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from prosip.tables.columns import XI_COLUMNS

__all__ = ["weights_figure", "xi_figure"]

_SCALE = {"d_x": 1e3, "d_y": 1e3, "d_z": 1e3}


def xi_figure(motions: dict[str, pd.DataFrame]) -> Figure:
    """Six panels, xi along the path's arc length s, one line per motion (paper Fig. 7).

    Args:
        motions: motion tables (``s``, ``d_x..q_z``, ``var_*``) by label.
    """
    fig, axes = plt.subplots(2, 3, figsize=(13, 6.5), sharex=True, constrained_layout=True)
    for axis, column in zip(axes.flat, XI_COLUMNS, strict=True):
        scale = _SCALE.get(column, 1.0)
        for label, motion in motions.items():
            mean = motion[column].to_numpy() * scale
            sd = np.sqrt(motion[f"var_{column}"].to_numpy()) * scale
            (line,) = axis.plot(motion["s"], mean, label=label, lw=1.2)
            axis.fill_between(motion["s"], mean - sd, mean + sd, color=line.get_color(), alpha=0.2)
        axis.set(title=column, xlabel="s", ylabel="[mm]" if column in _SCALE else "[-]")
        axis.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("generated tool pose in the contact frame (mean +- 1 sd)")
    return fig


def weights_figure(motions: dict[str, pd.DataFrame]) -> Figure:
    """The weight w_k of every sub-model along s, one panel per motion (paper Fig. 8)."""
    fig, axes = plt.subplots(
        1, len(motions), figsize=(6 * len(motions), 4), squeeze=False, constrained_layout=True
    )
    for axis, (label, motion) in zip(axes[0], motions.items(), strict=True):
        weights = sorted(
            (c for c in motion.columns if c.startswith("w_")), key=lambda c: int(c[2:])
        )
        for column in weights:
            axis.plot(motion["s"], motion[column], label=f"k = {column[2:]}")
        axis.set(title=label, xlabel="s", ylabel="weight", ylim=(-0.02, 1.02))
        axis.grid(alpha=0.3)
        axis.legend(fontsize=8)
    return fig
