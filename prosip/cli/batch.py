"""``prosip batch``: several verbs one after the other in one process, as if each were run on
its own (the same outputs, byte for byte), without starting Python and importing the stages'
libraries again for each. The workflow runs a series' trials so, and a path's stages in two
jobs (its motions, among them one ``prosip generate --method <name>`` for each method of
:mod:`prosip.model.methods`, then the robot's). The log gives each command's wall and CPU
seconds (``benchmarks/bench_recordings.py`` reads them)."""

from __future__ import annotations

import argparse
import shlex
import time
from pathlib import Path

from prosip.cli.common import Outcome, Verb, log, made_by
from prosip.errors import ConfigError, ProsipError

__all__ = ["VERBS"]


_REQUIRED, _TRIED = "command", "try"


def _batch_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "-c",
        "--command",
        dest="commands",
        action="append",
        required=True,
        type=lambda text: (_REQUIRED, text),
        metavar="'VERB ARGS'",
        help="one verb and its arguments, quoted as for a shell (repeat for each)",
    )
    p.add_argument(
        "-t",
        "--try",
        dest="commands",
        action="append",
        type=lambda text: (_TRIED, text),
        metavar="'VERB ARGS'",
        help=(
            "a verb whose refusal is a warning and does not end the batch (e.g. a picture "
            "that needs a renderer); it runs where it stands among the commands"
        ),
    )
    p.add_argument(
        "--failure-record",
        metavar="FILE",
        help=(
            "when a command refuses its input or its task, write this JSON record of the "
            "refusal (the --label values, the verb, its one-line error), remove what that "
            "command and the ones after it would have written, and end with status 0: a "
            "workflow then goes on with its other jobs and reports this one as failed"
        ),
    )
    p.add_argument(
        "--label",
        dest="labels",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="what the failure record says it is about, e.g. object=sink_a (repeat)",
    )


def cmd_batch(args: argparse.Namespace) -> None:
    """Run each ``--command`` and ``--try`` in turn; the first command that fails ends the
    batch (with ``--failure-record``, a refusal is recorded instead).

    Raises:
        ConfigError: a command is empty, unparsable or itself a batch, or a label is not
            KEY=VALUE (before any runs).
        ProsipError: a command failed (its own error is on stderr before it).
    """
    labels = _labels(args.labels)
    commands = [(kind, _argv(text)) for kind, text in args.commands]
    for i, (kind, argv) in enumerate(commands, start=1):
        outcome = _timed(argv, f"{i} of {len(commands)}")
        if outcome.status == 0:
            continue
        if kind == _TRIED and outcome.refused:
            log(f"prosip batch: warning: command {i} (prosip {argv[0]}) was refused; going on")
            continue
        if args.failure_record and outcome.refused:
            _record_failure(args.failure_record, labels, outcome, [c for _, c in commands[i - 1 :]])
            return
        raise ProsipError(
            f"command {i} of {len(commands)} (prosip {argv[0]}) failed with status "
            f"{outcome.status}; the {len(commands) - i} after it did not run"
        )


def _argv(text: str) -> list[str]:
    try:
        argv = shlex.split(text)
    except ValueError as error:
        raise ConfigError(f"command {text!r} cannot be split into arguments ({error})") from error
    if not argv or argv[0] == "batch":
        raise ConfigError(f"command {text!r}: give a verb other than batch and its arguments")
    return argv


def _labels(items: list[str]) -> dict[str, str]:
    pairs = [item.partition("=") for item in items]
    bad = [item for item, (key, sep, _) in zip(items, pairs, strict=True) if not key or not sep]
    if bad:
        raise ConfigError(f"labels must be KEY=VALUE, got {', '.join(map(repr, bad))}")
    return {key: value for key, _, value in pairs}


def _timed(argv: list[str], which: str) -> Outcome:
    """Run one verb, logging its wall and CPU seconds."""
    from prosip.cli import run

    log(f"prosip batch: {which}: prosip {shlex.join(argv)}")
    start, cpu = time.perf_counter(), time.process_time()
    try:
        outcome = run(argv)
    except SystemExit as stop:  # argparse's refusal of the command's arguments
        outcome = Outcome(argv[0], stop.code if isinstance(stop.code, int) else 2)
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu
    log(f"prosip batch: {which}: {wall:.2f} s wall, {cpu:.2f} s CPU")
    return outcome


def _record_failure(
    file: str, labels: dict[str, str], outcome: Outcome, unrun: list[list[str]]
) -> None:
    """Write the failure record and remove the outputs of the refused command and of those
    after it, so that none of an earlier run's is taken for this one's."""
    from prosip.cli import output_options, parser
    from prosip.io.jsonfile import write_json

    for argv in unrun:
        for output in output_options(parser().parse_args(argv)).values():
            Path(output).unlink(missing_ok=True)
    record = {**labels, "failed_verb": outcome.verb, "failure": outcome.error}
    write_json(file, record, provenance=made_by("batch", [], None, **labels))
    log(f"prosip batch: {file}: {outcome.error}")


VERBS = (
    Verb(
        "batch",
        "run several verbs one after the other in one process (-c 'VERB ARGS' for each)",
        _batch_arguments,
        cmd_batch,
    ),
)
