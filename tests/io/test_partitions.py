"""The dataset as a hive-partitioned Parquet dataset (``prosip dataset --by-trial``): DuckDB and
polars read it as pandas reads the single file, and each file keeps its schema and its own
trial's provenance."""

from __future__ import annotations

import json
from pathlib import Path

import duckdb
import numpy as np
import pandas as pd
import polars as pl
import pyarrow.parquet as pq
import pytest

from prosip.io.arrow_schema import SCHEMA_KEY
from prosip.io.partitions import partition_folder
from prosip.io.provenance import make_provenance, read_provenance
from prosip.io.tables import read_table_with_meta, write_table
from prosip.tables.metadata import DatasetMeta
from prosip.tables.schemas import TableKind
from tests.chain import ok
from tests.model.synthetic_demos import synthetic_frame


@pytest.fixture(scope="module")
def dataset(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Three series of two or three trials, through ``prosip dataset --by-trial``; in the
    returned folder: ``features.parquet`` and ``by_trial/``."""
    folder = tmp_path_factory.mktemp("dataset")
    frame = synthetic_frame(seed=11, trials_per_series=(2, 3, 2), n_points=40)
    trials = []
    for (series, trial), rows in frame.groupby(["series", "trial"], sort=False):
        path = folder / "trials" / f"{series}_{trial}.parquet"
        made = make_provenance("features", None, [], {"series": series, "trial": trial})
        write_table(rows.reset_index(drop=True), path, kind=TableKind.FEATURES, provenance=made)
        trials.append(str(path))
    ok("dataset", *trials, "--out", str(folder / "features.parquet"),
       "--by-trial", str(folder / "by_trial"))  # fmt: skip
    return folder


def test_duckdb_averages_each_series_of_the_partitions_as_pandas_does_the_file(
    dataset: Path,
) -> None:
    files = dataset / "by_trial" / "**" / "*.parquet"
    query = (
        f"SELECT series, avg(d_z) AS d_z FROM read_parquet('{files}', hive_partitioning = true) "
        "GROUP BY series ORDER BY series"
    )
    ours = duckdb.sql(query).df()
    single = pd.read_parquet(dataset / "features.parquet")
    expected = single.groupby("series")["d_z"].mean()
    assert list(ours["series"]) == list(expected.index) == ["S1", "S2", "S3"]
    np.testing.assert_allclose(ours["d_z"], expected.to_numpy(), rtol=1e-12)


def test_duckdb_reads_one_series_from_its_folders_alone(dataset: Path) -> None:
    files = dataset / "by_trial" / "series=S2" / "**" / "*.parquet"
    count = duckdb.sql(
        f"SELECT count(*) FROM read_parquet('{files}', hive_partitioning = true)"
    ).fetchall()
    single = pd.read_parquet(dataset / "features.parquet")
    assert count == [((single["series"] == "S2").sum(),)]


def test_polars_scans_the_partitions_to_the_rows_pandas_reads_from_the_file(
    dataset: Path,
) -> None:
    scanned = (
        pl.scan_parquet(dataset / "by_trial" / "**" / "*.parquet", hive_partitioning=True)
        .sort("series", "trial", "sample")
        .collect()
        .to_pandas()
    )
    single = pd.read_parquet(dataset / "features.parquet")
    single = single.sort_values(["series", "trial", "sample"], ignore_index=True)
    columns = list(single.columns)
    assert sorted(scanned.columns) == sorted(columns)
    pd.testing.assert_frame_equal(
        scanned[columns].astype({"series": str, "trial": str}),
        single.astype({"series": str, "trial": str}),
        check_dtype=False,
    )


def test_each_partition_keeps_the_schema_and_its_own_trials_provenance(dataset: Path) -> None:
    part = dataset / "by_trial" / "series=S2" / "trial=T3" / "part-0.parquet"
    schema = pq.read_schema(part)
    stored = json.loads(schema.metadata[SCHEMA_KEY])
    assert stored == {"kind": "dataset", "version": 2, "partitioning": ["series", "trial"]}
    assert "series" not in schema.names and schema.field("d_z").metadata[b"unit"] == b"m"
    made = read_provenance(part)
    assert made is not None and [Path(f.path).name for f in made.inputs] == ["S2_T3.parquet"]
    whole = read_provenance(dataset / "features.parquet")
    assert whole is not None and len(whole.inputs) == 7
    assert pq.ParquetFile(part).metadata.num_row_groups == 1


def test_the_single_file_is_a_dataset_table_of_every_trial(dataset: Path) -> None:
    path = dataset / "features.parquet"
    table, meta = read_table_with_meta(path, TableKind.DATASET, DatasetMeta.from_json)
    assert meta == DatasetMeta(7) and len(table) == 7 * 40


def test_a_rewritten_partitioned_dataset_keeps_no_stale_trial(
    dataset: Path, tmp_path: Path
) -> None:
    out = tmp_path / "by_trial"
    first, second = (str(dataset / "trials" / f"S1_{t}.parquet") for t in ("T1", "T2"))
    ok("dataset", first, second, "--out", str(tmp_path / "f.parquet"), "--by-trial", str(out))
    assert (out / "series=S1" / "trial=T2" / "part-0.parquet").is_file()
    ok("dataset", first, "--out", str(tmp_path / "f.parquet"), "--by-trial", str(out))
    assert sorted(p.relative_to(out).as_posix() for p in out.rglob("*.parquet")) == [
        "series=S1/trial=T1/part-0.parquet"
    ]


def test_a_name_a_folder_cannot_hold_is_percent_encoded() -> None:
    assert partition_folder({"series": "a/b=c", "trial": "t 1"}) == Path(
        "series=a%2Fb%3Dc", "trial=t 1"
    )
