"""Printing the benchmark scripts' results as aligned tables."""

from __future__ import annotations

from collections.abc import Sequence

__all__ = ["print_table"]


def print_table(
    header: Sequence[str], cells: Sequence[Sequence[str]], right: set[int], blocks: bool = True
) -> None:
    """Print rows of cells under a header, columns in ``right`` right-aligned, and (``blocks``)
    a blank line whenever the first column changes (one block per task)."""
    widths = [max(len(c[i]) for c in [header, *cells]) for i in range(len(header))]

    def line(values: Sequence[str]) -> str:
        return "  ".join(
            v.rjust(w) if i in right else v.ljust(w)
            for i, (v, w) in enumerate(zip(values, widths, strict=True))
        ).rstrip()

    print(line(header))
    print("  ".join("-" * w for w in widths))
    for k, row in enumerate(cells):
        if blocks and k and row[0] != cells[k - 1][0]:
            print()
        print(line(row))
