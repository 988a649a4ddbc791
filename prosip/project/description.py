"""The dataset description ``data/<ds>/dataset.yaml``: tool geometry, calibration, objects,
series, and where the robot finds the objects (DESIGN.md, input data contract)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from prosip.errors import ConfigError
from prosip.geometry.rotations import pq_from_transform, transform_from_pq
from prosip.io.yamlfile import package_schema, read_yaml

__all__ = [
    "UNITS",
    "DatasetDescription",
    "Series",
    "dict_from_pose",
    "pose_from_dict",
    "read_description",
]


def pose_from_dict(pose: dict[str, list[float]]) -> NDArray[np.float64]:
    """(4, 4) transform from ``{position: [x, y, z], quaternion_wxyz: [w, x, y, z]}``."""
    q = np.asarray(pose["quaternion_wxyz"], dtype=float)
    return transform_from_pq(np.asarray(pose["position"], dtype=float), q / np.linalg.norm(q))


def dict_from_pose(T: NDArray[np.float64]) -> dict[str, list[float]]:
    """The YAML form of a (4, 4) transform (inverse of :func:`pose_from_dict`)."""
    p, q = pq_from_transform(T)
    return {
        "position": [round(float(x), 9) for x in p],
        "quaternion_wxyz": [round(float(x), 12) for x in q],
    }


@dataclass(frozen=True)
class Series:
    """One series of demonstrations: its object and calibration session."""

    name: str
    description: str
    object: str
    session: str


@dataclass(frozen=True)
class DatasetDescription:
    """A parsed and checked ``dataset.yaml``.

    Attributes:
        root: the dataset folder.
        name: short name, also the results folder name.
        rigid_body: the sponge's rigid body in the tracking exports (None without
            demonstrations).
        training_object: the object the demonstrations were made on (None without them).
        sponge_size: (3,) sponge box size [m].
        T_body_tool: (4, 4) TCP in the rigid body's frame (None without demonstrations).
        T_tool_sensor: (4, 4) the force/torque sensor's frame in the TCP's (None: the tool
            has no sensor described).
        foam_modulus: the sponge foam's compressive modulus [Pa], if the file gives it.
        sessions: (4, 4) T_object_tracking of each recording session.
        objects: mesh path of each object.
        object_scales: metres per unit of each object's mesh file (its units times its scale).
        series: the series by name (none: a dataset of objects and paths only).
        truth: folder of noise-free poses, if the dataset is simulated.
        platform: the settings of the robot's gantry and sponge holder that the file gives,
            keyed by the names of :class:`prosip.robot.platform.PlatformConfig` (the sponge's
            size always among them); what the file is silent on takes that class's defaults.
        objects_in_robot: (4, 4) T_robot_object of each object the file places.
        raw: the YAML content as read.
    """

    root: Path
    name: str
    rigid_body: str | None
    training_object: str | None
    sponge_size: tuple[float, float, float]
    T_body_tool: NDArray[np.float64] | None
    T_tool_sensor: NDArray[np.float64] | None
    foam_modulus: float | None
    sessions: dict[str, NDArray[np.float64]]
    objects: dict[str, Path]
    object_scales: dict[str, float]
    series: dict[str, Series]
    truth: Path | None
    platform: dict[str, Any]
    objects_in_robot: dict[str, NDArray[np.float64]]
    raw: dict[str, Any]

    @property
    def sponge_half_width(self) -> float:
        """Half the sponge's width (its size along the tool y) [m]: the length against which the
        tool-scaled curvatures are measured."""
        return 0.5 * float(self.sponge_size[1])

    def mesh_path(self, obj: str) -> Path:
        """Mesh file of an object.

        Raises:
            ConfigError: the dataset has no such object.
        """
        if obj not in self.objects:
            raise ConfigError(
                f"has no object {obj!r} (objects: {', '.join(self.objects)})",
                path=self.root / "dataset.yaml",
            )
        return self.objects[obj]

    def T_robot_object(self, obj: str) -> NDArray[np.float64]:
        """(4, 4) pose of an object in the robot base frame R.

        Raises:
            ConfigError: ``robot.objects`` does not place the object.
        """
        if obj not in self.objects_in_robot:
            placed = ", ".join(self.objects_in_robot) or "none"
            raise ConfigError(
                f"robot.objects has no pose for object {obj!r} (placed: {placed}); add "
                f"robot: objects: {obj}: {{position: [x, y, z], quaternion_wxyz: [w, x, y, z]}}",
                path=self.root / "dataset.yaml",
            )
        return self.objects_in_robot[obj]

    def calibration(self, series: str) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """T_object_tracking (4, 4), the calibration of the session a series was recorded in,
        and T_body_tool (4, 4), the TCP on the tracked rigid body.

        Raises:
            ConfigError: the dataset has no such series.
        """
        if series not in self.series or self.T_body_tool is None:
            raise ConfigError(
                f"series {series!r} is not in the dataset ({', '.join(self.series) or 'none'})",
                path=self.root / "dataset.yaml",
            )
        return self.sessions[self.series[series].session], self.T_body_tool


def _check_references(raw: dict[str, Any], path: Path) -> None:
    if "series" not in raw:
        return
    if raw["training_object"] not in raw["objects"]:
        raise ConfigError(
            f"training_object {raw['training_object']!r} is not among the objects "
            f"({', '.join(raw['objects'])})",
            path=path,
        )
    for name, s in raw["series"].items():
        for key, pool in (("object", raw["objects"]), ("session", raw["sessions"])):
            if s[key] not in pool:
                raise ConfigError(
                    f"series {name!r} names {key} {s[key]!r}, which is not defined "
                    f"(defined: {', '.join(pool)})",
                    path=path,
                )


_SCHEMA = package_schema("prosip.project", "dataset")

_LENGTHS = {
    "tool/sponge_size": 0.5,
    "tool/T_body_tool/position": 0.5,
    "tool/T_tool_sensor/position": 0.5,
    "sessions/*/T_object_tracking/position": 50.0,
    "robot/objects/*/position": 5.0,
}
"""The largest plausible length [m] at each place of dataset.yaml: a sponge and its offset from
the tracked body are centimetres, a tracking frame lies within its volume, an object within the
robot's reach; more is a length in millimetres."""

UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001}
"""Metres per unit of a mesh file's declared ``units``."""

_GANTRY = {
    "travel": "gantry_travel",
    "velocity": "gantry_velocity",
    "acceleration": "gantry_acceleration",
    "carriage_mass": "carriage_mass",
    "force": "gantry_force",
}


def _check_lengths(raw: dict[str, Any], path: Path) -> None:
    """Refuse lengths far beyond :data:`_LENGTHS` (a value in mm where metres are meant)."""
    for place, limit in _LENGTHS.items():
        for where, values in _at(raw, place.split("/")):
            big = [v for v in values if abs(v) > limit]
            if big:
                raise ConfigError(
                    f"at {where}: {big[0]:g} m is beyond the {limit:g} m a value here can be: "
                    "dataset.yaml's lengths are in metres (is this millimetres?)",
                    path=path,
                )


_POSES = (
    "tool/T_body_tool",
    "tool/T_tool_sensor",
    "sessions/*/T_object_tracking",
    "robot/objects/*",
)
"""The places of dataset.yaml that hold a pose."""

# A quaternion written with rounded digits is normalised; one this far from unit is no rotation.
_QUATERNION_TOLERANCE = 1e-2


def _check_quaternions(raw: dict[str, Any], path: Path) -> None:
    """Refuse a pose whose ``quaternion_wxyz`` is far from unit (a zero quaternion)."""
    for place in _POSES:
        for where, q in _at(raw, [*place.split("/"), "quaternion_wxyz"]):
            norm = float(np.linalg.norm(q))
            if abs(norm - 1.0) > _QUATERNION_TOLERANCE:
                raise ConfigError(
                    f"at {where}: the quaternion {q} has norm {norm:.6g}; a rotation's is 1 "
                    "(w, x, y, z)",
                    path=path,
                )


def _at(raw: Any, keys: list[str], where: str = "") -> list[tuple[str, list[float]]]:
    """The lists of numbers at a key path of parsed YAML, ``*`` matching every key."""
    if not keys:
        return [(where, [float(v) for v in raw])] if isinstance(raw, list) else []
    if not isinstance(raw, dict):
        return []
    head, rest = keys[0], keys[1:]
    names = list(raw) if head == "*" else [head] if head in raw else []
    return [
        found
        for name in names
        for found in _at(raw[name], rest, f"{where}/{name}" if where else name)
    ]


def _platform_settings(raw: dict[str, Any]) -> dict[str, Any]:
    """The platform settings of ``robot`` (schema-checked), the sponge's size from ``tool``."""
    robot = raw.get("robot", {})
    values: dict[str, Any] = {_GANTRY[k]: v for k, v in robot.get("gantry", {}).items()}
    values |= robot.get("holder", {})
    if "arm_mount" in robot:
        values["arm_mount"] = list(robot["arm_mount"])
    values["sponge_size"] = list(raw["tool"]["sponge_size"])
    return values


def read_description(path: str | Path) -> DatasetDescription:
    """Read and validate ``dataset.yaml`` (or the folder holding it).

    Raises:
        ConfigError: missing file, invalid YAML, a schema violation (with its location), or a
            series naming an undefined object or session.
    """
    path = Path(path)
    if path.is_dir():
        path = path / "dataset.yaml"
    raw = read_yaml(path, "dataset description", _SCHEMA)
    _check_references(raw, path)
    _check_lengths(raw, path)
    _check_quaternions(raw, path)
    root = path.parent
    files = {k: v if isinstance(v, dict) else {"file": v} for k, v in raw["objects"].items()}
    tool = raw["tool"]
    return DatasetDescription(
        root=root,
        name=raw["name"],
        rigid_body=raw.get("rigid_body"),
        training_object=raw.get("training_object"),
        sponge_size=tuple(tool["sponge_size"]),
        T_body_tool=pose_from_dict(tool["T_body_tool"]) if "T_body_tool" in tool else None,
        T_tool_sensor=pose_from_dict(tool["T_tool_sensor"]) if "T_tool_sensor" in tool else None,
        foam_modulus=float(tool["foam_modulus"]) if "foam_modulus" in tool else None,
        sessions={
            k: pose_from_dict(v["T_object_tracking"]) for k, v in raw.get("sessions", {}).items()
        },
        objects={k: root / v["file"] for k, v in files.items()},
        object_scales={
            k: UNITS[v.get("units", "m")] * float(v.get("scale", 1.0)) for k, v in files.items()
        },
        series={
            k: Series(k, v.get("description", ""), v["object"], v["session"])
            for k, v in raw.get("series", {}).items()
        },
        truth=root / raw["truth"] if "truth" in raw else None,
        platform=_platform_settings(raw),
        objects_in_robot={
            k: pose_from_dict(v) for k, v in raw.get("robot", {}).get("objects", {}).items()
        },
        raw=raw,
    )
