"""Screenshots of a recording in the real Rerun viewer, headless.

:func:`screenshots` starts one viewer without a window (``rerun`` of this Python's
environment, on a free local port), opens the recording, waits until the viewer lists it with
its timelines and the blueprint's views, then for each time moves the cursor there (paused) and
saves the named view as a PNG, and quits the viewer whatever happened. The PNGs are written
under temporary names beside their outputs and renamed only when all of them are done.

The viewer renders with Vulkan: without a driver (on a machine without a GPU, Debian's
``mesa-vulkan-drivers`` gives the llvmpipe software one) it cannot start, and
:func:`screenshots` refuses before it tries.
"""

from __future__ import annotations

import contextlib
import glob
import os
import re
import shutil
import socket
import sys
import tempfile
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO, TYPE_CHECKING

from prosip.errors import ConfigError, InputFormatError, OutputError, ProsipError

if TYPE_CHECKING:
    from rerun.experimental import ViewerClient, ViewerState

__all__ = [
    "RRD_MAGIC",
    "VULKAN_DRIVER_FOLDERS",
    "Screenshot",
    "check_recording_file",
    "rerun_executable",
    "screenshots",
    "vulkan_drivers",
]

RRD_MAGIC = b"RRF2"
"""The first bytes of a Rerun recording file."""

VULKAN_DRIVER_FOLDERS = ("/usr/share/vulkan/icd.d", "/etc/vulkan/icd.d")
"""Where Vulkan loaders look for driver manifests (``*.json``)."""

LOAD_TIMEOUT = 60.0
"""How long the viewer may take to list the recording with its timelines and views [s]."""

_POLL = 0.05  # between two looks at the viewer's state [s]
_ANSI = re.compile(r"\x1b\[[0-9;]*m")  # the colours of the viewer's log lines


@dataclass(frozen=True)
class Screenshot:
    """One PNG to take: the view at a fraction of a timeline.

    Attributes:
        fraction: where on the timeline, 0 (its first time) to 1 (its last).
        out: the PNG file.
    """

    fraction: float
    out: Path


def vulkan_drivers() -> list[str]:
    """The Vulkan driver manifests installed (``VK_ICD_FILENAMES`` if set, else the files in
    :data:`VULKAN_DRIVER_FOLDERS`)."""
    given = os.environ.get("VK_ICD_FILENAMES") or os.environ.get("VK_DRIVER_FILES")
    if given:
        return [f for f in given.split(os.pathsep) if os.path.isfile(f)]
    return sorted(f for folder in VULKAN_DRIVER_FOLDERS for f in glob.glob(f"{folder}/*.json"))


def rerun_executable() -> str | None:
    """The ``rerun`` command beside this Python (its virtual environment's), else on PATH."""
    beside = Path(sys.executable).with_name("rerun")
    return str(beside) if beside.is_file() else shutil.which("rerun")


def check_recording_file(path: Path) -> None:
    """Refuse a recording that is not there or is not a Rerun file.

    Raises:
        InputFormatError: naming ``path``: missing, a folder, or not a ``.rrd`` (its first
            bytes are not :data:`RRD_MAGIC`).
    """
    if not path.exists():
        raise InputFormatError("does not exist: give a recording (.rrd)", path=path)
    if not path.is_file():
        raise InputFormatError("is a folder, not a recording (.rrd)", path=path)
    with path.open("rb") as file:
        head = file.read(len(RRD_MAGIC))
    if head != RRD_MAGIC:
        raise InputFormatError(
            f"is not a Rerun recording: it starts with {head!r}, not {RRD_MAGIC!r}", path=path
        )


def screenshots(
    recording: Path,
    shots: Sequence[Screenshot],
    view: str,
    *,
    timeline: str = "t",
    timeout: float = LOAD_TIMEOUT,
) -> None:
    """Save PNGs of one view of a recording at fractions of a timeline, in one headless viewer.

    Args:
        recording: the ``.rrd`` file.
        shots: the fractions (0..1) and their PNG files.
        view: the name of the blueprint's view to save.
        timeline: the timeline the fractions are of (a duration timeline such as ``t``).
        timeout: how long the viewer may take to load the recording [s].

    Raises:
        InputFormatError: naming ``recording``: not a recording, or without ``timeline``.
        ConfigError: naming ``recording``: it has no view called ``view`` (the message lists
            the views).
        OutputError: naming ``recording``: no Vulkan driver or no ``rerun`` executable, the
            viewer did not start, load or save in time; or naming a PNG it cannot write.
    """
    check_recording_file(recording)
    if not vulkan_drivers():
        raise OutputError(
            "cannot be rendered here: the Rerun viewer needs a Vulkan driver and none is "
            f"installed (no *.json in {' or '.join(VULKAN_DRIVER_FOLDERS)}); install "
            "mesa-vulkan-drivers (apt-get install mesa-vulkan-drivers)",
            path=recording,
        )
    executable = rerun_executable()
    if executable is None:
        raise OutputError(
            "cannot be rendered: no `rerun` executable beside this Python or on PATH "
            "(pip install rerun-sdk)",
            path=recording,
        )
    from rerun.experimental import ViewerClient

    with tempfile.TemporaryFile(mode="w+b") as viewer_log:
        try:
            with _stderr_to(viewer_log.fileno()):
                client = ViewerClient.spawn(
                    headless=True,
                    port=_free_port(),
                    executable_path=executable,
                    hide_welcome_screen=True,
                )
        except Exception as error:  # the bindings raise plain exceptions
            raise OutputError(
                f"cannot be rendered: the Rerun viewer did not start ({error}){_tail(viewer_log)}",
                path=recording,
            ) from error
        try:
            _save_all(client, recording, shots, view, timeline, timeout, viewer_log)
        finally:
            with contextlib.suppress(Exception):
                client.quit()


