"""Where a run's models come from: its own demonstrations, another dataset, or a folder."""

from __future__ import annotations

from pathlib import Path

import pytest

from prosip.errors import ConfigError
from prosip.project.folders import DataFolder
from prosip.project.layout import Layout
from prosip.project.sources import model_names, model_source


def _layout(root: Path, trials: list[tuple[str, str]]) -> Layout:
    return Layout(DataFolder(root), ["o"], {"o": root / "o.ply"}, {"s": "o"}, trials, [], {})


def test_a_dataset_with_demonstrations_trains_its_own_models(tmp_path: Path) -> None:
    own = _layout(tmp_path / "lab", [("s", "t1")])
    source = model_source(None, own, lambda folder: None)
    assert source.layout is own and source.names == ["all", "s"]
    assert source.files() == [Path("results/lab/models/all.npz"), Path("results/lab/models/s.npz")]
    assert source.features == [Path("results/lab/dataset/features.parquet")]


def test_a_dataset_without_demonstrations_needs_models_from_elsewhere(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"lab: has no tracking exports .* set `models`"):
        model_source(None, _layout(tmp_path / "lab", []), lambda folder: None)


def test_another_dataset_provides_its_models_and_features(tmp_path: Path) -> None:
    demo = _layout(tmp_path / "demo", [("s", "t1")])
    source = model_source("data/demo", _layout(tmp_path / "lab", []), lambda folder: demo)
    assert source.layout is demo and source.features == [
        Path("results/demo/dataset/features.parquet")
    ]


def test_a_folder_of_model_files_provides_them_all_first(tmp_path: Path) -> None:
    for name in ("b", "all", "a"):
        (tmp_path / f"{name}.npz").write_bytes(b"")
        (tmp_path / f"{name}.npz-metadata.json").write_text("{}")
    (tmp_path / "stray.npz").write_bytes(b"")  # no sidecar: not a sub-model
    assert model_names(tmp_path) == ["all", "a", "b"]
    source = model_source(str(tmp_path), _layout(tmp_path / "lab", []), lambda folder: None)
    assert source.files()[0] == tmp_path / "all.npz" and source.features == []


def test_a_folder_without_the_combined_model_is_refused(tmp_path: Path) -> None:
    (tmp_path / "a.npz").write_bytes(b"")
    (tmp_path / "a.npz-metadata.json").write_text("{}")
    with pytest.raises(ConfigError, match=r"holds no combined sub-model all.npz .* found: a"):
        model_names(tmp_path)
    with pytest.raises(ConfigError, match="is not a folder of sub-model files"):
        model_names(tmp_path / "missing")
