"""No answer depends on the tessellation: the demo sinks' front edges decimated as the whole
sinks to 20k and 5k faces (the curvature along them, ProSIP's motion and the area it cleans, and
on sink_a a demonstration projected and read), and paths by points on the faces of real meshes
(benchmarks/bench_resolution.py measures the rest, on the whole sinks)."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from prosip.geometry.curvature import (
    PAPER_READING,
    SurfaceConfig,
    curvature_at,
    fitted_curvatures,
    principal_curvatures,
)
from prosip.geometry.geodesic import geodesic_through, vertex_components, with_vertices_at
from prosip.geometry.mesh import Mesh
from prosip.geometry.remeshing import decimated, subdivided, submesh
from prosip.geometry.rotations import invert_transform
from prosip.model.aggregation import generate
from prosip.model.prosip import ProSIPModel, train
from prosip.model.record import load_model
from prosip.project.objects import load_mesh
from prosip.robot.platform import PlatformConfig, build_platform
from prosip.sim.cleaning import faces_near_path
from prosip.synth.demonstrator import DemoConfig, Demonstration, Lab, demonstrate, true_curvature
from prosip.synth.policy import SERIES
from prosip.synth.sink import SINK_A, SINK_B, SinkSpec, make_sink, sink_profile, sink_surface_point
from prosip.synth.world import T_ROBOT_OBJECT, World
from prosip.tables.poses import poses_from_table
from prosip.tables.xi import motion_table
from tests.conftest import recording_features

# the benchmarks' rim paths of the real meshes, simulation and motion comparison
sys.path.insert(0, str(Path(__file__).parents[2] / "benchmarks"))
from bench_real_geometry import OBJECTS, simulated_metrics
from bench_resolution import REAL_CROP, annotated, pose_difference

HALF_WIDTH = 0.03


SINKS = {"sink_a": SINK_A, "sink_b": SINK_B}
SINK_FACES = len(make_sink(SINK_A)[1])
REGION = 0.06
"""[m]: the tests read sink_a within this of its front edge and of the demonstration's tool,
the part of it the fit (15 mm), the projection and the segmentation see."""


@pytest.fixture(scope="module")
def sink(small_world: World) -> Mesh:
    """sink_a's front edge, where the world's first demonstration wipes (a quarter of the
    250k-face sink, and of the time of every fit and decimation)."""
    whole = Mesh(*make_sink(SINK_A))
    tool = small_world.demos[0].truth[["tool_px", "tool_py", "tool_pz"]].to_numpy()
    near = [faces_near_path(whole.vertices, whole.faces, p, REGION) for p in (front_edge(), tool)]
    return submesh(whole, np.concatenate(near))


def decimations(part: Mesh, whole: int) -> dict[int, Mesh]:
    """A part of a sink of ``whole`` faces decimated as the whole sink decimated to 20k faces
    would be, and that as to 5k, keyed by the whole sink's face count."""
    share = len(part.faces) / whole
    twenty = decimated(part, round(20000 * share))
    return {20000: twenty, 5000: decimated(twenty, round(5000 * share))}


@pytest.fixture(scope="module")
def coarse(sink: Mesh) -> dict[int, Mesh]:
    """sink_a's front edge decimated (made once for the module)."""
    return decimations(sink, SINK_FACES)


@pytest.fixture(scope="module")
def sinks(sink: Mesh, coarse: dict[int, Mesh]) -> dict[str, tuple[Mesh, dict[int, Mesh]]]:
    """Both demo sinks' front edges, fine and decimated."""
    whole = Mesh(*make_sink(SINK_B))
    near = faces_near_path(whole.vertices, whole.faces, front_edge(spec=SINK_B), REGION)
    part = submesh(whole, near)
    return {"sink_a": (sink, coarse), "sink_b": (part, decimations(part, len(whole.faces)))}


