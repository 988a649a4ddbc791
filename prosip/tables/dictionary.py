"""The data dictionary: every table kind's columns, types, units and meaning as Markdown, made
from :data:`prosip.tables.schemas.SCHEMAS` so that it is never written twice
(``docs/data_dictionary.py`` writes it to ``docs/data_dictionary.md``)."""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence

from prosip.tables.schemas import SCHEMAS, Column, TableKind, TableSchema

__all__ = ["data_dictionary"]

_INTRODUCTION = """\
Every Parquet table prosip writes carries its schema and its provenance in its Arrow metadata,
so that pandas, polars, DuckDB or a colleague's own reader can tell what a column is:

- each declared column's field metadata holds its `unit` (SI; `1` for a number without unit,
  empty for names, indices and flags) and its `description`; the column is stored as the Arrow
  type given here;
- the schema metadata key `prosip.schema` holds the table kind and its schema version
  (`{"kind": "features", "version": 2}`; a file of a partitioned dataset adds the columns its
  folders name); `prosip.provenance` what made the table: the stage, the prosip version and git
  commit, the settings and their SHA-256, and the input and source files with their sizes and
  SHA-256; `prosip` what a stage passes to the next (sampling rate, object...).

A CSV report table cannot hold metadata, so its schema and provenance are in a sidecar beside
it, where the W3C's CSV on the Web recommendation looks for them: `validation.csv` has
`validation.csv-metadata.json`, whose `tableSchema` lists each column's `datatype`,
`dc:description` and unit (`schema:unitText`), and whose `prosip.schema` and
`prosip.provenance` are those of a Parquet table. Its Markdown twin ends with a line naming what
made it. A JSON record (a simulation's metrics, the reference check) and a model file's
sidecar hold their provenance under the same key `prosip.provenance`, and a curvature file
(`.npz`) in its array of that name.

`prosip info FILE` prints all of it, for a table, a report table, a record or a model file;
`prosip info --verify FILE` checks it instead of repeating it (the checksums of the files its
provenance names, where they are found; the table kind, version and every unit against the
schemas below, and the values against their ranges; a CSV's sidecar against its header; a
model's sidecar against its arrays and its values) and exits 1 with a line per mismatch. A
stage refuses an input table whose stored schema is another kind's or another version's, or
whose column has another type or unit, naming the file and the column; a table without a
stored schema (your own) is checked by its values: the columns, their types and the plausible
ranges below."""


def data_dictionary(locations: Mapping[TableKind, Sequence[str]]) -> str:
    """The data dictionary as Markdown; ``locations`` gives where the tables of each kind are
    (path patterns such as ``results/<ds>/dataset/features.parquet``)."""
    lines = [
        "# Data dictionary",
        "",
        "<!-- Generated from prosip/tables/schemas.py by `python docs/data_dictionary.py`; "
        "do not edit. -->",
        "",
        _INTRODUCTION,
    ]
    for schema in SCHEMAS.values():
        lines += ["", *_section(schema, locations.get(schema.kind, ()))]
    return "\n".join(lines) + "\n"


def _section(schema: TableSchema, locations: Sequence[str]) -> Iterator[str]:
    """One kind's heading, description, files and table of columns."""
    yield f"## `{schema.kind}` (schema version {schema.version})"
    yield ""
    yield f"{schema.description[0].upper()}{schema.description[1:]}."
    if locations:
        yield f"Files: {', '.join(f'`{path}`' for path in locations)}."
    if schema.extends:
        yield f"It may be read wherever a `{schema.extends}` table is."
    if schema.stored_as == "csv":
        yield "A CSV report table: its schema and provenance are in its `-metadata.json` sidecar."
    yield ""
    yield "| column | type | unit | description | plausible range |"
    yield "|---|---|---|---|---|"
    for column in schema.columns:
        optional = " (optional)" if column.name in schema.optional else ""
        per_model = " (one per sub-model k = 0..N)" if "{k}" in column.name else ""
        yield (
            f"| `{column.name}` | {column.arrow_type} | {column.unit or ''} | "
            f"{column.description}{optional}{per_model} | {_range(column)} |"
        )


def _range(column: Column) -> str:
    """The plausible range and what else a column may hold (missing, infinite, rising)."""
    parts = []
    if column.low is not None or column.high is not None:
        low = "-inf" if column.low is None else f"{column.low:g}"
        high = "inf" if column.high is None else f"{column.high:g}"
        parts.append(f"[{low}, {high}]")
    if column.nan:
        parts.append("NaN where missing")
    if column.infinite:
        parts.append("may be ±inf")
    if column.increasing:
        parts.append("rising strictly")
    return "; ".join(parts)
