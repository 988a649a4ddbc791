"""The colours of the recordings: one per series, the curvature on a mesh, and the fixed colours
of paper Fig. 6 (white surface path, yellow tool path, green sponge, cyan cleaned surface).

Colours are RGBA, 0..255. The curvature is a grey ramp, light where the surface is flat and
dark on sharp edges, so that a series' colour stays visible on the edge it was demonstrated on.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib import colormaps
from numpy.typing import NDArray

__all__ = [
    "ANNOTATED_PATH",
    "CLEANED",
    "CONTACT_PATH",
    "FREE_MOTION",
    "MESH",
    "RAW",
    "SIMULATED_PAD",
    "SPONGE",
    "TOOL_PATH",
    "Colour",
    "curvature_colours",
    "indexed_colours",
    "series_colours",
    "shades",
]

Colour = tuple[int, int, int, int]

CONTACT_PATH: Colour = (255, 255, 255, 255)
"""The annotated surface path (white in paper Fig. 6)."""
ANNOTATED_PATH: Colour = (255, 0, 255, 255)
"""The annotated surface path in a path's recording (pure magenta: unmistakable on the grey
mesh, beside the yellow tool path, and easy to count in a screenshot)."""
TOOL_PATH: Colour = (255, 215, 0, 255)
"""The generated tool path (yellow)."""
SPONGE: Colour = (40, 200, 80, 90)
"""The sponge box along the generated motion (transparent green)."""
SIMULATED_PAD: Colour = (255, 140, 0, 110)
"""The simulated sponge, where the physics put it (transparent orange)."""
CLEANED: Colour = (0, 230, 230, 255)
"""The cleaned surface (cyan dots)."""
MESH: Colour = (190, 190, 195, 255)
"""An object without curvature colours."""
FREE_MOTION: Colour = (150, 150, 150, 255)
"""The TCP while the sponge is off the surface."""
RAW: Colour = (200, 90, 220, 255)
"""The rigid body's raw tracked positions."""

_SERIES_MAP = "tab10"
_CURVATURE_MAP = "Greys"
_CURVATURE_RAMP = (0.12, 0.8)  # the part of the map used, flat to sharp
_CURVATURE_PERCENTILE = 99.0


def indexed_colours(n: int) -> list[Colour]:
    """n distinct colours (matplotlib's tab10, cycled), e.g. one per sub-model or joint."""
    palette = colormaps[_SERIES_MAP]
    return [_rgba(palette(k % palette.N)) for k in range(n)]


def series_colours(names: Sequence[str]) -> dict[str, Colour]:
    """One colour per series, in the order of the sorted names (as the report's figures)."""
    ordered = sorted(names)
    return dict(zip(ordered, indexed_colours(len(ordered)), strict=True))


def curvature_colours(k_max: NDArray[np.float64], k_min: NDArray[np.float64]) -> NDArray[np.uint8]:
    """(V, 4) vertex colours of the magnitude of the mean curvature (k_max + k_min) / 2 (V,)
    [1/m]: light grey where flat, darker the sharper, saturated at the 99th percentile (so that
    a few sharp vertices do not wash out every edge)."""
    mean = np.abs(0.5 * (np.asarray(k_max, dtype=np.float64) + np.asarray(k_min, dtype=np.float64)))
    scale = float(np.percentile(mean, _CURVATURE_PERCENTILE)) if len(mean) else 0.0
    unit = np.clip(mean / scale, 0.0, 1.0) if scale > 0 else np.zeros(len(mean))
    low, high = _CURVATURE_RAMP
    rgba = colormaps[_CURVATURE_MAP](low + (high - low) * unit)
    return np.asarray(np.round(255 * rgba), dtype=np.uint8)


def shades(colour: Colour) -> list[Colour]:
    """Three shades of a colour for a frame's x, y, z axes: the colour, lighter, darker."""
    rgb = np.asarray(colour[:3], dtype=np.float64)
    lighter = _rgba((*(rgb + 0.55 * (255.0 - rgb)) / 255.0, colour[3] / 255.0))
    darker = _rgba((*(0.45 * rgb) / 255.0, colour[3] / 255.0))
    return [colour, lighter, darker]


def _rgba(colour: tuple[float, float, float, float]) -> Colour:
    r, g, b, a = (round(255 * c) for c in colour)
    return (r, g, b, a)
