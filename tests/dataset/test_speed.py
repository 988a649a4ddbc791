import numpy as np
import pandas as pd
import pytest

from prosip.dataset.speed import process_speed, tcp_speed_limit
from prosip.errors import InputFormatError


def _phase(trial: str, speed: float, n: int, rate: float = 200.0) -> pd.DataFrame:
    t = np.arange(n) / rate
    return pd.DataFrame(
        {
            "series": "a",
            "trial": trial,
            "part": 0,
            "phase": 0,
            "t": t,
            "eta_px": speed * t,
            "eta_py": 0.0,
            "eta_pz": 0.1,
        }
    )


def test_process_speed_is_the_median_over_samples_of_all_phases() -> None:
    table = pd.concat([_phase("t0", 0.02, 101), _phase("t1", 0.05, 51), _phase("t2", 0.03, 301)])
    # 100 + 50 + 300 speed samples: the median lies among the 300 at 0.03
    assert process_speed(table) == pytest.approx(0.03, rel=1e-9)


def test_process_speed_never_spans_two_trials() -> None:
    first, second = _phase("t0", 0.02, 11), _phase("t1", 0.02, 11)
    second["eta_px"] += 5.0  # a jump between trials that must not count as motion
    assert process_speed(pd.concat([first, second])) == pytest.approx(0.02, rel=1e-9)


def test_process_speed_refuses_a_table_without_contact_points() -> None:
    with pytest.raises(InputFormatError, match="eta_px"):
        process_speed(_phase("t0", 0.02, 11).drop(columns="eta_px"))


def test_a_demonstrated_speed_no_hand_wipes_at_is_refused_and_a_configured_one_wins() -> None:
    assert tcp_speed_limit(None, 0.16) == 0.16
    assert tcp_speed_limit(0.05, 50.0) == 0.05  # the user's own limit is taken as given
    for wrong in (50.0, 0.0001):
        with pytest.raises(InputFormatError, match=r"outside what a hand wipes at"):
            tcp_speed_limit(None, wrong)
