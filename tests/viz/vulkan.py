"""A Vulkan driver for the tests that render with the real Rerun viewer: Debian's
``mesa-vulkan-drivers`` (llvmpipe, a software rasterizer), installed with apt where it is
missing, as :mod:`tests.viz.chromium` installs Chromium; the tests skip, saying why, where it
cannot be."""

from __future__ import annotations

import os
import shutil
import subprocess

import pytest

from prosip.io.viewer import rerun_executable, vulkan_drivers

__all__ = ["install_vulkan", "vulkan_or_skip"]

PACKAGE = "mesa-vulkan-drivers"


def vulkan_or_skip() -> str:
    """The ``rerun`` executable, once a Vulkan driver is installed (with apt when missing);
    else the test is skipped."""
    rerun = rerun_executable()
    if rerun is None:
        pytest.skip("no `rerun` executable beside this Python or on PATH")
    missing = install_vulkan()
    if missing is not None:
        pytest.skip(missing)
    return rerun


def install_vulkan() -> str | None:
    """Install a Vulkan driver with apt where none is; None once one is there, else why not
    (the workflow runs of the tests then make no pictures, and say so)."""
    if vulkan_drivers():
        return None
    if os.geteuid() != 0 or shutil.which("apt-get") is None:
        return f"no Vulkan driver, and {PACKAGE} cannot be installed here (needs root, apt)"
    env = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
    for command in (["apt-get", "update"], ["apt-get", "install", "-y", PACKAGE]):
        done = subprocess.run(command, env=env, capture_output=True, text=True, timeout=900)
        if done.returncode != 0:
            return f"`{' '.join(command)}` failed: {done.stderr.strip()[-300:]}"
    if not vulkan_drivers():
        return f"apt-get installed {PACKAGE}, but no Vulkan driver manifest is there"
    return None
