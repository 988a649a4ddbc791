"""Procedural bathroom sinks: a ring sweep of an analytic front-section profile.

Object frame O: metres, origin at the centre of the sink's footprint on the floor (underside
plane z = 0), z up, x to the person's right, the front at negative y (the person stands at
y < 0).

A profile curve (r, z) in the front section, r being the distance from the centre towards the
front (along -y), runs from the drain centre up the bowl, over the inner rim, across the deck,
over the front edge, down the outer wall and back along the underside to the axis. Every profile
point becomes a superellipse ring in plan, so the sink is one closed, outward-oriented genus-0
surface, and the plan angle theta [rad] together with the profile arc length v [m] parametrise
it exactly: a simulated demonstrator places paths on named parts of the sink through
:func:`sink_profile` and :func:`sink_surface_point`.

The front-edge fillet may change its radius along the sink (``SinkSpec.R_swing``): blunter on
one side of the front, sharper on the other. Its profile then depends on the plan angle, and v
is the arc length of the profile at the nominal radius ``R_edge``: a point keeps its fraction
of every part (the deck, the fillet, the wall) whatever the local radius.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import cumulative_trapezoid

from prosip.errors import ConfigError

__all__ = [
    "PART_NAMES",
    "SINK_A",
    "SINK_B",
    "SinkProfile",
    "SinkSpec",
    "make_sink",
    "ring_vertex_ids",
    "sink_profile",
    "sink_surface_point",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

PART_NAMES: tuple[str, ...] = (
    "bowl",
    "inner_rim",
    "deck",
    "front_edge",
    "outer_wall",
    "bottom_fillet",
    "underside",
)
"""The parts of a sink profile, in the order the profile runs through them."""

# The bowl's arc length has no closed form; this many samples make the tabulated length exact
# to well below a micrometre.
_ELLIPSE_TABLE_SIZE = 4097


@dataclass(frozen=True)
class SinkSpec:
    """Shape parameters of a procedural sink; all lengths in metres.

    Attributes:
        a: bowl semi-axis along x (half its width).
        b: bowl semi-axis along y (half its front-to-back size).
        B: outer half-size along y; the outer half-size along x is ``A = a + (B - b)``.
        D: bowl depth from the deck down to the drain centre.
        z_top: height of the flat deck above the underside.
        r_in: radius of the inner-rim fillet between bowl wall and deck.
        R_edge: radius of the front-edge fillet between deck and outer wall, at the front
            centre (its nominal radius).
        R_swing: how much that radius changes along the front: it runs from ``R_edge -
            R_swing`` at ``R_span`` to the left of the front centre to ``R_edge + R_swing`` at
            ``R_span`` to its right (a quarter sine), stays there along the sides and returns
            symmetrically along the back (see :meth:`edge_radius`).
        R_span: plan angle from the front centre over which the radius changes [rad].
        n_out: superellipse exponent of the outer plan (2 is an ellipse; larger is boxier).
        r_bottom: radius of the fillet between outer wall and underside.
        n_theta: number of plan angles per ring.
        fine_spacing: largest profile sample spacing on the fillets.
        coarse_spacing: largest profile sample spacing elsewhere.

    Raises:
        ConfigError: if the parts do not fit together (for example a deck of no width).
    """

    a: float
    b: float
    B: float
    D: float
    z_top: float
    r_in: float
    R_edge: float
    R_swing: float = 0.0
    R_span: float = np.deg2rad(40.0)
    n_out: float = 4.0
    r_bottom: float = 0.005
    n_theta: int = 640
    fine_spacing: float = 0.001
    coarse_spacing: float = 0.005

    def __post_init__(self) -> None:
        lengths = (
            self.a,
            self.b,
            self.B,
            self.D,
            self.z_top,
            self.r_in,
            self.R_edge,
            self.r_bottom,
            self.fine_spacing,
            self.coarse_spacing,
        )
        R_max = self.R_edge + abs(self.R_swing)
        checks = (
            (min(lengths) > 0.0, "every length must be positive"),
            (
                abs(self.R_swing) < self.R_edge,
                "the edge radius must stay positive: |R_swing| < R_edge",
            ),
            (0.0 < self.R_span <= 0.5 * np.pi, "R_span must lie in (0, pi/2]"),
            (self.r_in < self.D, "the bowl depth D must exceed the inner-rim radius r_in"),
            (self.z_top > self.D, "the drain must lie above the underside: z_top > D"),
            (
                self.b + self.r_in < self.B - R_max,
                "the deck must have a positive width: b + r_in < B - (R_edge + |R_swing|)",
            ),
            (
                self.z_top - R_max > self.r_bottom,
                "the outer wall must have a positive height: z_top - (R_edge + |R_swing|) > "
                "r_bottom",
            ),
            (self.n_out >= 2.0, "n_out must be >= 2 so that the plan stays convex"),
            (self.n_theta >= 8, "n_theta must be >= 8"),
        )
        for ok, message in checks:
            if not ok:
                raise ConfigError(f"invalid SinkSpec: {message}; got {self}")

    @property
    def A(self) -> float:
        """Outer half-size along x [m]."""
        return self.a + (self.B - self.b)

    @property
    def z_drain(self) -> float:
        """Height of the drain centre, the lowest point of the bowl [m]."""
        return self.z_top - self.D

    def edge_radius(self, theta: ArrayLike) -> FloatArray:
        """Radius of the front-edge fillet [m] at plan angles ``theta`` [rad] (any shape).

        With alpha the plan angle from the front centre (theta + pi/2, wrapped to (-pi, pi]),
        the radius is ``R_edge + R_swing sin(pi/2 clip(alpha / R_span, -1, 1))`` on the front
        half and its mirror image about the x axis on the back half, so that it is smooth all
        round: flat (zero slope) where it stops changing.
        """
        alpha = np.angle(np.exp(1j * (np.asarray(theta, dtype=float) + 0.5 * np.pi)))
        front = np.where(np.abs(alpha) <= 0.5 * np.pi, alpha, np.sign(alpha) * np.pi - alpha)
        swing = np.sin(0.5 * np.pi * np.clip(front / self.R_span, -1.0, 1.0))
        return np.asarray(self.R_edge + self.R_swing * swing, dtype=np.float64)


SINK_A = SinkSpec(
    a=0.20, b=0.15, B=0.225, D=0.13, z_top=0.18, r_in=0.012, R_edge=0.020, R_swing=0.007
)
"""Training sink: outer 0.55 x 0.45 m, bowl 0.40 x 0.30 m, 0.18 m high, bowl 0.13 m deep; its
front edge runs from a 13 mm radius (left of the front) to 27 mm (right of it)."""

SINK_B = SinkSpec(a=0.22, b=0.15, B=0.24, D=0.14, z_top=0.20, r_in=0.008, R_edge=0.025)
"""Test sink: outer 0.62 x 0.48 m, bowl 0.44 x 0.30 m, 0.20 m high, a constant 25 mm front
edge (blunter than most of the training sink's, in another sink) and an 8 mm inner rim,
sharper than any edge demonstrated."""


@dataclass(frozen=True, eq=False)
class SinkProfile:
    """The sampled front-section profile of a sink, the rows of the sink mesh's rings.

    Attributes:
        v: (M,) arc length along the profile from the drain centre [m]; strictly increasing,
            ``v[0] = 0``.
        r: (M,) distance from the plan centre towards the front [m]; 0 at both ends.
        z: (M,) height [m].
        n: (M,) superellipse exponent of the ring through each sample.
        parts: for every name in :data:`PART_NAMES`, its arc-length interval ``(v_start,
            v_end)`` [m]. The fillets (``inner_rim``, ``front_edge``, ``bottom_fillet``) start
            on the side nearer the drain: ``front_edge`` runs from the deck side to the wall
            side. Every interval end is also a sample of ``v``.
    """

    v: FloatArray
    r: FloatArray
    z: FloatArray
    n: FloatArray
    parts: Mapping[str, tuple[float, float]]

    @property
    def length(self) -> float:
        """Total arc length of the profile [m]."""
        return float(self.v[-1])


Scalar = float | FloatArray
"""A length that is one number for the whole profile, or one per point being evaluated."""


class _Curve(Protocol):
    """A profile piece in the (r, z) plane, parametrised by arc length."""

    @property
    def length(self) -> Scalar:
        """Arc length [m]."""
        ...

    def at(self, s: FloatArray) -> tuple[FloatArray, FloatArray]:
        """(r, z) [m] at arc lengths ``s`` in [0, length], each of the shape of ``s``."""
        ...


@dataclass(frozen=True)
class _Line:
    start: tuple[Scalar, Scalar]
    end: tuple[Scalar, Scalar]

    @property
    def length(self) -> Scalar:
        return np.hypot(self.end[0] - self.start[0], self.end[1] - self.start[1])

    def at(self, s: FloatArray) -> tuple[FloatArray, FloatArray]:
        t = s / self.length
        return (
            self.start[0] + t * (self.end[0] - self.start[0]),
            self.start[1] + t * (self.end[1] - self.start[1]),
        )


@dataclass(frozen=True)
class _Arc:
    """Circle arc from polar angle ``start_angle`` [rad] about ``centre``, turning clockwise."""

    centre: tuple[Scalar, Scalar]
    radius: Scalar
    start_angle: float
    sweep: float

    @property
    def length(self) -> Scalar:
        return self.radius * self.sweep

    def at(self, s: FloatArray) -> tuple[FloatArray, FloatArray]:
        angle = self.start_angle - s / self.radius
        return (
            self.centre[0] + self.radius * np.cos(angle),
            self.centre[1] + self.radius * np.sin(angle),
        )


class _QuarterEllipse:
    """Bowl wall r = b sin(phi), z = z_rim - d cos(phi), phi in [0, pi/2], by arc length.

    It leaves the drain horizontally and meets the inner rim vertically at (b, z_rim).
    """

    def __init__(self, semi_r: float, semi_z: float, z_rim: float) -> None:
        self._semi_r = semi_r
        self._semi_z = semi_z
        self._z_rim = z_rim
        self._phi = np.linspace(0.0, 0.5 * np.pi, _ELLIPSE_TABLE_SIZE)
        speed = np.hypot(semi_r * np.cos(self._phi), semi_z * np.sin(self._phi))
        self._s = cumulative_trapezoid(speed, x=self._phi, initial=0)

    @property
    def length(self) -> float:
        return float(self._s[-1])

    def at(self, s: FloatArray) -> tuple[FloatArray, FloatArray]:
        # The table only maps arc length to the angle: the point itself is on the exact ellipse.
        phi = np.interp(s, self._s, self._phi)
        return self._semi_r * np.sin(phi), self._z_rim - self._semi_z * np.cos(phi)


def _curves(spec: SinkSpec, R: Scalar) -> tuple[_Curve, ...]:
    """The profile's parts, in :data:`PART_NAMES` order, for a front-edge radius R [m]."""
    s = spec
    quarter = 0.5 * np.pi
    rim_z = s.z_top - s.r_in
    return (
        # The ellipse stops r_in below the deck so that the rim fillet meets it where it is
        # vertical; drain to deck is still exactly D.
        _QuarterEllipse(s.b, s.D - s.r_in, rim_z),
        _Arc((s.b + s.r_in, rim_z), s.r_in, np.pi, quarter),
        _Line((s.b + s.r_in, s.z_top), (s.B - R, s.z_top)),
        _Arc((s.B - R, s.z_top - R), R, quarter, quarter),
        _Line((s.B, s.z_top - R), (s.B, s.r_bottom)),
        _Arc((s.B - s.r_bottom, s.r_bottom), s.r_bottom, 0.0, quarter),
        _Line((s.B - s.r_bottom, 0.0), (0.0, 0.0)),
    )


_EDGE_PARTS = frozenset(PART_NAMES.index(name) for name in ("deck", "front_edge", "outer_wall"))
"""The parts whose shape depends on the front-edge radius."""


@dataclass(frozen=True, eq=False)
class _Profile:
    """The analytic profile at the nominal edge radius: its parts in order, their start arc
    lengths and sample spacings, and where a point lies at another radius."""

    spec: SinkSpec
    curves: tuple[_Curve, ...]
    spacings: tuple[float, ...]
    starts: FloatArray

    @property
    def length(self) -> float:
        return float(self.starts[-1] + self.curves[-1].length)

    def part_interval(self, name: str) -> tuple[float, float]:
        k = PART_NAMES.index(name)
        return float(self.starts[k]), float(self.starts[k] + self.curves[k].length)

    def at(self, v: FloatArray, theta: FloatArray) -> tuple[FloatArray, FloatArray]:
        """(r, z) [m] at profile arc lengths ``v`` in [0, length] and plan angles ``theta``
        [rad], broadcast against each other; on the parts next to the front edge a point keeps
        its fraction of the part at the local edge radius."""
        v, theta = np.broadcast_arrays(np.asarray(v, dtype=float), np.asarray(theta, dtype=float))
        part = np.clip(np.searchsorted(self.starts, v, side="right") - 1, 0, len(self.curves) - 1)
        radius = self.spec.edge_radius(theta)
        r = np.empty(v.shape)
        z = np.empty(v.shape)
        for k, nominal in enumerate(self.curves):
            mask = part == k
            s = v[mask] - self.starts[k]
            if k in _EDGE_PARTS and self.spec.R_swing != 0.0:
                local = _curves(self.spec, radius[mask])[k]
                r[mask], z[mask] = local.at(s / nominal.length * local.length)
            else:
                r[mask], z[mask] = nominal.at(s)
        return r, z


@lru_cache(maxsize=16)
def _profile(spec: SinkSpec) -> _Profile:
    curves = _curves(spec, spec.R_edge)
    spacings = tuple(
        spec.fine_spacing if isinstance(c, _Arc) else spec.coarse_spacing for c in curves
    )
    lengths = np.array([float(c.length) for c in curves])
    starts = np.concatenate([[0.0], np.cumsum(lengths[:-1])])
    return _Profile(spec, curves, spacings, starts)


def _exponent(spec: SinkSpec, deck: tuple[float, float], v: FloatArray) -> FloatArray:
    """Superellipse exponent (shape of ``v``): 2 up to the deck, n_out past it, smoothstep on it."""
    t = np.clip((v - deck[0]) / (deck[1] - deck[0]), 0.0, 1.0)
    return 2.0 + (spec.n_out - 2.0) * t * t * (3.0 - 2.0 * t)


def _sweep_points(
    spec: SinkSpec, theta: FloatArray, r: FloatArray, z: FloatArray, n: FloatArray
) -> FloatArray:
    """Ring points (..., 3) [m] at plan angles ``theta`` of the profile points (r, z), exponent n.

    All inputs broadcast against each other.
    """
    # Beyond the bowl the plan half-sizes grow by the same offset, so the edge fillets have the
    # same radius at the front and at the sides.
    half_x = np.where(r <= spec.b, r * (spec.a / spec.b), spec.a + (r - spec.b))
    half_y = r
    # rad = (|cos/X|^n + |sin/Y|^n)^(-1/n), rewritten so that the poles (X = Y = 0) give 0.
    cos, sin = np.cos(theta), np.sin(theta)
    norm = ((np.abs(cos) * half_y) ** n + (np.abs(sin) * half_x) ** n) ** (1.0 / n)
    numerator = np.broadcast_to(half_x * half_y, norm.shape)
    rad = np.divide(numerator, norm, out=np.zeros_like(norm), where=norm > 0.0)
    return np.stack(np.broadcast_arrays(rad * cos, rad * sin, z), axis=-1)


def sink_profile(spec: SinkSpec) -> SinkProfile:
    """The front-section profile samples of a sink, as used by :func:`make_sink`.

    Every part is sampled uniformly by arc length with ``spec.fine_spacing`` (fillets) or
    ``spec.coarse_spacing`` (bowl, deck, walls, underside) or finer, at every edge radius the
    sink has, including both its end points.

    Args:
        spec: the sink's shape.

    Returns:
        The profile arrays (r and z at the nominal edge radius) and the arc-length interval of
        every named part.
    """
    profile = _profile(spec)
    extremes = [_curves(spec, spec.R_edge + sign * spec.R_swing) for sign in (-1.0, 1.0)]
    pieces = []
    for k, (curve, spacing) in enumerate(zip(profile.curves, profile.spacings, strict=True)):
        longest = max(float(curves[k].length) for curves in extremes)
        count = max(1, math.ceil(longest / spacing - 1e-9))
        # Each part keeps its end points exactly; the shared start is taken from the previous part.
        s = np.linspace(0.0, float(curve.length), count + 1)[(k > 0) :]
        pieces.append(profile.starts[k] + s)
    v = np.concatenate(pieces)
    r, z = profile.at(v, np.full_like(v, -0.5 * np.pi))
    parts = {name: profile.part_interval(name) for name in PART_NAMES}
    # Rounding in v - start can leave r ~ 1e-17 at the poles, which lie exactly on the axis.
    r[[0, -1]] = 0.0
    return SinkProfile(v=v, r=r, z=z, n=_exponent(spec, parts["deck"], v), parts=parts)


def sink_surface_point(spec: SinkSpec, theta: ArrayLike, v: ArrayLike) -> FloatArray:
    """Exact analytic sink surface points.

    Args:
        spec: the sink's shape.
        theta: (n,) plan angles [rad] about the vertical axis, from +x towards +y; the front
            centre line is ``theta = -pi/2``. Broadcast against ``v``.
        v: (n,) profile arc lengths [m] in ``[0, sink_profile(spec).length]``.

    Returns:
        (n, 3) points in the object frame [m].

    Raises:
        ValueError: if some ``v`` lies outside the profile.
    """
    theta_arr, v_arr = np.broadcast_arrays(
        np.atleast_1d(np.asarray(theta, dtype=float)), np.atleast_1d(np.asarray(v, dtype=float))
    )
    theta_arr, v_arr = theta_arr.ravel(), v_arr.ravel()
    profile = _profile(spec)
    outside = (v_arr < 0.0) | (v_arr > profile.length)
    if np.any(outside):
        raise ValueError(
            f"profile arc length v={v_arr[outside][0]!r} at index {int(np.argmax(outside))} is "
            f"outside the profile [0, {profile.length:.6f}] m"
        )
    r, z = profile.at(v_arr, theta_arr)
    n = _exponent(spec, profile.part_interval("deck"), v_arr)
    return _sweep_points(spec, theta_arr, r, z, n)


def _sweep_faces(n_rings: int, n_theta: int) -> IntArray:
    """Triangles (F, 3) of a ring sweep closed by a fan at each pole.

    Vertex 0 is the first pole, then ``n_rings`` rings of ``n_theta`` vertices, then the last
    pole. Face normals point along dP/dv x dP/dtheta, which is outward because the profile goes
    clockwise around the solid's section in the (r, z) plane.
    """
    ring = 1 + np.arange(n_rings)[:, None] * n_theta + np.arange(n_theta)[None, :]
    nxt = np.roll(ring, -1, axis=1)
    here, there = ring[:-1], ring[1:]
    here_next, there_next = nxt[:-1], nxt[1:]
    quads = np.concatenate(
        [
            np.stack([here, there, there_next], axis=-1).reshape(-1, 3),
            np.stack([here, there_next, here_next], axis=-1).reshape(-1, 3),
        ]
    )
    first_pole = np.zeros(n_theta, dtype=np.int64)
    last_pole = np.full(n_theta, 1 + n_rings * n_theta, dtype=np.int64)
    first_fan = np.stack([first_pole, ring[0], nxt[0]], axis=-1)
    last_fan = np.stack([ring[-1], last_pole, nxt[-1]], axis=-1)
    return np.concatenate([first_fan, quads, last_fan]).astype(np.int64)


def make_sink(spec: SinkSpec) -> tuple[FloatArray, IntArray]:
    """A closed, watertight, outward-oriented genus-0 sink mesh.

    Vertex 0 is the drain centre, then one ring of ``spec.n_theta`` vertices (plan angles
    ``2 pi k / n_theta``) per interior profile sample of :func:`sink_profile`, in profile order,
    and last the underside centre. Every vertex lies exactly on :func:`sink_surface_point`.

    Args:
        spec: the sink's shape.

    Returns:
        vertices (V, 3) [m] in the object frame and faces (F, 3) vertex ids, F = 2 (M - 2)
        n_theta for M profile samples.
    """
    profile = sink_profile(spec)
    theta = 2.0 * np.pi * np.arange(spec.n_theta) / spec.n_theta
    inner = slice(1, -1)
    r, z = _profile(spec).at(profile.v[inner, None], theta[None, :])
    rings = _sweep_points(spec, theta[None, :], r, z, profile.n[inner, None]).reshape(-1, 3)
    poles = np.column_stack([np.zeros(2), np.zeros(2), profile.z[[0, -1]]])
    vertices = np.concatenate([poles[:1], rings, poles[1:]])
    return vertices, _sweep_faces(len(profile.v) - 2, spec.n_theta)


def ring_vertex_ids(spec: SinkSpec, v: float, theta: ArrayLike) -> IntArray:
    """Ids of the :func:`make_sink` vertices on the ring nearest to profile arc length ``v`` [m],
    at the plan angles nearest to ``theta`` (n,) [rad]."""
    samples = sink_profile(spec).v
    # The poles are single vertices, not rings: the nearest ring is an interior sample.
    ring = int(np.clip(np.argmin(np.abs(samples - v)), 1, len(samples) - 2))
    k = np.round(np.asarray(theta, dtype=float) * spec.n_theta / (2.0 * np.pi)).astype(np.int64)
    return 1 + (ring - 1) * spec.n_theta + np.mod(k, spec.n_theta)
