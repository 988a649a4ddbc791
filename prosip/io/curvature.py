"""Per-vertex curvature of an object, cached between workflow stages as ``.npz``, with the
fit radius of the estimator that made it, its reach across edges and, for the ``sponge``
estimator, its samples of the mesh, which the later stages fit at their surface points
(:mod:`prosip.geometry.curvature`)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from prosip.errors import MeshError
from prosip.geometry.curvature import Curvature
from prosip.geometry.sampling import SurfaceSamples
from prosip.io.atomic import atomic_path
from prosip.tables.provenance import PROVENANCE_KEY, Provenance, canonical_json

__all__ = ["read_curvature", "write_curvature"]

_FIELDS = ("k_max", "k_min", "d_max", "d_min")
_SAMPLES = {"points": 3, "normals": 3, "areas": 0, "face_ids": 0}  # name: columns (0: a vector)


def write_curvature(
    path: str | Path, curvature: Curvature, mesh: str = "", provenance: Provenance | None = None
) -> None:
    """Write the four per-vertex arrays of ``curvature`` atomically, with the fingerprint of
    the mesh they belong to (:attr:`prosip.geometry.mesh.Mesh.fingerprint`) and, given, what
    made them (as JSON text in the array ``prosip.provenance``)."""
    arrays: dict[str, Any] = {
        "quantile": curvature.quantile,
        # NaN: the vertex estimator, interpolated between the vertices.
        "radius": np.nan if curvature.radius is None else curvature.radius,
        "reach": curvature.reach,
        "mesh": np.array(mesh),
        **{name: getattr(curvature, name) for name in _FIELDS},
    }
    if curvature.samples is not None:
        arrays |= {f"samples_{name}": getattr(curvature.samples, name) for name in _SAMPLES}
    if provenance is not None:
        arrays[PROVENANCE_KEY] = np.array(canonical_json(provenance.to_json()))
    with atomic_path(path) as tmp, tmp.open("wb") as fh:
        np.savez(fh, **arrays)


def read_curvature(path: str | Path, n_vertices: int, mesh: str = "") -> Curvature:
    """Read a curvature file and check it belongs to a mesh of ``n_vertices`` vertices (and,
    given, of fingerprint ``mesh``) and holds finite values.

    Raises:
        MeshError: the file is missing, malformed, holds a non-finite value, or was made for
            another mesh.
    """
    path = Path(path)
    if not path.is_file():
        raise MeshError(
            "is a folder, not a curvature file" if path.is_dir() else "curvature file not found",
            path=path,
        )
    try:
        with np.load(path) as data:
            arrays = {name: np.asarray(data[name], dtype=np.float64) for name in _FIELDS}
            quantile = float(data["quantile"])
            # A file from before the sponge estimator holds per-vertex values only.
            radius = float(data["radius"]) if "radius" in data else np.nan
            # A file from before the reach across edges reads at the points themselves.
            reach = float(data["reach"]) if "reach" in data else 0.0
            made_for = str(data["mesh"]) if "mesh" in data else ""
            stored = {name: np.asarray(data[f"samples_{name}"]) for name in _SAMPLES
                      if f"samples_{name}" in data}  # fmt: skip
    except (OSError, KeyError, ValueError, EOFError) as err:
        reason = "not a NumPy .npz archive" if "pickle" in str(err) else str(err)
        raise MeshError(f"not a curvature file ({reason})", path=path) from err
    if any(len(a) != n_vertices for a in arrays.values()) or (
        mesh and made_for and made_for != mesh
    ):
        raise MeshError(
            f"made for another mesh ({len(arrays['k_max'])} vertices, fingerprint "
            f"{made_for or 'unknown'}; this one has {n_vertices}, fingerprint {mesh or 'unknown'}):"
            " recompute it with prosip surface for this mesh",
            path=path,
        )
    for name, values in arrays.items():
        if not np.isfinite(values).all():
            row = int(np.argmax(~np.isfinite(values).reshape(len(values), -1).all(axis=1)))
            raise MeshError(f"{name} of vertex {row} is not finite", path=path)
    fit_radius = None if np.isnan(radius) else radius
    samples = _samples(stored, path) if stored and fit_radius is not None else None
    try:
        return Curvature(
            **arrays, quantile=quantile, radius=fit_radius, samples=samples, reach=reach
        )
    except MeshError as err:
        raise MeshError(str(err), path=path) from err


def _samples(stored: dict[str, Any], path: Path) -> SurfaceSamples:
    """The sponge estimator's samples of a curvature file, checked: all four arrays, of one
    length and their columns, finite positions, unit normals, positive areas."""
    if stored.keys() != _SAMPLES.keys():
        missing = ", ".join(f"samples_{name}" for name in _SAMPLES if name not in stored)
        raise MeshError(f"its sponge samples lack {missing}", path=path)
    count = len(stored["points"])
    for name, columns in _SAMPLES.items():
        shape = (count, columns) if columns else (count,)
        if stored[name].shape != shape:
            raise MeshError(
                f"samples_{name} has shape {stored[name].shape}, expected {shape}", path=path
            )
    points, normals = (np.asarray(stored[k], dtype=np.float64) for k in ("points", "normals"))
    areas = np.asarray(stored["areas"], dtype=np.float64)
    if not (np.isfinite(points).all() and np.isfinite(normals).all() and np.isfinite(areas).all()):
        raise MeshError("its sponge samples hold a value that is not finite", path=path)
    if np.abs(np.linalg.norm(normals, axis=1) - 1.0).max(initial=0.0) > 1e-6 or (areas <= 0).any():
        raise MeshError("its sponge samples need unit normals and positive areas", path=path)
    face_ids = stored["face_ids"]
    if face_ids.dtype.kind not in "iu" or (face_ids < 0).any():
        raise MeshError("its sponge samples' face ids must be non-negative integers", path=path)
    return SurfaceSamples(points, normals, areas, face_ids.astype(np.int64))
