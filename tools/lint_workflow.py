"""``snakemake --lint`` on the workflow, failing on every lint but one.

The one allowed lint asks each rule for a conda environment or a container: prosip's rules all
run the ``prosip`` of one PyPI environment, the project's ``.venv`` (README, two commands), so a
per-rule environment would only repeat it. Any other lint, or a workflow that does not load,
fails with the lints printed. Run from the repository root (``make lint`` does)::

    .venv/bin/python tools/lint_workflow.py
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

ALLOWED = ("Specify a conda environment or container for each rule.",)
CLEAN = "Congratulations, your workflow is in a good condition!"


def lints(text: str) -> list[tuple[str, str]]:
    """(where, lint title) of every lint in ``snakemake --lint text`` output."""
    found, where = [], ""
    for line in text.splitlines():
        if line.startswith("Lints for "):
            where = line.removeprefix("Lints for ").rstrip(":")
        title = re.fullmatch(r"\s+\* (.*?):?", line)
        if title:
            found.append((where, title.group(1)))
    return found


def main() -> int:
    snakemake = Path(sys.executable).with_name("snakemake")
    done = subprocess.run(
        [str(snakemake), "--lint", "text"], capture_output=True, text=True, check=False
    )
    text = done.stdout + done.stderr
    found = lints(text)
    if not found and CLEAN not in text:
        print(text, file=sys.stderr)
        print("snakemake --lint did not finish: the workflow does not load", file=sys.stderr)
        return 1
    bad = [(where, title) for where, title in found if title not in ALLOWED]
    for where, title in bad:
        print(f"{where}: {title}", file=sys.stderr)
    allowed = len(found) - len(bad)
    print(f"snakemake --lint: {len(bad)} lint(s), {allowed} allowed (conda/container)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
