"""``prosip <verb>``: one verb per workflow rule, in modules that mirror the rule files.

Each verb parses its arguments, reads its inputs, calls one stage and writes its outputs. An
error in the input ends with one line, ``prosip <verb>: error: <file>: <fault>``, and exit
status 1, and leaves no output file behind; bad arguments end with argparse's usage line and
exit status 2.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from prosip.cli import dataset, model, paths, report, robot, synth
from prosip.cli.common import Verb
from prosip.errors import ProsipError

__all__ = ["main"]

VERBS: tuple[Verb, ...] = (
    *synth.VERBS,
    *dataset.VERBS,
    *model.VERBS,
    *paths.VERBS,
    *robot.VERBS,
    *report.VERBS,
)


def parser() -> argparse.ArgumentParser:
    """The argument parser of every verb."""
    top = argparse.ArgumentParser(prog="prosip", description=__doc__.splitlines()[0])
    sub = top.add_subparsers(dest="verb", required=True, metavar="VERB")
    for verb in VERBS:
        p = sub.add_parser(verb.name, help=verb.help, description=verb.help)
        verb.arguments(p)
        p.set_defaults(run=verb.run)
    return top


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``prosip`` console script; returns the exit status."""
    args = parser().parse_args(argv)
    try:
        args.run(args)
    except ProsipError as error:
        print(f"prosip {args.verb}: error: {error}", file=sys.stderr)
        return 1
    return 0
