"""The recordings' colours: one per series, the curvature ramp, a frame's shades."""

from __future__ import annotations

import numpy as np

from prosip.viz.colours import curvature_colours, indexed_colours, series_colours, shades


def test_series_get_distinct_colours_in_the_order_of_their_sorted_names() -> None:
    colours = series_colours(["rtl", "ltr", "ltr_turned"])
    assert list(colours) == ["ltr", "ltr_turned", "rtl"]
    assert list(colours.values()) == indexed_colours(3)
    assert len(set(colours.values())) == 3


def test_the_sharper_the_surface_the_darker_its_vertices() -> None:
    k = np.array([0.0, 1.0, 5.0, 20.0, -20.0])
    grey = curvature_colours(k, k)[:, 0].astype(int)
    assert grey[0] > grey[1] > grey[2] > grey[3]
    assert grey[3] == grey[4]  # the magnitude counts, not the sign


def test_a_flat_object_is_one_light_grey() -> None:
    colours = curvature_colours(np.zeros(4), np.zeros(4))
    assert len(np.unique(colours, axis=0)) == 1 and colours[0, 0] > 200


def test_a_frame_s_shades_are_the_colour_a_lighter_and_a_darker_one() -> None:
    base, lighter, darker = shades((100, 50, 200, 255))
    assert base == (100, 50, 200, 255)
    assert all(a > b for a, b in zip(lighter[:3], base[:3], strict=True))
    assert all(a < b for a, b in zip(darker[:3], base[:3], strict=True))
