"""The metrics of a validation run, and their JSON record.

:class:`ValidationMetrics` is what :func:`prosip.sim.validation.validate_trajectory` measures.
A field the validation table shows (:func:`prosip.sim.report.validation_row`) is named as its
column there, so that a run, its JSON record (``prosip simulate``) and the report use one name.
Every field is JSON-ready (float, int, list, dict, None where undefined):
:func:`record_from_metrics` and :func:`metrics_from_record` convert.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from prosip.errors import InputFormatError

__all__ = ["ValidationMetrics", "metrics_from_record", "record_from_metrics"]


@dataclass(frozen=True)
class ValidationMetrics:
    """What a simulated trajectory did to the object, and what the simulation cost.

    Attributes:
        duration_s: simulated time [s].
        steps: simulation steps.
        timestep_s: simulation timestep [s].
        contact_fraction: fraction of the path points that, at the step the pad's face passed
            nearest them, lay under it (within ``contact_radius`` of its plane) with the sponge
            in contact: a stretch passed lifted off is missed.
        contact_time_fraction: fraction of the steps with the sponge in contact.
        mean_force_n, max_force_n: mean and largest normal force of the sponge (along the
            contact normal, as its force sensor reads it) over the steps in contact [N]; None
            without contact.
        path_force_mean_n: the normal force at the step the pad's face passed nearest each
            path point, averaged over the points [N]: a mean over the path, as the person's
            force on a path is taken; the touchdown's ramp weighs in only where the pad
            passed points during it. None without contact.
        above_60n_s: time the normal force spent above 60 N [s] (robosuite's Wipe task
            penalises more).
        wiping_speed_mps: median speed of the pad's face over the steps in contact [m/s].
        force_reference_mean_n: mean of the normal force the trajectory asked for over the
            steps it asked for one [N]; None without a force (the impedance only).
        force_err_median_n, force_err_p95_n: median and 95th percentile of the distance of
            the normal force from the one asked for, over the steps the force was controlled
            and its command had reached the reference (the touchdown's ramp and the lift-off
            left out) [N]; None without.
        force_err_median_pct, force_err_p95_pct: the same relative to the reference [%].
        touchdown_overshoot_pct: how far the normal force rose above the reference at the
            touchdown (from the touch to 0.5 s after the command reached the reference),
            relative to it [%], 0 without overshoot; None without a force.
        mount_collisions, link_collisions: steps with the mounting plate, with another robot
            geom (not the sponge) touching the object's faces near the path.
        mount_collision_first_s, link_collision_first_s: time of the first such step [s];
            None without any.
        link_object_hits: checked instants with an arm link holding a vertex of the object,
            anywhere on it (:func:`prosip.sim.clearance.link_hits`).
        link_object_hit_first_s: time of the first such instant [s]; None without any.
        link_object_hit_links: names of the links that did, sorted.
        link_object_checked_samples: instants checked.
        stray_contact_steps: steps with a contact of the sponge more than ``stray_margin``
            outside the commanded pad's face (another part of the object, a neighbouring
            surface).
        stray_contact_first_s: time of the first such step [s]; None without any.
        tracking_err_mm, tracking_err_max_mm: mean and largest distance of the simulated from
            the commanded TCP in the commanded tool's x-y plane [mm] (along z the compliance
            lets the pad stop at the surface).
        tracking_mm_mean, tracking_mm_max: the same in 3-D [mm].
        tracking_rotation_deg_mean, tracking_rotation_deg_max: angle between the simulated
            and the commanded TCP orientation [deg].
        clean_samples: area-uniform samples of the simulated surface the cleaning is measured
            on (:func:`prosip.sim.cleaning.cleaning_samples`).
        cleaned_area_m2: the area the sponge cleaned: under its face, pressing [m^2].
        band_area_m2: the area of the target band, ``band_distance`` either side of the path
            between its ends [m^2].
        band_cleaned_fraction: cleaned fraction of the band's area; None for an empty band.
        sponge_band_area_m2, sponge_band_cleaned_fraction: the same for the band as wide as the
            sponge along the path (half its width either side).
        torque_saturated_steps: steps with an arm torque command beyond its joint's limit.
        joint_limit_steps: steps with a joint at or beyond its range (a trajectory the robot
            cannot follow).
        initial_pad_retraction_mm: how far the deepest foam column was pushed in at the start
            to leave an object it started inside [mm].
        mujoco_warnings: MuJoCo's warnings by name, with their counts; empty for a clean run.
        prism_count: prisms the object collided as (the faces near the path, coarsened).
        degenerate_faces_skipped: faces near the path too small to make a prism.
        compile_s: wall time to compile the scene [s].
        step_us: wall time per simulation step [us].
        realtime_factor: simulated time over wall time of the stepping loop; None when the
            loop took no measurable time.
    """

    duration_s: float
    steps: int
    timestep_s: float
    contact_fraction: float
    contact_time_fraction: float
    mean_force_n: float | None
    max_force_n: float | None
    path_force_mean_n: float | None
    above_60n_s: float
    wiping_speed_mps: float | None
    force_reference_mean_n: float | None
    force_err_median_n: float | None
    force_err_p95_n: float | None
    force_err_median_pct: float | None
    force_err_p95_pct: float | None
    touchdown_overshoot_pct: float | None
    mount_collisions: int
    mount_collision_first_s: float | None
    link_collisions: int
    link_collision_first_s: float | None
    link_object_hits: int
    link_object_hit_first_s: float | None
    link_object_hit_links: list[str]
    link_object_checked_samples: int
    stray_contact_steps: int
    stray_contact_first_s: float | None
    tracking_err_mm: float
    tracking_err_max_mm: float
    tracking_mm_mean: float
    tracking_mm_max: float
    tracking_rotation_deg_mean: float
    tracking_rotation_deg_max: float
    clean_samples: int
    cleaned_area_m2: float
    band_area_m2: float
    band_cleaned_fraction: float | None
    sponge_band_area_m2: float
    sponge_band_cleaned_fraction: float | None
    torque_saturated_steps: int
    joint_limit_steps: int
    initial_pad_retraction_mm: float
    mujoco_warnings: dict[str, int]
    prism_count: int
    degenerate_faces_skipped: int
    compile_s: float
    step_us: float
    realtime_factor: float | None


def record_from_metrics(metrics: ValidationMetrics) -> dict[str, Any]:
    """The metrics as a JSON object: one key per field, in field order."""
    return dataclasses.asdict(metrics)


def metrics_from_record(
    record: Mapping[str, Any], source: str | Path | None = None
) -> ValidationMetrics:
    """The metrics of a JSON object as :func:`record_from_metrics` writes it.

    Args:
        record: one key per field of :class:`ValidationMetrics`.
        source: the file the record was read from, for the error message.

    Raises:
        InputFormatError: a field is missing or a key is not a field; names them all.
    """
    names = [field.name for field in dataclasses.fields(ValidationMetrics)]
    missing = [name for name in names if name not in record]
    unknown = [key for key in record if key not in names]
    if missing or unknown:
        faults = [f"missing {', '.join(missing)}"] if missing else []
        faults += [f"unknown {', '.join(map(str, unknown))}"] if unknown else []
        raise InputFormatError(
            f"validation metrics: {'; '.join(faults)} (expected the keys {', '.join(names)})",
            path=source,
        )
    return ValidationMetrics(**record)
