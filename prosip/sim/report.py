"""One row of the validation table (``results/<ds>/report/validation.csv``) per simulated path,
with what falls short of the targets and by how much."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from prosip.sim.metrics import ValidationMetrics
from prosip.tables.metadata import MOSTLY_EXTRAPOLATED

__all__ = ["TARGETS", "validation_row"]

TARGETS = {"contact_fraction": 0.95, "band_cleaned_fraction": 0.90}
"""Least fraction of the path in contact, and of the target band cleaned."""


def validation_row(
    metrics: ValidationMetrics,
    object_name: str,
    path: str,
    limit_ratios: Mapping[str, float] | None = None,
    out_of_range: float | None = None,
) -> dict[str, Any]:
    """The table row of one simulated path.

    Args:
        metrics: what the simulation measured.
        object_name: the object's name; path: the path's name.
        limit_ratios: the trajectory's peak / limit by limit name (velocity, acceleration,
            torque, tcp_speed), if known.

    Returns:
        Columns: object, path, duration_s, contact_fraction, mean_force_n, max_force_n,
        mount_collisions, link_collisions (simulation steps with contact near the path),
        link_object_hits (checked instants with a link inside the object anywhere),
        stray_contact_steps (steps with the sponge touching the object outside its commanded
        face),
        tracking_err_mm (mean TCP error in the tool's x-y plane; along z the compliance lets
        the pad stop at the surface), tracking_err_max_mm, cleaned_area_m2,
        band_cleaned_fraction, sponge_band_cleaned_fraction (the fields of ``metrics`` of these
        names; the real-time factor, a measure of this machine rather than of the result, stays
        in the metrics file), the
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
        "mount_collisions": metrics.mount_collisions,
        "link_collisions": metrics.link_collisions,
        "link_object_hits": metrics.link_object_hits,
        "stray_contact_steps": metrics.stray_contact_steps,
        "tracking_err_mm": metrics.tracking_err_mm,
        "tracking_err_max_mm": metrics.tracking_err_max_mm,
        "cleaned_area_m2": metrics.cleaned_area_m2,
        "band_cleaned_fraction": metrics.band_cleaned_fraction,
        "sponge_band_cleaned_fraction": metrics.sponge_band_cleaned_fraction,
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
    return missed
