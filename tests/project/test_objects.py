"""Objects' meshes as the stages use them: PLY as written, OBJ and STL welded."""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import pytest
import trimesh

from prosip.io.mesh import write_mesh
from prosip.project.objects import load_mesh


@pytest.fixture
def meshes(realdata: Path) -> Path:
    """The folder of the real meshes."""
    return realdata / "meshes"


@pytest.mark.parametrize(
    ("name", "n_vertices", "n_faces"),
    [
        ("trimesh_bunny.ply", 8171, 16301),
        ("ycb_bowl_16k.stl", 8191, 16375),
        ("sh3d_sink.obj", 818, 1584),
        ("sh3d_washbasin.obj", 4044, 8072),
        ("sh3d_washbasinWithCabinet.obj", 1214, 2376),
    ],
)
def test_reads_real_meshes(meshes: Path, name: str, n_vertices: int, n_faces: int) -> None:
    mesh = load_mesh(meshes / name)
    vertices, faces = mesh.vertices, mesh.faces
    assert vertices.dtype == np.float64 and faces.dtype == np.int64
    assert vertices.shape == (n_vertices, 3) and faces.shape == (n_faces, 3)
    assert np.isfinite(vertices).all()
    assert faces.min() >= 0 and faces.max() < n_vertices


def test_stl_triangle_soup_is_welded(meshes: Path) -> None:
    welded = load_mesh(meshes / "ycb_bowl_16k.stl")
    faces = welded.faces
    mesh = trimesh.Trimesh(welded.vertices, faces, process=False)
    # A welded scan shares almost every edge between two faces; a soup shares none.
    assert len(mesh.face_adjacency) > 0.95 * 1.5 * len(faces)


def test_multi_part_obj_is_concatenated(meshes: Path) -> None:
    faces = load_mesh(meshes / "sh3d_washbasin.obj").faces
    assert len(faces) > 7808  # the bowl part alone has 7,808 faces


@pytest.mark.parametrize("suffix", [".obj", ".stl"])
def test_obj_and_stl_round_trip_keep_the_geometry(tmp_path: Path, suffix: str) -> None:
    sphere = trimesh.creation.icosphere(subdivisions=2)
    path = write_mesh(tmp_path / f"sphere{suffix}", sphere.vertices, sphere.faces)
    read = load_mesh(path)
    read_vertices, read_faces = read.vertices, read.faces
    assert read_vertices.shape == sphere.vertices.shape and read_faces.shape == sphere.faces.shape
    read = trimesh.Trimesh(read_vertices, read_faces, process=False)
    assert read.is_watertight
    assert read.volume == pytest.approx(sphere.volume, rel=1e-6)


def test_zero_area_faces_are_dropped_from_obj(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    path = tmp_path / "flat.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\n")
    with caplog.at_level(logging.WARNING, logger="prosip.project.objects"):
        mesh = load_mesh(path)
    vertices, faces = mesh.vertices, mesh.faces
    assert faces.shape == (1, 3) and vertices.shape == (3, 3)
    assert "removed 1 zero-area faces" in caplog.text
