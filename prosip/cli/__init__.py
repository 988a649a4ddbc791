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

from prosip.cli import (
    batch,
    dataset,
    info,
    model,
    paths,
    record,
    report,
    robot,
    schema,
    snapshot,
    synth,
)
from prosip.cli.common import Outcome, Verb
from prosip.errors import ProsipError

__all__ = [
    "NOT_PATHS",
    "OUTPUT_FILES",
    "OUTPUT_FOLDERS",
    "VERBS",
    "input_paths",
    "main",
    "output_options",
    "parser",
    "run",
]

VERBS: tuple[Verb, ...] = (
    *synth.VERBS,
    *dataset.VERBS,
    *model.VERBS,
    *paths.VERBS,
    *robot.VERBS,
    *report.VERBS,
    *record.VERBS,
    *snapshot.VERBS,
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
        # the names a message gives the arguments: the option, or a positional's name
        names = {a.dest: (a.option_strings or [a.dest])[-1] for a in p._actions}
        p.set_defaults(run=verb.run, option_names=names)
    return top


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``prosip`` console script; returns the exit status."""
    return run(argv).status


def run(argv: Sequence[str] | None = None) -> Outcome:
    """Run one verb (argparse's refusal of its arguments exits, as for the console script)."""
    args = parser().parse_args(argv)
    try:
        _check_outputs(args)
        args.run(args)
    except ProsipError as error:
        return _fail(args.verb, str(error), refused=True)
    except OSError as error:
        # What the checks before it missed: a file that vanished, a device that failed.
        where = f"{error.filename}: " if error.filename else ""
        return _fail(args.verb, f"{where}{error.strerror or error}", refused=True)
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
    return Outcome(args.verb, 0)


OUTPUT_FILES = (
    "out", "run_out", "xi_out", "weights_out", "markdown", "failure_record", "screenshots"
)  # fmt: skip
"""The arguments that name a verb's output files."""

OUTPUT_FOLDERS = ("out_dir", "reference_dir", "by_trial")
"""The arguments that name a verb's output folders."""

REPLACED_WHOLE = ("by_trial",)
"""The output folders a verb replaces whole (the others it writes its files into: a
``demonstration`` given ``trial/raw.parquet`` fills the rest of ``trial/``)."""


def _check_outputs(args: argparse.Namespace) -> None:
    """Refuse, before the verb does any work, outputs that cannot be written, that would
    write over an input or over each other, or folders to replace that hold files prosip did
    not write."""
    from prosip.io.atomic import check_apart, check_replaceable, check_writable

    for name in (*OUTPUT_FILES, *OUTPUT_FOLDERS):
        for path in _given(getattr(args, name, None)):
            check_writable(path, folder=name in OUTPUT_FOLDERS)
            if name in REPLACED_WHOLE:
                check_replaceable(path)
    whole = {args.option_names[name] for name in REPLACED_WHOLE if name in args.option_names}
    check_apart(output_options(args), input_paths(args), whole)


def _given(value: str | list[str] | None) -> list[str]:
    """An output argument's paths: none, one, or a list's (``--out A.png B.png``)."""
    if not value:
        return []
    return [str(v) for v in value] if isinstance(value, list) else [str(value)]


NOT_PATHS = frozenset(
    {"verb", "run", "settings", "settings_sections", "method", "series", "trial", "trials",
     "object", "rigid_body", "name", "labels", "up", "commands"}
)  # fmt: skip
"""The arguments that never name a file: names, choices and JSON (``--curvature`` names a
scale for ``train`` and a file for ``record-dataset``: a path when it is one)."""


def output_options(args: argparse.Namespace) -> dict[str, str]:
    """The outputs a verb was given, by option (``--out``; a positional by its name; ``--out
    [1]`` for the second of a list)."""
    found: dict[str, str] = {}
    for name in (*OUTPUT_FILES, *OUTPUT_FOLDERS):
        value = getattr(args, name, None)
        option = args.option_names.get(name, name)
        if isinstance(value, list):
            found |= {f"{option} [{i}]": path for i, path in enumerate(_given(value))}
        elif value:
            found[option] = str(value)
    return found


def input_paths(args: argparse.Namespace) -> dict[str, str]:
    """The existing files and folders among a verb's other arguments, by option (``--models
    [2]`` for the third of a list; ``--motion NAME=FILE`` by its file)."""
    found = {}
    for name, value in vars(args).items():
        if name in NOT_PATHS or name in OUTPUT_FILES or name in OUTPUT_FOLDERS:
            continue
        values = value if isinstance(value, list) else [value]
        for i, item in enumerate(v for v in values if isinstance(v, str)):
            path = item if os.path.lexists(item) else item.partition("=")[2]
            if path and os.path.lexists(path):
                option = args.option_names[name]
                found[option + (f" [{i}]" if isinstance(value, list) else "")] = path
    if getattr(args, "dataset", None):
        found |= _object_meshes(args.dataset, args.option_names["dataset"])
    return found


def _object_meshes(dataset: str, option: str) -> dict[str, str]:
    """The mesh files the dataset description names, as inputs (``prosip surface --out`` given
    an object's own mesh would write over it); none if it does not read, which the verb itself
    reports."""
    from prosip.project.description import read_description

    try:
        description = read_description(dataset)
    except ProsipError:
        return {}
    return {
        f"the mesh of object {name!r} in {option}": str(path)
        for name, path in description.objects.items()
        if os.path.lexists(path)
    }


def _fail(verb: str, message: str, status: int = 1, refused: bool = False) -> Outcome:
    line = f"prosip {verb}: error: {message}"
    print(line, file=sys.stderr)
    return Outcome(verb, status, line, refused)
