"""Where a path file's path runs on its object: the polyline through its picks (the file's vertex
ids, or points snapped to the closest points of the surface) along geodesics or, with ``follow:
ridge``, along the crest of the edge they lie on; or the path it is transferred from, carried
over by face and barycentric coordinates."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from prosip.errors import ConfigError, ProsipError
from prosip.geometry.geodesic import geodesic_through, transfer, with_vertices_at
from prosip.geometry.mesh import Mesh
from prosip.geometry.ridge import ridge_through
from prosip.project.description import DatasetDescription
from prosip.project.folders import DataFolder
from prosip.project.objects import ObjectMesh, object_mesh
from prosip.project.pathfile import PathSpec, transfer_source

__all__ = ["Polyline", "path_points"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Polyline:
    """A path's polyline on its object.

    Attributes:
        points: (n, 3) in the object frame [m].
        snaps: (k,) how far each picked point of a path given by points was from the surface
            [m]; empty for picks by vertex id.
    """

    points: FloatArray
    snaps: FloatArray


def path_points(
    spec: PathSpec,
    description: DatasetDescription,
    snap_tolerance: float,
    ridge_radius: float,
    load: Callable[[DatasetDescription, str], ObjectMesh] = object_mesh,
) -> Polyline:
    """The path's polyline on its object.

    Args:
        spec: the path file.
        description: its dataset.
        snap_tolerance: a picked point farther than this from the surface is refused [m].
        ridge_radius: the curvature fit radius of a path that follows the ridge [m], the
            chain's (:meth:`prosip.geometry.curvature.SurfaceConfig.fit_radius_m`).
        load: the mesh of an object of the dataset (the command line's loads each file once a
            process, for the verb that then uses the mesh itself and for the verbs after it).

    Raises:
        ConfigError: the object (or the transfer's source object) is not in the dataset, a
            vertex id is out of range, a point is too far from the mesh, or the transfer's
            source is missing or itself transferred; every error names the path file unless
            it names a file of its own.
    """
    try:
        target = load(description, spec.object)
        if spec.transfer is None:
            return _through_picks(spec, target, description, snap_tolerance, ridge_radius)
        source = transfer_source(spec, DataFolder(description.root))
        if source.object not in description.objects:
            raise ConfigError(f"transfers from object {source.object!r}, which the dataset lacks")
        origin = load(description, source.object)
        picked = _through_picks(source, origin, description, snap_tolerance, ridge_radius)
        return Polyline(transfer(origin.mesh, target.mesh, picked.points), picked.snaps)
    except ProsipError as error:
        raise error.located(spec.file) from error


def _through_picks(
    spec: PathSpec,
    loaded: ObjectMesh,
    description: DatasetDescription,
    tolerance: float,
    radius: float,
) -> Polyline:
    """The polyline through a path file's picked vertices or snapped points, as it follows.

    Snapped points become vertices of a refined copy of the mesh (the same surface), so the
    path starts and ends at the points themselves, wherever they lie on a face.
    """
    if spec.points is None:
        assert spec.vertices is not None  # the schema asks for exactly one of them
        ids = loaded.vertices(np.asarray(spec.vertices))
        return Polyline(_joined(spec, loaded.mesh, ids, radius), np.zeros(0))
    points = np.asarray(spec.points, dtype=float) * description.object_scales[spec.object]
    on = loaded.mesh.closest_points(points)
    distances = np.linalg.norm(on.points - points, axis=1)
    far = np.flatnonzero(distances > tolerance)
    if len(far):
        k = int(far[0])
        raise ConfigError(
            f"point {k} {list(spec.points[k])} is {distances[k] * 1e3:.2f} mm from the surface "
            f"of {spec.object!r}, more than paths.snap_tolerance ({tolerance * 1e3:g} mm): is "
            "it on the object, in the object frame and the mesh file's units?"
        )
    refined, ids = with_vertices_at(loaded.mesh, on)
    same = np.flatnonzero(ids[1:] == ids[:-1])
    if len(same):
        k = int(same[0]) + 1
        raise ConfigError(
            f"point {k} {list(spec.points[k])} snaps to where point {k - 1} does (within 0.1 mm):"
            " consecutive points must differ"
        )
    return Polyline(_joined(spec, refined, ids, radius), distances)


def _joined(spec: PathSpec, mesh: Mesh, ids: NDArray[np.int64], radius: float) -> FloatArray:
    """(n, 3) the polyline through the picked vertex ids [m], along the ridge fitted within
    ``radius`` [m] if the path file follows it, else along geodesics."""
    if spec.follow == "ridge":
        return ridge_through(mesh, ids, radius)
    return geodesic_through(mesh, ids)
