"""Procedural demonstration objects: parametric bathroom sinks and a blobby rabbit.

Object frame O: metres, origin at the centre of the object's footprint on the floor (underside
plane z = 0), z up, x to the person's right, the front of a sink at negative y (the person
stands at y < 0).

A sink is a *ring sweep*. A profile curve (r, z) in the front section, r being the distance
from the centre towards the front (along -y), runs from the drain centre up the bowl, over the
inner rim, across the deck, over the front edge, down the outer wall and back along the
underside to the axis. Every profile point becomes a superellipse ring in plan, so the sink is
one closed, outward-oriented genus-0 surface, and the plan angle theta [rad] together with the
profile arc length v [m] parametrise it exactly: a simulated demonstrator places paths on named
parts of the sink through :func:`sink_profile` and :func:`sink_surface_point`.

The rabbit is a smooth union of ellipsoids, meshed by marching cubes and projected back onto
the exact iso-surface.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache, reduce
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import sparse
from scipy.integrate import cumulative_trapezoid
from skimage.measure import marching_cubes

from prosip.errors import ConfigError

__all__ = [
    "PART_NAMES",
    "SINK_A",
    "SINK_B",
    "SinkProfile",
    "SinkSpec",
    "make_rabbit",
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
        R_edge: radius of the front-edge fillet between deck and outer wall.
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
        checks = (
            (min(lengths) > 0.0, "every length must be positive"),
            (self.r_in < self.D, "the bowl depth D must exceed the inner-rim radius r_in"),
            (self.z_top > self.D, "the drain must lie above the underside: z_top > D"),
            (
                self.b + self.r_in < self.B - self.R_edge,
                "the deck must have a positive width: b + r_in < B - R_edge",
            ),
            (
                self.z_top - self.R_edge > self.r_bottom,
                "the outer wall must have a positive height: z_top - R_edge > r_bottom",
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


SINK_A = SinkSpec(a=0.20, b=0.15, B=0.225, D=0.13, z_top=0.18, r_in=0.012, R_edge=0.020)
"""Training sink: outer 0.55 x 0.45 m, bowl 0.40 x 0.30 m, 0.18 m high, bowl 0.13 m deep."""

SINK_B = SinkSpec(a=0.22, b=0.15, B=0.24, D=0.14, z_top=0.20, r_in=0.018, R_edge=0.012)
"""Test sink: outer 0.62 x 0.48 m, bowl 0.44 x 0.30 m, 0.20 m high, a sharper front edge."""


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


class _Curve(Protocol):
    """A profile piece in the (r, z) plane, parametrised by arc length."""

    @property
    def length(self) -> float:
        """Arc length [m]."""
        ...

    def at(self, s: FloatArray) -> tuple[FloatArray, FloatArray]:
        """(r, z) [m] at arc lengths ``s`` in [0, length], each of the shape of ``s``."""
        ...


@dataclass(frozen=True)
class _Line:
    start: tuple[float, float]
    end: tuple[float, float]

    @property
    def length(self) -> float:
        return math.dist(self.start, self.end)

    def at(self, s: FloatArray) -> tuple[FloatArray, FloatArray]:
        t = s / self.length
        return (
            self.start[0] + t * (self.end[0] - self.start[0]),
            self.start[1] + t * (self.end[1] - self.start[1]),
        )


@dataclass(frozen=True)
class _Arc:
    """Circle arc from polar angle ``start_angle`` [rad] about ``centre``, turning clockwise."""

    centre: tuple[float, float]
    radius: float
    start_angle: float
    sweep: float

    @property
    def length(self) -> float:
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


@dataclass(frozen=True, eq=False)
class _Profile:
    """The analytic profile: its parts in order, their start arc lengths and sample spacings."""

    curves: tuple[_Curve, ...]
    spacings: tuple[float, ...]
    starts: FloatArray

    @property
    def length(self) -> float:
        return float(self.starts[-1] + self.curves[-1].length)

    def part_interval(self, name: str) -> tuple[float, float]:
        k = PART_NAMES.index(name)
        return float(self.starts[k]), float(self.starts[k] + self.curves[k].length)

    def at(self, v: FloatArray) -> tuple[FloatArray, FloatArray]:
        """(r, z) [m] at profile arc lengths ``v`` (n,) in [0, length]."""
        part = np.clip(np.searchsorted(self.starts, v, side="right") - 1, 0, len(self.curves) - 1)
        r = np.empty_like(v)
        z = np.empty_like(v)
        for k, curve in enumerate(self.curves):
            mask = part == k
            r[mask], z[mask] = curve.at(v[mask] - self.starts[k])
        return r, z


@lru_cache(maxsize=16)
def _profile(spec: SinkSpec) -> _Profile:
    s = spec
    quarter = 0.5 * np.pi
    rim_z = s.z_top - s.r_in
    curves: tuple[_Curve, ...] = (
        # The ellipse stops r_in below the deck so that the rim fillet meets it where it is
        # vertical; drain to deck is still exactly D.
        _QuarterEllipse(s.b, s.D - s.r_in, rim_z),
        _Arc((s.b + s.r_in, rim_z), s.r_in, np.pi, quarter),
        _Line((s.b + s.r_in, s.z_top), (s.B - s.R_edge, s.z_top)),
        _Arc((s.B - s.R_edge, s.z_top - s.R_edge), s.R_edge, quarter, quarter),
        _Line((s.B, s.z_top - s.R_edge), (s.B, s.r_bottom)),
        _Arc((s.B - s.r_bottom, s.r_bottom), s.r_bottom, 0.0, quarter),
        _Line((s.B - s.r_bottom, 0.0), (0.0, 0.0)),
    )
    spacings = tuple(s.fine_spacing if isinstance(c, _Arc) else s.coarse_spacing for c in curves)
    lengths = np.array([c.length for c in curves])
    starts = np.concatenate([[0.0], np.cumsum(lengths[:-1])])
    return _Profile(curves, spacings, starts)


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
    ``spec.coarse_spacing`` (bowl, deck, walls, underside) or finer, including both its end
    points.

    Args:
        spec: the sink's shape.

    Returns:
        The profile arrays and the arc-length interval of every named part.
    """
    profile = _profile(spec)
    pieces = []
    for k, (curve, spacing) in enumerate(zip(profile.curves, profile.spacings, strict=True)):
        count = max(1, math.ceil(curve.length / spacing - 1e-9))
        # Each part keeps its end points exactly; the shared start is taken from the previous part.
        s = np.linspace(0.0, curve.length, count + 1)[(k > 0) :]
        pieces.append(profile.starts[k] + s)
    v = np.concatenate(pieces)
    r, z = profile.at(v)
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
    r, z = profile.at(v_arr)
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
    rings = _sweep_points(
        spec,
        theta[None, :],
        profile.r[inner, None],
        profile.z[inner, None],
        profile.n[inner, None],
    ).reshape(-1, 3)
    poles = np.column_stack([np.zeros(2), np.zeros(2), profile.z[[0, -1]]])
    vertices = np.concatenate([poles[:1], rings, poles[1:]])
    return vertices, _sweep_faces(len(profile.v) - 2, spec.n_theta)


