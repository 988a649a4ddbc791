"""One row of the validation table (``results/<ds>/report/validation.csv``) per simulated path,
with what falls short of the targets and by how much."""

from __future__ import annotations

from typing import Any

__all__ = ["TARGETS", "validation_row"]

TARGETS = {"contact_fraction": 0.95, "band_cleaned_fraction": 0.90}
"""Least fraction of the path in contact, and of the target band cleaned."""


def validation_row(metrics: dict[str, Any]) -> dict[str, Any]:
    """The table row of one validation file's metrics (as ``prosip simulate`` writes them).

    Columns: object, path, duration_s, contact_fraction, mean_force_n, max_force_n,
    mount_collisions, link_collisions (simulation steps with contact near the path),
    link_object_hits (checked instants with a link inside the object anywhere),
    tracking_err_mm (mean TCP error in the tool's x-y plane; along z the compliance lets the
    pad stop at the surface), tracking_err_max_mm, cleaned_area_m2, band_cleaned_fraction,
    realtime_factor, the trajectory's peak / limit of joint velocity, acceleration, torque
    and TCP speed (``*_ratio``, <= 1 within the limits), and ``shortfall``: every target
    missed, with the value, the target and the difference (empty when all are met).
    """
    ratios = metrics.get("limit_ratios") or {}
    row = {
        "object": metrics["object"],
        "path": metrics["path"],
        "duration_s": metrics["duration_s"],
        "contact_fraction": metrics["contact_fraction"],
        "mean_force_n": metrics["normal_force_mean_N"],
        "max_force_n": metrics["normal_force_max_N"],
        "mount_collisions": metrics["mount_collision_steps"],
        "link_collisions": metrics["link_collision_steps"],
        "link_object_hits": metrics["link_object_hit_samples"],
        "tracking_err_mm": metrics["tracking_lateral_mm_mean"],
        "tracking_err_max_mm": metrics["tracking_lateral_mm_max"],
        "cleaned_area_m2": metrics["cleaned_area_m2"],
        "band_cleaned_fraction": metrics["band_cleaned_fraction"],
        "realtime_factor": metrics["real_time_factor"],
        **{f"{name}_ratio": value for name, value in ratios.items()},
    }
    return {**row, "shortfall": "; ".join(_shortfalls(metrics, row, ratios))}


def _shortfalls(
    metrics: dict[str, Any], row: dict[str, Any], ratios: dict[str, float]
) -> list[str]:
    # a band of no faces has no cleaned fraction: that counts as missed, by the whole target
    missed = [
        f"{key} {row[key] or 0.0:.3f} < {target:.2f} (by {target - (row[key] or 0.0):.3f})"
        for key, target in TARGETS.items()
        if (row[key] or 0.0) < target
    ]
    missed += [
        f"{part} collisions in {metrics[f'{part}_collision_steps']} steps, first at "
        f"{metrics[f'{part}_collision_first_s']:.3f} s"
        for part in ("mount", "link")
        if metrics[f"{part}_collision_steps"] > 0
    ]
    if metrics["link_object_hit_samples"] > 0:
        missed.append(
            f"links {', '.join(metrics['link_object_hit_links'])} inside the object at "
            f"{metrics['link_object_hit_samples']} checked instants, first at "
            f"{metrics['link_object_hit_first_s']:.3f} s"
        )
    missed += [f"{name} {value:.3f} x its limit" for name, value in ratios.items() if value > 1.0]
    return missed
