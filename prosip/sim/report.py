"""One row of the validation table (``results/<ds>/report/validation.csv``) per simulated path,
with what falls short of the targets and by how much."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from prosip.sim.metrics import ValidationMetrics
from prosip.tables.metadata import MOSTLY_EXTRAPOLATED

__all__ = ["FORCE_LIMIT", "FORCE_TARGETS", "TARGETS", "validation_row"]

TARGETS = {
    "contact_fraction": 0.95,
    "band_cleaned_fraction": 0.90,
    "sponge_band_cleaned_fraction": 0.90,
}
"""Least fraction of the path in contact, and of the target band and the sponge-wide band
cleaned."""

FORCE_TARGETS = {
    "least_mean_force_n": 5.0,
    "person_force_rel": 0.20,
    "force_err_median_n": 1.0,
    "force_err_median_pct": 10.0,
    "touchdown_overshoot_pct": 30.0,
    "least_wiping_speed_mps": 0.1,
}
"""Where the trajectory asks for a force: the least mean normal force [N], how far from the
person's own force on the path it may be [-], the median force-tracking error (within one of
1 N or 10 %), the touchdown's overshoot [%], the least median wiping speed [m/s]; people press
10-27 N at 0.15-0.31 m/s (issue 23). No time above :data:`FORCE_LIMIT` is allowed in any run."""

FORCE_LIMIT = 60.0
"""[N] pressing harder counts against a wipe (robosuite's Wipe task), in any run."""


def validation_row(
    metrics: ValidationMetrics,
    object_name: str,
    path: str,
    limit_ratios: Mapping[str, float] | None = None,
    out_of_range: float | None = None,
    person_force: float | None = None,
    person_band: float | None = None,
) -> dict[str, Any]:
    """The table row of one simulated path.

    Args:
        metrics: what the simulation measured.
        object_name: the object's name; path: the path's name.
        limit_ratios: the trajectory's peak / limit by limit name (velocity, acceleration,
            torque, tcp_speed), if known.
        out_of_range: the motion's fraction outside its sub-models' training range, if known.
        person_force: the person's own mean normal force on the path [N] (the demo world's
            truth), if known.
        person_band: the fraction of the sponge-wide band the person's own sponge cleans on
            the path (the demo world's truth, by the same rule), if known.

    Returns:
        Columns: object, path, duration_s, contact_fraction, mean_force_n, max_force_n,
        path_force_mean_n (compared with the person's),
        mount_collisions, link_collisions (simulation steps with contact near the path),
        link_object_hits (checked instants with a link inside the object anywhere),
        stray_contact_steps (steps with the sponge touching the object outside its commanded
        face),
        tracking_err_mm (mean TCP error in the tool's x-y plane; along z the compliance lets
        the pad stop at the surface), tracking_err_max_mm, cleaned_area_m2,
        band_cleaned_fraction, sponge_band_cleaned_fraction, force_reference_mean_n,
        force_err_median_n, force_err_p95_n, force_err_median_pct, touchdown_overshoot_pct,
        above_60n_s, wiping_speed_mps (the fields of ``metrics`` of these names; the real-time
        factor, a measure of this machine rather than of the result, stays in the metrics
        file), person_force_mean_n (``person_force``),
        person_sponge_band_cleaned_fraction (``person_band``), the
        trajectory's peak / limit of each limit (``<limit>_ratio``, <= 1 within the limits),
        ``out_of_range``: the fraction of the path outside the training range of every
        sub-model the motion uses (NaN when the motion does not say, a baseline's), and
        ``shortfall``: every target missed, with the value, the target and the difference
        (empty when all are met); a motion mostly out of range
        (:data:`prosip.tables.metadata.MOSTLY_EXTRAPOLATED`) is one.
    """
    ratios = dict(limit_ratios or {})
    row = {
        "object": object_name,
        "path": path,
        "duration_s": metrics.duration_s,
        "contact_fraction": metrics.contact_fraction,
        "mean_force_n": metrics.mean_force_n,
        "max_force_n": metrics.max_force_n,
        "path_force_mean_n": metrics.path_force_mean_n,
        "mount_collisions": metrics.mount_collisions,
        "link_collisions": metrics.link_collisions,
        "link_object_hits": metrics.link_object_hits,
        "stray_contact_steps": metrics.stray_contact_steps,
        "tracking_err_mm": metrics.tracking_err_mm,
        "tracking_err_max_mm": metrics.tracking_err_max_mm,
        "cleaned_area_m2": metrics.cleaned_area_m2,
        "band_cleaned_fraction": metrics.band_cleaned_fraction,
        "sponge_band_cleaned_fraction": metrics.sponge_band_cleaned_fraction,
        "person_sponge_band_cleaned_fraction": person_band,
        "force_reference_mean_n": metrics.force_reference_mean_n,
        "person_force_mean_n": person_force,
        "force_err_median_n": metrics.force_err_median_n,
        "force_err_p95_n": metrics.force_err_p95_n,
        "force_err_median_pct": metrics.force_err_median_pct,
        "touchdown_overshoot_pct": metrics.touchdown_overshoot_pct,
        "above_60n_s": metrics.above_60n_s,
        "wiping_speed_mps": metrics.wiping_speed_mps,
        **{f"{name}_ratio": value for name, value in ratios.items()},
        "out_of_range": float("nan") if out_of_range is None else out_of_range,
    }
    missed = _shortfalls(metrics, row, ratios)
    if out_of_range is not None and out_of_range > MOSTLY_EXTRAPOLATED:
        missed.append(
            f"out_of_range {out_of_range:.3f} > {MOSTLY_EXTRAPOLATED:.2f}: the motion is mostly "
            "the model extrapolating beyond its training range"
        )
    return {**row, "shortfall": "; ".join(missed)}


def _shortfalls(
    metrics: ValidationMetrics, row: dict[str, Any], ratios: dict[str, float]
) -> list[str]:
    # a band of no faces has no cleaned fraction: that counts as missed, by the whole target
    missed = [
        f"{key} {row[key] or 0.0:.3f} < {target:.2f} (by {target - (row[key] or 0.0):.3f})"
        + _persons(row, key)
        for key, target in TARGETS.items()
        if (row[key] or 0.0) < target
    ]
    collisions = (
        ("mount", metrics.mount_collisions, metrics.mount_collision_first_s),
        ("link", metrics.link_collisions, metrics.link_collision_first_s),
    )
    missed += [
        f"{part} collisions in {steps} steps, first at {first:.3f} s"
        for part, steps, first in collisions
        if steps > 0
    ]
    if metrics.link_object_hits > 0:
        missed.append(
            f"links {', '.join(metrics.link_object_hit_links)} inside the object at "
            f"{metrics.link_object_hits} checked instants, first at "
            f"{metrics.link_object_hit_first_s:.3f} s"
        )
    if metrics.stray_contact_steps > 0:
        missed.append(
            f"the sponge touched the object outside its commanded face in "
            f"{metrics.stray_contact_steps} steps, first at {metrics.stray_contact_first_s:.3f} s"
        )
    missed += [f"{name} {value:.3f} x its limit" for name, value in ratios.items() if value > 1.0]
    if metrics.above_60n_s > 0:
        missed.append(f"above {FORCE_LIMIT:g} N for {metrics.above_60n_s:.3f} s")
    if metrics.force_reference_mean_n is not None:
        missed += _force_shortfalls(metrics, row["person_force_mean_n"])
    return missed


def _persons(row: dict[str, Any], key: str) -> str:
    """What the person's own sponge did on the path, beside a cleaned fraction missed."""
    person = row.get(f"person_{key}")
    return "" if person is None else f"; the person's own sponge {person:.3f}"


def _force_shortfalls(metrics: ValidationMetrics, person: float | None) -> list[str]:
    """What a force-controlled run missed of :data:`FORCE_TARGETS`."""
    goal = FORCE_TARGETS
    missed = []
    mean = metrics.mean_force_n or 0.0
    if mean < goal["least_mean_force_n"]:
        missed.append(f"mean_force_n {mean:.2f} < {goal['least_mean_force_n']:g} N")
    along = metrics.path_force_mean_n or 0.0
    if person is not None and abs(along - person) > goal["person_force_rel"] * person:
        missed.append(
            f"path_force_mean_n {along:.2f} is {100 * (along / person - 1):+.0f} % of the "
            f"person's {person:.2f} N (more than {100 * goal['person_force_rel']:.0f} %)"
        )
    median, pct = metrics.force_err_median_n, metrics.force_err_median_pct
    if median is None or pct is None:
        missed.append("the force was never tracked (no touch, or the command never rose)")
    elif median > goal["force_err_median_n"] and pct > goal["force_err_median_pct"]:
        missed.append(
            f"force_err_median_n {median:.2f} N ({pct:.1f} %) > {goal['force_err_median_n']:g} N "
            f"and {goal['force_err_median_pct']:g} %"
        )
    overshoot = metrics.touchdown_overshoot_pct or 0.0
    if overshoot > goal["touchdown_overshoot_pct"]:
        missed.append(
            f"touchdown_overshoot_pct {overshoot:.1f} > {goal['touchdown_overshoot_pct']:g}"
        )
    speed = metrics.wiping_speed_mps or 0.0
    if speed < goal["least_wiping_speed_mps"]:
        missed.append(f"wiping_speed_mps {speed:.3f} < {goal['least_wiping_speed_mps']:g}")
    return missed
