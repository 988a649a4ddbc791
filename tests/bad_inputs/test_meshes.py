"""Broken object meshes given to ``prosip surface`` (through a dataset.yaml that names them).

The faults that crashed libigl or Open3D run in a process of their own, so that a segmentation
fault or a hang fails the test instead of ending the session.
"""

from __future__ import annotations

import dataclasses
import struct
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
import yaml

from prosip.io.mesh import write_mesh
from prosip.synth.sink import make_sink
from prosip.synth.world import SINKS
from tests.bad_inputs.conftest import assert_refused, run, run_apart
from tests.chain import COARSE, ok

Mesh = tuple[np.ndarray, np.ndarray]


def _sink() -> Mesh:
    return make_sink(dataclasses.replace(SINKS["sink_a"], **COARSE))


def _dataset(folder: Path, mesh_file: str, units: str = "m") -> Path:
    """A dataset folder of one object, ``thing``, stored in ``objects/<mesh_file>``."""
    (folder / "objects").mkdir(parents=True, exist_ok=True)
    description = {
        "name": "broken",
        "tool": {"sponge_size": [0.09, 0.06, 0.03]},
        "objects": {"thing": {"file": f"objects/{mesh_file}", "units": units}},
    }
    (folder / "dataset.yaml").write_text(yaml.safe_dump(description), encoding="utf-8")
    return folder / "objects" / mesh_file


def _obj_text(vertices: np.ndarray, faces: np.ndarray) -> str:
    lines = [f"v {x:.17g} {y:.17g} {z:.17g}" for x, y, z in vertices]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in faces]
    return "\n".join(lines) + "\n"


def _degenerate() -> str:
    vertices, faces = _sink()
    flat = vertices.copy()
    flat[faces[:, 2]] = flat[faces[:, 0]]  # every triangle collapses onto an edge
    return _obj_text(flat, np.column_stack([faces[:, 0], faces[:, 1], faces[:, 0]]))


def _huge() -> str:
    vertices, faces = _sink()
    return _obj_text(vertices * 1e200, faces)


def _nan_vertex() -> str:
    vertices, faces = _sink()
    vertices = vertices.copy()
    vertices[5] = np.nan
    return _obj_text(vertices, faces)


def _index_out_of_range() -> str:
    vertices, faces = _sink()
    faces = faces.copy()
    faces[7, 1] = len(vertices) + 41
    return _obj_text(vertices, faces)


# (name, OBJ text, fault); the ones that reached native code run apart.
OBJ_VARIANTS: list[tuple[str, Callable[[], str], str, bool]] = [
    ("degenerate_triangles", _degenerate, r"no face is left once the degenerate", True),
    ("coordinates_near_1e200", _huge, r"bounding-box diagonal is inf m", True),
    ("nan_vertex", _nan_vertex, r"vertex 5 is not finite", True),
    ("face_index_out_of_range", _index_out_of_range, r"face 7 refers to vertices", False),
    ("garbage_text", lambda: "this is not\x00 a mesh\n", r"no faces: .* not an .obj", False),
    ("empty_file", lambda: "", r"no faces: the file is empty", False),
    ("one_tiny_triangle", lambda: "v 0 0 0\nv 0.001 0 0\nv 0 0.001 0\nf 1 2 3\n",
     r"diagonal is 0.001414 m .* not between 0.02 and 5 m", False),
]  # fmt: skip


@pytest.mark.parametrize(
    ("text", "fault", "apart"), [v[1:] for v in OBJ_VARIANTS], ids=[v[0] for v in OBJ_VARIANTS]
)
def test_a_broken_obj_mesh_is_refused_before_any_native_code_sees_it(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    text: Callable[[], str],
    fault: str,
    apart: bool,
) -> None:
    mesh = _dataset(tmp_path, "thing.obj")
    mesh.write_text(text(), encoding="utf-8")
    out = tmp_path / "thing.npz"
    argv = ["surface", "--dataset", str(tmp_path), "--object", "thing", "--out", str(out)]
    result = run_apart(argv) if apart else run(argv, capsys)
    assert_refused(result, "surface", mesh, fault, [out])


