"""Mesh reading (.ply, .obj, .stl) and atomic writing."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import trimesh
from numpy.typing import NDArray

from prosip.errors import MeshError, OutputError
from prosip.io.mesh import read_mesh, write_mesh

PLY_HEADER = (
    "ply\nformat ascii 1.0\nelement vertex {v}\nproperty float x\nproperty float y\n"
    "property float z\nelement face {f}\nproperty list uchar int vertex_indices\nend_header\n"
)
TRIANGLE_VERTICES = "0 0 0\n1 0 0\n0 1 0\n"


@pytest.fixture
def meshes(realdata: Path) -> Path:
    """The folder of the real meshes."""
    return realdata / "meshes"


def ascii_ply(tmp_path: Path, vertices: str, faces: str, v: int, f: int) -> Path:
    """A small ASCII PLY file with the given vertex and face lines."""
    path = tmp_path / "mesh.ply"
    path.write_text(PLY_HEADER.format(v=v, f=f) + vertices + faces)
    return path


def shuffled_sphere() -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """An icosphere with shuffled vertex and face ids and one vertex duplicated at a seam."""
    sphere = trimesh.creation.icosphere(subdivisions=2)
    rng = np.random.default_rng(3)
    order = rng.permutation(len(sphere.vertices))
    vertices = sphere.vertices[order]
    faces = np.argsort(order)[sphere.faces][rng.permutation(len(sphere.faces))]
    # A seam: face 0 gets its own copy of a vertex, which a PLY reader must not merge away.
    vertices = np.vstack([vertices, vertices[faces[0, 0]]])
    faces[0, 0] = len(vertices) - 1
    return vertices, faces


def test_an_stl_is_read_as_the_triangle_soup_it_holds(meshes: Path) -> None:
    vertices, faces = read_mesh(meshes / "ycb_bowl_16k.stl")
    assert faces.shape == (16375, 3) and vertices.shape == (3 * 16375, 3)
    np.testing.assert_array_equal(faces.ravel(), np.arange(3 * 16375))


def test_ply_ids_are_kept_as_written(meshes: Path) -> None:
    path = meshes / "trimesh_bunny.ply"
    vertices, faces = read_mesh(path)
    lines = path.read_text().splitlines()
    body = lines[lines.index("end_header") + 1 :]
    np.testing.assert_allclose(vertices[0], [float(x) for x in body[0].split()[:3]], rtol=1e-6)
    np.testing.assert_array_equal(faces[0], [int(x) for x in body[8171].split()[1:]])
    np.testing.assert_array_equal(faces[-1], [int(x) for x in body[8171 + 16300].split()[1:]])


def test_ply_round_trip_keeps_ids_and_duplicates(tmp_path: Path) -> None:
    vertices, faces = shuffled_sphere()
    path = write_mesh(tmp_path / "out" / "ring.ply", vertices, faces)
    assert path.read_bytes().startswith(b"ply\nformat binary_little_endian")
    read_vertices, read_faces = read_mesh(path)
    np.testing.assert_array_equal(read_vertices, vertices)
    np.testing.assert_array_equal(read_faces, faces)


def test_zero_area_faces_are_kept_in_ply(tmp_path: Path) -> None:
    path = ascii_ply(tmp_path, TRIANGLE_VERTICES + "2 0 0\n", "3 0 1 2\n3 0 1 3\n", 4, 2)
    _, faces = read_mesh(path)
    np.testing.assert_array_equal(faces, [[0, 1, 2], [0, 1, 3]])


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(MeshError, match="mesh file not found") as error:
        read_mesh(tmp_path / "nothing.ply")
    assert error.value.path == tmp_path / "nothing.ply"


def test_unsupported_format(tmp_path: Path) -> None:
    path = tmp_path / "mesh.off"
    path.write_text("OFF\n")
    with pytest.raises(MeshError, match=r"unsupported mesh format '\.off'"):
        read_mesh(path)


@pytest.mark.parametrize("suffix", [".ply", ".obj", ".stl"])
def test_garbage_file(tmp_path: Path, suffix: str) -> None:
    path = tmp_path / f"garbage{suffix}"
    path.write_bytes(np.random.default_rng(0).bytes(600))
    with pytest.raises(MeshError, match=r"cannot read|no faces|not a PLY") as error:
        read_mesh(path)
    assert error.value.path == path


def test_mesh_without_faces(tmp_path: Path) -> None:
    with pytest.raises(MeshError, match="no faces"):
        read_mesh(ascii_ply(tmp_path, TRIANGLE_VERTICES, "", 3, 0))


def test_non_finite_vertex_is_named(tmp_path: Path) -> None:
    path = ascii_ply(tmp_path, "0 0 0\n1 0 0\n0 1 0\n0 nan 1\n", "3 0 1 2\n3 1 2 3\n", 4, 2)
    with pytest.raises(MeshError, match=r"vertex 3 is not finite"):
        read_mesh(path)


def test_face_index_out_of_range_is_named(tmp_path: Path) -> None:
    path = ascii_ply(tmp_path, TRIANGLE_VERTICES, "3 0 1 2\n3 0 2 7\n", 3, 2)
    with pytest.raises(MeshError, match=r"face 1 refers to vertices \[0, 2, 7\].*0\.\.2"):
        read_mesh(path)


def test_obj_face_index_out_of_range(tmp_path: Path) -> None:
    path = tmp_path / "bad.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
    with pytest.raises(MeshError, match=r"face 0 refers to vertices \[0, 1, 8\], .* 0\.\.2"):
        read_mesh(path)


def test_an_obj_is_read_in_the_order_of_its_lines_with_polygons_fanned(tmp_path: Path) -> None:
    path = tmp_path / "quad.obj"
    path.write_text(
        "# a quad and a triangle, with texture and normal indices\n"
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nvt 0 0\nvn 0 0 1\n"
        "o part\nf 1/1/1 2/1/1 3/1/1 4/1/1\nf -4//1 -1//1 -3//1\n"
    )
    vertices, faces = read_mesh(path)
    np.testing.assert_array_equal(vertices[4], [2.0, 0.0, 0.0])
    np.testing.assert_array_equal(faces, [[0, 1, 2], [0, 2, 3], [1, 4, 2]])


def test_a_malformed_obj_line_is_named(tmp_path: Path) -> None:
    path = tmp_path / "bad.obj"
    path.write_text("v 0 0 0\nv 1 zero 0\nv 0 1 0\nf 1 2 3\n")
    with pytest.raises(MeshError, match=r"bad.obj, row 2: malformed 'v' line"):
        read_mesh(path)


def test_invalid_mesh_is_not_written(tmp_path: Path) -> None:
    vertices, faces = shuffled_sphere()
    with pytest.raises(MeshError, match="faces must be"):
        write_mesh(tmp_path / "sphere.ply", vertices, faces.astype(float))
    with pytest.raises(MeshError, match="face 0 refers to vertices"):
        write_mesh(tmp_path / "sphere.ply", vertices[:-1], faces)
    vertices[5] = np.inf
    with pytest.raises(MeshError, match="vertex 5 is not finite"):
        write_mesh(tmp_path / "sphere.ply", vertices, faces)
    assert list(tmp_path.iterdir()) == []


def test_interrupted_write_leaves_the_old_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    path = tmp_path / "sphere.stl"
    path.write_bytes(b"old")

    def partial_export(self: trimesh.Trimesh, file_obj: Path, **kwargs: object) -> None:
        Path(file_obj).write_bytes(b"solid partial")
        raise OSError("disk full")

    monkeypatch.setattr(trimesh.Trimesh, "export", partial_export)
    with pytest.raises(OutputError, match=r"sphere\.stl: cannot be written: disk full"):
        write_mesh(path, *shuffled_sphere())
    assert path.read_bytes() == b"old"
    assert list(tmp_path.iterdir()) == [path]
