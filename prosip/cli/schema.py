"""``prosip config-schema``: the JSON schema of ``config.yaml``, made from the settings
dataclasses (``workflow/schemas/config.schema.yaml`` is its output, committed)."""

from __future__ import annotations

import argparse
import sys

from prosip.cli.common import Verb

__all__ = ["VERBS"]


def _schema_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--out",
        help="the file to write, e.g. workflow/schemas/config.schema.yaml (default: stdout)",
    )


def cmd_config_schema(args: argparse.Namespace) -> None:
    from prosip.cli.config import schema_text
    from prosip.io.atomic import write_atomic

    text = schema_text()
    if args.out is None:
        sys.stdout.write(text)
        return
    write_atomic(args.out, lambda tmp: tmp.write_text(text, encoding="utf-8"))


VERBS = (
    Verb(
        "config-schema",
        "write the JSON schema of config.yaml (types, ranges, defaults, descriptions) as "
        "the settings dataclasses define it",
        _schema_arguments,
        cmd_config_schema,
    ),
)
