"""The dataset made from the noisy tracking exports against the noise-free reference."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from prosip.dataset.filtering import FilterConfig
from prosip.dataset.reference import compare_with_reference, switching_errors
from prosip.io.tracking import read_tracking
from prosip.io.tracking.motive import format_motive_csv
from prosip.synth.world import World
from tests.conftest import dataset_of

FILTER = FilterConfig()


@pytest.fixture(scope="module")
def both(
    small_world: World, small_reference: pd.DataFrame, tmp_path_factory: pytest.TempPathFactory
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Features from the Motive exports (written and read back) and from the truth."""
    folder = tmp_path_factory.mktemp("exports")
    recorded = {}
    for demo in small_world.demos:
        csv = folder / f"{demo.series}.csv"
        text = format_motive_csv(
            demo.recorded, rigid_body="sponge", rate_hz=240.0, length_units="Millimeters"
        )
        csv.write_text(text, encoding="utf-8", newline="")
        recorded[(demo.series, demo.trial)] = read_tracking(csv)
    return dataset_of(small_world, recorded), small_reference


def test_noisy_dataset_matches_the_reference_within_a_millimetre_and_a_degree(
    both: tuple[pd.DataFrame, pd.DataFrame],
) -> None:
    report = compare_with_reference(*both)
    assert report["matched_fraction"] > 0.99
    assert report["contact_mm_median"] < 1.0
    assert report["xi_position_mm_median"] < 1.0
    assert report["xi_rotation_deg_median"] < 1.0


def test_interaction_phase_is_found_within_three_samples_of_the_true_switching_times(
    both: tuple[pd.DataFrame, pd.DataFrame], small_world: World
) -> None:
    truth = {(d.series, d.trial): (d.t_touch, d.t_leave) for d in small_world.demos}
    report = switching_errors(both[0], truth, FILTER.target_rate_hz)
    assert report["switch_trials"] == 4
    assert report["switch_start_max_samples"] <= 3.0
    assert report["switch_end_max_samples"] <= 3.0


def test_reference_comparison_detects_a_shifted_contact_path(
    both: tuple[pd.DataFrame, pd.DataFrame],
) -> None:
    noisy, reference = both
    shifted = noisy.assign(eta_px=noisy["eta_px"] + 0.002, d_z=noisy["d_z"] + 0.003)
    report = compare_with_reference(shifted, reference)
    assert report["contact_mm_median"] == pytest.approx(2.0, abs=0.2)
    assert report["xi_position_mm_median"] > 2.5
    assert np.isfinite(report["xi_rotation_deg_median"])