def ring_vertex_ids(spec: SinkSpec, v: float, theta: ArrayLike) -> IntArray:
    """Ids of the :func:`make_sink` vertices on the ring nearest to profile arc length ``v`` [m],
    at the plan angles nearest to ``theta`` (n,) [rad]."""
    ring = int(
        np.clip(np.argmin(np.abs(sink_profile(spec).v - v)), 1, len(sink_profile(spec).v) - 2)
    )
    k = np.round(np.asarray(theta, dtype=float) * spec.n_theta / (2.0 * np.pi)).astype(np.int64)
    return 1 + (ring - 1) * spec.n_theta + np.mod(k, spec.n_theta)


@dataclass(frozen=True)
class _Blob:
    """An ellipsoid of the rabbit in the nominal rabbit frame [m].

    Its local z axis is first pitched about +y by ``pitch`` [rad] (positive leans it towards
    -x, backwards), then rolled about +x by ``roll`` [rad] (negative tilts it towards +y).
    """

    centre: tuple[float, float, float]
    semi_axes: tuple[float, float, float]
    pitch: float = 0.0
    roll: float = 0.0

    def rotation(self) -> FloatArray:
        """(3, 3) rotation from the blob's local axes to the rabbit frame."""
        cp, sp = math.cos(self.pitch), math.sin(self.pitch)
        cr, sr = math.cos(self.roll), math.sin(self.roll)
        about_y = np.array([[cp, 0.0, -sp], [0.0, 1.0, 0.0], [sp, 0.0, cp]])
        about_x = np.array([[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]])
        return about_x @ about_y

    def half_extent(self) -> FloatArray:
        """(3,) half-sizes [m] of the blob's axis-aligned bounding box."""
        return np.linalg.norm(self.rotation() * np.asarray(self.semi_axes), axis=1)

    def mirrored(self) -> _Blob:
        """The same blob reflected in the rabbit's sagittal plane y = 0."""
        x, y, z = self.centre
        return _Blob((x, -y, z), self.semi_axes, self.pitch, -self.roll)

    def distance(self, points: FloatArray) -> FloatArray:
        """Approximate signed distance (n,) [m] of points (n, 3) [m], negative inside.

        The bound k0 (k0 - 1) / k1 of Quilez is exact on the surface and along the axes and
        smooth near the surface, which is all that meshing and Newton projection need.
        """
        local = (points - np.asarray(self.centre)) @ self.rotation()
        semi = np.asarray(self.semi_axes)
        k0 = np.sqrt(np.einsum("ij,ij->i", local / semi, local / semi))
        k1 = np.sqrt(np.einsum("ij,ij->i", local / semi**2, local / semi**2))
        # At the centre k0 / k1 is 0 / 0 (its limits lie between the semi-axes): the true
        # distance there, -min(semi), keeps the sign right.
        ratio = np.divide(k0, k1, out=np.full_like(k0, semi.min()), where=k1 > 0.0)
        return ratio * (k0 - 1.0)


