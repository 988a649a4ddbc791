"""Headless Chromium for the report page's tests: Debian's ``chromium``, installed with apt where
it is missing (the tests skip, saying why, where it cannot be), driven over the DevTools protocol
on a pipe (``--remote-debugging-pipe``: JSON messages ended by a NUL byte on file descriptors 3
and 4, so no websocket library is needed).

:func:`load_page` opens a page, waits for its load event and returns what a reader would see
(the text of every table cell) and every problem the console reported: an uncaught exception,
a ``console.error`` or ``console.warn``, a resource that failed to load.
"""

from __future__ import annotations

import contextlib
import json
import os
import select
import shutil
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

__all__ = ["LoadedPage", "chromium_or_skip", "load_page", "screenshot"]

FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
"""The flags known to work on this kind of machine (as root, without network)."""

_TABLES = """JSON.stringify([...document.querySelectorAll('table')].map(t => ({
  section: t.closest('section') ? t.closest('section').id : '',
  header: [...t.querySelectorAll('thead th')].map(c => c.textContent),
  rows: [...t.querySelectorAll('tbody tr')].map(r => [...r.cells].map(c => c.textContent)),
})))"""


def chromium_or_skip() -> str:
    """The chromium executable; installed with apt when missing, else the test is skipped."""
    found = shutil.which("chromium")
    if found:
        return found
    if os.geteuid() != 0 or shutil.which("apt-get") is None:
        pytest.skip("chromium is missing and cannot be installed here (needs root and apt-get)")
    env = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
    for command in (["apt-get", "update"], ["apt-get", "install", "-y", "chromium"]):
        done = subprocess.run(command, env=env, capture_output=True, text=True, timeout=900)
        if done.returncode != 0:
            pytest.skip(f"`{' '.join(command)}` failed: {done.stderr.strip()[-300:]}")
    found = shutil.which("chromium")
    if not found:
        pytest.skip("apt-get installed chromium, but no chromium is on PATH")
    return found


@dataclass(frozen=True)
class LoadedPage:
    """What a page showed: its tables (section id, header cells, rows of cells) and the
    console's problems, one line each."""

    tables: list[dict[str, Any]]
    problems: list[str]


class _DevTools:
    """A DevTools-protocol session with a headless Chromium over its debugging pipe."""

    def __init__(self, chromium: str, profile: Path) -> None:
        commands_read, self._commands = os.pipe()
        self._replies, replies_write = os.pipe()

        def wire() -> None:  # in the child: fd 3 reads commands, fd 4 writes replies
            os.dup2(commands_read, 3)
            os.dup2(replies_write, 4)

        self._process = subprocess.Popen(
            [chromium, *FLAGS, f"--user-data-dir={profile}", "--remote-debugging-pipe"],
            pass_fds=(3, 4),
            preexec_fn=wire,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        os.close(commands_read)
        os.close(replies_write)
        self._buffer = b""
        self._id = 0
        self.events: list[dict[str, Any]] = []

    def call(self, method: str, params: dict[str, Any] | None = None, session: str = "") -> Any:
        """Send a command and wait for its result."""
        self._id += 1
        message: dict[str, Any] = {"id": self._id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self._commands, json.dumps(message).encode() + b"\0")
        sent = self._id
        reply = self.wait(lambda m: m.get("id") == sent)
        if "error" in reply:
            raise RuntimeError(f"{method}: {reply['error']}")
        return reply["result"]

    def wait(self, done: Any, timeout: float = 30.0) -> dict[str, Any]:
        """The first message for which ``done(message)`` holds; other messages are events."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            while b"\0" in self._buffer:
                raw, self._buffer = self._buffer.split(b"\0", 1)
                message = json.loads(raw)
                if done(message):
                    return dict(message)
                self.events.append(message)
            ready, _, _ = select.select([self._replies], [], [], 0.2)
            if ready:
                self._buffer += os.read(self._replies, 1 << 20)
        raise TimeoutError("chromium did not answer in time")

    def close(self) -> None:
        with contextlib.suppress(OSError, RuntimeError, TimeoutError):
            self.call("Browser.close")
        try:
            self._process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self._process.kill()
        os.close(self._commands)
        os.close(self._replies)


def _page_session(devtools: _DevTools, url: str) -> str:
    """Attach to the browser's page, enable the console's domains, load ``url``."""
    targets = devtools.call("Target.getTargets")["targetInfos"]
    page = next(t["targetId"] for t in targets if t["type"] == "page")
    session = str(
        devtools.call("Target.attachToTarget", {"targetId": page, "flatten": True})["sessionId"]
    )
    for domain in ("Runtime", "Log", "Page"):
        devtools.call(f"{domain}.enable", session=session)
    devtools.call("Page.navigate", {"url": url}, session)
    devtools.wait(lambda m: m.get("method") == "Page.loadEventFired")
    return session


def _problem(event: dict[str, Any]) -> str | None:
    """A console problem an event reports, or None."""
    method, params = event.get("method"), event.get("params", {})
    if method == "Runtime.exceptionThrown":
        details = params["exceptionDetails"]
        description = details.get("exception", {}).get("description", "")
        return f"{details.get('text', 'exception')}: {description}"
    if method == "Runtime.consoleAPICalled" and params["type"] in ("error", "warning", "assert"):
        return f"console.{params['type']}: {params['args']}"
    if method == "Log.entryAdded" and params["entry"]["level"] in ("error", "warning"):
        return f"{params['entry']['level']}: {params['entry']['text']}"
    return None


def load_page(chromium: str, page: Path) -> LoadedPage:
    """Open a page file in headless Chromium: its tables and its console's problems."""
    with tempfile.TemporaryDirectory() as profile:
        devtools = _DevTools(chromium, Path(profile))
        try:
            session = _page_session(devtools, page.resolve().as_uri())
            value = devtools.call(
                "Runtime.evaluate", {"expression": _TABLES, "returnByValue": True}, session
            )["result"]["value"]
            time.sleep(0.2)  # let late console messages arrive
            devtools.call("Runtime.evaluate", {"expression": "1"}, session)
        finally:
            devtools.close()
    problems = [p for p in map(_problem, devtools.events) if p is not None]
    return LoadedPage(json.loads(value), problems)


def screenshot(chromium: str, page: Path, out: Path, size: tuple[int, int]) -> None:
    """A PNG of the top ``size`` (width, height) [px] of a page, as Chromium renders it."""
    with tempfile.TemporaryDirectory() as profile:
        subprocess.run(
            [
                chromium,
                *FLAGS,
                f"--user-data-dir={profile}",
                "--hide-scrollbars",
                f"--window-size={size[0]},{size[1]}",
                f"--screenshot={out.resolve()}",
                page.resolve().as_uri(),
            ],
            capture_output=True,
            timeout=120,
            check=True,
        )
