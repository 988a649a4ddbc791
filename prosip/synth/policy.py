"""The simulated demonstrator's hidden cleaning policy.

The person places the sponge relative to the contact frame C as a function of the physical
geometry under it and the series: ``xi = pi(sharpness, phi; series) + per-trial variation``,
where the sharpness is the edge's curvature relative to the sponge (its maximum principal
curvature times the sponge's half-width: 1 when the edge's radius equals the half-width), not a
curvature normalised by the object. The person presses with a force (:func:`policy_force`:
about 20 N on a flat face, lighter the sharper the edge, as people do), and how deep the sponge
sinks follows from its foam and the surface under it (:mod:`prosip.synth.demonstrator`). The
sharper the edge, the further the sponge is pushed over the edge (along the direction of
maximum curvature, across the edge) and the more it is turned about the normal; crossing an
edge obliquely the person turns it further with the edge. The response keeps growing over every
sharpness an object here has (it flattens only slowly, :func:`edge_response`), so no constant
motion matches it. The sponge face stays tangent to the surface at the contact point (its tilt
over the edge is *where* on the edge the contact runs, chosen by the path), so the rotation in
C is about the normal only; an offset of the TCP along the edge, or anywhere on a flat patch,
would not be observable from the sponge's pose, so the person makes none.

This module is the ground truth of the demo world: only the synthesiser and the evaluation
against the truth use it, never the learning code.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "FORCE_RANGE",
    "SERIES",
    "SeriesStyle",
    "TrialVariation",
    "draw_variation",
    "edge_response",
    "edge_sharpness",
    "policy_force",
    "policy_xi",
]

FloatArray = NDArray[np.float64]


FORCE_RANGE = (5.0, 25.0)
"""The normal forces the person presses with [N]: people wiping with a tool press 10-27 N
(median) in public wiping demonstrations, lighter over edges."""

_FLAT_FORCE = 20.0  # [N] on a flat face


@dataclass(frozen=True)
class SeriesStyle:
    """How one series of demonstrations is performed.

    Attributes:
        name: series name (the folder of its trials).
        description: one line for ``dataset.yaml``.
        direction: +1 moves along +x of the sink (left to right seen by the person), -1 back.
        yaw: rotation of the sponge about the surface normal, relative to the path tangent
            [rad].
        arc: range of the contact's position across the front-edge fillet, as fractions of the
            fillet from the deck side (0) to the wall side (1).
    """

    name: str
    description: str
    direction: int
    yaw: float
    arc: tuple[float, float]


SERIES: tuple[SeriesStyle, ...] = (
    SeriesStyle(
        "front_edge_ltr", "front edge, left to right, sponge along the path", 1, 0.0, (0.05, 0.55)
    ),
    SeriesStyle(
        "front_edge_rtl", "front edge, right to left, sponge along the path", -1, 0.0, (0.05, 0.55)
    ),
    SeriesStyle(
        "front_edge_ltr_turned",
        "front edge, left to right, sponge turned 15 deg",
        1,
        np.deg2rad(15.0),
        (0.15, 0.7),
    ),
    SeriesStyle(
        "front_edge_rtl_turned",
        "front edge, right to left, sponge turned -15 deg",
        -1,
        np.deg2rad(-15.0),
        (0.15, 0.7),
    ),
)


@dataclass(frozen=True)
class TrialVariation:
    """Per-trial deviation from the series' policy: the latent spread ProSIP should learn.

    Attributes:
        force: factor on the pressing force.
        offset: extra offset across the path [m].
        yaw: extra rotation about the normal [rad].
        gain: factor on the curvature-dependent part.
    """

    force: float = 1.0
    offset: float = 0.0
    yaw: float = 0.0
    gain: float = 1.0


def draw_variation(rng: np.random.Generator) -> TrialVariation:
    """A random per-trial variation (about 8 % of the force, 0.6 mm, 1.5 deg, 10 %)."""
    return TrialVariation(
        force=float(rng.normal(1.0, 0.08)),
        offset=float(rng.normal(0.0, 0.0006)),
        yaw=float(rng.normal(0.0, np.deg2rad(1.5))),
        gain=float(rng.normal(1.0, 0.1)),
    )


def edge_sharpness(k_max: ArrayLike, half_width: float) -> FloatArray:
    """How sharp an edge feels under the sponge [-]: the maximum principal curvature k_max
    (n,) [1/m] times the sponge's half-width [m]; 0 on flat and concave patches."""
    return np.maximum(np.asarray(k_max, dtype=float), 0.0) * half_width


def edge_response(sharpness: ArrayLike) -> FloatArray:
    """How strongly the person reacts to an edge of this sharpness (n,): ``c / (1 + c / 4)``,
    0 on a flat patch, still growing by half its slope at c = 1.7 (a 13 mm edge under a 6 cm
    wide sponge is at c = 2.3)."""
    c = np.asarray(sharpness, dtype=float)
    return c / (1.0 + c / 4.0)


def policy_xi(
    sharpness: ArrayLike,
    across: ArrayLike,
    style: SeriesStyle,
    variation: TrialVariation | None = None,
) -> FloatArray:
    """The sponge pose in C the person chooses at each contact point.

    Args:
        sharpness: (n,) :func:`edge_sharpness` at the contact points.
        across: (n, 2) the maximum principal direction in C's x-y plane, unit, oriented to
            C's +y side: ``(cos phi, sin phi)`` up to the sign of the first entry, with phi the
            angle between the path tangent and that direction.
        style: the series.
        variation: the trial's deviation (none: the series' mean behaviour).

    Returns:
        (n, 6) xi = ``d_x, d_y, d_z`` [m] and ``q_x, q_y, q_z`` (unit quaternion, w >= 0), with
        ``d_z = 0``: how deep the face sinks follows from the force (:func:`policy_force`).
    """
    v = variation or TrialVariation()
    response = edge_response(sharpness)
    direction = np.asarray(across, dtype=float)
    # Crossing the edge obliquely (phi away from 90 deg) the person turns the sponge with it; on
    # a flat patch the principal directions are undefined, so obliqueness only counts on edges.
    oblique = direction[:, 0] ** 2 * np.minimum(response, 1.0)
    offset = response * (v.offset + v.gain * 0.003)
    yaw = style.yaw + v.yaw + v.gain * np.deg2rad(6.0) * response + np.deg2rad(10.0) * oblique
    xi = np.zeros((len(response), 6))
    xi[:, :2] = offset[:, None] * direction
    xi[:, 5] = np.sin(yaw / 2.0)
    return xi


def policy_force(sharpness: ArrayLike, variation: TrialVariation | None = None) -> FloatArray:
    """(n,) the normal force [N] the person presses with at each contact point: 20 N on a flat
    face, ``20 / (1 + 0.5 r)`` over an edge of response r (:func:`edge_response`: 11-12 N over
    the demo front edge), times the trial's force factor, within :data:`FORCE_RANGE`."""
    v = variation or TrialVariation()
    force = v.force * _FLAT_FORCE / (1.0 + 0.5 * edge_response(sharpness))
    return np.clip(force, *FORCE_RANGE)
