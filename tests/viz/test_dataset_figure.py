"""The dataset figure."""

from __future__ import annotations

import numpy as np
import pandas as pd

from prosip.viz.dataset_figure import dataset_figure


def _dataset(rng: np.random.Generator) -> pd.DataFrame:
    rows = []
    for series in ("a", "b"):
        for trial in ("t0", "t1"):
            n = 300
            s = np.linspace(0.0, 1.0, n)
            rows.append(
                pd.DataFrame(
                    {
                        "series": series,
                        "trial": trial,
                        "s": s,
                        "d_z": 0.003 + 0.001 * rng.normal(size=n),
                        "q_z": 0.05 * np.ones(n),
                        "kappa1": rng.uniform(0.2, 0.4, n),
                        "kappa2": rng.uniform(0.0, 0.1, n),
                        "eta_px": s - 0.5,
                        "eta_py": -0.2 + 0.01 * np.sin(6 * s),
                        "eta_pz": 0.18 * np.ones(n),
                    }
                )
            )
    return pd.concat(rows, ignore_index=True)


def test_dataset_figure_has_four_panels_and_counts_the_trials() -> None:
    figure = dataset_figure(_dataset(np.random.default_rng(0)))
    assert len(figure.axes) == 4
    assert figure.get_suptitle() == "1,200 interaction samples, 4 trials, 2 series"
    top_view = figure.axes[0]
    assert len(top_view.get_lines()) == 4 + 2  # one line per trial, one legend entry per series
