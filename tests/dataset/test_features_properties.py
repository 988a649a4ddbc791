"""Properties of the dataset stages over hypothesis-drawn scenes, speeds and length units.

One demonstration of the demo world's simulated person (a short stroke along the front edge of
a coarse copy of the training sink, whose fillet radius changes along the edge, so that kappa
varies along the path) is run through every stage: filter -> tool_in_object -> segment ->
project -> trial_features. The features of that trial must not depend on

(a) where the scene is placed: the mesh moved by M in the object frame, the tracking frame moved
    by N (the tracked poses left-multiplied by N), the calibration T_object_tracking following
    (``M T_object_tracking N^-1``). xi, kappa, phi and s are unchanged, the contact frames move
    by M, and so do the mesh's principal curvatures and directions;
(b) how fast the person moved: the same geometric trajectory played back ``factor`` times as
    fast, resampled at the capture rate, should give the same xi, kappa and phi as functions
    of s. It does once both low-pass filters pass the whole motion; with the default settings
    it does not (an expected failure: the contact path is smoothed in time, see below);
(c) the export's length units: a Motive CSV in Millimeters and one in Meters of the same take
    give the same frame table and the same features.

Tolerances are stated beside each test.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.typing import NDArray
from scipy.interpolate import CubicSpline
from scipy.spatial.transform import Rotation, RotationSpline

from prosip.dataset.features import trial_features
from prosip.dataset.filtering import FilterConfig, filter_trajectory
from prosip.dataset.projection import ProjectionConfig, project
from prosip.dataset.segmentation import SegmentationConfig, segment
from prosip.dataset.transform import tool_in_object
from prosip.geometry.mesh import Mesh
from prosip.geometry.rotations import invert_transform
from prosip.io.tracking import TRACKING_COLUMNS, read_tracking
from prosip.io.tracking.motive import format_motive_csv, write_motive_csv
from prosip.synth.demonstrator import DemoConfig, Demonstration, Lab, demonstrate
from prosip.synth.policy import SERIES
from prosip.synth.sink import SINK_A, make_sink
from prosip.tables.columns import XI_COLUMNS, pose_columns
from prosip.tables.poses import poses_from_table, table_from_poses
from tests.properties import DETERMINISTIC, rigid_transforms
from tests.scene import Scene, front_of

FloatArray = NDArray[np.float64]

SINK = dataclasses.replace(SINK_A, n_theta=160, fine_spacing=0.002, coarse_spacing=0.015)
"""The training sink, meshed coarsely (26k faces; its front, :func:`front_of`, 5.6k)."""

DEMO = DemoConfig(
    trials=(1,),
    speed=(0.018, 0.026),
    plan_span=np.deg2rad(8.0),
    hover_s=0.1,
    approach_s=0.4,
    retreat_s=0.4,
)
"""One short, slow trial (7 s at 240 Hz, 9 cm along the front edge at about 20 mm/s) of the
first series: slow enough that twice its speed stays within the tracking filter's band, which
the tolerances below were measured for (the demo world's 0.15-0.25 m/s would leave it 180
samples)."""

LAB = Lab()
FILTER = FilterConfig()
RATE = FILTER.target_rate_hz
FEATURES = [*XI_COLUMNS, "kappa1", "kappa2", "kappa1_tool", "kappa2_tool", "phi", "s"]
"""The feature columns that depend on neither the placement of the object nor the units."""
LENGTHS = ["d_x", "d_y", "d_z", *pose_columns("eta")[:3]]
"""The feature columns in metres."""
RATIOS = [c for c in [*FEATURES, *pose_columns("eta")] if c not in LENGTHS]
"""The dimensionless feature columns (phi in rad)."""


def features(
    raw: pd.DataFrame,
    T_object_tracking: FloatArray,
    scene: Scene,
    projection: ProjectionConfig | None = None,
    filtering: FilterConfig = FILTER,
) -> pd.DataFrame:
    """The feature table of one recording (tracking-frame poses at the lab's capture rate)."""
    filtered = filter_trajectory(raw, DEMO.rate_hz, filtering)
    tool = tool_in_object(filtered, T_object_tracking, LAB.T_body_tool)
    segmented = segment(tool, scene.mesh, RATE, SegmentationConfig())
    projected = project(segmented, scene.mesh, projection or ProjectionConfig())
    return trial_features(projected, scene.mesh, scene.curvature, LAB.half_width)


def tracked_by(N: FloatArray, raw: pd.DataFrame) -> pd.DataFrame:
    """The recording as a tracking system placed N^-1 from the old one reports it: every valid
    pose left-multiplied by N (4, 4); occluded frames stay NaN."""
    out = raw.copy()
    valid = raw["valid"].to_numpy(dtype=bool)
    out.loc[valid, pose_columns()] = table_from_poses(
        N @ poses_from_table(raw[valid]), ""
    ).to_numpy()
    return out


def played_back(raw: pd.DataFrame, factor: float) -> pd.DataFrame:
    """The same trajectory played ``factor`` times as fast, sampled at the capture rate.

    The pose at new time tau is the old pose at ``factor * tau``: positions from a cubic
    spline, rotations from a cubic rotation spline through the 240 Hz frames (both exact to
    far below a micrometre on this smooth motion). ``raw`` must have no occluded frames.
    """
    t = raw["t"].to_numpy(dtype=float)
    tau = np.arange(int(np.floor(t[-1] / factor * DEMO.rate_hz)) + 1) / DEMO.rate_hz
    p = CubicSpline(t, raw[["px", "py", "pz"]].to_numpy(dtype=float))(factor * tau)
    q = Rotation.from_quat(raw[["qw", "qx", "qy", "qz"]].to_numpy(dtype=float), scalar_first=True)
    quats = RotationSpline(t, q)(factor * tau).as_quat(scalar_first=True)
    out = pd.DataFrame(np.column_stack([tau, p, quats]), columns=list(TRACKING_COLUMNS[:-1]))
    out["valid"] = True
    return out


@pytest.fixture(scope="module")
def home() -> Scene:
    """The front of the coarse training sink in its own object frame."""
    return Scene.of(front_of(Mesh(*make_sink(SINK))))


@pytest.fixture(scope="module")
def demo(home: Scene) -> Demonstration:
    """One noisy, occluded recording and its noise-free truth."""
    return demonstrate(home.mesh, home.curvature, SINK, SERIES[:1], LAB, DEMO, seed=3)[0]


@pytest.fixture(scope="module")
def recorded(demo: Demonstration, home: Scene) -> pd.DataFrame:
    """The features of the noisy recording, in the home scene."""
    return features(demo.recorded, LAB.T_object_tracking, home)


def test_the_demonstration_varies_kappa_and_phi_along_one_phase(recorded: pd.DataFrame) -> None:
    # Otherwise the invariances below would hold for constant features. The fillet's radius
    # changes along the stroke, and with it the curvature the sponge meets: by 0.07 of the
    # object's range (measured), 7e4 times the tolerance of the rigid-motion tests below.
    assert set(recorded["phase"]) == {0} and len(recorded) > 1000
    assert np.ptp(recorded["kappa1"]) > 0.05 and np.ptp(recorded["phi"]) > 0.8
    assert np.ptp(recorded["q_z"]) > 0.1 and np.ptp(recorded["d_z"]) > 0.003


# (a) A rigid motion of the scene.
#
# 1e-6 [m and dimensionless]: every stage is a composition of rigid-motion-equivariant steps in
# float64, except that Open3D picks ray-hit and closest triangles in float32 (about 1e-7 m at
# 2 m from the origin); where it picks a neighbour of the right triangle, the float64 plane or
# neighbourhood recomputation keeps the error near 1e-8. Measured: 2e-9.
RIGID_ATOL = 1e-6


@settings(DETERMINISTIC, max_examples=8)
@given(M=rigid_transforms())
def test_curvature_is_invariant_to_a_rigid_motion_of_the_mesh(home: Scene, M: FloatArray) -> None:
    moved = home.moved(M).curvature
    here = home.curvature
    # ~1e-6 relative to the object's curvature scale (flat vertices have k near 0).
    scale = float(np.abs(here.k_max).max())
    np.testing.assert_allclose(moved.k_max, here.k_max, rtol=1e-6, atol=1e-6 * scale)
    np.testing.assert_allclose(moved.k_min, here.k_min, rtol=1e-6, atol=1e-6 * scale)
    np.testing.assert_allclose(moved.bounds, here.bounds, rtol=1e-6)
    # The maximum direction (a line: either sign) turns with M where it is defined.
    distinct = here.k_max - here.k_min > 0.1 * scale
    turned = here.d_max[distinct] @ M[:3, :3].T
    alignment = np.abs(np.einsum("ij,ij->i", turned, moved.d_max[distinct]))
    np.testing.assert_allclose(alignment, 1.0, rtol=0, atol=1e-6)


@settings(DETERMINISTIC, max_examples=6)
@given(M=rigid_transforms(), N=rigid_transforms())
def test_features_are_invariant_to_a_rigid_motion_of_the_scene(
    home: Scene, demo: Demonstration, recorded: pd.DataFrame, M: FloatArray, N: FloatArray
) -> None:
    calibration = M @ LAB.T_object_tracking @ invert_transform(N)
    there = features(tracked_by(N, demo.recorded), calibration, home.moved(M))
    np.testing.assert_array_equal(there["sample"], recorded["sample"])
    np.testing.assert_array_equal(there["phase"], recorded["phase"])
    for column in FEATURES:
        np.testing.assert_allclose(
            there[column], recorded[column], rtol=0, atol=RIGID_ATOL, err_msg=column
        )
    # The contact frames (and so the contact points) move with the object.
    np.testing.assert_allclose(
        poses_from_table(there, "eta"),
        M @ poses_from_table(recorded, "eta"),
        rtol=0,
        atol=RIGID_ATOL,
    )


# (b) The demonstration's speed.
#
# The truth (noise-free, with the hand's slow jitter) is played back 0.5 to 2 times as fast and
# each feature is compared as a function of s over s in [0.02, 0.98]. The phase starts and ends
# where the sponge lands and lifts along the normal, at the same contact point at every speed
# (measured: within 1.2e-6 m), so s needs no alignment. The runs are sampled at different s
# (1.5e-3 apart at the demonstrated speed, 3e-3 at twice it), and at the sharp turn of this path
# (s near 0.7, where phi turns by 1 rad within 3 mm) kappa changes by 0.01 between samples: each
# sample of one run must lie within the range of the other run over one sample step in s
# (``delta``, the larger of the two), plus the tolerance below.
#
# Every low-pass filter of the chain runs in time, so its reach along the surface scales with the
# speed: no filtered chain is exactly speed invariant. With both filters well above the motion's
# content (:data:`WIDE_BAND`) what is left is measured over 0.5x..2x as d 1.1e-5 m, q 1.2e-3,
# kappa 1e-4, kappa_tool 3e-4: the wobble of the contact point (fitted from a ray pattern on a
# faceted mesh, some micrometres from sample to sample) smoothed over another arc at every
# speed, which the 6 mm tangent window turns into about 1e-3 rad. Tolerances, about twice that:
# d 2e-5 m, quaternion parts 2e-3 (0.2 deg), normalised curvature 1e-3, tool-scaled curvature
# 3e-3 (it spans 3x the normalised range here). phi is an angle between lines: it folds at
# pi/2 into a cusp, and where the path turns across the principal direction (0.37 rad/mm) a
# sample half a step (0.07 mm) from the cusp reads 0.026 rad below its peak, whatever the speed
# (measured: 1.6e-2 rad, there): phi 3e-2 rad.
# The depth d_z follows the person's force through the foam, and the force's 1 Hz jitter
# makes it change faster along the path than the offsets do: measured 2.4e-5 m, so 4e-5 m.
SPEED_ATOL = {
    **dict.fromkeys(["d_x", "d_y"], 2e-5),
    "d_z": 4e-5,
    **dict.fromkeys(["q_x", "q_y", "q_z"], 2e-3),
    "phi": 3e-2,
    **dict.fromkeys(["kappa1", "kappa2"], 1e-3),
    **dict.fromkeys(["kappa1_tool", "kappa2_tool"], 3e-3),
}
S_RANGE = (0.02, 0.98)

Configs = tuple[ProjectionConfig, FilterConfig]
DEFAULTS: Configs = (ProjectionConfig(), FILTER)
WIDE_BAND: Configs = (ProjectionConfig(), FilterConfig(cutoff_hz=40.0))
"""The stages with the tracking filter well above the motion's content at any tested speed
(the default: 12 Hz on the tracked poses; the contact path is smoothed along its arc length,
which no speed changes)."""


def beyond_one_step(a: pd.DataFrame, b: pd.DataFrame, column: str, delta: float) -> float:
    """The largest distance of a sample of ``b`` (within :data:`S_RANGE`) from the range of
    ``a``'s ``column`` over ``[s - delta, s + delta]`` (its samples there and its linear
    interpolation at both ends); 0 where the sample lies inside that range."""
    sa, va = a["s"].to_numpy(), a[column].to_numpy()
    sb, vb = b["s"].to_numpy(), b[column].to_numpy()
    inside = (sb >= S_RANGE[0]) & (sb <= S_RANGE[1])
    sb, vb = sb[inside], vb[inside]
    first = np.searchsorted(sa, sb - delta, side="left")
    last = np.searchsorted(sa, sb + delta, side="right")
    ends = np.interp(np.stack([sb - delta, sb + delta]), sa, va)
    low, high = ends.min(axis=0), ends.max(axis=0)
    for i, (j, k) in enumerate(zip(first, last, strict=True)):
        if k > j:
            low[i] = min(low[i], va[j:k].min())
            high[i] = max(high[i], va[j:k].max())
    return float(np.max(np.maximum(low - vb, vb - high).clip(0.0)))


def speed_discrepancy(a: pd.DataFrame, b: pd.DataFrame) -> dict[str, float]:
    """Per feature, how far the runs ``a`` and ``b`` of the same geometry differ as functions of
    s, beyond one sample step (see :func:`beyond_one_step`, applied both ways)."""
    delta = float(max(np.diff(a["s"].to_numpy()).max(), np.diff(b["s"].to_numpy()).max()))
    return {
        c: max(beyond_one_step(a, b, c, delta), beyond_one_step(b, a, c, delta)) for c in SPEED_ATOL
    }


def truth_features(
    demo: Demonstration, home: Scene, configs: Configs, factor: float = 1.0
) -> pd.DataFrame:
    """The features of the noise-free trial played ``factor`` times as fast."""
    raw = demo.truth[list(TRACKING_COLUMNS)]
    take = raw if factor == 1.0 else played_back(raw, factor)
    return features(take, LAB.T_object_tracking, home, *configs)


def assert_speed_invariant(
    discrepancy: dict[str, float], atol: dict[str, float] = SPEED_ATOL
) -> None:
    """Every feature within its tolerance (default :data:`SPEED_ATOL`)."""
    beyond = {c: v for c, v in discrepancy.items() if not v <= atol[c]}
    assert not beyond, f"beyond tolerance: {beyond}"


@pytest.fixture(scope="module")
def as_demonstrated(demo: Demonstration, home: Scene) -> dict[Configs, pd.DataFrame]:
    """The features of the truth at the demonstrated speed, with each of the two settings."""
    return {configs: truth_features(demo, home, configs) for configs in (DEFAULTS, WIDE_BAND)}


speeds = st.floats(min_value=0.5, max_value=2.0).filter(lambda f: abs(f - 1.0) > 0.05)
"""Playback speeds, half to twice the demonstrated one, not within 5 % of it."""


@settings(DETERMINISTIC, max_examples=4)
@given(factor=speeds)
def test_features_are_invariant_to_speed_when_the_filters_pass_the_whole_motion(
    demo: Demonstration,
    home: Scene,
    as_demonstrated: dict[Configs, pd.DataFrame],
    factor: float,
) -> None:
    replay = truth_features(demo, home, WIDE_BAND, factor)
    assert_speed_invariant(speed_discrepancy(as_demonstrated[WIDE_BAND], replay))


# With the default 12 Hz tracking filter, a take played twice as fast loses a little more of
# its motion to the filter: measured beyond one sample step in s at 2x, q_z 6.8e-3 (0.8 deg of
# yaw), phi 1.7e-2 rad, d 2e-5 m, kappa1_tool 1.1e-3 (at 0.5x q_z 1.4e-3); with the filter wide
# open, q_z 8e-4. (Smoothed in time rather than along the arc, the contact path made it 7.4e-2,
# 8.5 deg.)
DEFAULT_SPEED_ATOL = {
    **SPEED_ATOL,
    **dict.fromkeys(["d_x", "d_y", "d_z"], 5e-5),
    **dict.fromkeys(["q_x", "q_y", "q_z"], 1e-2),
}


@pytest.mark.parametrize("factor", [0.5, 2.0])
def test_features_are_invariant_to_the_demonstrations_speed(
    demo: Demonstration,
    home: Scene,
    as_demonstrated: dict[Configs, pd.DataFrame],
    factor: float,
) -> None:
    replay = truth_features(demo, home, DEFAULTS, factor)
    assert_speed_invariant(speed_discrepancy(as_demonstrated[DEFAULTS], replay), DEFAULT_SPEED_ATOL)


# (c) The length units of the export.
#
# Motive writes 6 decimals in every unit: 5e-7 m of rounding in Meters, 5e-10 m in Millimeters,
# the quaternions (unitless) identically. The features of the two files may then differ by that
# rounding: 1e-6 m for lengths (measured: 4e-7 m); the path tangent is a chord over 6 mm, which
# 5e-7 m at its ends can turn by up to 8e-5 rad, so 1e-4 for the angles and quaternion parts of
# xi, phi and C, and for s and the curvatures (measured: phi 4e-5 rad, q_z 2e-5, s 3e-6).
UNITS_ATOL = {**dict.fromkeys(LENGTHS, 1e-6), **dict.fromkeys(RATIOS, 1e-4)}


@pytest.fixture(scope="module")
def exports(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A folder for the Motive files of the units test."""
    return tmp_path_factory.mktemp("exports")


def motive_export(folder: Path, raw: pd.DataFrame, units: str) -> pd.DataFrame:
    """``raw`` written as a Motive CSV in ``units`` and read back."""
    text = format_motive_csv(raw, rigid_body="sponge", rate_hz=DEMO.rate_hz, length_units=units)
    return read_tracking(write_motive_csv(folder / f"take_{units}.csv", text))


@settings(DETERMINISTIC, max_examples=3)
@given(N=rigid_transforms())
def test_features_are_invariant_to_the_length_units_of_the_export(
    demo: Demonstration, home: Scene, exports: Path, N: FloatArray
) -> None:
    raw = tracked_by(N, demo.recorded)  # the tracking system anywhere within 2 m
    metres, millimetres = (
        motive_export(exports, raw, units) for units in ("Meters", "Millimeters")
    )
    assert (metres.attrs["length_units"], millimetres.attrs["length_units"]) == (
        "Meters",
        "Millimeters",
    )
    np.testing.assert_array_equal(millimetres["t"], metres["t"])
    np.testing.assert_array_equal(millimetres["valid"], metres["valid"])
    np.testing.assert_array_equal(
        millimetres[["qw", "qx", "qy", "qz"]], metres[["qw", "qx", "qy", "qz"]]
    )
    positions = ["px", "py", "pz"]
    # Each file holds the take to half its last decimal (plus the float error of the scaling).
    np.testing.assert_allclose(millimetres[positions], raw[positions], rtol=0, atol=5e-10 + 1e-12)
    np.testing.assert_allclose(metres[positions], raw[positions], rtol=0, atol=5e-7 + 1e-12)
    calibration = LAB.T_object_tracking @ invert_transform(N)
    a, b = (features(table, calibration, home) for table in (metres, millimetres))
    np.testing.assert_array_equal(a["sample"], b["sample"])
    for column, atol in UNITS_ATOL.items():
        np.testing.assert_allclose(a[column], b[column], rtol=0, atol=atol, err_msg=column)
