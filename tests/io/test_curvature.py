"""Curvature files: the sponge estimator's samples go with its values, checked on reading."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import prosip.geometry.curvature as curvature_module
from prosip.errors import MeshError
from prosip.geometry.curvature import SurfaceConfig, curvature_at, principal_curvatures
from prosip.geometry.mesh import Mesh
from prosip.io.curvature import read_curvature, write_curvature
from tests.dataset.shapes import sphere

HALF_WIDTH = 0.03


def test_a_sponge_curvature_file_fits_at_surface_points_without_sampling_the_mesh_again(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    mesh = sphere(0.05, 3)
    fresh = principal_curvatures(mesh, SurfaceConfig(estimator="sponge"), HALF_WIDTH)
    path = tmp_path / "sphere.npz"
    write_curvature(path, fresh, mesh.fingerprint)
    rng = np.random.default_rng(2)
    points = mesh.closest_points(rng.normal(size=(50, 3)) * 0.05)
    expected = curvature_at(mesh, fresh, points)
    # another process: the same mesh read again, with no cloud cached for it
    again = Mesh(mesh.vertices.copy(), mesh.faces.copy())

    def refused(*_: object) -> None:
        raise AssertionError("the mesh was sampled again")

    monkeypatch.setattr(curvature_module, "area_samples", refused)
    read = read_curvature(path, len(again.vertices), again.fingerprint)
    got = curvature_at(again, read, again.closest_points(points.points))
    np.testing.assert_allclose(got.k_max, expected.k_max, rtol=1e-12)
    np.testing.assert_allclose(got.k_min, expected.k_min, rtol=1e-12)
    assert read.reach == fresh.reach == SurfaceConfig().edge_reach * HALF_WIDTH
    np.testing.assert_allclose(np.median(got.k_max), 1 / 0.05, rtol=0.02)


def test_a_vertex_curvature_file_holds_no_samples(tmp_path: Path) -> None:
    mesh = sphere(0.05, 3)
    path = tmp_path / "sphere.npz"
    write_curvature(path, principal_curvatures(mesh, SurfaceConfig(estimator="vertex"), HALF_WIDTH))
    assert read_curvature(path, len(mesh.vertices)).samples is None


def test_a_curvature_file_from_before_the_reach_reads_at_the_points_themselves(
    tmp_path: Path,
) -> None:
    mesh = sphere(0.05, 2)
    path = tmp_path / "sphere.npz"
    write_curvature(path, principal_curvatures(mesh, SurfaceConfig(estimator="vertex"), 0.03))
    with np.load(path) as data:
        arrays = {name: data[name] for name in data if name != "reach"}
    np.savez(path, **arrays)
    assert read_curvature(path, len(mesh.vertices)).reach == 0.0


@pytest.mark.parametrize(
    ("fault", "message"),
    [
        ("nan_point", "not finite"),
        ("short_normals", "samples_normals has shape"),
        ("no_areas", "lack samples_areas"),
        ("zero_area", "positive areas"),
        ("float_faces", "non-negative integers"),
        ("negative_reach", "reach must be 0 or more"),
    ],
)
def test_a_curvature_file_with_broken_sponge_samples_is_refused_naming_the_fault(
    tmp_path: Path, fault: str, message: str
) -> None:
    mesh = sphere(0.05, 2)
    path = tmp_path / "sphere.npz"
    write_curvature(path, principal_curvatures(mesh, SurfaceConfig(estimator="sponge"), 0.03))
    with np.load(path) as data:
        arrays = dict(data)
    if fault == "nan_point":
        arrays["samples_points"][3, 1] = np.nan
    elif fault == "short_normals":
        arrays["samples_normals"] = arrays["samples_normals"][:-1]
    elif fault == "no_areas":
        del arrays["samples_areas"]
    elif fault == "zero_area":
        arrays["samples_areas"][0] = 0.0
    elif fault == "negative_reach":
        arrays["reach"] = np.array(-0.015)
    else:
        arrays["samples_face_ids"] = arrays["samples_face_ids"].astype(float)
    broken = tmp_path / "broken.npz"
    np.savez(broken, **arrays)
    with pytest.raises(MeshError, match=message) as error:
        read_curvature(broken, len(mesh.vertices))
    assert "broken.npz" in str(error.value)
