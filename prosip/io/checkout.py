"""The git commit of the prosip source that is running, read from its checkout's files.

No ``git`` process: a table's provenance is written by every stage, and starting git there would
cost more than the stage's write. Outside a git checkout (an installed wheel), there is none.
"""

from __future__ import annotations

import functools
import re
from pathlib import Path

__all__ = ["head_commit", "source_commit"]

_SHA = re.compile(r"[0-9a-f]{40}(?:[0-9a-f]{24})?")


@functools.cache
def source_commit() -> str | None:
    """The commit the prosip package's checkout is at (HEAD), or None outside a checkout or
    where its files cannot be read."""
    import prosip

    try:
        return head_commit(Path(prosip.__file__).resolve().parents[1] / ".git")
    except (OSError, UnicodeDecodeError):
        return None


def head_commit(dot_git: Path) -> str | None:
    """HEAD of the repository at ``dot_git`` (a folder, or a worktree's ``gitdir:`` file)."""
    if dot_git.is_file():
        link = dot_git.read_text(encoding="utf-8").strip()
        if not link.startswith("gitdir:"):
            return None
        dot_git = (dot_git.parent / link.removeprefix("gitdir:").strip()).resolve()
    if not dot_git.is_dir():
        return None
    head = (dot_git / "HEAD").read_text(encoding="utf-8").strip()
    if _SHA.fullmatch(head):
        return head  # a detached HEAD
    if not head.startswith("ref:"):
        return None
    return _ref(dot_git, head.removeprefix("ref:").strip())


def _ref(git_dir: Path, ref: str) -> str | None:
    """The commit of ``ref`` (``refs/heads/main``): loose, or in packed-refs; a worktree keeps
    its branches in the common folder its ``commondir`` file names."""
    folders = [git_dir]
    common = git_dir / "commondir"
    if common.is_file():
        folders.append((git_dir / common.read_text(encoding="utf-8").strip()).resolve())
    for folder in folders:
        loose = folder / ref
        if loose.is_file():
            sha = loose.read_text(encoding="utf-8").strip()
            return sha if _SHA.fullmatch(sha) else None
        packed = folder / "packed-refs"
        if packed.is_file():
            for line in packed.read_text(encoding="utf-8").splitlines():
                sha, _, name = line.partition(" ")
                if name == ref and _SHA.fullmatch(sha):
                    return sha
    return None
