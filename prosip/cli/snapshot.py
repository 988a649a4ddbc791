"""``prosip snapshot``: PNGs of a recording's view at fractions of its ``t`` timeline, rendered
by the real Rerun viewer without a window (:mod:`prosip.io.viewer`): what a reviewer sees on
opening the recording, for a report, a README or a test."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from prosip.cli.common import Verb, log
from prosip.errors import ConfigError

__all__ = ["VERBS", "fractions_of"]


def _snapshot_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("recording", help="the recording (.rrd)")
    p.add_argument(
        "--at",
        nargs="+",
        required=True,
        metavar="F",
        help="where on the recording's t timeline, as fractions from 0 (its start) to 1 (its "
        "end); one PNG each",
    )
    p.add_argument(
        "--out",
        dest="screenshots",
        nargs="+",
        required=True,
        metavar="PNG",
        help="the PNG files, one for each --at, in the same order",
    )
    p.add_argument(
        "--view",
        metavar="NAME",
        help="the name of the view to save (default: a path recording's main view, the "
        "close-up of the path)",
    )


def fractions_of(texts: list[str]) -> list[float]:
    """The ``--at`` values as fractions.

    Raises:
        ConfigError: a value is not a finite number from 0 to 1 (the message names it).
    """
    fractions = []
    for i, text in enumerate(texts):
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not (math.isfinite(value) and 0.0 <= value <= 1.0):
            raise ConfigError(
                f"--at [{i}] is {text!r}: give fractions of the timeline, finite numbers from "
                "0 (its start) to 1 (its end)"
            )
        fractions.append(value)
    return fractions


def cmd_snapshot(args: argparse.Namespace) -> None:
    """Save the view at each fraction, all or none.

    Raises:
        ConfigError: a fraction is not in [0, 1], the numbers of --at and --out differ, an
            --out is not a .png, or the recording has no such view.
        OutputError: the viewer cannot render here (no Vulkan driver) or failed (an --out
            that is the recording or another --out, or cannot be written, is refused before
            the verb runs, as every verb's).
        InputFormatError: the recording is missing or not a Rerun recording.
    """
    import time

    from prosip.io.viewer import Screenshot, screenshots
    from prosip.viz.recording_path import MAIN_VIEW

    start = time.perf_counter()
    fractions = fractions_of(args.at)
    outs = [Path(out) for out in args.screenshots]
    if len(outs) != len(fractions):
        raise ConfigError(
            f"--at gives {len(fractions)} fractions and --out {len(outs)} files: give one PNG "
            "for each fraction"
        )
    recording = Path(args.recording)
    for i, out in enumerate(outs):
        if out.suffix.lower() != ".png":
            raise ConfigError(f"--out [{i}] is not a .png file: the viewer saves PNGs", path=out)
    shots = [Screenshot(f, out) for f, out in zip(fractions, outs, strict=True)]
    view = args.view or MAIN_VIEW
    screenshots(recording, shots, view)
    seconds = time.perf_counter() - start
    for shot in shots:
        log(f"{shot.out}: view {view!r} of {recording} at {shot.fraction:g} of t")
    log(f"prosip snapshot: {len(shots)} PNGs in {seconds:.1f} s")


VERBS = (
    Verb(
        "snapshot",
        "save PNGs of a recording's view at fractions of its t timeline (headless Rerun viewer)",
        _snapshot_arguments,
        cmd_snapshot,
    ),
)
