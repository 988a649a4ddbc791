"""``prosip evaluate-model --series`` in parts and ``report-model-evaluation``: the same
summary as the whole comparison in one job."""

from __future__ import annotations

from pathlib import Path

import pytest

from prosip.cli import main
from prosip.io.tables import write_table
from tests.model.synthetic_demos import synthetic_frame

FAST = '{"model": {"curvature": "object", "mle_max_iter": 20, "map_max_iter": 3}}'


@pytest.fixture(scope="module")
def features(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("evaluation") / "features.parquet"
    write_table(synthetic_frame(seed=2, trials_per_series=(3, 3), n_points=60), path)
    return path


def test_the_series_parts_pool_to_the_summary_of_the_whole(features: Path, tmp_path: Path) -> None:
    whole = tmp_path / "whole.csv"
    argv = ["evaluate-model", "--features", str(features), "--settings", FAST]
    assert main([*argv, "--out", str(whole)]) == 0
    parts = [tmp_path / f"{series}.csv" for series in ("S1", "S2")]
    for series, part in zip(("S1", "S2"), parts, strict=True):
        assert main([*argv, "--series", series, "--out", str(part)]) == 0
    pooled = tmp_path / "pooled.csv"
    assert main(["report-model-evaluation", *map(str, parts), "--out", str(pooled)]) == 0
    assert pooled.read_bytes() == whole.read_bytes()


def test_an_unknown_series_is_named_with_the_known_ones(
    features: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "S9.csv"
    argv = ["evaluate-model", "--features", str(features), "--series", "S9", "--out", str(out)]
    assert main([*argv, "--settings", FAST]) == 1
    assert "no series 'S9' in the feature table (it has S1, S2)" in capsys.readouterr().err
    assert not out.exists()