def test_a_mesh_in_millimetres_declared_in_metres_is_refused_with_the_unit_hint(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    vertices, faces = _sink()
    mesh = _dataset(tmp_path, "thing.ply", units="m")
    write_mesh(mesh, vertices * 1000.0, faces)
    out = tmp_path / "thing.npz"
    argv = ["surface", "--dataset", str(tmp_path), "--object", "thing", "--out", str(out)]
    assert_refused(run(argv, capsys), "surface", mesh, r"in mm it would be", [out])
    # Declared in millimetres, the same file goes through.
    _dataset(tmp_path, "thing.ply", units="mm")
    ok(*argv)
    assert out.is_file()


def _ascii_ply(vertices: np.ndarray, faces: np.ndarray) -> bytes:
    header = f"ply\nformat ascii 1.0\nelement vertex {len(vertices)}\n"
    header += "property double x\nproperty double y\nproperty double z\n"
    header += f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n"
    body = "".join(f"{x:.17g} {y:.17g} {z:.17g}\n" for x, y, z in vertices)
    body += "".join(f"3 {a} {b} {c}\n" for a, b, c in faces)
    return (header + body).encode("ascii")


@pytest.mark.parametrize(
    ("binary", "mutate", "fault"),
    [
        (False, lambda data: data.replace(b"element vertex ", b"element vertex 9", 1),
         r"header declares .* holds"),
        (True, lambda data: data[: len(data) * 2 // 3], r"header declares .* truncated"),
        (False, lambda data: data.replace(b"end_header", b"end_of_it"), r"end_header"),
    ],
    ids=["header_claims_more_vertices", "binary_file_cut_short", "no_end_header"],
)  # fmt: skip
def test_a_ply_file_that_holds_less_than_its_header_declares_is_refused(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    binary: bool,
    mutate: Callable[[bytes], bytes],
    fault: str,
) -> None:
    vertices, faces = _sink()
    mesh = _dataset(tmp_path, "thing.ply")
    if binary:
        write_mesh(mesh, vertices, faces)
        mesh.write_bytes(mutate(mesh.read_bytes()))
    else:
        mesh.write_bytes(mutate(_ascii_ply(vertices, faces)))
    out = tmp_path / "thing.npz"
    argv = ["surface", "--dataset", str(tmp_path), "--object", "thing", "--out", str(out)]
    assert_refused(run(argv, capsys), "surface", mesh, fault, [out])


def test_a_binary_stl_of_garbage_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    mesh = _dataset(tmp_path, "thing.stl")
    mesh.write_bytes(b"\x00" * 80 + struct.pack("<I", 1000) + b"\x01" * 100)
    out = tmp_path / "thing.npz"
    argv = ["surface", "--dataset", str(tmp_path), "--object", "thing", "--out", str(out)]
    assert_refused(run(argv, capsys), "surface", mesh, r"no faces: .* not a .stl", [out])


@pytest.mark.parametrize(
    ("make", "fault"),
    [("missing", "mesh file not found"), ("folder", "is a folder, not a mesh file")],
)
def test_a_mesh_file_that_is_missing_or_a_folder_is_named(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], make: str, fault: str
) -> None:
    mesh = _dataset(tmp_path, "thing.ply")
    if make == "folder":
        mesh.mkdir()
    out = tmp_path / "thing.npz"
    argv = ["surface", "--dataset", str(tmp_path), "--object", "thing", "--out", str(out)]
    assert_refused(run(argv, capsys), "surface", mesh, fault, [out])


def test_an_unknown_object_lists_the_objects_of_the_dataset(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    _dataset(tmp_path, "thing.ply")
    out = tmp_path / "x.npz"
    argv = ["surface", "--dataset", str(tmp_path), "--object", "vase", "--out", str(out)]
    assert_refused(run(argv, capsys), "surface", tmp_path / "dataset.yaml", r"vase.*thing", [out])
