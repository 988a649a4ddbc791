"""The validation table's row: its columns, and every target missed spelled out."""

from __future__ import annotations

import numpy as np

from prosip.sim.report import validation_row
from tests.sim.examples import clean_metrics

RATIOS = {"velocity": 0.5, "acceleration": 1.2, "torque": 0.3, "tcp_speed": 1.0}


def test_the_row_has_the_table_columns_and_the_metrics_values() -> None:
    metrics = clean_metrics()
    row = validation_row(metrics, "sink", "edge", RATIOS)
    assert list(row) == [
        "object", "path", "duration_s", "contact_fraction", "mean_force_n", "max_force_n",
        "path_force_mean_n", "mount_collisions", "link_collisions", "link_object_hits",
        "stray_contact_steps",
        "tracking_err_mm", "tracking_err_max_mm", "cleaned_area_m2", "band_cleaned_fraction",
        "sponge_band_cleaned_fraction", "person_sponge_band_cleaned_fraction",
        "force_reference_mean_n", "person_force_mean_n",
        "force_err_median_n", "force_err_p95_n", "force_err_median_pct",
        "touchdown_overshoot_pct", "above_60n_s", "wiping_speed_mps", "velocity_ratio",
        "acceleration_ratio", "torque_ratio", "tcp_speed_ratio", "out_of_range", "shortfall",
    ]  # fmt: skip
    assert (row["object"], row["path"]) == ("sink", "edge")
    for column in [*list(row)[2:16], *list(row)[17:18], *list(row)[19:25]]:
        assert row[column] == getattr(metrics, column)
    assert row["person_force_mean_n"] is None and row["person_sponge_band_cleaned_fraction"] is None
    assert row["acceleration_ratio"] == 1.2


def test_a_run_that_meets_every_target_without_limit_ratios_has_no_shortfall() -> None:
    row = validation_row(clean_metrics(), "sink", "edge")
    assert row["shortfall"] == ""
    assert not any(column.endswith("_ratio") for column in row)


def test_every_target_missed_is_listed_with_its_value_and_first_time() -> None:
    metrics = clean_metrics(
        contact_fraction=0.9,
        band_cleaned_fraction=None,
        mount_collisions=500,
        mount_collision_first_s=2.384,
        link_collisions=2,
        link_collision_first_s=0.5,
        link_object_hits=102,
        link_object_hit_first_s=0.0,
        link_object_hit_links=["iiwa_link_3", "iiwa_link_4"],
        stray_contact_steps=40,
        stray_contact_first_s=3.25,
    )
    assert validation_row(metrics, "sink", "edge", RATIOS)["shortfall"] == (
        "contact_fraction 0.900 < 0.95 (by 0.050); "
        # a band of no faces counts as missed by the whole target
        "band_cleaned_fraction 0.000 < 0.90 (by 0.900); "
        "mount collisions in 500 steps, first at 2.384 s; "
        "link collisions in 2 steps, first at 0.500 s; "
        "links iiwa_link_3, iiwa_link_4 inside the object at 102 checked instants, first at "
        "0.000 s; "
        "the sponge touched the object outside its commanded face in 40 steps, first at 3.250 s; "
        "acceleration 1.200 x its limit"
    )


def test_a_motion_mostly_out_of_range_is_a_shortfall_in_words() -> None:
    inside = validation_row(clean_metrics(), "sink", "edge", out_of_range=0.5)
    outside = validation_row(clean_metrics(), "sink", "rim", out_of_range=0.8)
    assert inside["out_of_range"] == 0.5 and inside["shortfall"] == ""
    assert outside["shortfall"] == (
        "out_of_range 0.800 > 0.50: the motion is mostly the model extrapolating beyond its "
        "training range"
    )


def test_a_motion_that_says_nothing_of_its_range_has_no_fraction() -> None:
    row = validation_row(clean_metrics(), "sink", "edge")
    assert np.isnan(row["out_of_range"]) and row["shortfall"] == ""


def test_a_force_controlled_run_is_held_to_the_force_targets_and_the_person_s_force() -> None:
    clean = validation_row(clean_metrics(), "sink", "edge", person_force=12.5)
    assert clean["person_force_mean_n"] == 12.5 and clean["shortfall"] == ""
    missed = clean_metrics(
        mean_force_n=4.0,
        path_force_mean_n=4.5,
        force_err_median_n=1.5,
        force_err_median_pct=12.5,
        touchdown_overshoot_pct=40.0,
        above_60n_s=0.01,
        wiping_speed_mps=0.07,
    )
    assert validation_row(missed, "sink", "edge", person_force=12.5)["shortfall"] == (
        "above 60 N for 0.010 s; "
        "mean_force_n 4.00 < 5 N; "
        "path_force_mean_n 4.50 is -64 % of the person's 12.50 N (more than 20 %); "
        "force_err_median_n 1.50 N (12.5 %) > 1 N and 10 %; "
        "touchdown_overshoot_pct 40.0 > 30; "
        "wiping_speed_mps 0.070 < 0.1"
    )
    # within 1 N or within 10 % is tracked; a run without a force has no force target
    within = clean_metrics(force_err_median_n=1.5, force_err_median_pct=8.0)
    assert validation_row(within, "sink", "edge")["shortfall"] == ""
    unforced = clean_metrics(force_reference_mean_n=None, mean_force_n=1.3, wiping_speed_mps=0.02)
    assert validation_row(unforced, "sink", "edge")["shortfall"] == ""


def test_a_sponge_band_missed_is_set_beside_what_the_person_s_own_sponge_cleaned() -> None:
    metrics = clean_metrics(sponge_band_cleaned_fraction=0.5)
    row = validation_row(metrics, "sink", "edge", person_band=0.59)
    assert row["person_sponge_band_cleaned_fraction"] == 0.59
    assert row["shortfall"] == (
        "sponge_band_cleaned_fraction 0.500 < 0.90 (by 0.400); the person's own sponge 0.590"
    )
