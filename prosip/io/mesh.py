"""Reading and writing triangle meshes (.ply, .obj, .stl).

Vertices and faces are returned as the file holds them, ids included: vertex k is the k-th
vertex of a PLY's vertex element and the k-th ``v`` line of an OBJ (0-based, as mesh viewers
number them); an STL holds one triangle after another, so its vertex k is corner k % 3 of
triangle k // 3. Paths picked in another tool, and paths transferred between a sink and its
distorted copy, rely on these ids. OBJ and STL files repeat vertices (per texture coordinate or
normal, per triangle): :func:`prosip.geometry.repair.weld` joins them.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh
from numpy.typing import ArrayLike, NDArray

from prosip.errors import MeshError
from prosip.io.atomic import atomic_path

__all__ = ["MESH_SUFFIXES", "read_mesh", "write_mesh"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

MESH_SUFFIXES: tuple[str, ...] = (".ply", ".obj", ".stl")
"""File name suffixes (lower case) that :func:`read_mesh` and :func:`write_mesh` accept."""


def read_mesh(path: str | Path) -> tuple[FloatArray, IntArray]:
    """Read a triangle mesh as written; multi-part files (OBJ scenes) become one mesh.

    Polygons are triangulated as fans from their first vertex.

    Args:
        path: a .ply, .obj or .stl file.

    Returns:
        vertices (V, 3) float64 in the file's units and faces (F, 3) int64 vertex ids.

    Raises:
        MeshError: if the file is missing, not a readable mesh of a supported format, has no
            faces, a non-finite vertex or a face referring to a vertex that does not exist.
    """
    path = Path(path)
    suffix = _checked_suffix(path)
    if path.is_dir():
        raise MeshError("is a folder, not a mesh file", path=path)
    if not path.is_file():
        raise MeshError("mesh file not found", path=path)
    if suffix == ".obj":
        vertices, faces = _read_obj(path)
    else:
        if suffix == ".ply":
            _check_ply_size(path)
        vertices, faces = _read_with_trimesh(path, suffix)
    _check_mesh(vertices, faces, path)
    return vertices, faces


_PLY_SIZES = {
    "char": 1, "uchar": 1, "int8": 1, "uint8": 1, "short": 2, "ushort": 2, "int16": 2,
    "uint16": 2, "int": 4, "uint": 4, "int32": 4, "uint32": 4, "float": 4, "float32": 4,
    "double": 8, "float64": 8,
}  # fmt: skip
"""Bytes of each PLY scalar type."""


def _check_ply_size(path: Path) -> None:
    """Refuse a PLY file that holds less data than its header declares (a truncated file, or a
    header whose counts are wrong), before trimesh reads face lines as vertices."""
    data = path.read_bytes()
    end = data.find(b"end_header")
    if end < 0:
        raise MeshError("not a PLY file: no end_header line", path=path)
    header = data[:end].decode("ascii", errors="replace").splitlines()
    body = data[data.index(b"\n", end) + 1 :]
    elements: list[tuple[str, int, list[list[str]]]] = []
    for line in header:
        words = line.split()
        if words[:1] == ["element"] and len(words) == 3 and words[2].isdigit():
            elements.append((words[1], int(words[2]), []))
        elif words[:1] == ["property"] and elements:
            elements[-1][2].append(words[1:])
    binary = any(line.startswith("format binary") for line in header)
    declared = {name: count for name, count, _ in elements}
    if binary:
        needed = sum(count * _min_record(props) for _, count, props in elements)
        held = len(body)
        unit = "bytes"
    else:
        needed = sum(declared.values())
        held = sum(1 for line in body.splitlines() if line.strip())
        unit = "lines"
    if held < needed:
        counts = ", ".join(f"{count} {name}" for name, count in declared.items())
        raise MeshError(
            f"the header declares {counts}, which need {needed} {unit} of data, but the file "
            f"holds {held}: it is truncated or its header is wrong",
            path=path,
        )


def _min_record(props: list[list[str]]) -> int:
    """The fewest bytes a binary PLY record of these properties takes (a list of three)."""
    size = 0
    for prop in props:
        if prop[0] == "list":
            size += _PLY_SIZES.get(prop[1], 1) + 3 * _PLY_SIZES.get(prop[2], 4)
        else:
            size += _PLY_SIZES.get(prop[0], 4)
    return size


def _read_with_trimesh(path: Path, suffix: str) -> tuple[FloatArray, IntArray]:
    """Vertices and faces of a PLY or STL file, in the file's order."""
    try:
        loaded = trimesh.load(path, file_type=suffix[1:], force="mesh", process=False)
    except Exception as error:  # trimesh's loaders raise anything from ValueError to KeyError
        raise MeshError(f"cannot read as a {suffix} mesh: {error}", path=path) from error
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise MeshError(f"no faces: the file is empty or not a {suffix} triangle mesh", path=path)
    return np.asarray(loaded.vertices, dtype=np.float64), np.asarray(loaded.faces, dtype=np.int64)


