"""``prosip info FILE``: what a table, report table, record or model file says about itself:
its schema (columns, types, units, descriptions) and version, and its provenance (the stage,
prosip version and commit, the settings and their hash, and the input and source files with
sizes and checksums)."""

from __future__ import annotations

import argparse
import json
from collections.abc import Iterator
from typing import TYPE_CHECKING

from prosip.cli.common import Verb

if TYPE_CHECKING:
    from prosip.io.fileinfo import FileInfo
    from prosip.tables.provenance import FileRecord, Provenance

__all__ = ["VERBS", "info_lines"]


def _info_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "file",
        help="a prosip table (.parquet), report table (.csv), JSON record or model file (.npz)",
    )


def cmd_info(args: argparse.Namespace) -> None:
    from prosip.io.fileinfo import describe_file

    print("\n".join(info_lines(describe_file(args.file), args.file)))


def info_lines(info: FileInfo, name: str) -> list[str]:
    """The report of ``prosip info`` on the file ``name``, line by line."""
    version = "none stored" if info.version is None else str(info.version)
    label = "format" if info.rows is None else "schema"  # a model file's record format
    heading = f"{name}: {info.what}"
    if info.what != "JSON record":  # a record's keys are its own: it has no version
        heading += f", {label} version {version}"
    lines = [heading]
    if info.rows is not None:
        groups = "" if info.row_groups is None else f" in {info.row_groups} row group(s)"
        lines.append(f"rows: {info.rows}{groups}")
    if info.partitioning:
        lines.append(f"partitioned by: {', '.join(info.partitioning)} (the folder names)")
    lines.append("")
    lines.extend(_columns(info))
    if info.meta:
        lines += ["", f"metadata: {json.dumps(info.meta, sort_keys=True)}"]
    lines.append("")
    lines.extend(_provenance(info.provenance))
    return lines


def _columns(info: FileInfo) -> Iterator[str]:
    """The columns as an aligned table: name, type, unit, description."""
    rows = [("column", "type", "unit", "description")]
    rows += [(f.name, f.type, f.unit or "-", f.description) for f in info.fields]
    widths = [max(len(row[i]) for row in rows) for i in range(3)]
    for row in rows:
        cells = [cell.ljust(width) for cell, width in zip(row[:3], widths, strict=True)]
        yield "  ".join([*cells, row[3]]).rstrip()


def _provenance(provenance: Provenance | None) -> Iterator[str]:
    """What made the file: stage, version, commit, arguments, settings, inputs, sources."""
    if provenance is None:
        yield "provenance: none stored (written before prosip stored it)"
        return
    commit = provenance.git_commit or "unknown (not run from a git checkout)"
    version = provenance.prosip_version
    yield f"made by: prosip {provenance.stage} (prosip {version}, commit {commit})"
    if provenance.arguments:
        yield f"arguments: {json.dumps(provenance.arguments, sort_keys=True)}"
    yield f"settings sha256: {provenance.settings_sha256}"
    yield "settings:"
    for section, values in sorted(provenance.settings.items()):
        yield f"  {section}: {json.dumps(values, sort_keys=True)}"
    yield from _files("inputs", provenance.inputs)
    yield from _files("sources", provenance.sources)


def _files(title: str, files: tuple[FileRecord, ...]) -> Iterator[str]:
    yield f"{title} ({len(files)}):"
    if not files:
        yield "  none"
    for f in files:
        yield f"  {f.path}  {f.size} bytes  sha256 {f.sha256}"


VERBS = (
    Verb(
        "info",
        "show a table's or model file's schema, units, settings and source files",
        _info_arguments,
        cmd_info,
    ),
)