def _save_all(
    client: ViewerClient,
    recording: Path,
    shots: Sequence[Screenshot],
    view: str,
    timeline: str,
    timeout: float,
    viewer_log: IO[bytes],
) -> None:
    """Open the recording, find the view and the timeline's range, save every shot."""
    from prosip.io.atomic import atomic_path

    try:
        client.open(str(recording.resolve()))
        state = _loaded(client, recording, timeline, timeout)
    except ProsipError:
        raise
    except Exception as error:  # the bindings raise plain exceptions
        raise OutputError(
            f"cannot be rendered: the Rerun viewer failed to open it ({error}){_tail(viewer_log)}",
            path=recording,
        ) from error
    views = {v.name: v.view_id for v in state.views}
    if view not in views:
        known = ", ".join(repr(name) for name in sorted(views))
        raise ConfigError(f"has no view {view!r}; its views are: {known}", path=recording)
    shown = next(r for r in state.recordings if r.store_id == state.active_recording)
    line = next(t for t in shown.timelines if t.name == timeline)
    start, end = int(line.start or 0), int(line.end or 0)
    with contextlib.ExitStack() as stack:
        for shot in shots:
            tmp = stack.enter_context(atomic_path(shot.out))
            seconds = (start + shot.fraction * (end - start)) * 1e-9
            try:
                client.set_time(timeline, duration=seconds, play_state="paused")
                _save_view(client, tmp, view)
            except Exception as error:  # the bindings raise plain exceptions
                raise OutputError(
                    f"the Rerun viewer did not save the view {view!r} at {shot.fraction:g} of "
                    f"{timeline!r} ({error}){_tail(viewer_log)}",
                    path=shot.out,
                ) from error
            if tmp.stat().st_size == 0:
                raise OutputError(
                    f"the Rerun viewer saved an empty screenshot of {recording}", path=shot.out
                )


def _save_view(client: ViewerClient, png: Path, view: str) -> None:
    """Save the view named ``view`` as ``png``, asking the viewer for its id each try: just
    after loading, the viewer can list a view whose id it does not know yet (1 run in 10 of
    the demo's paths here: "View ... not found")."""
    for attempt in range(_SAVE_TRIES):
        ids = {v.name: v.view_id for v in client.get_state().views}
        try:
            client.save_screenshot(str(png.resolve()), view_id=ids[view])
            return
        except Exception:  # the bindings raise plain exceptions
            if attempt + 1 == _SAVE_TRIES:
                raise
            time.sleep(_SAVE_PAUSE)


_SAVE_TRIES = 5
_SAVE_PAUSE = 0.5  # [s] between two tries


def _loaded(client: ViewerClient, recording: Path, timeline: str, timeout: float) -> ViewerState:
    """The viewer's state once it shows the recording, done loading, with its timelines (the
    one wanted among them, with times) and its views.

    Raises:
        InputFormatError: the recording loaded without ``timeline``.
        OutputError: it did not load within ``timeout`` seconds.
    """
    deadline = time.monotonic() + timeout
    while True:
        state = client.get_state()
        shown = [r for r in state.recordings if r.store_id == state.active_recording]
        if shown and shown[0].timelines and not state.loading and state.views:
            names = {t.name: t for t in shown[0].timelines}
            if timeline in names and names[timeline].end is not None:
                return state
            if timeline not in names:
                raise InputFormatError(
                    f"has no timeline {timeline!r}; its timelines are: "
                    + ", ".join(repr(n) for n in sorted(names)),
                    path=recording,
                )
        if time.monotonic() > deadline:
            raise OutputError(
                f"cannot be rendered: the Rerun viewer did not show it with its timelines and "
                f"views within {timeout:g} s (still loading: "
                f"{[s.name for s in state.loading] or 'nothing'})",
                path=recording,
            )
        time.sleep(_POLL)


def _free_port() -> int:
    """A TCP port free on this machine now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


@contextlib.contextmanager
def _stderr_to(fd: int) -> Iterator[None]:
    """Point this process's standard error (file descriptor 2) at ``fd`` for the block, so
    that a child started in it writes its log there (the viewer's messages are not ours)."""
    sys.stderr.flush()
    saved = os.dup(2)
    try:
        os.dup2(fd, 2)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)


def _tail(log: IO[bytes], lines: int = 3) -> str:
    """The viewer log's last error or warning lines, for a message (empty if none)."""
    log.flush()
    log.seek(0)
    text = _ANSI.sub("", log.read().decode("utf-8", "replace")).splitlines()
    wanted = [line.strip() for line in text if "ERROR" in line or "panic" in line.lower()]
    return f"; the viewer said: {' | '.join(wanted[-lines:])}" if wanted else ""
