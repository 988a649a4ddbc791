"""The demo world's new surface paths (cf. paper Fig. 6): picked vertices on the edges of the
sinks and the rabbit, and the front edge transferred onto the twisted sinks by vertex ids."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from prosip.synth.sink import SinkSpec, ring_vertex_ids, sink_profile, sink_surface_point

__all__ = ["DEMO_PATHS", "DemoPath", "crossing_picks", "demo_paths", "edge_picks", "ridge_picks"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class DemoPath:
    """One path file of the demo world.

    Attributes:
        object, name: where it goes: ``paths/<object>/<name>.yaml``.
        series: the style its truth is cleaned in.
        description: one line.
        vertices: picked vertex ids, or None for a transferred path (and in
            :data:`DEMO_PATHS`, before the objects exist).
        transfer: (object, name) of the path it is transferred from, or None.
    """

    object: str
    name: str
    series: str
    description: str
    vertices: tuple[int, ...] | None = None
    transfer: tuple[str, str] | None = None

    @property
    def key(self) -> tuple[str, str]:
        """(object, name)."""
        return self.object, self.name


def edge_picks(
    spec: SinkSpec, part: str, fraction: float, degrees: tuple[float, float], step: float = 0.04
) -> tuple[int, ...]:
    """Vertices of a sink mesh along one of its fillets, about ``step`` [m] apart.

    Args:
        spec: the sink (its mesh is ``make_sink(spec)``).
        part: a fillet of :func:`sink_profile` (``front_edge``, ``inner_rim``).
        fraction: position across the fillet, from its deck-side start (0) to its end (1);
            the picks lie on the ring of vertices nearest to it.
        degrees: plan angles [deg] of the first and last pick (the front centre is 270).
    """
    v0, v1 = sink_profile(spec).parts[part]
    v = v0 + fraction * (v1 - v0)
    dense = np.deg2rad(np.linspace(*degrees, 400))
    points = sink_surface_point(spec, dense, np.full_like(dense, v))
    length = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
    count = max(2, int(np.round(length[-1] / step)) + 1)
    theta = np.interp(np.linspace(0.0, length[-1], count), length, dense)
    return tuple(int(i) for i in ring_vertex_ids(spec, v, theta))


def crossing_picks(spec: SinkSpec, degrees: tuple[float, float]) -> tuple[int, ...]:
    """Vertices of a path from the deck, down over the front edge obliquely, onto the outer
    wall: a deck vertex at plan angle ``degrees[0]`` and a wall vertex at ``degrees[1]``."""
    parts = sink_profile(spec).parts
    deck, wall = parts["deck"], parts["outer_wall"]
    on_deck = deck[0] + 0.85 * (deck[1] - deck[0])
    on_wall = wall[0] + 0.1 * (wall[1] - wall[0])
    start = ring_vertex_ids(spec, on_deck, np.deg2rad([degrees[0]]))
    end = ring_vertex_ids(spec, on_wall, np.deg2rad([degrees[1]]))
    return int(start[0]), int(end[0])


def ridge_picks(vertices: FloatArray, x_range: tuple[float, float], count: int) -> tuple[int, ...]:
    """Vertices along the top of an object's y = 0 section (a rabbit's back), from x_range[0]."""
    near_plane = np.abs(vertices[:, 1]) < 0.004
    xs = np.linspace(*x_range, count)
    picks = []
    for x in xs:
        candidates = np.flatnonzero(near_plane & (np.abs(vertices[:, 0] - x) < 0.004))
        picks.append(int(candidates[np.argmax(vertices[candidates, 2])]))
    return tuple(picks)


_LTR, _RTL = "front_edge_ltr", "front_edge_rtl"
_FRONT = (235.0, 305.0)

DEMO_PATHS: tuple[DemoPath, ...] = (
    DemoPath("sink_a", "front_edge_ltr", _LTR, "training edge, left to right"),
    DemoPath("sink_a", "front_edge_rtl", _RTL, "training edge, right to left"),
    DemoPath("sink_a", "inner_rim", _LTR, "inner bowl edge at the front, left to right"),
    DemoPath("sink_a", "side_corner", _LTR, "left side edge round the front-left corner"),
    DemoPath("sink_b", "front_edge_ltr", _LTR, "front edge of the second sink, left to right"),
    DemoPath(
        "sink_b", "crossing", _LTR, "from the deck over the front edge, obliquely, down the wall"
    ),
    DemoPath(
        "sink_b", "inner_rim", _LTR, "inner bowl edge at the front, sharper than any demonstrated"
    ),
    DemoPath(
        "sink_a_twisted",
        "front_edge_ltr",
        _LTR,
        "training edge moved onto the twisted sink",
        transfer=("sink_a", "front_edge_ltr"),
    ),
    DemoPath(
        "sink_b_twisted",
        "front_edge_ltr",
        _LTR,
        "second sink's front edge on its twisted copy",
        transfer=("sink_b", "front_edge_ltr"),
    ),
    DemoPath("rabbit", "back", _LTR, "along the rabbit's back, from the tail towards the head"),
)
"""The demo paths, without their picks (known before the objects are built); the picks of the
ones not transferred come from :func:`demo_paths`."""


def _picks(
    objects: dict[str, tuple[FloatArray, NDArray[np.int64]]], sinks: dict[str, SinkSpec]
) -> dict[tuple[str, str], tuple[int, ...]]:
    """Picked vertex ids of every demo path that is not transferred."""
    a, b = sinks["sink_a"], sinks["sink_b"]
    front_a = edge_picks(a, "front_edge", 0.35, _FRONT)
    return {
        ("sink_a", "front_edge_ltr"): front_a,
        ("sink_a", "front_edge_rtl"): front_a[::-1],
        ("sink_a", "inner_rim"): edge_picks(a, "inner_rim", 0.5, (240.0, 300.0)),
        ("sink_a", "side_corner"): edge_picks(a, "front_edge", 0.35, (170.0, 250.0)),
        ("sink_b", "front_edge_ltr"): edge_picks(b, "front_edge", 0.35, _FRONT),
        ("sink_b", "crossing"): crossing_picks(b, (255.0, 265.0)),
        ("sink_b", "inner_rim"): edge_picks(b, "inner_rim", 0.5, (240.0, 300.0)),
        # Nearer the tail the face of a flat sponge would hit it (the projection then finds its
        # contact there); beyond x = -0.025 m the robot's wrist, 9 cm above the sponge, would
        # hit the head (x >= 0.04 m, 0.23 m high): the path stays on the open part of the back.
        ("rabbit", "back"): ridge_picks(objects["rabbit"][0], (-0.06, -0.025), 4),
    }


def demo_paths(
    objects: dict[str, tuple[FloatArray, NDArray[np.int64]]], sinks: dict[str, SinkSpec]
) -> list[DemoPath]:
    """The demo paths (:data:`DEMO_PATHS`) with their picks on the demo objects."""
    picks = _picks(objects, sinks)
    return [
        path if path.transfer else dataclasses.replace(path, vertices=picks[path.key])
        for path in DEMO_PATHS
    ]
