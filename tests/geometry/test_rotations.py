"""Quaternions (scalar first) and rigid transforms."""

from __future__ import annotations

import numpy as np

from prosip.geometry.rotations import (
    angle_between_quats,
    canonical_quat,
    continuous_quats,
    invert_transform,
    matrix_from_quat,
    pq_from_transform,
    quat_from_matrix,
    quat_multiply,
    transform_from_pq,
    transform_points,
)
from tests.dataset.shapes import random_quats, random_transforms, rotation_matrix


def generator(seed: int = 1234) -> np.random.Generator:
    """A seeded random generator."""
    return np.random.default_rng(seed)


def test_matrix_from_quat_is_the_textbook_rotation_matrix_of_a_scalar_first_quaternion() -> None:
    q = random_quats(generator(), 50)
    np.testing.assert_allclose(matrix_from_quat(q), rotation_matrix(q), atol=1e-14)


def test_matrix_from_quat_keeps_leading_dimensions_and_normalises() -> None:
    q = random_quats(generator(), 6).reshape(2, 3, 4)
    R = matrix_from_quat(3.0 * q)
    assert R.shape == (2, 3, 3, 3)
    np.testing.assert_allclose(R.reshape(-1, 3, 3), rotation_matrix(q.reshape(-1, 4)), atol=1e-14)


def test_a_quarter_turn_about_z_maps_x_to_y() -> None:
    q = [np.cos(np.pi / 4), 0.0, 0.0, np.sin(np.pi / 4)]
    np.testing.assert_allclose(matrix_from_quat(q) @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], atol=1e-15)


def test_quat_from_matrix_round_trips_up_to_sign_with_w_non_negative() -> None:
    q = random_quats(generator(), 200)
    back = quat_from_matrix(matrix_from_quat(q))
    assert np.all(back[:, 0] >= 0.0)
    np.testing.assert_allclose(back, canonical_quat(q), atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(back, axis=1), 1.0, atol=1e-14)


def test_matrix_round_trip_through_quaternions_is_exact() -> None:
    R = rotation_matrix(random_quats(generator(), 100))
    np.testing.assert_allclose(matrix_from_quat(quat_from_matrix(R)), R, atol=1e-14)


def test_canonical_quat_flips_exactly_the_quaternions_with_negative_w() -> None:
    q = random_quats(generator(), 100)
    out = canonical_quat(q)
    flip = q[:, 0] < 0
    np.testing.assert_array_equal(out[flip], -q[flip])
    np.testing.assert_array_equal(out[~flip], q[~flip])


def test_continuous_quats_removes_sign_flips_and_keeps_the_first_sign() -> None:
    angle = np.linspace(0.0, 3 * np.pi, 300)  # more than a full turn: w changes sign
    axis = np.array([1.0, 2.0, -2.0]) / 3.0
    smooth = np.column_stack([np.cos(angle / 2), np.sin(angle / 2)[:, None] * axis])
    signs = np.where(generator().random(len(angle)) < 0.4, -1.0, 1.0)
    signs[0] = -1.0
    out = continuous_quats(smooth * signs[:, None])
    np.testing.assert_allclose(out, -smooth, atol=1e-15)
    assert np.all(np.einsum("ij,ij->i", out[1:], out[:-1]) > 0)


def test_continuous_quats_leaves_a_single_quaternion_alone() -> None:
    np.testing.assert_array_equal(continuous_quats([[-1.0, 0.0, 0.0, 0.0]]), [[-1, 0, 0, 0]])


def test_quat_multiply_matches_the_matrix_product() -> None:
    a, b = random_quats(generator(), 100), random_quats(generator(99), 100)
    np.testing.assert_allclose(
        matrix_from_quat(quat_multiply(a, b)), matrix_from_quat(a) @ matrix_from_quat(b), atol=1e-14
    )


def test_quat_multiply_broadcasts_and_has_the_identity() -> None:
    q = random_quats(generator(), 10)
    np.testing.assert_allclose(quat_multiply([1.0, 0.0, 0.0, 0.0], q), q, atol=1e-16)
    np.testing.assert_allclose(quat_multiply(q, [1.0, 0.0, 0.0, 0.0]), q, atol=1e-16)


def test_angle_between_quats_is_the_relative_rotation_angle_whatever_the_signs() -> None:
    a = random_quats(generator(), 100)
    angle = np.linspace(0.0, np.pi, 100)
    axis = random_quats(generator(7), 100)[:, 1:]
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    delta = np.column_stack([np.cos(angle / 2), np.sin(angle / 2)[:, None] * axis])
    b = quat_multiply(a, delta)
    np.testing.assert_allclose(angle_between_quats(a, b), angle, atol=1e-7)
    np.testing.assert_allclose(angle_between_quats(-a, 2.0 * b), angle, atol=1e-7)


def test_transform_from_pq_and_pq_from_transform_round_trip() -> None:
    gen = generator()
    p, q = gen.normal(size=(20, 3)), canonical_quat(random_quats(gen, 20))
    T = transform_from_pq(p, q)
    np.testing.assert_array_equal(T[:, 3], np.tile([0.0, 0.0, 0.0, 1.0], (20, 1)))
    p2, q2 = pq_from_transform(T)
    np.testing.assert_allclose(p2, p, atol=0)
    np.testing.assert_allclose(q2, q, atol=1e-12)


def test_invert_transform_gives_the_identity_on_both_sides() -> None:
    T = random_transforms(generator(), 30)
    inv = invert_transform(T)
    np.testing.assert_allclose(T @ inv, np.broadcast_to(np.eye(4), T.shape), atol=1e-14)
    np.testing.assert_allclose(inv @ T, np.broadcast_to(np.eye(4), T.shape), atol=1e-14)
    np.testing.assert_allclose(inv, np.linalg.inv(T), atol=1e-13)


def test_transform_points_applies_one_transform_or_one_per_point() -> None:
    gen = generator()
    T = random_transforms(gen, 25)
    points = gen.normal(size=(25, 3))
    homogeneous = np.hstack([points, np.ones((25, 1))])
    expected_each = np.einsum("nij,nj->ni", T, homogeneous)[:, :3]
    np.testing.assert_allclose(transform_points(T, points), expected_each, atol=1e-14)
    expected_one = (homogeneous @ T[0].T)[:, :3]
    np.testing.assert_allclose(transform_points(T[0], points), expected_one, atol=1e-14)
