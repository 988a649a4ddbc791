"""xi, the TCP pose in the contact frame, and the motion table that carries it along a path."""

from __future__ import annotations

import numpy as np
import pandas as pd

from prosip.tables.columns import XI_COLUMNS, pose_columns
from prosip.tables.poses import poses_from_table, table_from_poses
from prosip.tables.xi import motion_table, transform_from_xi, xi_from_transforms
from tests.dataset.shapes import random_transforms, rotation_matrix


def test_xi_is_the_tcp_pose_in_the_contact_frame_with_w_non_negative() -> None:
    gen = np.random.default_rng(13)
    contact, tool = random_transforms(gen, 2 * 30).reshape(2, 30, 4, 4)
    out = xi_from_transforms(contact, tool)
    relative = np.linalg.inv(contact) @ tool
    np.testing.assert_allclose(out[:, :3], relative[:, :3, 3], atol=1e-12)
    w = np.sqrt(np.clip(1.0 - np.sum(out[:, 3:] ** 2, axis=1), 0.0, None))
    rebuilt = rotation_matrix(np.column_stack([w, out[:, 3:]]))
    np.testing.assert_allclose(rebuilt, relative[:, :3, :3], atol=1e-9)


def test_transform_from_xi_inverts_xi_from_transforms() -> None:
    contact, tool = random_transforms(np.random.default_rng(14), 2 * 20).reshape(2, 20, 4, 4)
    xi = xi_from_transforms(contact, tool)
    np.testing.assert_allclose(contact @ transform_from_xi(xi), tool, atol=1e-12)


def test_the_motion_table_puts_the_tool_at_eta_times_xi_and_the_variances_beside_xi() -> None:
    rng = np.random.default_rng(15)
    contact, tool = random_transforms(rng, 2 * 10).reshape(2, 10, 4, 4)
    path = pd.concat(
        [pd.DataFrame({"s": np.linspace(0, 1, 10)}), table_from_poses(contact, "eta")], axis=1
    )
    path["d_x"] = 99.0  # a stale xi column of the path is replaced
    xi = xi_from_transforms(contact, tool)
    cov = np.einsum("ni,ij->nij", rng.uniform(1, 2, (10, 6)), np.eye(6))
    weights = pd.DataFrame({"w_0": np.ones(10)})
    table = motion_table(path, xi, cov, [weights])
    np.testing.assert_allclose(poses_from_table(table, "tool"), tool, atol=1e-12)
    np.testing.assert_array_equal(table[list(XI_COLUMNS)], xi)
    np.testing.assert_array_equal(table["var_d_y"], cov[:, 1, 1])
    assert list(table.columns) == [
        "s",
        *pose_columns("eta"),
        *XI_COLUMNS,
        *(f"var_{c}" for c in XI_COLUMNS),
        "w_0",
        *pose_columns("tool"),
    ]