class _Field(Protocol):
    """An implicit function: values (n,) [m] at points (n, 3) [m], negative inside."""

    def __call__(self, points: FloatArray, /) -> FloatArray: ...


# The nominal rabbit (x forward, head at +x) is about 0.26 m long; make_rabbit scales it.
_RABBIT_BLEND = 0.012
_RABBIT_FLOOR = 0.008
_RABBIT_FLOOR_BLEND = 0.004
_EAR_HALF_LENGTH = 0.05
# Coarse-grid factor of the narrow-band sampling, and the band half-width in coarse cells: the
# field changes by about its distance, so trilinear values off by less than a coarse cell
# diagonal (sqrt 3 cells) still have the right sign outside the band.
_COARSE_FACTOR = 3
_BAND_CELLS = 2.5


def _rabbit_blobs(rng: np.random.Generator) -> list[_Blob]:
    """The rabbit's ellipsoids; head size, ear length, lean and spread drawn from ``rng``."""
    head = rng.uniform(0.92, 1.08)
    ear_half = _EAR_HALF_LENGTH * rng.uniform(0.85, 1.15)
    lean, spread = rng.uniform(0.15, 0.35), rng.uniform(0.12, 0.30)
    ear_shape = _Blob((0.0, 0.0, 0.0), (0.013, 0.007, ear_half), pitch=lean, roll=-spread)
    # The ear grows from a base inside the top of the head whatever its lean and spread.
    base = np.array([0.07, 0.018, 0.135 + 0.035 * head])
    centre = base + 0.85 * ear_half * ear_shape.rotation()[:, 2]
    paired = [
        _Blob((centre[0], centre[1], centre[2]), ear_shape.semi_axes, lean, -spread),
        _Blob((-0.035, 0.035, 0.055), (0.055, 0.035, 0.05)),  # haunch
        _Blob((0.06, 0.026, 0.02), (0.032, 0.014, 0.02)),  # front paw
        _Blob((-0.01, 0.052, 0.016), (0.06, 0.02, 0.016)),  # hind foot
    ]
    single = [
        _Blob((0.0, 0.0, 0.075), (0.085, 0.062, 0.068)),  # body
        _Blob((0.085, 0.0, 0.135), (0.05 * head, 0.04 * head, 0.042 * head)),  # head
        _Blob((0.085 + 0.04 * head, 0.0, 0.128), (0.02, 0.022, 0.02)),  # snout
        _Blob((-0.095, 0.0, 0.085), (0.022, 0.022, 0.022)),  # tail
    ]
    return single + paired + [blob.mirrored() for blob in paired]


def _smooth_min(a: FloatArray, b: FloatArray, k: float) -> FloatArray:
    """Polynomial smooth minimum (C1) of two fields, blending over a width ``k`` [m]."""
    h = np.maximum(k - np.abs(a - b), 0.0) / k
    return np.minimum(a, b) - 0.25 * k * h * h


def _rabbit_field(points: FloatArray, blobs: list[_Blob]) -> FloatArray:
    """Implicit function (n,) [m] of the nominal rabbit at points (n, 3) [m], negative inside."""
    distances = (blob.distance(points) for blob in blobs)
    union = reduce(lambda f, g: _smooth_min(f, g, _RABBIT_BLEND), distances)
    # Intersecting with the half-space above a floor plane gives flat soles to stand on.
    return -_smooth_min(-union, points[:, 2] - _RABBIT_FLOOR, _RABBIT_FLOOR_BLEND)


def _sample_grid(field: _Field, origin: FloatArray, shape: IntArray, spacing: float) -> FloatArray:
    """Field values of the grid ``origin + spacing * index`` with the given (3,) shape."""
    index = np.indices(tuple(shape)).reshape(3, -1).T
    return field(origin + spacing * index).reshape(tuple(shape))


