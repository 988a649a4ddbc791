"""Rerun recordings as ``.rrd`` files, and URDF text as Rerun's robot model.

:func:`write_recording` opens a recording stream that goes to a file only (no viewer), embeds
the default blueprint, lets the caller log into it and closes it, so that the file has its
footer, under a temporary name that is renamed onto the output only when everything went
well. Recordings are reproducible: the recording id is the caller's, the wall-clock log time
is off, no start time is written, and the data reach the file in the order they were logged
(Rerun's ``log`` goes through a batching thread, ``send_columns`` does not: the stream waits for
the batcher after each ``log`` and before each ``send_columns``), so two runs of the same inputs
give recordings that ``rerun rrd compare`` finds identical.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import rerun as rr
import rerun.blueprint as rrb

from prosip.io.atomic import atomic_path

__all__ = ["APPLICATION_ID", "urdf_tree", "write_recording"]

APPLICATION_ID = "prosip"
"""The Rerun application of every prosip recording."""


class _InOrder(rr.RecordingStream):
    """A recording stream whose data reach its sink in the order they are logged."""

    def log(self, *args: Any, **kwargs: Any) -> None:
        super().log(*args, **kwargs)
        self.flush()

    def send_columns(self, *args: Any, **kwargs: Any) -> None:
        self.flush()  # what the URDF tree logged natively, too
        super().send_columns(*args, **kwargs)


def write_recording(
    path: str | Path,
    recording_id: str,
    name: str,
    blueprint: rrb.Blueprint,
    content: Callable[[rr.RecordingStream], None],
) -> Path:
    """Write a recording: ``content(stream)`` logs into a stream saved to ``path``.

    Args:
        path: the ``.rrd`` file; written to a temporary name beside it and renamed.
        recording_id: the recording's fixed id (e.g. from the dataset and path names).
        name: the recording's name, as the viewer lists it.
        blueprint: the default layout of the viewer, embedded in the file.
        content: logs everything into the stream it is given.

    Returns:
        ``path``.
    """
    with atomic_path(path) as tmp:
        # properties off: they would hold the wall-clock start time; the name is sent instead
        stream = _InOrder(APPLICATION_ID, recording_id=recording_id, send_properties=False)
        with stream:
            stream.set_log_time_enabled(False)
            stream.save(tmp, default_blueprint=blueprint)
            stream.send_recording_name(name)
            content(stream)
    return Path(path)


def urdf_tree(urdf: str, entity_prefix: str) -> rr.urdf.UrdfTree:
    """Rerun's model of a robot from its URDF text (read from a temporary file: Rerun parses
    files only), its entities under ``/<entity_prefix>/<robot name>``."""
    with tempfile.TemporaryDirectory() as folder:
        file = Path(folder) / "robot.urdf"
        file.write_text(urdf, encoding="utf-8")
        return rr.urdf.UrdfTree.from_file_path(file, entity_path_prefix=entity_prefix)
