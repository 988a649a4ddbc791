"""Objects' meshes as the stages use them: in metres, welded and repaired, with every vertex id
of the file still pointing where it did; meshes of implausible size for their units refused."""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import pytest
import trimesh

from prosip.errors import ConfigError, MeshError
from prosip.io.mesh import read_mesh, write_mesh
from prosip.project.objects import load_mesh


@pytest.fixture
def meshes(realdata: Path) -> Path:
    """The folder of the real meshes."""
    return realdata / "meshes"


@pytest.mark.parametrize(
    ("name", "scale", "n_vertices", "n_faces"),
    [
        ("ycb_bowl_16k.stl", 1.0, 8188, 16372),  # 3 stray triangles and their 3 vertices go
        ("sh3d_sink.obj", 1.0, 818, 1584),
        ("sh3d_washbasin.obj", 0.3, 4044, 8072),  # exported at an arbitrary scale
        ("sh3d_washbasinWithCabinet.obj", 1.0, 1214, 2376),
    ],
)
def test_real_meshes_go_through_as_shipped(
    meshes: Path, name: str, scale: float, n_vertices: int, n_faces: int
) -> None:
    loaded = load_mesh(meshes / name, scale)
    vertices, faces = loaded.mesh.vertices, loaded.mesh.faces
    assert vertices.dtype == np.float64 and faces.dtype == np.int64
    assert vertices.shape == (n_vertices, 3) and faces.shape == (n_faces, 3)
    assert faces.min() >= 0 and faces.max() < n_vertices
    # every file vertex that is kept maps onto the same position (in metres)
    raw, _ = read_mesh(meshes / name)
    kept = loaded.vertex_of >= 0
    np.testing.assert_allclose(vertices[loaded.vertex_of[kept]], raw[kept] * scale, atol=1e-12)


def test_the_bowls_stray_triangles_are_reported_and_removed(meshes: Path) -> None:
    loaded = load_mesh(meshes / "ycb_bowl_16k.stl")
    assert len(loaded.report.stray_faces) == 3 and len(loaded.report.non_manifold_edges) == 3
    mesh = trimesh.Trimesh(loaded.mesh.vertices, loaded.mesh.faces, process=False)
    edges = np.sort(mesh.edges, axis=1)
    assert np.unique(edges, axis=0, return_counts=True)[1].max() == 2  # manifold now


def test_a_surface_with_non_manifold_edges_is_refused_naming_them(meshes: Path) -> None:
    with pytest.raises(
        MeshError, match=r"trimesh_bunny.ply: 7 non-manifold edges .* \(1699, 1938\)"
    ):
        load_mesh(meshes / "trimesh_bunny.ply")


def test_a_millimetre_mesh_declared_in_metres_is_refused_with_the_likely_unit(
    tmp_path: Path,
) -> None:
    sphere = trimesh.creation.icosphere(subdivisions=2, radius=80.0)  # a bowl-sized ball in mm
    path = write_mesh(tmp_path / "ball.stl", sphere.vertices, sphere.faces)
    with pytest.raises(MeshError, match=r"diagonal is 277.1 m .* in cm or mm it would be"):
        load_mesh(path)
    assert load_mesh(path, 0.001).mesh.vertices.max() == pytest.approx(0.08, rel=1e-3)


def test_the_obj_vertex_ids_are_the_files_order_whatever_the_welding_does(tmp_path: Path) -> None:
    # two triangles sharing an edge, the shared corners repeated as an exporter does at seams
    path = tmp_path / "seam.obj"
    path.write_text(
        "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0.1 0 0\nv 0.1 0.1 0\nv 0 0.1 0\nf 1 2 3\nf 4 5 6\n"
    )
    loaded = load_mesh(path)
    assert len(loaded.mesh.vertices) == 4
    np.testing.assert_array_equal(loaded.vertex_of[[1, 3]], [1, 1])
    np.testing.assert_array_equal(loaded.vertices(np.array([4])), [3])
    with pytest.raises(ConfigError, match=r"vertex id 6 is out of range: .* has 6 vertices"):
        loaded.vertices(np.array([6]))


@pytest.mark.parametrize("suffix", [".obj", ".stl"])
def test_obj_and_stl_round_trip_keep_the_geometry(tmp_path: Path, suffix: str) -> None:
    sphere = trimesh.creation.icosphere(subdivisions=2)
    path = write_mesh(tmp_path / f"sphere{suffix}", sphere.vertices, sphere.faces)
    read = load_mesh(path).mesh
    assert read.vertices.shape == sphere.vertices.shape and read.faces.shape == sphere.faces.shape
    mesh = trimesh.Trimesh(read.vertices, read.faces, process=False)
    assert mesh.is_watertight
    assert mesh.volume == pytest.approx(sphere.volume, rel=1e-6)


def test_zero_area_faces_are_dropped_with_a_warning(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    path = tmp_path / "flat.obj"
    path.write_text("v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0.2 0 0\nf 1 2 3\nf 1 2 4\n")
    with caplog.at_level(logging.WARNING, logger="prosip.project.objects"):
        loaded = load_mesh(path)
    assert loaded.mesh.faces.shape == (1, 3) and loaded.mesh.vertices.shape == (3, 3)
    assert "1 degenerate (zero-area) faces: 1" in caplog.text
    assert loaded.vertex_of[3] == -1