def _linear_upsampling(n_fine: int, n_coarse: int, factor: int) -> FloatArray:
    """(n_fine, n_coarse) weights of linear interpolation from every ``factor``-th sample."""
    t = np.arange(n_fine) / factor
    left = np.minimum(np.floor(t).astype(np.int64), n_coarse - 2)
    weight = t - left
    rows = np.arange(n_fine)
    matrix = np.zeros((n_fine, n_coarse))
    matrix[rows, left] = 1.0 - weight
    matrix[rows, left + 1] = weight
    return matrix


def _sample_narrow_band(
    field: _Field, origin: FloatArray, shape: IntArray, voxel: float
) -> FloatArray:
    """Field values on a grid of the given (3,) shape, exact only within a band of the surface.

    A coarse grid is interpolated everywhere, and only the cells near the surface are evaluated
    again: marching cubes needs exact values there and just the sign elsewhere.
    """
    coarse_shape = (shape - 1) // _COARSE_FACTOR + 2
    coarse = _sample_grid(field, origin, coarse_shape, _COARSE_FACTOR * voxel)
    weights = [
        _linear_upsampling(int(n), int(m), _COARSE_FACTOR)
        for n, m in zip(shape, coarse_shape, strict=True)
    ]
    volume: FloatArray = np.einsum("ai,bj,ck,ijk->abc", *weights, coarse, optimize=True)
    near = np.abs(volume) < _BAND_CELLS * _COARSE_FACTOR * voxel
    volume[near] = field(origin + voxel * np.argwhere(near))
    return volume


def _neighbour_mean(vertices: FloatArray, faces: IntArray) -> FloatArray:
    """(V, 3) mean of each vertex's edge neighbours (one uniform Laplacian smoothing step)."""
    edges = faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
    edges = np.concatenate([edges, edges[:, ::-1]])
    adjacency = sparse.csr_matrix(
        (np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(len(vertices), len(vertices))
    )
    # Every interior edge appears twice (once per side); binarise before averaging.
    adjacency.data[:] = 1.0
    degree = np.asarray(adjacency.sum(axis=1)).ravel()
    return np.asarray(adjacency @ vertices) / degree[:, None]


def _project_to_zero(points: FloatArray, field: _Field, step: float) -> FloatArray:
    """Three Newton steps from points (n, 3) [m] along the field gradient onto its zero set.

    The gradient is a forward difference of ``step`` [m]: its small error only slows the
    convergence, the fixed point stays exactly on the zero set.
    """
    offsets = step * np.eye(3)
    for _ in range(3):
        value = field(points)
        grad = np.column_stack([(field(points + e) - value) / step for e in offsets])
        points = points - (value / np.einsum("ij,ij->i", grad, grad))[:, None] * grad
    return points


def make_rabbit(
    seed: int = 0, length: float = 0.27, voxel: float = 0.002
) -> tuple[FloatArray, IntArray]:
    """A smooth blobby rabbit: body, haunches, head, snout, two ears, a tail and four feet.

    Meshed by marching cubes, then every vertex is projected onto the exact iso-surface, so the
    surface is smooth rather than terraced. Head towards +x, flat soles on z = 0.

    Args:
        seed: draws head size, ear length, lean and spread; the same seed gives the same mesh.
        length: nose-to-tail length [m].
        voxel: marching-cubes cell size [m]; the face count grows as (length / voxel)^2.

    Returns:
        vertices (V, 3) [m] and faces (F, 3) of a closed, outward-oriented single-component
        mesh.
    """
    blobs = _rabbit_blobs(np.random.default_rng(seed))
    centres = np.array([blob.centre for blob in blobs])
    reach = np.array([blob.half_extent() for blob in blobs])
    low, high = (centres - reach).min(axis=0), (centres + reach).max(axis=0)
    scale = length / (high[0] - low[0])

    def field(points: FloatArray) -> FloatArray:
        return scale * _rabbit_field(points / scale, blobs)

    # The smooth union reaches at most a quarter of the blend width beyond the blobs.
    margin = _RABBIT_BLEND * scale + 2.0 * voxel
    origin = low * scale - margin
    origin[2] = _RABBIT_FLOOR * scale - 2.0 * voxel
    shape = np.ceil((high * scale + margin - origin) / voxel).astype(np.int64) + 1
    volume = _sample_narrow_band(field, origin, shape, voxel)
    verts, faces, _, _ = marching_cubes(  # type: ignore[no-untyped-call]
        volume, 0.0, spacing=(voxel, voxel, voxel), allow_degenerate=False
    )
    faces = faces.astype(np.int64)
    # Marching cubes leaves slivers where the surface passes near grid points; one smoothing
    # step evens them out before the projection puts every vertex back on the surface.
    relaxed = _neighbour_mean(origin + verts, faces)
    vertices = _project_to_zero(relaxed, field, step=1e-3 * voxel)
    vertices[:, 2] -= vertices[:, 2].min()
    return vertices, faces
