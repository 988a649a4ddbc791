"""The blobby rabbit: a closed, seeded mesh that stands on the floor."""

from __future__ import annotations

import numpy as np
import pytest

from prosip.synth.rabbit import make_rabbit
from tests.synth.watertight import Mesh, assert_closed_single_outward


@pytest.fixture(scope="module")
def rabbit() -> Mesh:
    """The default rabbit."""
    return make_rabbit()


def test_rabbit_is_closed_single_outward_and_stands_on_the_floor(rabbit: Mesh) -> None:
    vertices, faces = rabbit
    assert 60_000 <= len(faces) <= 150_000
    assert_closed_single_outward(vertices, faces)
    assert vertices[:, 2].min() == 0.0
    # Projection onto the exact floor plane leaves flat soles: many vertices exactly on z = 0.
    assert np.count_nonzero(np.abs(vertices[:, 2]) < 1e-9) > 200
    extent = vertices.max(axis=0) - vertices.min(axis=0)
    assert extent[0] == pytest.approx(0.27, rel=0.02)
    assert 0.2 < extent[2] < 0.3 and extent[1] < extent[0]


def test_rabbit_is_deterministic_and_seeded(rabbit: Mesh) -> None:
    again = make_rabbit()
    np.testing.assert_array_equal(rabbit[0], again[0])
    np.testing.assert_array_equal(rabbit[1], again[1])
    assert not np.array_equal(make_rabbit(seed=1)[0], rabbit[0])