def front_edge(
    count: int = 40, degrees: tuple[float, float] = (235.0, 305.0), spec: SinkSpec = SINK_A
) -> np.ndarray:
    """Points along a sink's front edge at plan angles ``degrees`` [deg] (270: the front
    centre), a third of the way round its fillet (sink_a's radius there runs from 13 to
    27 mm)."""
    start, end = sink_profile(spec).parts["front_edge"]
    theta = np.deg2rad(np.linspace(*degrees, count))
    return sink_surface_point(spec, theta, np.full_like(theta, start + 0.35 * (end - start)))


def k_max_along(mesh: Mesh, config: SurfaceConfig, points: np.ndarray) -> np.ndarray:
    on = mesh.closest_points(points)
    if config.estimator == "sponge":  # at the points only, not at every vertex
        radius = config.fit_radius * HALF_WIDTH
        return fitted_curvatures(mesh, on.points, mesh.normals_at(on), radius)[0]
    return curvature_at(mesh, principal_curvatures(mesh, config, HALF_WIDTH), on).k_max


@pytest.mark.parametrize("faces", [5000, 20000])
@pytest.mark.parametrize("name", ["sink_a", "sink_b"])
def test_the_front_edges_curvature_on_a_decimated_sink_is_the_fine_ones(
    sinks: dict[str, tuple[Mesh, dict[int, Mesh]]], name: str, faces: int
) -> None:
    fine_mesh, coarse = sinks[name]
    points = front_edge(spec=SINKS[name])
    fine = k_max_along(fine_mesh, SurfaceConfig(estimator="sponge"), points)
    decimated_k = k_max_along(coarse[faces], SurfaceConfig(estimator="sponge"), points)
    assert 35.0 < np.median(fine) < 75.0  # 1/R for R of 13-27 mm (sink_a; 40 on sink_b)
    # measured 0.008 (5k) and 0.001 (20k) on sink_a, 0.010 and 0.001 on sink_b
    assert np.median(np.abs(decimated_k / fine - 1.0)) < 0.15


def test_the_per_vertex_reading_on_the_5k_sink_misses_the_edge(
    sink: Mesh, coarse: dict[int, Mesh]
) -> None:
    """The paper's per-vertex reading follows the tessellation: the check above can fail."""
    points = front_edge()
    fine = k_max_along(sink, PAPER_READING, points)
    decimated_k = k_max_along(coarse[5000], PAPER_READING, points)
    assert np.median(np.abs(decimated_k / fine - 1.0)) > 0.3  # measured 0.55


def demonstration_features(
    demo: Demonstration, lab: Lab, rate_hz: float, mesh: Mesh, reading: SurfaceConfig
) -> pd.DataFrame:
    """The features table of a demonstration's noise-free motion, through every dataset stage
    on ``mesh`` with the curvature ``reading``, indexed by sample."""
    curvature = principal_curvatures(mesh, reading, lab.half_width)
    return recording_features(demo.truth, lab, rate_hz, mesh, curvature).set_index("sample")


def first_features(world: World, mesh: Mesh, reading: SurfaceConfig) -> pd.DataFrame:
    """:func:`demonstration_features` of the world's first demonstration."""
    return demonstration_features(world.demos[0], world.lab, world.rate_hz, mesh, reading)


@pytest.mark.parametrize("faces", [5000, 20000])
def test_a_demonstration_on_a_decimated_copy_projects_and_reads_as_on_the_fine_mesh(
    small_world: World, sink: Mesh, coarse: dict[int, Mesh], faces: int
) -> None:
    fine = first_features(small_world, sink, SurfaceConfig())
    on_coarse = first_features(small_world, coarse[faces], SurfaceConfig())
    common = fine.index.intersection(on_coarse.index)
    # the segmentation finds the same interaction samples, to a couple at a phase's ends
    assert max(len(fine), len(on_coarse)) - len(common) <= 2
    a, b = fine.loc[common], on_coarse.loc[common]
    delta = invert_transform(poses_from_table(a, "eta")) @ poses_from_table(b, "eta")
    position = 1e3 * np.linalg.norm(delta[:, :3, 3], axis=1)
    cos = (np.trace(delta[:, :3, :3], axis1=1, axis2=2) - 1.0) / 2.0
    angle = np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))
    # measured: contact points 0.22 / 0.03 mm, contact frames 0.60 / 0.19 degrees (median)
    assert np.median(position) < 0.5 and np.median(angle) < 1.5
    kappa = np.abs(b["kappa1_tool"].to_numpy() / a["kappa1_tool"].to_numpy() - 1.0)
    assert np.median(kappa) < 0.05  # measured 0.006 / 0.001
    # the paper's per-vertex reading of the same samples does not agree on the 5k copy
    if faces == 5000:
        vertex = first_features(small_world, sink, PAPER_READING).loc[common]
        coarse_vertex = first_features(small_world, coarse[faces], PAPER_READING).loc[common]
        ratio = coarse_vertex["kappa1_tool"].to_numpy() / vertex["kappa1_tool"].to_numpy()
        assert np.median(np.abs(ratio - 1.0)) > 0.3  # measured 0.53


