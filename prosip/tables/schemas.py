"""The declared schema of every table kind between the stages: columns, types, units, what each
means, and the range a plausible value lies in.

A table read at a stage's input is checked against its kind's schema (:meth:`TableSchema.check`):
a missing column, a wrong type, a non-finite value where none may be, or a value outside the
plausible range (a position in millimetres where metres are meant, an angle in degrees where
radians are) is a one-line error naming the file, the column and the first row. The ranges are
wide: they catch a wrong unit, not an unusual motion.

The same schema goes into every Parquet file prosip writes (:mod:`prosip.io.tables`): each
field's Arrow type, unit and description, and the file's table kind and schema version, so a
table read by pandas, polars or DuckDB says what its columns are. ``docs/data_dictionary.md``
is generated from here (:mod:`prosip.tables.dictionary`).
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field, replace
from enum import StrEnum
from pathlib import Path
from typing import Literal

import numpy as np
import pandas as pd

from prosip.errors import InputFormatError
from prosip.tables.columns import POSE_SUFFIXES, WRENCH_COLUMNS, XI_COLUMNS, joint_columns

__all__ = [
    "ARROW_TYPES",
    "SCHEMAS",
    "Column",
    "TableKind",
    "TableSchema",
    "require_columns",
    "schema_of",
    "table_kind",
]


class TableKind(StrEnum):
    """Every kind of table between the stages, and of report table. Its value is the name a
    file stores (``prosip.schema``'s ``kind``) and messages show."""

    RAW = "raw"
    TRUTH = "truth"
    FILTERED = "filtered"
    TOOL = "tool"
    SEGMENTED = "segmented"
    PROJECTED = "projected"
    WRENCH = "wrench"
    FEATURES = "features"
    DATASET = "dataset"
    PATH = "path"
    MOTION = "motion"
    TRAJECTORY = "trajectory"
    RUN = "run"
    EVALUATION = "evaluation"
    MODEL_EVALUATION = "model_evaluation"
    MODEL_SUMMARY = "model_summary"
    VALIDATION = "validation"


Kind = Literal["float", "int", "bool", "str"]

ARROW_TYPES: dict[str, str] = {"float": "double", "int": "int64", "bool": "bool", "str": "string"}
"""The Arrow type (by its pyarrow alias) a column of each kind is stored as."""

# Plausible magnitudes [m]: a tracking volume, an object frame, the robot's workspace.
_TRACKING = 50.0
_OBJECT = 5.0
_XI = 0.1


@dataclass(frozen=True)
class Column:
    """One column of a table kind.

    Attributes:
        name: its name; ``{k}`` stands for a sub-model index (``w_{k}`` is ``w_0``, ``w_1``...).
        kind: the values' type.
        unit: the SI unit (``m``, ``rad``, ``s``, ``1`` for a number without unit; empty for
            names and flags).
        description: one line.
        low, high: the plausible range (None: open).
        nan: whether a missing value (NaN) is allowed (an occluded frame's pose).
        infinite: whether +-inf is allowed (a distance to a surface out of sight).
        increasing: whether the values must rise strictly from row to row (time).
    """

    name: str
    kind: Kind
    unit: str
    description: str
    low: float | None = None
    high: float | None = None
    nan: bool = False
    infinite: bool = False
    increasing: bool = False

    @property
    def arrow_type(self) -> str:
        """The Arrow type it is stored as (``double``, ``int64``, ``bool``, ``string``)."""
        return ARROW_TYPES[self.kind]

    def matches(self, name: str) -> bool:
        """Whether a table column of this name is this column (``w_3`` is ``w_{k}``)."""
        if "{k}" not in self.name:
            return name == self.name
        return re.fullmatch(re.escape(self.name).replace(r"\{k\}", r"\d+"), name) is not None


@dataclass(frozen=True)
class TableSchema:
    """The declared columns of one table kind.

    Attributes:
        kind: the table kind (``raw``, ``features``, ``motion``, ...).
        version: the schema's version; it rises when a column changes. Every kind is at 2:
            version 1 stored no schema in its files (types, units and descriptions are stored
            and checked from 2 on).
        description: what a table of this kind is.
        columns: its columns; those with ``{k}`` may repeat, one per sub-model.
        optional: names of columns a table of this kind may lack.
        extends: the kind a table of this kind is also (the dataset is a features table of
            many trials: it may be read where one is asked for).
        stored_as: ``parquet`` (the schema and provenance are in the file) or ``csv`` (a report
            table: they are in its CSVW sidecar, :mod:`prosip.io.csv_tables`).
    """

    kind: TableKind
    version: int
    description: str
    columns: tuple[Column, ...]
    optional: frozenset[str] = field(default_factory=frozenset)
    extends: TableKind | None = None
    stored_as: Literal["parquet", "csv"] = "parquet"

    def serves_as(self, kind: TableKind) -> bool:
        """Whether a table of this kind may be read where a ``kind`` table is asked for."""
        return kind in (self.kind, self.extends)

    @property
    def required(self) -> list[str]:
        """The columns every table of this kind has: the declared ones but the optional and
        the per-sub-model ones."""
        return [c.name for c in self.columns if "{k}" not in c.name and c.name not in self.optional]

    def column(self, name: str) -> Column | None:
        """The declared column of a table column, if any."""
        return next((c for c in self.columns if c.matches(name)), None)

    def check(
        self,
        table: pd.DataFrame,
        path: str | Path | None = None,
        required: Iterable[str] | None = None,
    ) -> None:
        """Refuse a table that does not fit the schema.

        Args:
            required: the columns the table must have (default: every declared column but the
                optional and the per-sub-model ones); the others are checked where present.

        Raises:
            InputFormatError: naming the file and the column (and the first row) of a missing
                column, a wrong type, a missing or non-finite value, or one outside the
                plausible range.
        """
        if required is None:
            required = self.required
        require_columns(table, required, path, f"is not a {self.kind} table: ")
        for name in table.columns:
            declared = self.column(str(name))
            if declared is not None:
                _check_column(table[name], declared, self.kind, path)
        _check_quaternions(table, self.kind, path)


# Stored quaternions are normalised; a norm this far from 1 is not a rotation (a zero row).
_NORM_TOLERANCE = 1e-3


def _check_quaternions(table: pd.DataFrame, kind: str, path: str | Path | None) -> None:
    """Refuse a pose whose quaternion (``<prefix>qw..qz``) is not unit, naming the row."""
    for name in table.columns:
        if not str(name).endswith("qw"):
            continue
        columns = [f"{str(name)[:-2]}q{axis}" for axis in "wxyz"]
        if not set(columns) <= set(table.columns):
            continue
        norm = np.linalg.norm(table[columns].to_numpy(dtype=float), axis=1)
        bad = np.abs(norm - 1.0) > _NORM_TOLERANCE  # NaN rows (occluded frames) pass
        if bad.any():
            row = int(np.argmax(bad))
            raise InputFormatError(
                f"the quaternion {', '.join(columns)} of the {kind} table, row {row}, has norm "
                f"{norm[row]:.6g}; a rotation's is 1",
                path=path,
            )


def require_columns(
    table: pd.DataFrame, columns: Iterable[str], path: str | Path | None = None, what: str = ""
) -> None:
    """Raise :class:`InputFormatError` naming the columns of ``columns`` missing from ``table``
    (after ``what``, e.g. ``is not a path table: ``) and the columns it has."""
    missing = [c for c in columns if c not in table.columns]
    if missing:
        raise InputFormatError(
            f"{what}missing column(s) {', '.join(missing)}; it has "
            f"{', '.join(map(str, table.columns))}",
            path=path,
        )


def _check_column(values: pd.Series, column: Column, kind: str, path: str | Path | None) -> None:
    """Type, missing values, finiteness and range of one column."""
    if not _of_kind(values, column.kind):
        raise InputFormatError(
            f"column {column.name!r} of the {kind} table holds {values.dtype} values; it must "
            f"hold {column.kind} values ({column.description})",
            path=path,
        )
    if column.kind not in ("float", "int"):
        return
    array = values.to_numpy(dtype=float)
    bad = (np.isnan(array) & (not column.nan)) | (np.isinf(array) & (not column.infinite))
    if bad.any():
        row = int(np.argmax(bad))
        raise InputFormatError(
            f"column {values.name!r} of the {kind} table, row {row}: {array[row]} is not a "
            f"finite number ({column.description})",
            path=path,
        )
    low = -math.inf if column.low is None else column.low
    high = math.inf if column.high is None else column.high
    outside = np.isfinite(array) & ((array < low) | (array > high))
    if outside.any():
        row = int(np.argmax(outside))
        raise InputFormatError(
            f"column {values.name!r} of the {kind} table, row {row}: {array[row]:.6g} is outside "
            f"[{low:g}, {high:g}] {column.unit} ({column.description}): is it in another unit?",
            path=path,
        )
    if column.increasing and len(array) > 1 and not (np.diff(array) > 0).all():
        row = int(np.argmax(~(np.diff(array) > 0))) + 1
        raise InputFormatError(
            f"column {values.name!r} of the {kind} table, row {row}: {array[row]:.6g} does not "
            f"come after {array[row - 1]:.6g} of the row before: it must rise strictly "
            f"({column.description})",
            path=path,
        )


def _of_kind(values: pd.Series, kind: Kind) -> bool:
    """Whether a column's values are of the declared type (integers pass as floats)."""
    types = pd.api.types
    if kind == "float":
        return bool(types.is_float_dtype(values) or types.is_integer_dtype(values))
    if kind == "int":
        return bool(types.is_integer_dtype(values))
    if kind == "bool":
        return bool(types.is_bool_dtype(values))
    return bool(types.is_string_dtype(values) or types.is_object_dtype(values))


def _pose(prefix: str, frame: str, reach: float, nan: bool = False) -> Iterator[Column]:
    """The seven columns of a pose: position [m] within ``reach``, unit quaternion."""
    label = f"{prefix}_" if prefix else ""
    for suffix in POSE_SUFFIXES:
        position = suffix.startswith("p")
        yield Column(
            f"{label}{suffix}",
            "float",
            "m" if position else "1",
            f"{frame}, {'position' if position else 'quaternion, scalar first'}",
            -reach if position else -1.0 - 1e-6,
            reach if position else 1.0 + 1e-6,
            nan=nan,
        )


_TIME = Column("t", "float", "s", "time since the recording started", 0.0, 1e6, increasing=True)
_TRIAL_TIME = Column("t", "float", "s", "time since the trial's recording started", 0.0, 1e6)
_PART = Column("part", "int", "", "stretch of the recording between long gaps", 0)
_PHASE = Column("phase", "int", "", "interaction phase (-1: free motion)", -1)
_SAMPLE = Column("sample", "int", "", "row of the filtered trial", 0)
_S = Column("s", "float", "1", "arc length along the contact path, 0..1", -1e-9, 1.0 + 1e-9)
_SERIES = Column("series", "str", "", "the series (demonstration style)")
_TRIAL = Column("trial", "str", "", "the trial")


def _measures_or_none(columns: Iterable[Column]) -> tuple[Column, ...]:
    """The columns of a table whose row may hold no measures (a failed path's): empty
    allowed."""
    return tuple(replace(column, nan=True) for column in columns)


_OBJECT_NAME = Column("object", "str", "", "the object")
_FACE = (
    Column("face", "int", "", "the mesh face the contact point is on", 0),
    *(Column(f"bary_{k}", "float", "1", "barycentric coordinate", -1e-6, 1 + 1e-6) for k in "012"),
)
_XI_COLUMNS = tuple(
    Column(
        name,
        "float",
        "m" if name.startswith("d") else "1",
        "xi, the TCP in the contact frame C: "
        + ("position" if name.startswith("d") else "quaternion vector part (w >= 0)"),
        -_XI if name.startswith("d") else -1.0 - 1e-6,
        _XI if name.startswith("d") else 1.0 + 1e-6,
    )
    for name in XI_COLUMNS
)
_FEATURES = (
    # The object-normalised curvatures leave [0, 1] where the object's bounds are quantiles.
    Column("kappa1", "float", "1", "maximum principal curvature, normalised by the object"),
    Column("kappa2", "float", "1", "minimum principal curvature, normalised by the object"),
    Column(
        "phi",
        "float",
        "rad",
        "angle between path tangent and maximum direction",
        0,
        math.pi / 2 + 1e-6,
    ),
    *(
        Column(
            f"kappa{k}_tool",
            "float",
            "1",
            f"{m} principal curvature x sponge half-width",
            -1e3,
            1e3,
        )
        for k, m in (("1", "maximum"), ("2", "minimum"))
    ),
)
_PATH = (
    _OBJECT_NAME,
    Column("path", "str", "", "the path"),
    Column("point", "int", "", "index along the path", 0),
    _S,
    *_FEATURES,
    *_pose("eta", "contact frame C in O", _OBJECT),
    *_FACE,
    Column("series", "str", "", "the style the path is meant to be cleaned in"),
)
_JOINT_UNITS = {
    # prefix: (what, unit of the two linear axes, unit of the iiwa's revolute joints, bound)
    "q": ("joint position", "m", "rad", 2 * math.pi),
    "qd": ("joint velocity", "m/s", "rad/s", 10.0),
    "qdd": ("joint acceleration", "m/s^2", "rad/s^2", 100.0),
    "tau": ("joint force or torque", "N", "N m", 1e4),
}


def _joints(*prefixes: str) -> Iterator[Column]:
    """The platform's joint columns ``<prefix>_0 .. <prefix>_8``: the x and y axes, then the
    iiwa's joints 1..7."""
    for prefix in prefixes:
        what, linear, angular, bound = _JOINT_UNITS[prefix]
        for j, name in enumerate(joint_columns(prefix)):
            axis = f"{'xy'[j]} axis" if j < 2 else f"iiwa joint {j - 1}"
            yield Column(name, "float", linear if j < 2 else angular, f"{what}, {axis}",
                         -bound, bound)  # fmt: skip


# A hand-held sponge presses with tens of N; a sensor's range is a few hundred.
_FORCE = 1e3
_FORCES = (
    Column("f_n", "float", "N", "normal force the sponge presses with (from the F/T sensor)",
           -_FORCE, _FORCE),
    Column("f_t", "float", "N", "force along the surface (friction, from the F/T sensor)",
           0.0, _FORCE),
)  # fmt: skip
_FEATURES_TABLE = (
    _SERIES, _TRIAL, _SAMPLE, _PART, _PHASE, _TRIAL_TIME, _S,
    *_XI_COLUMNS, *_FEATURES,
    *_pose("eta", "contact frame C in O", _OBJECT),
    *_FORCES,
    Column("ft_clock_offset", "float", "s", "the F/T sensor's clock at the tracking's zero, "
           "as found"),
    _OBJECT_NAME,
)  # fmt: skip
_WITHOUT_FORCE = frozenset({"f_n", "f_t", "ft_clock_offset"})
_CONTACT = ("sponge", "the sponge"), ("mount", "the sponge's mount"), ("link", "a robot link")


_METHOD = Column("method", "str", "", "the generation method (prosip, promp_time, kernel, ...)")
_SCORES = (
    Column("log_lik", "float", "1", "log-likelihood of the held-out xi per point"),
    *(
        Column(f"rmse_{part}", "float", unit, f"RMSE of {what} against the held-out xi", 0.0)
        for part, unit, what in (
            ("xi", "m, 1", "xi"),
            ("d", "m", "the position d"),
            ("q", "1", "the quaternion vector part q"),
        )
    ),
    Column("rmse_f_n", "float", "N", "RMSE of the normal force against the held-out trial's "
           "(NaN: a dataset without force)", 0.0, nan=True),
)  # fmt: skip
_ERRORS = tuple(
    Column(f"{name}_{stat}_{unit}", "float", unit, f"{what}, {label} along the path", 0.0)
    for name, unit, what in (
        ("pos_err", "mm", "TCP position error to the truth"),
        ("rot_err", "deg", "TCP rotation error to the truth"),
    )
    for stat, label in (("median", "median"), ("p95", "95th percentile"))
)
_REPORT_TABLES = (
    TableSchema(
        TableKind.EVALUATION,
        2,
        "a generated motion's errors against the demo world's truth, a row per method and path "
        "(report/generalization.csv pools every path's)",
        (
            _OBJECT_NAME, Column("path", "str", "", "the path"), _METHOD,
            Column("heldout", "bool", "", "the object is not the training object"),
            Column("curvature", "str", "", "the curvature scale of a ProSIP motion"),
            Column("aggregation", "str", "", "the aggregation of a ProSIP motion"),
            Column("out_of_range", "float", "1", "fraction of the path outside the training range",
                   0.0, 1.0),
            Column("extrapolated", "bool", "", "the path lies mostly outside the training range"),
            *_ERRORS,
            Column("smoothness", "float", "mm/mm",
                   "largest change of xi's position between points per mm of path", 0.0),
            Column("smoothness_rot_deg_per_mm", "float", "deg/mm",
                   "largest change of xi's rotation between points per mm of path", 0.0),
            *(Column(name, "float", "N", f"{what} (NaN: the motion has no force)", nan=True)
              for name, what in (
                  ("force_mean_n", "the motion's mean normal force"),
                  ("true_force_mean_n", "the demonstrator's mean normal force on the path"),
                  ("force_err_median_n", "median error of the normal force against the truth"),
                  ("force_err_p95_n", "95th percentile of that error"))),
            Column("true_sponge_band_cleaned", "float", "1",
                   "fraction of the band as wide as the sponge along the path that the "
                   "demonstrator's own sponge cleans (the simulation's rule)", 0.0, 1.0),
        ),
        stored_as="csv",
    ),
    TableSchema(
        TableKind.MODEL_EVALUATION,
        2,
        "leave-one-trial-out scores, a row per method and held-out trial "
        "(model_evaluation/<series>.csv)",
        (_METHOD, _SERIES, _TRIAL, Column("n_points", "int", "", "points of the trial", 0),
         *_SCORES),
        stored_as="csv",
    ),
    TableSchema(
        TableKind.MODEL_SUMMARY,
        2,
        "leave-one-trial-out scores pooled per method and series (report/model_evaluation.csv)",
        (_METHOD, _SERIES, Column("n_trials", "int", "", "held-out trials", 0),
         Column("n_points", "int", "", "points of the held-out trials", 0), *_SCORES),
        stored_as="csv",
    ),
    TableSchema(
        TableKind.VALIDATION,
        3,
        "what the simulation of each path's trajectory measured (report/validation.csv); a "
        "path whose robot stages failed has its error in failure and no measures",
        (
            _OBJECT_NAME, Column("path", "str", "", "the path"),
            Column("failure", "str", "", "the one-line error of the path's robot stage that "
                   "failed (plan, simulate or record-path); empty: simulated"),
            *_measures_or_none((
            Column("duration_s", "float", "s", "simulated time", 0.0),
            Column("contact_fraction", "float", "1", "fraction of the path in contact", 0.0, 1.0),
            Column("mean_force_n", "float", "N", "mean normal force in contact", 0.0),
            Column("max_force_n", "float", "N", "largest normal force", 0.0),
            Column("path_force_mean_n", "float", "N", "the normal force where the pad passed "
                   "each path point, averaged over the points (as the person's on the path)", 0.0),
            Column("mount_collisions", "int", "", "steps the sponge's mount touched the object",
                   0),
            Column("link_collisions", "int", "", "steps a robot link touched near the path", 0),
            Column("link_object_hits", "int", "", "checked instants a link was inside the object",
                   0),
            Column("stray_contact_steps", "int", "", "steps the sponge touched the object outside "
                   "its commanded face", 0),
            Column("tracking_err_mm", "float", "mm", "mean TCP error in the tool's x-y plane",
                   0.0),
            Column("tracking_err_max_mm", "float", "mm", "largest TCP error in that plane", 0.0),
            Column("cleaned_area_m2", "float", "m^2", "surface the sponge cleaned, pressing", 0.0),
            Column("band_cleaned_fraction", "float", "1", "cleaned fraction of the target band "
                   "along the path", 0.0, 1.0),
            Column("sponge_band_cleaned_fraction", "float", "1", "cleaned fraction of the band "
                   "as wide as the sponge along the path",
                   0.0, 1.0),
            Column("person_sponge_band_cleaned_fraction", "float", "1", "the same fraction "
                   "for the person's own sponge on the path (the demo world's truth, by the same "
                   "rule; empty where unknown)", 0.0, 1.0, nan=True),
            Column("force_reference_mean_n", "float", "N", "mean normal force asked for (empty: "
                   "none, the impedance only)", 0.0, nan=True),
            Column("person_force_mean_n", "float", "N", "the person's own mean normal force on "
                   "the path (the demo world's truth; empty where unknown)", 0.0, nan=True),
            Column("force_err_median_n", "float", "N", "median force-tracking error", 0.0,
                   nan=True),
            Column("force_err_p95_n", "float", "N", "95th percentile of the force-tracking "
                   "error", 0.0, nan=True),
            Column("force_err_median_pct", "float", "%", "median force-tracking error relative "
                   "to the force asked for", 0.0, nan=True),
            Column("touchdown_overshoot_pct", "float", "%", "the force's rise above the one "
                   "asked for at the touchdown", 0.0, nan=True),
            Column("above_60n_s", "float", "s", "time pressing harder than 60 N", 0.0),
            Column("wiping_speed_mps", "float", "m/s", "median speed of the pad in contact", 0.0,
                   nan=True),
            *(Column(f"{name}_ratio", "float", "1", f"peak {what} / its limit (<= 1 within)", 0.0)
              for name, what in (("velocity", "joint velocity"),
                                 ("acceleration", "joint acceleration"),
                                 ("torque", "joint torque"), ("tcp_speed", "TCP speed"))),
            Column("out_of_range", "float", "1", "fraction of the path outside the training "
                   "range of every sub-model the motion uses (empty: not a ProSIP motion)", 0.0,
                   1.0, nan=True),
            )),
            Column("shortfall", "str", "", "every target missed (empty when all are met)"),
        ),
        optional=frozenset({*(f"{n}_ratio" for n in ("velocity", "acceleration", "torque",
                                                     "tcp_speed")), "out_of_range", "failure"}),
        stored_as="csv",
    ),
)  # fmt: skip


def _schemas(schemas: Iterable[TableSchema]) -> dict[TableKind, TableSchema]:
    return {schema.kind: schema for schema in schemas}


SCHEMAS = _schemas(
    (
        TableSchema(
            TableKind.RAW,
            2,
            "a tracked rigid body's poses as exported, one row per frame",
            (_TIME, *_pose("", "rigid body in the tracking frame", _TRACKING, nan=True),
             Column("valid", "bool", "", "False for an occluded frame")),
        ),
        TableSchema(
            TableKind.TRUTH,
            2,
            "the demo world's noise-free recording of a trial: the raw table's columns, the "
            "true interaction phase and what the simulated person aimed at",
            (_TIME, *_pose("", "rigid body in the tracking frame", _TRACKING),
             Column("valid", "bool", "", "always True: nothing is occluded"),
             Column("contact", "bool", "", "the true interaction phase"),
             *_pose("tool", "TCP in the object frame O", _TRACKING),
             *(Column(f"path_p{a}", "float", "m", "the contact point the person follows, in O "
                      "(NaN in free motion)", -_OBJECT, _OBJECT, nan=True) for a in "xyz"),
             *_FORCES),
            optional=frozenset({"f_n", "f_t"}),
            extends=TableKind.RAW,
        ),
        TableSchema(
            TableKind.FILTERED,
            2,
            "the rigid body filtered and resampled",
            (_PART, _TIME, *_pose("", "rigid body in the tracking frame", _TRACKING)),
        ),
        TableSchema(
            TableKind.TOOL,
            2,
            "the TCP in the object frame",
            (_PART, _TIME, *_pose("tool", "TCP in the object frame O", _TRACKING)),
        ),
        TableSchema(
            TableKind.SEGMENTED,
            2,
            "the TCP with the interaction phases",
            (
                _PART,
                _TIME,
                *_pose("tool", "TCP in the object frame O", _TRACKING),
                Column("distance", "float", "m", "sponge face to surface", infinite=True),
                Column("contact", "bool", "", "in contact"),
                _PHASE,
            ),
        ),
        TableSchema(
            TableKind.PROJECTED,
            2,
            "the interaction phases projected onto the surface",
            (
                _SAMPLE, _PART, _PHASE, _TIME,
                *_pose("tool", "TCP in the object frame O", _OBJECT),
                *_pose("eta", "contact frame C in O", _OBJECT),
                _S, *_FACE,
            ),
        ),
        TableSchema(
            TableKind.WRENCH,
            2,
            "the force/torque sensor's wrench at every tracked sample: bias removed, clock "
            "aligned, in the tool frame about the TCP",
            (_TIME,
             *(Column(name, "float", "N" if name[0] == "f" else "N m",
                      f"{'force' if name[0] == 'f' else 'torque'} on the sponge, tool frame "
                      "(NaN where the export does not reach)", -_FORCE, _FORCE, nan=True)
               for name in WRENCH_COLUMNS)),
        ),
        TableSchema(
            TableKind.FEATURES,
            2,
            "one trial's rows: one per interaction sample, xi, the features, the contact frame, "
            "the force where the trial has a force/torque export",
            _FEATURES_TABLE,
            optional=_WITHOUT_FORCE,
        ),
        TableSchema(
            TableKind.DATASET,
            2,
            "every trial's features rows in one table (also partitioned by series and trial)",
            _FEATURES_TABLE,
            optional=_WITHOUT_FORCE,
            extends=TableKind.FEATURES,
        ),
        TableSchema(
            TableKind.PATH,
            2,
            "a new surface path: points every spacing, contact frames, features",
            _PATH,
        ),
        TableSchema(
            TableKind.MOTION,
            2,
            "a generated motion on a path: the path, xi, its variances, the sub-models, the tool",
            (
                *_PATH,

                *_XI_COLUMNS,
                *(Column(f"var_{c}", "float", "m^2" if c.startswith("d") else "1",
                         "variance of xi", 0.0) for c in XI_COLUMNS),
                Column("w_{k}", "float", "1", "weight of sub-model k", 0.0, 1.0 + 1e-9),
                *(Column(f"mean_{{k}}_{c}", "float", "m" if c.startswith("d") else "1",
                         "sub-model k's conditioned mean of xi") for c in XI_COLUMNS),
                Column("in_range_{k}", "bool", "", "within sub-model k's training range"),
                Column("extrapolated", "bool", "", "outside every used sub-model's range"),
                Column("f_n", "float", "N", "normal force to press with (models that learned "
                       "it)", -_FORCE, _FORCE),
                Column("var_f_n", "float", "N^2", "variance of the normal force", 0.0),
                Column("mean_{k}_f_n", "float", "N", "sub-model k's conditioned normal force"),
                *_pose("tool", "TCP in the object frame O", _OBJECT),
            ),
            optional=frozenset({"extrapolated", "f_n", "var_f_n"}),
        ),
        TableSchema(
            TableKind.TRAJECTORY,
            2,
            "a robot trajectory at the control rate",
            (
                Column("t", "float", "s", "time", 0.0, 1e5, increasing=True),
                Column("s", "float", "m", "the timing's path parameter", 0.0, 1e3),
                Column("segment", "int", "", "0 approach, 1 path, 2 retreat", 0, 2),
                Column("path_point", "float", "1", "fractional index along the path", 0.0),
                *_joints("q", "qd", "qdd", "tau"),
                *_pose("tcp", "commanded TCP in the robot base R", _OBJECT),
                *(Column(f"eta_p{a}", "float", "m", "the surface point cleaned, in O",
                         -_OBJECT, _OBJECT) for a in "xyz"),
                *(Column(f"eta_n{a}", "float", "1", "the contact normal there, out of the "
                         "object, in O", -1.0 - 1e-6, 1.0 + 1e-6) for a in "xyz"),
                Column("f_n", "float", "N", "normal force to press with (0 on the retreat)",
                       0.0, _FORCE),
            ),
            optional=frozenset({"eta_nx", "eta_ny", "eta_nz", "f_n"}),
        ),
        TableSchema(
            TableKind.RUN,
            2,
            "a simulated run of a trajectory, one row per simulation step",
            (
                Column("t", "float", "s", "simulated time", 0.0, 1e5),
                *_joints("q"),
                *_pose("tcp", "simulated rigid TCP in the robot base R", _OBJECT),
                *_pose("pad", "the sponge pad's face in the robot base R", _OBJECT),
                *(Column(f"{name}_contact", "bool", "", f"{what} touches the object")
                  for name, what in _CONTACT),
                Column("torque_saturated", "bool", "", "a joint torque is at its limit"),
                Column("normal_force", "float", "N", "force the sponge presses with along the "
                       "contact normal"),
                Column("force_command", "float", "N", "normal force commanded (0: none)"),
                Column("pressing", "bool", "", "the normal force is controlled"),
                Column("cleaned_area_m2", "float", "m^2", "surface cleaned up to this step", 0.0),
            ),
        ),
        *_REPORT_TABLES,
    )
)  # fmt: skip
"""Every table kind between the stages, and the report tables."""


def schema_of(kind: TableKind) -> TableSchema:
    """The schema of a table kind."""
    return SCHEMAS[kind]


def table_kind(name: str) -> TableKind | None:
    """The table kind a file names by ``name``; None for a name no kind has."""
    return next((kind for kind in TableKind if kind.value == name), None)
