"""Whether two finished runs made the same results: every table, report table, record and model
file of one run's results folder beside the same file of the other's, compared by their values.

Values, not bytes: a run of another commit records another commit in every file's provenance,
so the provenance (and a Parquet file's stored schema) is left out; a stage's own metadata
(sampling rate, object, fractions...) is compared with the values. Per file it prints
``identical`` (every value equal, NaN where NaN) or the largest absolute and relative
difference over its numbers and the columns or keys that differ; then the files only one run
has. Logs, benchmarks, recordings, figures and the report page are not compared.

Nothing is asserted: the script only prints. From the repository root::

    .venv/bin/python benchmarks/compare_results.py BEFORE/results/demo AFTER/results/demo
"""

from __future__ import annotations

import argparse
import json
import math
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
from table import print_table

_SKIPPED = {"logs", "benchmarks", "recordings", "report_page"}
_SUFFIXES = (".parquet", ".csv", ".json", ".npz")
_LEFT_OUT = ("provenance", "prosip.provenance", "prosip.schema", "@context")


@dataclass
class Difference:
    """How one file of the two runs differs: the largest absolute and relative difference of
    its numbers, and the columns or keys whose values differ."""

    absolute: float = 0.0
    relative: float = 0.0
    where: list[str] = field(default_factory=list)

    def numbers(self, name: str, a: np.ndarray, b: np.ndarray) -> None:
        """Compare two arrays of numbers named ``name``."""
        if a.shape != b.shape:
            self.where.append(f"{name} (shape {a.shape} vs {b.shape})")
            return
        a, b = a.astype(float), b.astype(float)
        same = (a == b) | (np.isnan(a) & np.isnan(b))
        if same.all():
            return
        finite = ~same & np.isfinite(a) & np.isfinite(b)
        if (~same & ~finite).any():
            self.absolute = math.inf
        if finite.any():
            gap = np.abs(a[finite] - b[finite])
            scale = np.maximum(np.abs(a[finite]), np.abs(b[finite]))
            self.absolute = max(self.absolute, float(gap.max()))
            self.relative = max(self.relative, float((gap / scale).max()))
        self.where.append(name)

    def values(self, name: str, a: Any, b: Any) -> None:
        """Compare two JSON-like values, their numbers by :meth:`numbers`."""
        if isinstance(a, dict) and isinstance(b, dict):
            for key in sorted(set(a) | set(b)):
                inner = f"{name}.{key}" if name else str(key)
                if key in _LEFT_OUT:
                    continue
                if key not in a or key not in b:
                    self.where.append(f"{inner} (in one run only)")
                else:
                    self.values(inner, a[key], b[key])
        elif _is_numbers(a) and _is_numbers(b):
            self.numbers(name, np.asarray(a, dtype=float), np.asarray(b, dtype=float))
        elif a != b:
            self.where.append(name)


def _is_numbers(value: Any) -> bool:
    values = value if isinstance(value, list) else [value]
    return all(isinstance(v, int | float) and not isinstance(v, bool) for v in values) or (
        value is None
    )


def compare_frames(a: pd.DataFrame, b: pd.DataFrame, difference: Difference) -> None:
    """Compare two tables column by column."""
    for column in sorted(set(a.columns) ^ set(b.columns)):
        difference.where.append(f"{column} (in one run only)")
    if len(a) != len(b):
        difference.where.append(f"rows ({len(a)} vs {len(b)})")
        return
    for column in [c for c in a.columns if c in b.columns]:
        x, y = a[column], b[column]
        if pd.api.types.is_numeric_dtype(x) and pd.api.types.is_numeric_dtype(y):
            difference.numbers(str(column), x.to_numpy(), y.to_numpy())
        elif not x.astype(str).equals(y.astype(str)):
            difference.where.append(str(column))


def compare_file(a: Path, b: Path) -> Difference:
    """The difference between the same file of the two runs."""
    difference = Difference()
    if a.suffix == ".parquet":
        compare_frames(pd.read_parquet(a), pd.read_parquet(b), difference)
        difference.values("meta", _stage_meta(a), _stage_meta(b))
    elif a.suffix == ".csv":
        compare_frames(pd.read_csv(a), pd.read_csv(b), difference)
    elif a.suffix == ".json":
        difference.values("", json.loads(a.read_text()), json.loads(b.read_text()))
    else:
        with np.load(a) as x, np.load(b) as y:
            for name in sorted(set(x.files) | set(y.files)):
                if name in _LEFT_OUT:
                    continue
                if name not in x.files or name not in y.files:
                    difference.where.append(f"{name} (in one run only)")
                elif x[name].dtype.kind in "fiub" and y[name].dtype.kind in "fiub":
                    difference.numbers(name, x[name], y[name])
                elif not np.array_equal(x[name], y[name]):
                    difference.where.append(name)
    return difference


def _stage_meta(path: Path) -> Any:
    raw = (pq.read_schema(path).metadata or {}).get(b"prosip", b"{}")
    return json.loads(raw)


def result_files(results: Path) -> Iterator[Path]:
    """The compared files of a results folder, relative to it."""
    for path in sorted(results.rglob("*")):
        relative = path.relative_to(results)
        hidden = relative.name.startswith(".") or _SKIPPED & set(relative.parts)
        if path.suffix in _SUFFIXES and path.is_file() and not hidden:
            yield relative


_SIDECAR = ".npz-metadata.json"


def _key(relative: Path) -> Path:
    """The name a file is paired by: a model's sidecar by the name it had before every sidecar
    was named ``<file name>-metadata.json`` (``m.npz-metadata.json`` was ``m.json``), so that a
    run of either side of that change compares with one of the other."""
    if relative.name.endswith(_SIDECAR):
        return relative.with_name(relative.name.removesuffix(_SIDECAR) + ".json")
    return relative


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before", type=Path, help="one run's results folder (results/demo)")
    parser.add_argument("after", type=Path, help="the other run's results folder")
    args = parser.parse_args()
    named_before = {_key(r): r for r in result_files(args.before)}
    named_after = {_key(r): r for r in result_files(args.after)}
    before, after = set(named_before), set(named_after)
    rows, identical = [], 0
    for relative in sorted(before & after):
        difference = compare_file(
            args.before / named_before[relative], args.after / named_after[relative]
        )
        if not difference.where:
            identical += 1
            continue
        shown = ", ".join(difference.where[:4]) + (" ..." if len(difference.where) > 4 else "")
        rows.append(
            [str(relative), f"{difference.absolute:.3g}", f"{difference.relative:.3g}", shown]
        )
    print(f"{len(before & after)} files in both runs: {identical} identical, {len(rows)} differ")
    if rows:
        print()
        print_table(["file", "max abs", "max rel", "differs in"], rows, {1, 2}, blocks=False)
    for name, only in (("before", before - after), ("after", after - before)):
        for relative in sorted(only):
            print(f"only {name}: {relative}")


if __name__ == "__main__":
    main()
