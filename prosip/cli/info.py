"""``prosip info FILE``: what a table, report table, record or model file says about itself:
its schema (columns, types, units, descriptions) and version, and its provenance (the stage,
prosip version and commit, the settings and their hash, and the input and source files with
sizes and checksums). ``--verify`` checks those claims (:mod:`prosip.io.verification`, and a
sub-model's values as ``generate`` reads them) and exits 1 with a line per claim that does not
hold."""

from __future__ import annotations

import argparse
import json
from collections.abc import Iterator
from dataclasses import replace
from typing import TYPE_CHECKING

from prosip.cli.common import Verb, log

if TYPE_CHECKING:
    from prosip.io.fileinfo import FileInfo
    from prosip.io.verification import Verification
    from prosip.tables.provenance import FileRecord, Provenance

__all__ = ["VERBS", "info_lines"]


def _info_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "file",
        help="a prosip table (.parquet), report table (.csv), JSON record or model file (.npz)",
    )
    p.add_argument(
        "--verify",
        action="store_true",
        help="check the file's claims: its provenance's checksums against the files it names "
        "(where found from here), its table kind and units against prosip's schemas, a CSV's "
        "sidecar against its header, a model's sidecar against its arrays; exit 1 with a line "
        "per mismatch",
    )


def cmd_info(args: argparse.Namespace) -> None:
    from prosip.errors import InputFormatError
    from prosip.io.fileinfo import describe_file

    info = describe_file(args.file)
    print("\n".join(info_lines(info, args.file)))
    if not args.verify:
        claims = f"these are the file's claims (prosip info --verify {args.file})"
        print(f"\nverified: nothing; {claims}")
        return
    verification = _verified(args.file, info)
    print("", f"verified: {'; '.join(verification.checked) or 'nothing to check'}", sep="\n")
    for line in verification.unchecked:
        print(f"not verified: {line}")
    for line in verification.mismatches:
        log(f"{args.file}: mismatch: {line}")
    if verification.mismatches:
        count = len(verification.mismatches)
        raise InputFormatError(
            f"{count} of its claims do{'es' if count == 1 else ''} not hold (listed above)",
            path=args.file,
        )


def _verified(path: str, info: FileInfo) -> Verification:
    """The file's claims checked, and a sub-model's values as ``generate`` reads them."""
    from prosip.errors import ProsipError
    from prosip.io.verification import verify_file
    from prosip.model.record import SUBMODEL_FORMAT, load_submodel

    verification = verify_file(path)
    if info.what != SUBMODEL_FORMAT.tag or verification.mismatches:
        return verification
    try:
        load_submodel(path)
    except ProsipError as error:
        return replace(verification, mismatches=(error.message,))
    return replace(verification, checked=(*verification.checked, "values of the sub-model"))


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
