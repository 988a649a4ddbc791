"""What a stage records in its table for the next stage (the Parquet metadata key ``prosip``),
as one frozen dataclass a family of table kinds.

Each class writes the JSON object it always was (the same keys, in the same order, with the same
values: :meth:`to_json`) and reads it back with every key it needs (``from_json``): a missing
key or a value of another type is a one-line :class:`~prosip.errors.InputFormatError` naming
the file and the key. Keys a class does not know are ignored on read.

============================  ===========================================================
table kinds                   metadata
============================  ===========================================================
raw, truth, filtered, tool    :class:`TrialMeta`: sampling rate, and the export or the truth
segmented, projected,         :class:`ObjectTrialMeta`: a :class:`TrialMeta`, and the object
features                      and mesh it was computed on
wrench                        :class:`WrenchMeta`: an :class:`ObjectTrialMeta`, and how the
                              force/torque export was brought to the tracking
dataset                       :class:`DatasetMeta`: how many trials
path                          :class:`PathMeta`: the path file, series, snap distances
motion                        :data:`MotionMeta`: a baseline's is its path's
                              (:class:`PathMeta`), ProSIP's a :class:`ConditionedMeta`
trajectory                    :class:`TrajectoryMeta`: the motion's, and the plan's
run                           :class:`RunMeta`: which run, and the faces it cleaned
============================  ===========================================================
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from prosip.tables.json_fields import JsonFields

__all__ = [
    "MOSTLY_EXTRAPOLATED",
    "ConditionedMeta",
    "Conditioning",
    "ContactTimes",
    "DatasetMeta",
    "MotionMeta",
    "ObjectTrialMeta",
    "PathMeta",
    "RunMeta",
    "TableMeta",
    "TrackedBody",
    "TrajectoryMeta",
    "TrialMeta",
    "WrenchMeta",
    "motion_meta_from_json",
]


class TableMeta(Protocol):
    """The metadata a table is written with."""

    def to_json(self) -> dict[str, Any]:
        """The metadata as the JSON object stored in the file."""
        ...


@dataclass(frozen=True)
class TrackedBody:
    """Where a trial's poses come from: a tracking export.

    Attributes:
        rigid_body: the tracked rigid body's name in the export.
        source: the export's path, as given to ``prosip read-tracking``.
    """

    rigid_body: str
    source: str


@dataclass(frozen=True)
class ContactTimes:
    """Where a demo-world trial's noise-free poses (its truth) come from: the simulated
    person, who touched the surface at ``t_touch`` and left it at ``t_leave`` [s]; the
    force/torque sensor's clock read ``ft_clock_offset`` [s] at the tracking's zero (None: a
    truth from before the sensor)."""

    t_touch: float
    t_leave: float
    ft_clock_offset: float | None = None


def _origin(fields: JsonFields) -> TrackedBody | ContactTimes:
    """The origin a trial's metadata names: an export's names its ``rigid_body``."""
    if fields.has("rigid_body"):
        return TrackedBody(fields.text("rigid_body"), fields.text("source"))
    offset = fields.number("ft_clock_offset") if fields.has("ft_clock_offset") else None
    return ContactTimes(fields.number("t_touch"), fields.number("t_leave"), offset)


@dataclass(frozen=True)
class TrialMeta:
    """The metadata of a trial's pose tables (raw, truth, filtered, tool).

    Attributes:
        rate_hz: the rows' sampling rate [Hz] (the export's, then the filter's target rate).
        origin: the export the poses were read from, or the demo world's truth.
    """

    rate_hz: float
    origin: TrackedBody | ContactTimes

    def to_json(self) -> dict[str, Any]:
        # a truth from before the force/torque sensor has no clock offset, and none is written
        origin = {k: v for k, v in dataclasses.asdict(self.origin).items() if v is not None}
        return {"rate_hz": self.rate_hz, **origin}

    @classmethod
    def from_json(cls, value: Any, path: str | Path) -> TrialMeta:
        """The metadata stored in the table ``path``."""
        fields = JsonFields.of(value, path)
        return cls(fields.number("rate_hz"), _origin(fields))


@dataclass(frozen=True)
class ObjectTrialMeta:
    """The metadata of a trial's tables on the object's surface (segmented, projected,
    features).

    Attributes:
        trial: the trial's pose metadata.
        object: the object the rows were computed on.
        mesh: the fingerprint of its mesh (:attr:`prosip.geometry.mesh.Mesh.fingerprint`).
    """

    trial: TrialMeta
    object: str
    mesh: str

    def to_json(self) -> dict[str, Any]:
        return {**self.trial.to_json(), "object": self.object, "mesh": self.mesh}

    @classmethod
    def from_json(cls, value: Any, path: str | Path) -> ObjectTrialMeta:
        fields = JsonFields.of(value, path)
        return cls(TrialMeta.from_json(value, path), fields.text("object"), fields.text("mesh"))


@dataclass(frozen=True)
class WrenchMeta:
    """The metadata of a trial's wrench table (the force/torque export at the tracked samples).

    Attributes:
        trial: the samples' metadata (the segmented table's).
        source: the force/torque export's path.
        clock_offset: the sensor clock's time at the tracking's zero, as found [s].
        bias: (6,) the unloaded reading removed, sensor frame [N, N m].
        correlation: of the sensor's pressing with the tracked compression at that offset.
        foam_modulus: the sponge foam's modulus the two imply [Pa].
    """

    trial: ObjectTrialMeta
    source: str
    clock_offset: float
    bias: tuple[float, ...]
    correlation: float
    foam_modulus: float

    def to_json(self) -> dict[str, Any]:
        return {
            **self.trial.to_json(),
            "ft_source": self.source,
            "clock_offset": self.clock_offset,
            "bias": list(self.bias),
            "correlation": self.correlation,
            "foam_modulus": self.foam_modulus,
        }

    @classmethod
    def from_json(cls, value: Any, path: str | Path) -> WrenchMeta:
        fields = JsonFields.of(value, path)
        return cls(
            ObjectTrialMeta.from_json(value, path),
            fields.text("ft_source"),
            fields.number("clock_offset"),
            fields.numbers("bias"),
            fields.number("correlation"),
            fields.number("foam_modulus"),
        )


@dataclass(frozen=True)
class DatasetMeta:
    """The metadata of the dataset (and of each of its partitions): its number of trials."""

    trials: int

    def to_json(self) -> dict[str, Any]:
        return {"trials": self.trials}

    @classmethod
    def from_json(cls, value: Any, path: str | Path) -> DatasetMeta:
        return cls(JsonFields.of(value, path).integer("trials"))


@dataclass(frozen=True)
class PathMeta:
    """The metadata of a path table, and of a baseline's motion on it.

    Attributes:
        path_file: the path file it was annotated from.
        series: the demonstration style the path is to be cleaned in.
        snap_distances: how far each picked point was from the surface it snapped to [m]
            (empty for a path given by vertex ids).
    """

    path_file: str
    series: str
    snap_distances: tuple[float, ...]

    def to_json(self) -> dict[str, Any]:
        return {
            "path_file": self.path_file,
            "series": self.series,
            "snap_distances": list(self.snap_distances),
        }

    @classmethod
    def from_json(cls, value: Any, path: str | Path) -> PathMeta:
        fields = JsonFields.of(value, path)
        return cls(
            fields.text("path_file"), fields.text("series"), fields.numbers("snap_distances")
        )


MOSTLY_EXTRAPOLATED = 0.5
"""A motion of which more than this fraction of points lies outside the training range of every
sub-model it uses is mostly the model extrapolating: the evaluation reports such a path apart,
and the validation counts it a shortfall."""


@dataclass(frozen=True)
class Conditioning:
    """How a motion was conditioned from the ProSIP sub-models: what its table records
    besides its path's file and snap distances.

    Attributes:
        series: the series of sub-models 1..N, in their order.
        aggregation: how the sub-models were combined (``paper`` or ``intent``).
        used: the sub-models that took part, by name.
        features: the feature kind of the models' basis (``mean``, ``both``, ``phase``).
        curvature: the curvature scale of the features (``object`` or ``tool``).
        in_range_fraction: for each sub-model, the fraction of the path within its training
            range [1].
        extrapolated_fraction: the fraction of the path outside every used sub-model's [1].
    """

    series: tuple[str, ...]
    aggregation: str
    used: tuple[str, ...]
    features: str
    curvature: str
    in_range_fraction: tuple[float, ...]
    extrapolated_fraction: float

    @classmethod
    def from_json(cls, value: Any, path: str | Path) -> Conditioning:
        fields = JsonFields.of(value, path)
        return cls(
            series=fields.texts("series"),
            aggregation=fields.text("aggregation"),
            used=fields.texts("used"),
            features=fields.text("features"),
            curvature=fields.text("curvature"),
            in_range_fraction=fields.numbers("in_range_fraction"),
            extrapolated_fraction=fields.number("extrapolated_fraction"),
        )


@dataclass(frozen=True)
class ConditionedMeta:
    """The metadata of a motion conditioned from the ProSIP sub-models.

    Attributes:
        path_file, snap_distances: the path's (:class:`PathMeta`); the path's series gives
            way to the sub-models' (``conditioning.series``).
        conditioning: how it was conditioned.
    """

    path_file: str
    snap_distances: tuple[float, ...]
    conditioning: Conditioning

    @classmethod
    def on(cls, path: PathMeta, conditioning: Conditioning) -> ConditionedMeta:
        """The metadata of a motion conditioned on the path ``path`` describes."""
        return cls(path.path_file, path.snap_distances, conditioning)

    def to_json(self) -> dict[str, Any]:
        c = self.conditioning
        return {
            "path_file": self.path_file,
            "series": list(c.series),
            "snap_distances": list(self.snap_distances),
            "aggregation": c.aggregation,
            "used": list(c.used),
            "features": c.features,
            "curvature": c.curvature,
            "in_range_fraction": list(c.in_range_fraction),
            "extrapolated_fraction": c.extrapolated_fraction,
        }

    @classmethod
    def from_json(cls, value: Any, path: str | Path) -> ConditionedMeta:
        fields = JsonFields.of(value, path)
        return cls(
            fields.text("path_file"),
            fields.numbers("snap_distances"),
            Conditioning.from_json(value, path),
        )


MotionMeta = PathMeta | ConditionedMeta
"""The metadata of a motion table: a baseline's motion carries its path's, a conditioned
motion says how it was conditioned."""


def motion_meta_from_json(value: Any, path: str | Path) -> MotionMeta:
    """The metadata of the motion table ``path``: a conditioned motion's names its
    ``aggregation``."""
    if JsonFields.of(value, path).has("aggregation"):
        return ConditionedMeta.from_json(value, path)
    return PathMeta.from_json(value, path)


@dataclass(frozen=True)
class TrajectoryMeta:
    """The metadata of a robot trajectory.

    Attributes:
        motion: the metadata of the motion it was planned from.
        object: the object cleaned.
        motion_file: the motion table's path, as given to ``prosip plan`` (JSON key
            ``motion``).
        tcp_speed: the TCP speed limit it was timed with [m/s].
        rate_hz: the control rate of its rows [Hz].
        limit_ratios: peak / limit of each timing limit (``velocity``, ``acceleration``,
            ``torque``, ``tcp_speed``) [1].
    """

    motion: MotionMeta
    object: str
    motion_file: str
    tcp_speed: float
    rate_hz: float
    limit_ratios: Mapping[str, float]

    def to_json(self) -> dict[str, Any]:
        return {
            **self.motion.to_json(),
            "object": self.object,
            "motion": self.motion_file,
            "tcp_speed": self.tcp_speed,
            "rate_hz": self.rate_hz,
            "limit_ratios": dict(self.limit_ratios),
        }

    @classmethod
    def from_json(cls, value: Any, path: str | Path) -> TrajectoryMeta:
        fields = JsonFields.of(value, path)
        return cls(
            motion=motion_meta_from_json(value, path),
            object=fields.text("object"),
            motion_file=fields.text("motion"),
            tcp_speed=fields.number("tcp_speed"),
            rate_hz=fields.number("rate_hz"),
            limit_ratios=fields.number_map("limit_ratios"),
        )


@dataclass(frozen=True)
class RunMeta:
    """The metadata of a simulated run.

    Attributes:
        object, path: the object and the path cleaned.
        trajectory: the trajectory table's path, as given to ``prosip simulate``.
        cleaned_points: the cleaned surface to show, (x, y, z) in O [m] to 0.1 mm, one a 2 mm
            cube, in the order they were first cleaned.
        cleaned_steps: the simulation step at which each of them was.
    """

    object: str
    path: str
    trajectory: str
    cleaned_points: tuple[tuple[float, float, float], ...]
    cleaned_steps: tuple[int, ...]

    def to_json(self) -> dict[str, Any]:
        return {
            "object": self.object,
            "path": self.path,
            "trajectory": self.trajectory,
            "cleaned_points": [[round(c, 4) for c in p] for p in self.cleaned_points],
            "cleaned_steps": list(self.cleaned_steps),
        }

    @classmethod
    def from_json(cls, value: Any, path: str | Path) -> RunMeta:
        fields = JsonFields.of(value, path)
        return cls(
            object=fields.text("object"),
            path=fields.text("path"),
            trajectory=fields.text("trajectory"),
            cleaned_points=fields.points("cleaned_points"),
            cleaned_steps=fields.integers("cleaned_steps"),
        )
