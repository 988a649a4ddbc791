"""Table kinds: one enum member a kind, one schema a member, and the names files store are the
strings they always were."""

from __future__ import annotations

import json

from prosip.tables.schemas import SCHEMAS, TableKind, table_kind


def test_every_table_kind_has_one_schema_under_its_own_name() -> None:
    assert list(SCHEMAS) == list(TableKind)
    assert all(schema.kind is kind for kind, schema in SCHEMAS.items())


def test_a_kind_is_stored_and_shown_by_the_name_files_have_always_had() -> None:
    assert [str(kind) for kind in TableKind] == [
        "raw", "truth", "filtered", "tool", "segmented", "projected", "wrench", "features",
        "dataset",
        "path", "motion", "trajectory", "run", "evaluation", "model_evaluation",
        "model_summary", "validation",
    ]  # fmt: skip
    assert json.dumps({"kind": TableKind.MODEL_SUMMARY}) == '{"kind": "model_summary"}'
    assert f"a {TableKind.RAW} table" == "a raw table"


def test_a_stored_name_gives_back_its_kind_and_an_unknown_one_none() -> None:
    assert table_kind("dataset") is TableKind.DATASET
    assert table_kind("Dataset") is None and table_kind("mesh") is None
    assert SCHEMAS[TableKind.DATASET].serves_as(TableKind.FEATURES)
    assert not SCHEMAS[TableKind.FEATURES].serves_as(TableKind.DATASET)
