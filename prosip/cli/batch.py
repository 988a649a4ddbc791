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

from prosip.cli.common import Verb, log
from prosip.errors import ConfigError, ProsipError

__all__ = ["VERBS"]


def _batch_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "-c",
        "--command",
        dest="commands",
        action="append",
        required=True,
        metavar="'VERB ARGS'",
        help="one verb and its arguments, quoted as for a shell (repeat for each)",
    )


def cmd_batch(args: argparse.Namespace) -> None:
    """Run each ``--command`` in turn; the first that fails ends the batch.

    Raises:
        ConfigError: a command is empty, unparsable or itself a batch (before any runs).
        ProsipError: a command failed (its own error is on stderr before it).
    """
    from prosip.cli import main

    commands = []
    for text in args.commands:
        try:
            argv = shlex.split(text)
        except ValueError as error:
            raise ConfigError(
                f"command {text!r} cannot be split into arguments ({error})"
            ) from error
        if not argv or argv[0] == "batch":
            raise ConfigError(f"command {text!r}: give a verb other than batch and its arguments")
        commands.append(argv)
    for i, argv in enumerate(commands, start=1):
        log(f"prosip batch: {i} of {len(commands)}: prosip {shlex.join(argv)}")
        start, cpu = time.perf_counter(), time.process_time()
        try:
            status = main(argv)
        except SystemExit as stop:  # argparse's refusal of the command's arguments
            status = stop.code if isinstance(stop.code, int) else 2
        wall, cpu = time.perf_counter() - start, time.process_time() - cpu
        log(f"prosip batch: {i} of {len(commands)}: {wall:.2f} s wall, {cpu:.2f} s CPU")
        if status != 0:
            raise ProsipError(
                f"command {i} of {len(commands)} (prosip {argv[0]}) failed with status "
                f"{status}; the {len(commands) - i} after it did not run"
            )


VERBS = (
    Verb(
        "batch",
        "run several verbs one after the other in one process (-c 'VERB ARGS' for each)",
        _batch_arguments,
        cmd_batch,
    ),
)