@pytest.fixture(scope="module")
def sponge_model(sink: Mesh) -> ProSIPModel:
    """ProSIP trained on three noise-free demonstrations of the first series, read on the
    front edge by the sponge estimator (the one a low-poly mesh needs)."""
    whole = Mesh(*make_sink(SINK_A))
    lab, config = Lab(), DemoConfig(trials=(3,))
    demos = demonstrate(
        whole, true_curvature(whole, lab.half_width), SINK_A, SERIES[:1], lab, config, seed=11
    )
    frame = pd.concat(
        demonstration_features(d, lab, config.rate_hz, sink, SurfaceConfig())
        .reset_index()
        .assign(series=d.series, trial=d.trial)
        for d in demos
    )
    return train(frame.reset_index(drop=True))


def front_edge_motion(model: ProSIPModel, mesh: Mesh, name: str) -> pd.DataFrame:
    """ProSIP's motion along 17 cm of sink ``name``'s front edge, its picks snapped to ``mesh``
    and read by the sponge estimator, as ``prosip annotate`` and ``generate`` make it."""
    picks = front_edge(5, (250.0, 290.0), SINKS[name])
    path = annotated(mesh, picks, SurfaceConfig())
    motion = generate(model, path, aggregation="intent", series=SERIES[0].name)
    # the path runs the whole 40 degrees of the front edge that the trials' spans (36-42
    # degrees each) cover only in part: its ends lie outside (measured: 0.12 of its points)
    assert motion.extrapolated.mean() < 0.2, motion.extrapolated.mean()
    return motion_table(path, motion.xi, motion.cov)


def sponge_band_cleaned(mesh: Mesh, motion: pd.DataFrame) -> float:
    """The cleaned fraction of the sponge-wide band of a motion planned at the demonstrations'
    mean speed and simulated on ``mesh``, as ``prosip plan`` and ``simulate`` do."""
    platform = build_platform(PlatformConfig())
    speed = float(np.mean(DemoConfig().speed))
    metrics = simulated_metrics(platform, mesh, motion, T_ROBOT_OBJECT, speed)
    assert metrics.sponge_band_cleaned_fraction is not None
    return metrics.sponge_band_cleaned_fraction


@pytest.fixture(scope="module")
def fine_motions(
    sponge_model: ProSIPModel, sinks: dict[str, tuple[Mesh, dict[int, Mesh]]]
) -> dict[str, tuple[pd.DataFrame, float]]:
    """Per sink, the motion on its fine front edge and its cleaned sponge-wide band."""
    motions = {
        name: front_edge_motion(sponge_model, fine, name) for name, (fine, _) in sinks.items()
    }
    return {
        name: (motion, sponge_band_cleaned(sinks[name][0], motion))
        for name, motion in motions.items()
    }


