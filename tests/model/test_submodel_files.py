"""Sub-model files: round trip, the sidecar's record, and every way a file can be bad."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import pytest

import prosip
from prosip.errors import InputFormatError, ModelError, ProsipError
from prosip.io.sidecar import sidecar_path
from prosip.model.aggregation import generate
from prosip.model.em import FitHistory
from prosip.model.prosip import ProSIPModel, SubModel, train
from prosip.model.record import SUBMODEL_FORMAT, load_model, load_submodel, save_submodel
from tests.model.synthetic_demos import FAST, path_table, synthetic_frame

FORMAT_VERSION = SUBMODEL_FORMAT.version


def save_model(model: ProSIPModel, directory: Path) -> list[Path]:
    """Every sub-model k to ``directory/<k>.npz``."""
    return [save_submodel(sub, directory / f"{sub.index}.npz") for sub in model.submodels]


@pytest.fixture(scope="module")
def model() -> ProSIPModel:
    """ProSIP with two series of three trials."""
    return train(synthetic_frame(seed=8), FAST)


@pytest.fixture
def saved(model: ProSIPModel, tmp_path: Path) -> Path:
    """Sub-model 1 written to ``tmp_path/1.npz``."""
    return save_submodel(model.submodels[1], tmp_path / "1.npz")


def test_a_saved_sub_model_loads_back_exactly(model: ProSIPModel, saved: Path) -> None:
    original, loaded = model.submodels[1], load_submodel(saved)
    assert loaded.index == 1 and loaded.config == original.config
    assert loaded.summary == original.summary
    for name in ("mu_z", "sigma_z", "sigma_y"):
        np.testing.assert_array_equal(getattr(loaded.params, name), getattr(original.params, name))
    np.testing.assert_array_equal(loaded.basis.centres, original.basis.centres)
    np.testing.assert_array_equal(loaded.basis.widths, original.basis.widths)
    np.testing.assert_array_equal(loaded.history.mle, original.history.mle)
    np.testing.assert_array_equal(loaded.history.map, original.history.map)


def test_a_saved_model_generates_the_same_motion(model: ProSIPModel, tmp_path: Path) -> None:
    paths = save_model(model, tmp_path / "models")
    assert sorted(p.name for p in (tmp_path / "models").iterdir()) == [
        "0.npz",
        "0.npz-metadata.json",
        "1.npz",
        "1.npz-metadata.json",
        "2.npz",
        "2.npz-metadata.json",
    ]
    loaded = load_model(reversed(paths))
    path = path_table(30)
    np.testing.assert_array_equal(generate(loaded, path).xi, generate(model, path).xi)


def test_the_sidecar_records_versions_training_data_and_objective(
    model: ProSIPModel, saved: Path
) -> None:
    record = json.loads(sidecar_path(saved).read_text())
    assert (record["format_version"], record["prosip_version"]) == (2, prosip.__version__)
    assert record["training"]["series"] == "S1"
    assert (record["training"]["n_trials"], record["training"]["n_points"]) == (3, 360)
    assert record["training"]["feature_names"] == ["mean curvature"]
    assert record["config"]["features"] == "mean"
    assert len(record["objective"]["mle"]) == len(model.submodels[1].history.mle)
    assert np.array(record["basis"]["centres"]).shape == (7, FAST.n_basis, 1)


def test_a_file_of_a_newer_format_version_is_an_input_format_error(saved: Path) -> None:
    sidecar = sidecar_path(saved)
    record = json.loads(sidecar.read_text())
    record["format_version"] = FORMAT_VERSION + 1
    sidecar.write_text(json.dumps(record))
    with pytest.raises(
        InputFormatError, match=f"format version {FORMAT_VERSION + 1}.*upgrade"
    ) as caught:
        load_submodel(saved)
    assert caught.value.path == sidecar


def test_a_truncated_array_file_is_an_input_format_error_naming_it(saved: Path) -> None:
    saved.write_bytes(saved.read_bytes()[:200])
    with pytest.raises(InputFormatError, match="truncated") as caught:
        load_submodel(saved)
    assert caught.value.path == saved and str(saved) in str(caught.value)


def test_a_truncated_sidecar_is_an_input_format_error_naming_it(saved: Path) -> None:
    sidecar = sidecar_path(saved)
    sidecar.write_text(sidecar.read_text()[:100])
    with pytest.raises(InputFormatError, match="not valid JSON") as caught:
        load_submodel(saved)
    assert str(sidecar) in str(caught.value)


def test_a_file_of_another_format_is_an_input_format_error(tmp_path: Path) -> None:
    foreign = tmp_path / "weights.npz"
    np.savez(foreign, w=np.ones(3))
    sidecar_path(foreign).write_text(json.dumps({"format": "keras", "version": 3}))
    with pytest.raises(InputFormatError, match="not a prosip sub-model file: format is 'keras'"):
        load_submodel(foreign)
    sidecar_path(foreign).unlink()
    with pytest.raises(InputFormatError, match="sidecar not found") as caught:
        load_submodel(foreign)
    assert isinstance(caught.value, ProsipError)


def test_an_archive_without_the_model_arrays_is_an_input_format_error(saved: Path) -> None:
    np.savez(saved, w=np.ones(3))
    sidecar = sidecar_path(saved)
    record = json.loads(sidecar.read_text())
    record["arrays"]["sha256"] = hashlib.sha256(saved.read_bytes()).hexdigest()
    sidecar.write_text(json.dumps(record))
    with pytest.raises(InputFormatError, match=r"lacks \['mu_z', 'sigma_z', 'sigma_y'\]"):
        load_submodel(saved)


def test_a_failed_write_leaves_no_file_and_keeps_the_previous_pair(
    model: ProSIPModel, saved: Path
) -> None:
    before = {p.name: p.read_bytes() for p in saved.parent.iterdir()}
    original = model.submodels[1]
    broken = SubModel(
        original.index,
        original.config,
        original.basis,
        original.params,
        FitHistory(mle=np.array([1.0, np.nan]), map=original.history.map),
        original.summary,
    )
    with pytest.raises(InputFormatError, match="cannot write the prosip sub-model"):
        save_submodel(broken, saved)
    with pytest.raises(InputFormatError, match="cannot write the prosip sub-model"):
        save_submodel(broken, saved.parent / "new.npz")
    assert {p.name: p.read_bytes() for p in saved.parent.iterdir()} == before


def test_a_file_name_not_ending_in_npz_is_an_input_format_error(
    model: ProSIPModel, tmp_path: Path
) -> None:
    with pytest.raises(InputFormatError, match=r"must end in \.npz"):
        save_submodel(model.submodels[0], tmp_path / "model.pkl")
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(InputFormatError, match=r"must end in \.npz"):
        load_submodel(tmp_path / "model.json")


def test_a_model_missing_a_sub_model_is_a_model_error(model: ProSIPModel, tmp_path: Path) -> None:
    paths = save_model(model, tmp_path)
    with pytest.raises(ModelError, match=r"indices are \[0, 2\].*files"):
        load_model([paths[0], paths[2]])


def test_no_model_files_is_a_model_error_saying_so() -> None:
    with pytest.raises(ModelError, match="no sub-model files given"):
        load_model([])
