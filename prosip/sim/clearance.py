"""Collisions of the robot's links with the whole object, along a trajectory.

The simulation only collides the object's faces near the path; an arm link that sweeps over
another part of the object would go unseen there. This check is purely geometric: at every
checked instant, a link collides when a vertex of the object's mesh lies inside its collision
primitive (cylinder, sphere or box). On meshes with faces of a few millimetres, as scanned or
CAD objects have, a primitive cannot pass through the surface between vertices by more than
that.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree
from scipy.spatial.transform import Rotation

from prosip.robot.kinematics import pinocchio_model
from prosip.robot.platform import SPONGE_LINK, Link, Platform, Primitive

__all__ = ["LinkHits", "link_hits"]

FloatArray = NDArray[np.float64]

_TOUCHING = ("mount_plate", SPONGE_LINK)
"""Links that work at the surface: the simulation's contacts judge them, near the path."""


@dataclass(frozen=True)
class LinkHits:
    """Where robot links were inside the object.

    Attributes:
        samples: (k,) the checked sample indices.
        hits: (k,) whether any link holds a vertex of the object at each checked sample.
        links: names of the links that did at some checked sample.
    """

    samples: NDArray[np.int64]
    hits: NDArray[np.bool_]
    links: tuple[str, ...]


def link_hits(platform: Platform, q: ArrayLike, vertices: ArrayLike, stride: int = 10) -> LinkHits:
    """Check every ``stride``-th configuration of q (m, 9) [m, rad] against the object's
    vertices (V, 3) in the robot base frame R [m]; the mounting plate and the sponge are left
    to the simulation."""
    q = np.asarray(q, dtype=np.float64)
    tree = cKDTree(np.asarray(vertices, dtype=np.float64))
    model = pinocchio_model(platform)
    data = model.createData()
    links = [link for link in platform.links if link.name not in _TOUCHING]
    frames = [model.getFrameId(link.name) for link in links]
    samples = np.arange(0, len(q), stride)
    hits = np.zeros(len(samples), dtype=bool)
    hit_links: set[str] = set()
    for k, i in enumerate(samples):
        pin.framesForwardKinematics(model, data, q[i])
        for link, frame in zip(links, frames, strict=True):
            if _holds_vertex(tree, data.oMf[frame].homogeneous @ _shape_pose(link), link.collision):
                hits[k] = True
                hit_links.add(link.name)
    return LinkHits(samples, hits, tuple(sorted(hit_links)))


def _shape_pose(link: Link) -> FloatArray:
    """(4, 4) pose of a link's collision primitive in the link frame."""
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("xyz", link.collision.origin.rpy).as_matrix()
    T[:3, 3] = link.collision.origin.xyz
    return T


def _holds_vertex(tree: cKDTree, T_robot_shape: FloatArray, shape: Primitive) -> bool:
    """Whether a vertex of ``tree`` lies inside the primitive at pose (4, 4) in R."""
    half = _half_extents(shape)
    ids = tree.query_ball_point(T_robot_shape[:3, 3], float(np.linalg.norm(half)))
    if not ids:
        return False
    local = (tree.data[ids] - T_robot_shape[:3, 3]) @ T_robot_shape[:3, :3]
    if shape.shape == "sphere":
        return bool(np.any(np.linalg.norm(local, axis=1) <= shape.size[0]))
    if shape.shape == "cylinder":
        radial = np.linalg.norm(local[:, :2], axis=1)
        return bool(np.any((radial <= shape.size[0]) & (np.abs(local[:, 2]) <= half[2])))
    return bool(np.any(np.all(np.abs(local) <= half, axis=1)))


def _half_extents(shape: Primitive) -> FloatArray:
    """Half-lengths (3,) of the primitive's bounding box in its own frame [m]."""
    if shape.shape == "sphere":
        return np.full(3, shape.size[0])
    if shape.shape == "cylinder":
        radius, length = shape.size
        return np.array([radius, radius, 0.5 * length])
    return 0.5 * np.asarray(shape.size, dtype=np.float64)