def _read_obj(path: Path) -> tuple[FloatArray, IntArray]:
    """Vertices (``v`` lines, in order) and fan-triangulated faces (``f`` lines) of an OBJ.

    trimesh's OBJ loader reorders and splits vertices; the ids of the file are what a user
    picks in a mesh viewer, so the two line kinds that matter are read here.
    """
    vertices: list[list[float]] = []
    faces: list[list[int]] = []
    text = path.read_bytes().decode("utf-8", errors="replace")
    for number, line in enumerate(text.splitlines(), start=1):
        kind, _, rest = line.strip().partition(" ")
        try:
            if kind == "v":
                vertices.append([float(x) for x in rest.split()[:3]])
            elif kind == "f":
                corners = [_obj_index(token, len(vertices)) for token in rest.split()]
                faces += [
                    [corners[0], corners[k], corners[k + 1]] for k in range(1, len(corners) - 1)
                ]
        except ValueError as error:
            raise MeshError(f"malformed {kind!r} line: {error}", path=path, row=number) from error
        if kind == "v" and len(vertices[-1]) != 3:
            raise MeshError("a 'v' line needs three coordinates", path=path, row=number)
    if not faces:
        raise MeshError("no faces: the file is empty or not an .obj triangle mesh", path=path)
    return np.asarray(vertices, dtype=np.float64).reshape(-1, 3), np.asarray(faces, dtype=np.int64)


def _obj_index(token: str, n_vertices: int) -> int:
    """The 0-based vertex id of a face corner ``v``, ``v/vt``, ``v//vn`` or ``v/vt/vn`` (1-based,
    negative counting back from the last vertex read)."""
    index = int(token.split("/")[0])
    return index - 1 if index > 0 else n_vertices + index


def write_mesh(path: str | Path, vertices: ArrayLike, faces: ArrayLike) -> Path:
    """Write a triangle mesh atomically; the format follows the suffix.

    PLY is written binary with double-precision vertices and keeps vertex and face ids, so a
    PLY round trip through :func:`read_mesh` returns the same arrays exactly. OBJ and STL are
    written by trimesh; reading them back merges vertices, and STL keeps only the triangles.

    Args:
        path: a .ply, .obj or .stl file name; missing parent folders are created.
        vertices: (V, 3) positions.
        faces: (F, 3) vertex ids.

    Returns:
        ``path``.

    Raises:
        MeshError: on an unsupported suffix, wrong shapes, no faces, a non-finite vertex or a
            face id out of range.
    """
    path = Path(path)
    suffix = _checked_suffix(path)
    vertex_array = np.asarray(vertices, dtype=np.float64)
    face_array = np.asarray(faces)
    if vertex_array.ndim != 2 or vertex_array.shape[1] != 3:
        raise MeshError(f"vertices must be (V, 3), got {vertex_array.shape}", path=path)
    if face_array.ndim != 2 or face_array.shape[1] != 3 or face_array.dtype.kind not in "iu":
        raise MeshError(
            f"faces must be (F, 3) integers, got {face_array.shape} {face_array.dtype}", path=path
        )
    face_array = face_array.astype(np.int64)
    _check_mesh(vertex_array, face_array, path)
    with atomic_path(path) as tmp:
        if suffix == ".ply":
            tmp.write_bytes(_binary_ply(vertex_array, face_array))
        else:
            trimesh.Trimesh(vertex_array, face_array, process=False).export(
                tmp, file_type=suffix[1:]
            )
    return path


def _binary_ply(vertices: FloatArray, faces: IntArray) -> bytes:
    """A little-endian binary PLY file of the mesh, with double-precision vertices.

    Written here rather than by trimesh, whose PLY export rounds vertices to float32, so that
    a round trip is exact.
    """
    header = (
        "ply\nformat binary_little_endian 1.0\ncomment written by prosip\n"
        f"element vertex {len(vertices)}\n"
        "property double x\nproperty double y\nproperty double z\n"
        f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n"
    )
    face_records = np.empty(len(faces), dtype=[("count", "u1"), ("ids", "<i4", (3,))])
    face_records["count"] = 3
    face_records["ids"] = faces
    return header.encode("ascii") + vertices.astype("<f8").tobytes() + face_records.tobytes()


def _checked_suffix(path: Path) -> str:
    """The lower-case suffix of ``path``; MeshError unless it is in MESH_SUFFIXES."""
    suffix = path.suffix.lower()
    if suffix not in MESH_SUFFIXES:
        raise MeshError(
            f"unsupported mesh format {path.suffix!r}; expected one of {', '.join(MESH_SUFFIXES)}",
            path=path,
        )
    return suffix


def _check_mesh(vertices: FloatArray, faces: IntArray, path: Path) -> None:
    """MeshError naming the first fault: no faces, a non-finite vertex, a face id out of range."""
    if len(faces) == 0:
        raise MeshError("the mesh has no faces", path=path)
    bad_vertex = np.flatnonzero(~np.isfinite(vertices).all(axis=1))
    if len(bad_vertex):
        first = int(bad_vertex[0])
        raise MeshError(
            f"vertex {first} is not finite: {vertices[first].tolist()} "
            f"({len(bad_vertex)} non-finite vertices in all)",
            path=path,
        )
    bad_face = np.flatnonzero(((faces < 0) | (faces >= len(vertices))).any(axis=1))
    if len(bad_face):
        first = int(bad_face[0])
        raise MeshError(
            f"face {first} refers to vertices {faces[first].tolist()}, but the valid ids are "
            f"0..{len(vertices) - 1}",
            path=path,
        )
