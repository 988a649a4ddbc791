"""``prosip <verb>``: one verb per workflow rule, in modules that mirror the rule files.

Each verb parses its arguments, reads its inputs, calls one stage and writes its outputs. An
error in the input ends with one line, ``prosip <verb>: error: <file>: <fault>``, and exit
status 1, and leaves no output file behind; bad arguments end with argparse's usage line and
exit status 2. A fault of prosip itself also ends in one line (``internal error``) and status 1;
``PROSIP_DEBUG=1`` shows its traceback.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence

from prosip.cli import batch, dataset, info, model, paths, record, report, robot, schema, synth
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
    *record.VERBS,
    *info.VERBS,
    *schema.VERBS,
    *batch.VERBS,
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
        _check_outputs(args)
        args.run(args)
    except ProsipError as error:
        return _fail(args.verb, str(error))
    except OSError as error:
        # What the checks before it missed: a file that vanished, a device that failed.
        where = f"{error.filename}: " if error.filename else ""
        return _fail(args.verb, f"{where}{error.strerror or error}")
    except KeyboardInterrupt:
        return _fail(args.verb, "interrupted", status=130)
    except Exception as error:
        if os.environ.get("PROSIP_DEBUG"):
            raise
        reason = " ".join(str(error).split())[:300]
        return _fail(
            args.verb,
            f"internal error ({type(error).__name__}: {reason}); please report it with the "
            "command, and run it with PROSIP_DEBUG=1 for the traceback",
        )
    return 0


_OUTPUTS = ("out", "run_out", "xi_out", "weights_out", "markdown")
"""The arguments that name a verb's output files."""

_FOLDERS = ("out_dir", "reference_dir", "by_trial")
"""The arguments that name a verb's output folders."""


def _check_outputs(args: argparse.Namespace) -> None:
    """Refuse unwritable outputs before the verb does any work."""
    from prosip.io.atomic import check_writable

    for name in (*_OUTPUTS, *_FOLDERS):
        if getattr(args, name, None):
            check_writable(getattr(args, name), folder=name in _FOLDERS)


def _fail(verb: str, message: str, status: int = 1) -> int:
    print(f"prosip {verb}: error: {message}", file=sys.stderr)
    return status
