"""Segmentation of a demonstration into free motion and interaction (paper IV-A.3).

The closest plane-to-plane distance between the sponge's cleaning face and the surface is
thresholded with hysteresis: contact begins when it drops below ``enter`` and ends when it rises
above ``leave`` (``enter < leave``), so that noise around a single threshold cannot make the phase
flicker. Interaction phases shorter than ``min_phase_s`` are discarded as brushes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.dataset.contact import face_gaps, face_pattern
from prosip.errors import InputFormatError, SettingError
from prosip.geometry.mesh import Mesh
from prosip.settings import Settings, setting
from prosip.tables.poses import poses_from_table

__all__ = ["SegmentationConfig", "hysteresis", "label_phases", "segment"]


@dataclass(frozen=True)
class SegmentationConfig(Settings):
    """Settings of the segmentation stage.

    Attributes:
        enter: distance below which contact begins [m] (negative: the sponge is pressed).
        leave: distance above which contact ends [m].
        min_phase_s: shortest interaction phase kept [s].
        radius: radius of the face neighbourhood [m].
        spacing: spacing of the neighbourhood's sample points [m].
    """

    enter: float = setting(
        -0.0001,
        doc=(
            "contact begins below this face-to-surface distance [m] (negative: the sponge is "
            "pressed)"
        ),
    )
    leave: float = setting(0.0001, doc="contact ends above this distance [m]; above enter")
    min_phase_s: float = setting(0.2, low=0, doc="shortest interaction phase kept [s]")
    radius: float = setting(0.02, low=0, low_open=True, doc="face neighbourhood radius [m]")
    spacing: float = setting(0.002, low=0, low_open=True, doc="neighbourhood sample spacing [m]")

    def check(self) -> None:
        if not self.enter < self.leave:
            raise SettingError(
                "enter", f"is {self.enter} m; it must lie below leave ({self.leave} m)"
            )


def hysteresis(distance: NDArray[np.float64], enter: float, leave: float) -> NDArray[np.bool_]:
    """Contact state of every sample (starting out of contact).

    Args:
        distance: (n,) face-to-surface distance [m] (``inf`` when the surface is out of sight).
        enter, leave: the two thresholds [m], ``enter < leave``.
    """
    if not enter < leave:
        raise InputFormatError(f"hysteresis needs enter < leave, got {enter} and {leave}")
    event = np.where(distance < enter, 1, np.where(distance > leave, -1, 0))
    # The state is the last event seen so far: forward-fill the index of the latest event.
    last = np.maximum.accumulate(np.where(event != 0, np.arange(len(event)), -1))
    return (last >= 0) & (event[np.maximum(last, 0)] == 1)


def label_phases(
    contact: NDArray[np.bool_], rate_hz: float, min_phase_s: float
) -> NDArray[np.int64]:
    """Number the interaction phases 0, 1, ...; free motion and short phases get -1."""
    edges = np.diff(np.concatenate([[0], contact.astype(np.int8), [0]]))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    phase = np.full(len(contact), -1, dtype=np.int64)
    kept = 0
    for a, b in zip(starts, ends, strict=True):
        if (b - a) / rate_hz >= min_phase_s:
            phase[a:b] = kept
            kept += 1
    return phase


def segment(
    tool: pd.DataFrame, mesh: Mesh, rate_hz: float, config: SegmentationConfig
) -> pd.DataFrame:
    """Add ``distance`` [m], ``contact`` (bool) and ``phase`` (int, -1 = free) to a tool table.

    Args:
        tool: table with ``part, t, tool_px..tool_qz`` (TCP in the object frame).
        mesh: the object.
        rate_hz: sampling rate of the table [Hz].
        config: the stage settings.
    """
    gaps = face_gaps(
        mesh, poses_from_table(tool, "tool"), face_pattern(config.radius, config.spacing)
    )
    out = tool.copy()
    out["distance"] = gaps.distance
    contact = np.zeros(len(out), dtype=bool)
    phase = np.full(len(out), -1, dtype=np.int64)
    offset = 0
    for _, rows in out.groupby("part", sort=True).indices.items():
        c = hysteresis(gaps.distance[rows], config.enter, config.leave)
        p = label_phases(c, rate_hz, config.min_phase_s)
        contact[rows] = p >= 0
        phase[rows] = np.where(p >= 0, p + offset, -1)
        offset += int(p.max()) + 1 if (p >= 0).any() else 0
    out["contact"] = contact
    out["phase"] = phase
    return out
