"""Builders and checks shared by the tracking tests: random frame tables, Motive texts, files."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.spatial.transform import Rotation

from prosip.geometry.rotations import continuous_quats
from prosip.io.tracking import TRACKING_COLUMNS

__all__ = [
    "HEADER_LINES",
    "assert_tracking_table",
    "edit_cell",
    "make_poses",
    "motive_rows",
    "save",
]

# Lines of the writer's header before frame 0 (line 1, empty line, Type, Name, ID, Rotation,
# Frame): frame i is on line HEADER_LINES + 1 + i.
HEADER_LINES = 7


def make_poses(n: int, seed: int) -> pd.DataFrame:
    """A smooth random walk of n poses at 100 Hz, sign-continuous, all valid."""
    rng = np.random.default_rng(seed)
    p = np.array([0.5, -0.2, 1.0]) + np.cumsum(rng.normal(0.0, 0.002, (n, 3)), axis=0)
    steps = Rotation.from_rotvec(rng.normal(0.0, 0.05, (n, 3)))
    q = np.empty((n, 4))
    r = Rotation.from_rotvec(rng.normal(0.0, 1.0, 3))
    for i in range(n):
        r = steps[i] * r
        q[i] = r.as_quat(scalar_first=True)
    table = pd.DataFrame(np.column_stack([np.arange(n) / 100.0, p, continuous_quats(q)]))
    table.columns = list(TRACKING_COLUMNS[:-1])
    table["valid"] = True
    return table


def save(tmp_path: Path, text: str, name: str = "take.csv") -> Path:
    """``text`` written to ``tmp_path / name`` without newline translation."""
    path = tmp_path / name
    path.write_text(text, encoding="utf-8", newline="")
    return path


def motive_rows(text: str) -> list[list[str]]:
    """The cells of every line of a Motive CSV text."""
    return list(csv.reader(text.split("\r\n")[:-1]))


def edit_cell(text: str, frame: int, column: int, value: str) -> str:
    """``text`` with the cell of ``frame`` and 0-based ``column`` replaced by ``value``."""
    lines = text.split("\r\n")
    cells = lines[HEADER_LINES + frame].split(",")
    cells[column] = value
    lines[HEADER_LINES + frame] = ",".join(cells)
    return "\r\n".join(lines)


def assert_tracking_table(df: pd.DataFrame) -> None:
    """The invariants of every reader output."""
    assert list(df.columns) == list(TRACKING_COLUMNS)
    assert df["valid"].dtype == bool
    assert np.all(np.diff(df["t"].to_numpy()) > 0.0)
    valid = df[df["valid"]]
    q = valid[["qw", "qx", "qy", "qz"]].to_numpy()
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
    assert np.all(np.einsum("ij,ij->i", q[1:], q[:-1]) > 0.0)
    assert df.loc[~df["valid"], ["px", "py", "pz", "qw", "qx", "qy", "qz"]].isna().all().all()
    assert np.isfinite(valid[["px", "py", "pz"]].to_numpy()).all()
