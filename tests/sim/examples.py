"""A hand-made :class:`ValidationMetrics` of a clean run, for the tests of the record and the
report (which need no simulation)."""

from __future__ import annotations

import dataclasses
from typing import Any

from prosip.sim.metrics import ValidationMetrics

__all__ = ["clean_metrics"]

_CLEAN = ValidationMetrics(
    duration_s=3.6,
    steps=1801,
    timestep_s=0.002,
    contact_fraction=1.0,
    contact_time_fraction=0.75,
    mean_force_n=11.8,
    max_force_n=16.2,
    path_force_mean_n=12.0,
    above_60n_s=0.0,
    wiping_speed_mps=0.16,
    force_reference_mean_n=12.1,
    force_err_median_n=0.56,
    force_err_p95_n=1.9,
    force_err_median_pct=4.6,
    force_err_p95_pct=16.2,
    touchdown_overshoot_pct=23.0,
    mount_collisions=0,
    mount_collision_first_s=None,
    link_collisions=0,
    link_collision_first_s=None,
    link_object_hits=0,
    link_object_hit_first_s=None,
    link_object_hit_links=[],
    link_object_checked_samples=181,
    tracking_err_mm=0.21,
    tracking_err_max_mm=0.36,
    tracking_mm_mean=0.5,
    tracking_mm_max=5.0,
    tracking_rotation_deg_mean=0.01,
    tracking_rotation_deg_max=0.05,
    stray_contact_steps=0,
    stray_contact_first_s=None,
    clean_samples=120000,
    cleaned_area_m2=0.0131,
    band_area_m2=0.0115,
    band_cleaned_fraction=1.0,
    sponge_band_area_m2=0.012,
    sponge_band_cleaned_fraction=0.95,
    torque_saturated_steps=0,
    joint_limit_steps=0,
    initial_pad_retraction_mm=0.0,
    mujoco_warnings={},
    prism_count=3468,
    degenerate_faces_skipped=0,
    compile_s=0.4,
    step_us=300.0,
    realtime_factor=3.3,
)


def clean_metrics(**changes: Any) -> ValidationMetrics:
    """The metrics of a clean run: all targets met, no collision; ``changes`` replace fields."""
    return dataclasses.replace(_CLEAN, **changes)
