"""Where a path file's path runs on its object: the geodesic polyline through its picks, or
the path it is transferred from, carried over by face and barycentric coordinates."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from prosip.errors import ConfigError, ProsipError
from prosip.geometry.geodesic import geodesic_through, transfer
from prosip.project.description import DatasetDescription
from prosip.project.folders import DataFolder
from prosip.project.objects import object_mesh
from prosip.project.pathfile import PathSpec, transfer_picks

__all__ = ["path_points"]


def path_points(spec: PathSpec, description: DatasetDescription) -> NDArray[np.float64]:
    """The path's polyline (n, 3) on its object, in the object frame [m].

    Raises:
        ConfigError: the object (or the transfer's source object) is not in the dataset, or
            the transfer's source is missing or itself transferred; every error names the
            path file unless it names a file of its own.
    """
    try:
        mesh = object_mesh(description, spec.object)
        if spec.vertices is not None:
            return geodesic_through(mesh, spec.vertices)
        source_object, picks = transfer_picks(spec, DataFolder(description.root))
        if source_object not in description.objects:
            raise ConfigError(f"transfers from object {source_object!r}, which the dataset lacks")
        source_mesh = object_mesh(description, source_object)
        return transfer(source_mesh, mesh, geodesic_through(source_mesh, picks))
    except ProsipError as error:
        raise error.located(spec.file) from error
