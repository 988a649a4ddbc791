"""A sub-model as plain data: the record round-trips exactly and a malformed one is refused."""

from __future__ import annotations

import json

import numpy as np
import pytest

from prosip.errors import ModelError
from prosip.model.prosip import train
from prosip.model.record import ARRAY_NAMES, record_from_submodel, submodel_from_record
from tests.model.synthetic_demos import FAST, synthetic_frame


def test_a_record_is_json_and_arrays_and_gives_the_sub_model_back() -> None:
    sub = train(synthetic_frame(seed=8), FAST).submodels[1]
    arrays, meta = record_from_submodel(sub)
    assert tuple(arrays) == ARRAY_NAMES
    back = submodel_from_record(json.loads(json.dumps(meta)), arrays)
    assert back.index == 1 and back.config == sub.config and back.summary == sub.summary
    np.testing.assert_array_equal(back.params.sigma_z, sub.params.sigma_z)
    np.testing.assert_array_equal(back.basis.widths, sub.basis.widths)
    np.testing.assert_array_equal(back.history.map, sub.history.map)


@pytest.mark.parametrize(
    ("damage", "message"),
    [
        (lambda meta, arrays: meta.pop("training"), "'training'"),
        (lambda meta, arrays: arrays.update(mu_z=np.zeros(3)), "array shapes"),
        (lambda meta, arrays: meta["config"].update(n_basis=0), "config.n_basis is 0"),
    ],
)
def test_a_malformed_record_is_a_model_error(damage: object, message: str) -> None:
    arrays, meta = record_from_submodel(train(synthetic_frame(seed=8), FAST).submodels[0])
    damage(meta, arrays)  # type: ignore[operator]
    with pytest.raises(ModelError, match=message):
        submodel_from_record(meta, arrays)


def test_a_version_1_record_read_the_object_normalised_curvatures() -> None:
    arrays, meta = record_from_submodel(train(synthetic_frame(seed=8), FAST).submodels[0])
    del meta["config"]["curvature"]
    assert submodel_from_record({**meta, "format_version": 1}, arrays).config.curvature == "object"
