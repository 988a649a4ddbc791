"""The motion figures (paper Fig. 7 and 8)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from prosip.tables.columns import XI_COLUMNS
from prosip.viz.motion_figures import weights_figure, xi_figure


def _motion(offset: float) -> pd.DataFrame:
    s = np.linspace(0.0, 1.0, 50)
    table = pd.DataFrame({"s": s, "w_0": 0.2 + 0 * s, "w_1": 0.8 - 0 * s})
    for column in XI_COLUMNS:
        table[column] = offset + 0.001 * np.sin(6 * s)
        table[f"var_{column}"] = 1e-8
    return table


def test_xi_figure_draws_each_motion_in_each_of_the_six_panels() -> None:
    figure = xi_figure({"a": _motion(0.0), "b": _motion(0.002)})
    assert len(figure.axes) == 6
    assert all(len(axis.get_lines()) == 2 for axis in figure.axes)
    d_x = figure.axes[0].get_lines()[1].get_ydata()
    np.testing.assert_allclose(
        np.asarray(d_x), (0.002 + 0.001 * np.sin(6 * np.linspace(0, 1, 50))) * 1e3
    )


def test_weights_figure_has_a_panel_per_motion_and_a_line_per_sub_model() -> None:
    figure = weights_figure({"a": _motion(0.0), "b": _motion(0.0), "c": _motion(0.0)})
    assert len(figure.axes) == 3
    assert [line.get_label() for line in figure.axes[0].get_lines()] == ["k = 0", "k = 1"]
