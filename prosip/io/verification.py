"""Checking what a prosip file says about itself (``prosip info --verify``) instead of
repeating it: the checksums of the files its provenance names, against those files where they
are found; its table kind, schema version and every column's type and unit, against this
prosip's schemas, and its values against the kind's plausible ranges; a report table's sidecar
against the CSV's own header; a record's sidecar against its archive.

Each claim that does not hold is one line; a claim that cannot be checked here (a named file
that is not found from the working folder) is listed apart, so that nothing is said to hold
that was not looked at.
"""

from __future__ import annotations

import csv
import json
import zipfile
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from prosip.errors import ProsipError
from prosip.io.arrow_schema import UNIT, StoredSchema, stored_schema
from prosip.io.csv_tables import CSVW_TYPES, read_csv_metadata
from prosip.io.provenance import file_record, read_provenance
from prosip.io.sidecar import sidecar_path
from prosip.tables.provenance import PROVENANCE_KEY, FileRecord
from prosip.tables.schemas import ARROW_TYPES, SCHEMAS, TableKind, TableSchema, table_kind

__all__ = ["Verification", "verify_file"]


@dataclass(frozen=True)
class Verification:
    """What checking a file's claims found.

    Attributes:
        mismatches: one line per claim that does not hold.
        checked: what was checked, one short phrase each.
        unchecked: what could not be checked here, one line each.
    """

    mismatches: tuple[str, ...]
    checked: tuple[str, ...]
    unchecked: tuple[str, ...]


@dataclass(frozen=True)
class _Claim:
    """A column as a file declares it: its name, stored type and unit (None: none stored)."""

    name: str
    type: str
    unit: str | None


def verify_file(path: str | Path) -> Verification:
    """Check the claims of a prosip table (``.parquet``), report table (``.csv``), record or
    curvature file (``.npz``) or JSON record (``.json``) described by
    :func:`prosip.io.fileinfo.describe_file`.

    Raises:
        InputFormatError: the file cannot be read at all (as ``describe_file`` refuses it).
    """
    path = Path(path)
    checks: list[tuple[str, list[str]]] = []
    if path.suffix == ".parquet":
        checks.append(("schema, units and values", list(_parquet_mismatches(path))))
    elif path.suffix == ".csv":
        checks.append(("sidecar against the header, schema and units", list(_csv_mismatches(path))))
    elif path.suffix == ".npz" and sidecar_path(path).is_file():
        checks.append(("sidecar against the archive", list(_record_mismatches(path))))
    provenance = read_provenance(path)
    # a source read by the stage itself is both an input and a source: checked once
    files = (
        ()
        if provenance is None
        else tuple(dict.fromkeys((*provenance.inputs, *provenance.sources)))
    )
    found = [f for f in files if Path(f.path).is_file()]
    if files:
        checks.append(
            (f"{len(found)} of {len(files)} checksums", list(_checksum_mismatches(found)))
        )
    unchecked = tuple(
        f"{f.path}: not found from {Path.cwd()}; its checksum is not verified"
        for f in files
        if f not in found
    )
    if provenance is None:
        unchecked += ("provenance: none stored; no checksum to verify",)
    return Verification(
        mismatches=tuple(line for _, lines in checks for line in lines),
        checked=tuple(what for what, _ in checks),
        unchecked=unchecked,
    )


def _checksum_mismatches(files: Iterable[FileRecord]) -> Iterator[str]:
    """A line for each file whose size or SHA-256 is no longer what provenance recorded."""
    for record in files:
        now = file_record(record.path)
        if (now.size, now.sha256) != (record.size, record.sha256):
            yield (
                f"{record.path}: changed since it was read: {record.size} bytes, sha256 "
                f"{record.sha256[:16]}... recorded; {now.size} bytes, sha256 "
                f"{now.sha256[:16]}... now"
            )


def _parquet_mismatches(path: Path) -> Iterator[str]:
    """The stored schema against this prosip's, then the values against the kind's ranges."""
    parquet = pq.ParquetFile(path)
    stored = stored_schema(parquet.schema_arrow, path)
    if stored is None:
        yield "stores no table kind or schema: its columns' units are not declared"
        return
    claims = [_Claim(f.name, str(f.type), _unit(f.metadata)) for f in parquet.schema_arrow]
    schema = _schema(stored)
    if isinstance(schema, str):
        yield schema
        return
    lines = list(_column_mismatches(schema, claims, stored.partitioning, _arrow_type))
    yield from lines
    if not lines:
        yield from _value_mismatches(schema, parquet, stored.partitioning)


def _unit(metadata: dict[bytes, bytes] | None) -> str | None:
    raw = (metadata or {}).get(UNIT)
    return None if raw is None else raw.decode(errors="replace")