@pytest.mark.parametrize("faces", [5000, 20000])
@pytest.mark.parametrize("name", ["sink_a", "sink_b"])
def test_prosips_motion_and_cleaning_on_a_decimated_sink_are_those_on_the_fine_mesh(
    sponge_model: ProSIPModel,
    sinks: dict[str, tuple[Mesh, dict[int, Mesh]]],
    fine_motions: dict[str, tuple[pd.DataFrame, float]],
    name: str,
    faces: int,
) -> None:
    reference, reference_cleaned = fine_motions[name]
    coarse = sinks[name][1][faces]
    motion = front_edge_motion(sponge_model, coarse, name)
    position, angle = pose_difference(reference, motion)
    # measured 0.17 mm / 0.57 degrees (5k), 0.05 mm / 0.13 degrees (20k) on sink_a,
    # 0.20 mm / 0.45 degrees and 0.03 mm / 0.06 degrees on sink_b
    assert position < 0.5 and angle < 1.0, (position, angle)
    cleaned = sponge_band_cleaned(coarse, motion)
    # measured 0.287 on sink_a's fine mesh, +0.007 (5k) and +0.004 (20k); 0.283, +0.004 and
    # +0.003 on sink_b
    assert reference_cleaned > 0.1 and abs(cleaned - reference_cleaned) < 0.03, (
        reference_cleaned,
        cleaned,
    )


# Every real mesh a path can be on (the bunny's non-manifold edges are refused when it loads).
REAL = ["sh3d_washbasin.obj", "sh3d_sink.obj", "sh3d_washbasinWithCabinet.obj", "ycb_bowl_16k.stl"]


@pytest.mark.parametrize("name", REAL)
def test_a_path_through_points_inside_faces_runs_through_them_on_every_real_mesh(
    realdata: Path, name: str
) -> None:
    mesh = load_mesh(realdata / "meshes" / name).mesh
    # The centroids of the biggest face and of two faces near it on its part: they lie as far
    # from every vertex as a point on the mesh can.
    rng = np.random.default_rng(4)
    first = int(np.argmax(mesh.face_areas))
    labels = vertex_components(mesh)[mesh.faces[:, 0]]
    centroids = mesh.corners.mean(axis=1)
    distance = np.linalg.norm(centroids - centroids[first], axis=1)
    distance[labels != labels[first]] = np.inf
    picks = centroids[np.argsort(distance)[[0, 10, 20]]] + rng.normal(0.0, 1e-9, (3, 3))
    on = mesh.closest_points(picks)
    assert np.linalg.norm(on.points - picks, axis=1).max() < 1e-6
    assert min(np.linalg.norm(mesh.vertices - p, axis=1).min() for p in picks) > 1e-4
    refined, ids = with_vertices_at(mesh, on)
    path = geodesic_through(refined, ids)
    for p in on.points:
        assert np.linalg.norm(path - p, axis=1).min() < 1e-9


def test_a_rim_path_reads_the_same_on_a_real_mesh_refined_and_decimated(
    realdata: Path, demo_run: Path
) -> None:
    """The sponge's reading (the README's for low-poly meshes) and the out-of-range fraction
    of the demo models, on each real mesh as given, refined 4x and decimated 2x
    (benchmarks/bench_resolution.py)."""
    config = SurfaceConfig(estimator="sponge")
    model = load_model(sorted((demo_run / "results/demo/models").glob("*.npz")))
    for obj in OBJECTS:  # the rim paths of benchmarks/bench_real_geometry.py
        given = load_mesh(realdata / "meshes" / obj.file, obj.scale).mesh
        readings = {}
        for label, mesh in (
            ("as given", given),
            ("refined 4x", subdivided(given)),
            ("decimated 2x", decimated(given, len(given.faces) // 2)),
        ):
            table = annotated(mesh, np.asarray(obj.points), config, REAL_CROP)
            motion = generate(model, table, aggregation="intent", series=SERIES[0].name)
            readings[label] = (table, float(motion.extrapolated.mean()))
        reference, outside = readings["as given"]
        for label, (table, fraction) in readings.items():
            kappa = np.interp(reference["s"], table["s"], table["kappa1_tool"])
            change = np.median(np.abs(kappa / reference["kappa1_tool"].to_numpy() - 1.0))
            assert change < 0.15, (obj.name, label, change)
            assert abs(fraction - outside) < 0.15, (obj.name, label, fraction, outside)
