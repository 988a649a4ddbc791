"""Import Open3D with its one system dependency satisfied from PyPI.

The ``open3d-cpu`` wheel links against ``libusb-1.0.so.0``, which a bare machine does not have;
``libusb-package`` ships that library, and loading it globally first lets the dynamic loader
resolve Open3D's dependency by its soname without any system package.
"""

from __future__ import annotations

import ctypes
import importlib
from pathlib import Path
from typing import Any

import libusb_package

ctypes.CDLL(str(Path(libusb_package.__file__).parent / "libusb-1.0.so"), mode=ctypes.RTLD_GLOBAL)

# Typed as Any: Open3D's partial stubs reject its own documented calls (numpy arrays to Tensor).
o3d: Any = importlib.import_module("open3d")

__all__ = ["o3d"]