def _arrow_type(kind: str) -> tuple[str, ...]:
    """The Arrow types a column of a declared kind may be stored as."""
    alias = ARROW_TYPES[kind]
    return ("string", "large_string") if alias == "string" else (str(pa.type_for_alias(alias)),)


def _csv_type(kind: str) -> tuple[str, ...]:
    return (CSVW_TYPES[kind],)


def _schema(stored: StoredSchema) -> TableSchema | str:
    """This prosip's schema of a stored kind and version, or why there is none."""
    known = table_kind(stored.kind)
    if known is None:
        kinds = ", ".join(k.value for k in TableKind)
        return f"table kind {stored.kind!r} is none of prosip's ({kinds})"
    schema = SCHEMAS[known]
    if stored.version != schema.version:
        return (
            f"schema version {stored.version} of the {known} table; this prosip's is "
            f"{schema.version}"
        )
    return schema


def _column_mismatches(
    schema: TableSchema,
    claims: Sequence[_Claim],
    partitioning: Sequence[str],
    allowed: Callable[[str], tuple[str, ...]],
) -> Iterator[str]:
    """A line for each column missing from the kind, not of it, or of another type or unit
    (``allowed`` gives the stored types of a declared kind of column)."""
    where = f"the {schema.kind} table (schema version {schema.version})"
    names = {claim.name for claim in claims}
    for name in schema.required:
        if name not in names and name not in partitioning:
            yield f"lacks column {name!r} of {where}"
    for claim in claims:
        declared = schema.column(claim.name)
        if declared is None:
            yield f"column {claim.name!r} is not a column of {where}"
            continue
        if claim.type not in allowed(declared.kind):
            yield (
                f"column {claim.name!r} is stored as {claim.type}; {where} stores it as "
                f"{' or '.join(allowed(declared.kind))}"
            )
        if claim.unit != declared.unit:
            found = "no unit" if claim.unit is None else f"unit {claim.unit!r}"
            yield (
                f"column {claim.name!r} declares {found}; in {where} its unit is "
                f"{declared.unit!r} ({declared.description})"
            )


def _value_mismatches(
    schema: TableSchema, parquet: pq.ParquetFile, partitioning: Sequence[str]
) -> Iterator[str]:
    """The first value outside the kind's plausible range, if any."""
    table = parquet.read().to_pandas()
    required = [name for name in schema.required if name not in partitioning]
    try:
        schema.check(table, required=required)
    except ProsipError as error:
        yield _without_path(error)


def _without_path(error: ProsipError) -> str:
    row = "" if error.row is None else f"row {error.row}: "
    return f"{row}{error.message}"


def _csv_mismatches(path: Path) -> Iterator[str]:
    """The sidecar's columns against the CSV's header, and its schema against prosip's."""
    metadata = read_csv_metadata(path)
    if metadata is None:
        yield f"has no sidecar {sidecar_path(path).name}: its columns are not described"
        return
    described = [c.name for c in metadata.columns]
    header = _csv_header(path)
    if header != described:
        yield (
            f"its sidecar {sidecar_path(path).name} describes the columns {described}; the "
            f"CSV's header is {header}"
        )
        return
    schema = _schema(metadata.schema)
    if isinstance(schema, str):
        yield schema
    else:
        claims = [_Claim(c.name, c.datatype, c.unit) for c in metadata.columns]
        yield from _column_mismatches(schema, claims, (), _csv_type)


def _csv_header(path: Path) -> list[str]:
    with path.open(encoding="utf-8", newline="") as stream:
        return next(csv.reader(stream), [])


def _record_mismatches(path: Path) -> Iterator[str]:
    """A record's sidecar against its archive: the SHA-256 and the array names."""
    sidecar = sidecar_path(path)
    try:
        meta = json.loads(sidecar.read_text(encoding="utf-8"))
        arrays = meta["arrays"]
        digest, names = str(arrays["sha256"]), [str(n) for n in arrays["names"]]
    except (ValueError, KeyError, TypeError) as error:
        yield f"its sidecar {sidecar.name} does not describe its arrays ({error})"
        return
    now = file_record(path).sha256
    if now != digest:
        yield (
            f"its sidecar {sidecar.name} records sha256 {digest[:16]}...; the archive's is "
            f"{now[:16]}...: replaced or from another save"
        )
    try:
        with np.load(path, allow_pickle=False) as archive:
            held = [name for name in archive.files if name != PROVENANCE_KEY]
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as error:
        yield f"not a readable .npz archive ({error})"
        return
    if held != names:
        yield f"its sidecar {sidecar.name} names the arrays {names}; the archive holds {held}"
