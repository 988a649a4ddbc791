"""Writing files so that a failure never leaves a partial output behind."""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

from prosip.errors import OutputError

__all__ = ["atomic_folder", "atomic_path", "check_writable", "write_atomic"]


def check_writable(path: str | Path, folder: bool = False) -> None:
    """Refuse, before any work, an output that cannot be written: a file output that is a
    folder, a parent that is a file, or a folder that is read-only.

    Args:
        folder: the output is a folder (replaced whole), not a file.

    Raises:
        OutputError: naming ``path`` and what is in the way.
    """
    path = Path(path)
    if path.is_dir() and not folder:
        raise OutputError("cannot be written: it is a folder", path=path)
    ancestor = path.parent
    while not ancestor.exists() and ancestor != ancestor.parent:
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise OutputError(f"cannot be written: {ancestor} is a file, not a folder", path=path)
    # A file made and dropped at once: permission bits do not tell for root or for a
    # read-only file system.
    try:
        with tempfile.TemporaryFile(dir=ancestor):
            pass
    except OSError as err:
        reason = err.strerror or str(err)
        raise OutputError(f"cannot be written: the folder {ancestor}: {reason}", path=path) from err


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; move it onto ``path`` only if the block succeeds.

    The temporary file keeps the suffix of ``path`` so that writers choosing a format by
    extension (meshes, Parquet) behave as for the final name.

    Raises:
        OutputError: naming ``path``: its folder cannot be made or written to, it is a folder,
            or writing failed (a full disk).
    """
    path = Path(path)
    try:
        if path.is_dir():
            raise IsADirectoryError(21, "it is a folder")
        path.parent.mkdir(parents=True, exist_ok=True)
        # What a killed writer of this output left (a kill leaves no time to clean up).
        for stale in path.parent.glob(f".{path.name}.*{path.suffix}"):
            stale.unlink(missing_ok=True)
        fd, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix, dir=path.parent)
    except OSError as err:
        raise OutputError(f"cannot be written: {err.strerror or err}", path=path) from err
    os.close(fd)
    tmp = Path(name)
    # mkstemp makes the file private (0600); outputs get the usual permissions under the umask.
    try:
        tmp.chmod(0o666 & ~_umask())
        yield tmp
        os.replace(tmp, path)
    except OSError as err:
        raise OutputError(f"cannot be written: {err.strerror or err}", path=path) from err
    finally:
        if tmp.exists():
            tmp.unlink()


def write_atomic(path: str | Path, write: Callable[[Path], object]) -> Path:
    """Call ``write(tmp_path)`` and move the result onto ``path`` atomically; return ``path``."""
    with atomic_path(path) as tmp:
        write(tmp)
    return Path(path)


@contextmanager
def atomic_folder(path: str | Path) -> Iterator[Path]:
    """Yield a temporary folder beside ``path``; it replaces ``path`` whole only if the block
    succeeds (a reader sees the old folder or the new one, never a mix).

    Raises:
        OutputError: naming ``path``: its parent cannot be made or written to, it is a file, or
            writing failed.
    """
    path = Path(path)
    try:
        if path.is_file():
            raise NotADirectoryError(20, "it is a file")
        path.parent.mkdir(parents=True, exist_ok=True)
        for stale in path.parent.glob(f".{path.name}.*"):  # what a killed writer left
            if stale.is_dir():
                shutil.rmtree(stale, ignore_errors=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.", dir=path.parent))
    except OSError as err:
        raise OutputError(f"cannot be written: {err.strerror or err}", path=path) from err
    try:
        tmp.chmod(0o777 & ~_umask())
        yield tmp
        if path.exists():
            shutil.rmtree(path)
        os.replace(tmp, path)
    except OSError as err:
        raise OutputError(f"cannot be written: {err.strerror or err}", path=path) from err
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)


def _umask() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return umask
