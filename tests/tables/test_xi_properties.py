"""Properties of xi, the TCP pose in the contact frame C, over hypothesis-drawn poses.

xi is a relative pose: moving the tool and the contact frame by the same rigid transform M
(a rotation from a random unit quaternion, a translation within +-2 m) leaves it unchanged, and
its quaternion is the one with ``w >= 0`` whatever sign the poses' quaternions were given in.

Tolerance 1e-9: the poses are within a few metres of the origin, so every step (a 4x4 product,
an inversion, a matrix-to-quaternion conversion) is exact to a few 1e-16 m or rad; 1e-9 leaves
six orders of magnitude and still catches any real dependence on M. Two exceptions, both of the
representation, not of the code: at a half-turn (``w = 0``, which hypothesis does draw) q and -q
both have ``w >= 0`` and rounding picks either, so there the rotation is compared rather than
the sign of ``q_vec``; and a rotation rebuilt from ``q_vec`` alone is only good to about 1e-8
near a half-turn (:data:`REBUILT_ATOL`).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.typing import NDArray

from prosip.tables.columns import pose_columns
from prosip.tables.poses import poses_from_table
from prosip.tables.xi import transform_from_xi, xi_from_transforms
from tests.dataset.shapes import rotation_matrix
from tests.properties import DETERMINISTIC, quaternions, rigid_transforms

FloatArray = NDArray[np.float64]

ATOL = 1e-9
"""Absolute tolerance on xi [m, -] (see the module docstring)."""

REBUILT_ATOL = 1e-7
"""Absolute tolerance on rotations rebuilt from q_vec: near a half-turn, w = sqrt(1 - |q_vec|^2)
turns a rounding of 1e-16 in |q_vec|^2 into about 1e-8 in w (the square root of it)."""

HALF_TURN_W = 1e-6
"""Below this w (rebuilt from q_vec, so good to about 1e-8) the relative rotation is within
rounding of a half-turn, where the sign of q_vec is not defined."""

pose_pairs = st.lists(st.tuples(rigid_transforms(), rigid_transforms()), min_size=1, max_size=6)
"""1 to 6 pairs (T_object_contact, T_object_tool) of (4, 4) poses within +-2 m."""


def _stack(pairs: list[tuple[FloatArray, FloatArray]]) -> tuple[FloatArray, FloatArray]:
    """The pairs as (n, 4, 4) contact frames and (n, 4, 4) tool poses."""
    return np.stack([c for c, _ in pairs]), np.stack([t for _, t in pairs])


def _rebuilt_w(xi: FloatArray) -> FloatArray:
    """(n,) the quaternion's w as the package rebuilds it from q_vec: sqrt(1 - |q_vec|^2)."""
    return np.sqrt(np.clip(1.0 - np.sum(xi[:, 3:] ** 2, axis=1), 0.0, None))


@settings(DETERMINISTIC, max_examples=25)
@given(pairs=pose_pairs, M=rigid_transforms())
def test_xi_is_invariant_to_a_rigid_motion_of_the_scene(
    pairs: list[tuple[FloatArray, FloatArray]], M: FloatArray
) -> None:
    contact, tool = _stack(pairs)
    here = xi_from_transforms(contact, tool)
    there = xi_from_transforms(M @ contact, M @ tool)
    np.testing.assert_allclose(there[:, :3], here[:, :3], rtol=0, atol=ATOL)
    # The same relative rotation everywhere, half-turns included.
    np.testing.assert_allclose(
        transform_from_xi(there)[:, :3, :3],
        transform_from_xi(here)[:, :3, :3],
        rtol=0,
        atol=REBUILT_ATOL,
    )
    away = _rebuilt_w(here) > HALF_TURN_W
    np.testing.assert_allclose(there[away, 3:], here[away, 3:], rtol=0, atol=ATOL)


@settings(DETERMINISTIC, max_examples=25)
@given(pairs=pose_pairs)
def test_xi_is_the_relative_pose_with_w_non_negative(
    pairs: list[tuple[FloatArray, FloatArray]],
) -> None:
    contact, tool = _stack(pairs)
    xi = xi_from_transforms(contact, tool)
    relative = np.linalg.inv(contact) @ tool
    assert np.all(np.linalg.norm(xi[:, 3:], axis=1) <= 1.0 + 1e-12)
    np.testing.assert_allclose(xi[:, :3], relative[:, :3, 3], rtol=0, atol=ATOL)
    # Rebuilt with w = +sqrt(1 - |q_vec|^2), the written-out rotation is the relative one;
    # had xi kept the quaternion with w < 0, this would be the inverse rotation.
    rebuilt = rotation_matrix(np.column_stack([_rebuilt_w(xi), xi[:, 3:]]))
    np.testing.assert_allclose(rebuilt, relative[:, :3, :3], rtol=0, atol=REBUILT_ATOL)


@settings(DETERMINISTIC, max_examples=25)
@given(
    p=st.lists(st.tuples(*[st.floats(-2.0, 2.0)] * 3), min_size=2, max_size=2),
    q=st.lists(quaternions(), min_size=2, max_size=2),
    flips=st.tuples(st.sampled_from([1.0, -1.0]), st.sampled_from([1.0, -1.0])),
)
def test_xi_does_not_depend_on_the_sign_of_the_table_quaternions(
    p: list[tuple[float, float, float]], q: list[FloatArray], flips: tuple[float, float]
) -> None:
    table = pd.DataFrame(
        [[*p[0], *q[0], *p[1], *q[1]]], columns=[*pose_columns("eta"), *pose_columns("tool")]
    )
    flipped = table.copy()
    for prefix, sign in zip(("eta", "tool"), flips, strict=True):
        quat = pose_columns(prefix)[3:]
        flipped[quat] = sign * table[quat].to_numpy()
    here, there = (
        xi_from_transforms(poses_from_table(t, "eta"), poses_from_table(t, "tool"))
        for t in (table, flipped)
    )
    np.testing.assert_allclose(there[:, :3], here[:, :3], rtol=0, atol=ATOL)
    away = _rebuilt_w(here) > HALF_TURN_W
    np.testing.assert_allclose(there[away, 3:], here[away, 3:], rtol=0, atol=ATOL)
