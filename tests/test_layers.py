"""The package's layers (README, layout) and the absence of import cycles inside any package
are contracts that ``lint-imports`` enforces: they hold on the package as it is and break as soon
as a lower layer imports a higher one, or two sibling modules import each other."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LINT_IMPORTS = Path(sys.executable).with_name("lint-imports")


def _lint(package_parent: Path) -> subprocess.CompletedProcess[str]:
    """lint-imports with the project's contracts on the ``prosip`` package in a folder."""
    env = {**os.environ, "PYTHONPATH": str(package_parent)}
    return subprocess.run(
        [str(LINT_IMPORTS), "--config", str(ROOT / "pyproject.toml"), "--no-cache"],
        cwd=package_parent,
        env=env,
        capture_output=True,
        text=True,
        check=False,
    )


@pytest.fixture
def copy(tmp_path: Path) -> Path:
    shutil.copytree(
        ROOT / "prosip", tmp_path / "prosip", ignore=shutil.ignore_patterns("__pycache__")
    )
    return tmp_path


def test_the_package_keeps_its_layer_contract(copy: Path) -> None:
    result = _lint(copy)
    assert result.returncode == 0, result.stdout


def _lint_with_import(copy: Path, module: str, imported: str) -> subprocess.CompletedProcess[str]:
    """lint-imports on the copy with ``import <imported>`` added to the file ``module``."""
    path = copy / module
    path.write_text(path.read_text() + f"\nimport {imported}  # noqa: E402\n")
    return _lint(copy)


def test_io_importing_the_model_breaks_the_layer_contract(copy: Path) -> None:
    result = _lint_with_import(copy, "prosip/io/atomic.py", "prosip.model")
    assert result.returncode != 0
    assert "prosip.io is not allowed to import prosip.model" in result.stdout


def test_two_io_modules_importing_each_other_break_the_acyclic_contract(copy: Path) -> None:
    result = _lint_with_import(copy, "prosip/io/atomic.py", "prosip.io.jsonfile")
    assert result.returncode != 0
    assert "No cycles are allowed in prosip.io." in result.stdout
    assert ".atomic -> .jsonfile" in result.stdout or ".jsonfile -> .atomic" in result.stdout
