"""What is wrong with a triangle mesh as a user's file holds it, and its repair.

Real meshes are not clean: OBJ and STL files repeat vertices (per texture coordinate, per
triangle), scans carry stray triangles hanging off the surface at an edge (which makes that edge
non-manifold: three faces on it), exporters leave duplicate and zero-area faces and vertices no
face uses. The stages need a welded, manifold-edged mesh without degenerate faces (libigl's
curvature and potpourri3d's geodesics crash or hang on them), but a user's vertex ids must keep
meaning what they meant in the file: the repair returns, beside the repaired mesh, the repaired
id of every vertex of the file.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from prosip.errors import MeshError

__all__ = ["MeshReport", "Repaired", "inspect_mesh", "repair_mesh", "weld"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

# Faces with twice their area below this fraction of the squared diagonal count as zero-area.
_ZERO_AREA = 1e-14
# A face component of at most this many faces, or this much smaller than the largest one,
# hanging on a non-manifold edge, is a stray: a scan's loose triangles, not part of the object.
_STRAY_FACES = 3
_STRAY_FRACTION = 0.01
# Messages list at most this many ids.
_LISTED = 8


@dataclass(frozen=True)
class MeshReport:
    """The faults of a mesh, ids as in the mesh that was inspected.

    Attributes:
        n_vertices, n_faces: its size.
        duplicate_faces: faces with the same three vertices as an earlier face.
        degenerate_faces: faces of zero area (a repeated vertex, or collinear corners).
        unreferenced_vertices: vertices no face uses.
        non_manifold_edges: (k, 2) vertex pairs of edges shared by more than two faces.
        stray_faces: faces of small components that hang on the surface by a non-manifold
            edge only.
        boundary_edges: edges of one face only (open boundaries).
        components: surface pieces, faces joined by edges they share.
    """

    n_vertices: int
    n_faces: int
    duplicate_faces: IntArray
    degenerate_faces: IntArray
    unreferenced_vertices: IntArray
    non_manifold_edges: IntArray
    stray_faces: IntArray
    boundary_edges: int
    components: int

    def lines(self) -> list[str]:
        """One line per finding that is not zero, for a log."""
        found = [
            (len(self.duplicate_faces), "duplicate faces", self.duplicate_faces),
            (len(self.degenerate_faces), "degenerate (zero-area) faces", self.degenerate_faces),
            (len(self.stray_faces), "stray faces on non-manifold edges", self.stray_faces),
            (len(self.unreferenced_vertices), "unreferenced vertices", self.unreferenced_vertices),
            (len(self.non_manifold_edges), "non-manifold edges", None),
        ]
        lines = [
            f"{n} {what}" + (f": {_listing(ids)}" if ids is not None else "")
            for n, what, ids in found
            if n
        ]
        lines.append(f"{self.boundary_edges} open boundary edges, {self.components} component(s)")
        return lines


@dataclass(frozen=True)
class Repaired:
    """A repaired mesh and what the repair did.

    Attributes:
        vertices: (V', 3) positions, in the units of the input.
        faces: (F', 3) vertex ids into ``vertices``.
        vertex_of: (V,) the repaired id of every input vertex, -1 for the ones dropped.
        report: the input's faults.
    """

    vertices: FloatArray
    faces: IntArray
    vertex_of: IntArray
    report: MeshReport

    @property
    def changed(self) -> bool:
        """Whether the repair removed anything."""
        return (
            len(self.faces) != self.report.n_faces or len(self.vertices) != self.report.n_vertices
        )


def weld(vertices: FloatArray, faces: IntArray) -> tuple[FloatArray, IntArray, IntArray]:
    """Merge vertices at bitwise-equal positions (OBJ and STL files repeat them).

    Returns:
        vertices (V', 3) in order of first appearance, faces (F, 3) renumbered, and the welded
        id of every input vertex (V,).
    """
    unique, first, inverse = np.unique(vertices, axis=0, return_index=True, return_inverse=True)
    order = np.argsort(first, kind="stable")
    rank = np.empty(len(order), dtype=np.int64)
    rank[order] = np.arange(len(order))
    vertex_of = rank[inverse.ravel()]
    return np.asarray(unique[order], dtype=np.float64), vertex_of[faces], vertex_of


def inspect_mesh(vertices: FloatArray, faces: IntArray) -> MeshReport:
    """The faults of a mesh (see :class:`MeshReport`); edges and components are those of the
    faces that are neither duplicate nor degenerate."""
    duplicate = _duplicate_faces(faces)
    degenerate = _degenerate_faces(vertices, faces)
    sound = _others(len(faces), duplicate, degenerate)
    edges, edge_of_face = _edges(faces[sound])
    counts = np.bincount(edge_of_face.ravel(), minlength=len(edges))
    labels = _components(edge_of_face, counts == 2, len(sound))
    return MeshReport(
        n_vertices=len(vertices),
        n_faces=len(faces),
        duplicate_faces=duplicate,
        degenerate_faces=degenerate,
        unreferenced_vertices=_others(len(vertices), faces.ravel()),
        non_manifold_edges=edges[counts > 2],
        stray_faces=sound[_stray_faces(labels, edge_of_face, counts > 2)],
        boundary_edges=int(np.sum(counts == 1)),
        components=int(labels.max() + 1) if len(labels) else 0,
    )


def repair_mesh(vertices: FloatArray, faces: IntArray) -> Repaired:
    """Drop duplicate, degenerate and stray faces and the vertices left unused.

    Raises:
        MeshError: no face is left, or non-manifold edges remain that are not made by strays
            (the message names their vertices, as ids of the input).
    """
    report = inspect_mesh(vertices, faces)
    drop = np.zeros(len(faces), dtype=bool)
    drop[report.duplicate_faces] = True
    drop[report.degenerate_faces] = True
    drop[report.stray_faces] = True
    kept = faces[~drop]
    if len(kept) == 0:
        raise MeshError("no face is left once the degenerate and duplicate faces are dropped")
    remaining = report.non_manifold_edges
    if len(report.stray_faces):  # else the kept faces are those the report's edges are of
        edges, edge_of_face = _edges(kept)
        remaining = edges[np.bincount(edge_of_face.ravel(), minlength=len(edges)) > 2]
    if len(remaining):
        pairs = [f"({a}, {b})" for a, b in remaining[:_LISTED]]
        raise MeshError(
            f"{len(remaining)} non-manifold edges (shared by 3 or more faces) are part "
            f"of the surface and cannot be repaired, at vertices {', '.join(pairs)}: split or "
            "remove the faces on them in a mesh editor"
        )
    used = np.flatnonzero(np.bincount(kept.ravel(), minlength=len(vertices)))
    vertex_of = np.full(len(vertices), -1, dtype=np.int64)
    vertex_of[used] = np.arange(len(used))
    return Repaired(vertices[used], vertex_of[kept], vertex_of, report)


def _others(n: int, *taken: IntArray) -> IntArray:
    """The sorted ids of 0..n-1 that none of ``taken`` holds."""
    free = np.ones(n, dtype=bool)
    for ids in taken:
        free[ids] = False
    return np.flatnonzero(free).astype(np.int64)


def _edges(faces: IntArray) -> tuple[IntArray, IntArray]:
    """The distinct undirected edges (E, 2), in lexicographic order, and each face's three
    edge ids (F, 3)."""
    directed = np.stack([faces, np.roll(faces, -1, axis=1)], axis=2).reshape(-1, 2)
    n = int(faces.max()) + 1 if len(faces) else 1
    # one integer per edge, ordered as its (low, high) pair: a 1-D unique is far faster
    low = np.minimum(directed[:, 0], directed[:, 1]).astype(np.int64)
    keys = low * n + np.maximum(directed[:, 0], directed[:, 1])
    unique, inverse = np.unique(keys, return_inverse=True)
    edges = np.column_stack([unique // n, unique % n])
    return edges.astype(np.int64), inverse.reshape(-1, 3).astype(np.int64)


def _components(edge_of_face: IntArray, joining: NDArray[np.bool_], n_faces: int) -> IntArray:
    """The component label of every face, faces joined by the edges ``joining`` marks."""
    face = np.repeat(np.arange(n_faces), 3)
    edge = edge_of_face.ravel()
    keep = joining[edge]
    incidence = coo_matrix(
        (np.ones(keep.sum()), (face[keep], edge[keep])), shape=(n_faces, len(joining))
    ).tocsr()
    _, labels = connected_components(incidence @ incidence.T, directed=False)
    return np.asarray(labels, dtype=np.int64)


def _stray_faces(
    labels: IntArray, edge_of_face: IntArray, non_manifold: NDArray[np.bool_]
) -> IntArray:
    """Faces of components far smaller than the largest that touch a non-manifold edge."""
    if not non_manifold.any():
        return np.zeros(0, dtype=np.int64)
    sizes = np.bincount(labels)
    touching = np.unique(labels[non_manifold[edge_of_face].any(axis=1)])
    small = touching[sizes[touching] <= max(_STRAY_FACES, _STRAY_FRACTION * sizes.max())]
    return np.flatnonzero(np.isin(labels, small)).astype(np.int64)


def _duplicate_faces(faces: IntArray) -> IntArray:
    """Faces with the vertex set of an earlier face (sorted ids)."""
    corners = np.sort(faces, axis=1)
    # stable: within a run of equal vertex sets the earliest face comes first
    order = np.lexsort((corners[:, 2], corners[:, 1], corners[:, 0]))
    ordered = corners[order]
    repeats = np.zeros(len(faces), dtype=bool)
    repeats[1:] = (ordered[1:] == ordered[:-1]).all(axis=1)
    return np.sort(order[repeats]).astype(np.int64)


def _degenerate_faces(vertices: FloatArray, faces: IntArray) -> IntArray:
    """Faces with a repeated vertex or (nearly) zero area."""
    corners = vertices[faces]
    doubled = np.linalg.norm(
        np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]), axis=1
    )
    diagonal = float(np.linalg.norm(np.ptp(vertices, axis=0)))
    repeated = (
        (faces[:, 0] == faces[:, 1]) | (faces[:, 1] == faces[:, 2]) | (faces[:, 0] == faces[:, 2])
    )
    return np.flatnonzero(repeated | (doubled <= _ZERO_AREA * diagonal**2)).astype(np.int64)


def _listing(ids: IntArray) -> str:
    shown = ", ".join(str(int(i)) for i in ids[:_LISTED])
    return shown if len(ids) <= _LISTED else f"{shown}, ... ({len(ids)} in all)"
