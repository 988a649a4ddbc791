"""Writing files so that a failure never leaves a partial output behind."""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from collections.abc import Callable, Collection, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path

from prosip.errors import OutputError

__all__ = [
    "MANIFEST",
    "atomic_folder",
    "atomic_path",
    "check_apart",
    "check_replaceable",
    "check_writable",
    "write_atomic",
]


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


def check_apart(
    outputs: Mapping[str, str | Path],
    inputs: Mapping[str, str | Path],
    folders: Collection[str] = (),
) -> None:
    """Refuse, before any work, outputs that would write over what a verb was given or over
    each other: an output that is an input, a folder output replaced whole that holds an
    input, and two outputs that are one file or one inside the other's folder replaced whole.
    Paths are compared resolved (symbolic links followed). A new file inside an input folder
    is allowed: a dataset folder (``--dataset .``) may hold the project's outputs.

    Args:
        outputs: the outputs by the option that names them (``--out``: ``path``).
        inputs: the existing files and folders the verb reads, by their option.
        folders: the options of ``outputs`` that name folders replaced whole.

    Raises:
        OutputError: naming the output, its option and the input or output in its way.
    """
    given = {name: Path(path).resolve() for name, path in inputs.items()}
    made: dict[str, Path] = {}
    for name, path in outputs.items():
        target = Path(path).resolve()
        for other, source in given.items():
            if target == source or (name in folders and source.is_relative_to(target)):
                what = "names" if target == source else "holds"
                raise OutputError(
                    f"{name} {what} the file given as {other} ({inputs[other]}): it would be "
                    "written over; give another path",
                    path=path,
                )
        for other, earlier in made.items():
            inside = (other in folders and target.is_relative_to(earlier)) or (
                name in folders and earlier.is_relative_to(target)
            )
            if target == earlier or inside:
                raise OutputError(
                    f"{name} and {other} name the same output ({outputs[other]}); give each "
                    "its own path",
                    path=path,
                )
        made[name] = target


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


MANIFEST = ".prosip-files.json"
"""The list of the files prosip wrote in a folder it replaces whole (hidden: Arrow, DuckDB and
Polars skip it when they read the folder as a dataset)."""


_BOOKKEEPING = (".snakemake_timestamp",)
"""Files a workflow tool keeps in a folder output of ours, and makes again after a job."""


def check_replaceable(path: str | Path) -> None:
    """Refuse, before any work, to replace a folder that holds anything prosip did not write
    there: every file in it must be listed in its :data:`MANIFEST` (an empty folder, or none,
    may be replaced).

    Raises:
        OutputError: naming the folder and a file that is not prosip's.
    """
    path = Path(path)
    if not path.is_dir():
        return
    listed = _listed(path)
    files = sorted(str(f.relative_to(path)) for f in path.rglob("*") if not f.is_dir())
    foreign = [f for f in files if f not in (MANIFEST, *_BOOKKEEPING) and f not in listed]
    if foreign:
        more = f" and {len(foreign) - 1} more" if len(foreign) > 1 else ""
        raise OutputError(
            f"holds {foreign[0]}{more}, which prosip did not write there, and the folder would "
            "be replaced whole: move them, or give another folder",
            path=path,
        )


def _listed(folder: Path) -> set[str]:
    """The files the folder's manifest lists (none without one, or with a broken one)."""
    try:
        value = json.loads((folder / MANIFEST).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return set()
    files = value.get("files") if isinstance(value, dict) else None
    return {f for f in files if isinstance(f, str)} if isinstance(files, list) else set()


@contextmanager
def atomic_folder(path: str | Path) -> Iterator[Path]:
    """Yield a temporary folder beside ``path``; it replaces ``path`` whole only if the block
    succeeds (a reader sees the old folder or the new one, never a mix), with the
    :data:`MANIFEST` of the files written in it.

    Raises:
        OutputError: naming ``path``: it holds a file prosip did not write (see
            :func:`check_replaceable`), its parent cannot be made or written to, it is a file,
            or writing failed.
    """
    path = Path(path)
    check_replaceable(path)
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
        made = sorted(str(f.relative_to(tmp)) for f in tmp.rglob("*") if not f.is_dir())
        (tmp / MANIFEST).write_text(json.dumps({"files": made}, indent=1) + "\n", "utf-8")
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
