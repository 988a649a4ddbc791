"""Does an answer depend on the mesh's tessellation? Curvature and motions along a path, the
same surface meshed from 2k to 1M faces.

Part 1, the demo sinks: each sink (250k faces, the reference) decimated with Open3D's quadric
decimation to about 60k, 20k, 5k and 2k faces and refined by one midpoint subdivision to about
1M. On each mesh the front-edge path of the demo world (its picks as surface points, snapped to
that mesh) is annotated as ``prosip annotate`` does, and per resolution the table gives:

- the tool-scale curvature ``kappa1_tool`` along the path, median relative difference from the
  250k mesh's, for the ``sponge`` estimator (fitted within ``--fit-radius`` sponge
  half-widths, the chain's default) and for the paper's reading (libigl's at the vertices,
  at the point itself: ``PAPER_READING``);
- with ``--results`` (a finished ``make run``): ProSIP's motion on the path read by the
  ``sponge`` estimator (the default ``intent``
  aggregation on the path's series) against its motion on the 250k mesh (median position and
  rotation difference of the tool pose) and against the truth (the simulated person on the
  fine mesh), with the constant motion (the series' mean xi) as the baseline that must do worse,
  and the fraction of the path outside the training range;
- with ``--results``, that motion planned (``prosip plan``) and simulated on that mesh
  (``prosip simulate``): the cleaned fraction of the target band (5 mm either side of the path)
  and of the band as wide as the sponge, and the sponge band's difference from the 250k mesh's.

Part 2, the real meshes of ``--realdata`` (skipped when absent): each mesh as given, refined 4x
(one midpoint subdivision) and decimated 2x; the curvature along its rim path (the points of
``bench_real_geometry.py``) against the mesh as given, and, with ``--results``, the fraction
outside the training range.

    .venv/bin/python benchmarks/bench_resolution.py [--results results/demo]
        [--realdata ../shared/realdata] [--sinks sink_a sink_b] [--faces 60000 20000 5000 2000]
        [--no-refined] [--no-real] [--fit-radius 0.5] [--region 0.06]
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.dataset.annotation import path_table
from prosip.dataset.projection import ProjectionConfig
from prosip.geometry.curvature import PAPER_READING, SurfaceConfig, principal_curvatures
from prosip.geometry.geodesic import geodesic_through, with_vertices_at
from prosip.geometry.mesh import Mesh
from prosip.geometry.remeshing import decimated, subdivided, submesh
from prosip.geometry.rotations import invert_transform
from prosip.model.aggregation import generate
from prosip.model.baselines import fit_constant, predict_constant
from prosip.model.record import load_model
from prosip.project.description import read_description
from prosip.project.objects import load_mesh
from prosip.robot.platform import PlatformConfig, build_platform
from prosip.settings import settings_from_dict
from prosip.sim.cleaning import faces_near_path
from prosip.sim.scene import SceneConfig
from prosip.sim.validation import ValidationConfig
from prosip.synth.demonstrator import Lab, true_curvature
from prosip.synth.paths import edge_picks
from prosip.synth.policy import SERIES
from prosip.synth.sink import SINK_A, SINK_B, make_sink
from prosip.synth.truth import true_xi
from prosip.tables.poses import poses_from_table
from prosip.tables.xi import motion_table

sys.path.insert(0, str(Path(__file__).parent))
from bench_real_geometry import OBJECTS, simulated_metrics
from table import print_table

FloatArray = NDArray[np.float64]
FOAM = Lab().foam  # the demo world's sponge
HALF_WIDTH = 0.5 * FOAM.size[1]  # [m]
STYLE = SERIES[0]  # front_edge_ltr
SINKS = {"sink_a": SINK_A, "sink_b": SINK_B}
WINDOW = ProjectionConfig().tangent_window
REAL_CROP = 0.05  # [m]: the real meshes are read within this of their rim paths
# The 1M-face sinks make about 125k prisms near the path, over the default cap (compiling them
# takes about half a minute); the cap only refuses, so the other rows simulate as by default.
SIMULATION = ValidationConfig(scene=SceneConfig(max_prisms=300_000))


def estimators(fit_radius: float) -> dict[str, SurfaceConfig]:
    """The two curvature estimators, the sponge's fitted within ``fit_radius`` half-widths."""
    return {
        "sponge": SurfaceConfig(estimator="sponge", fit_radius=fit_radius),
        "vertex": PAPER_READING,
    }


def annotated(
    mesh: Mesh, picks: FloatArray, config: SurfaceConfig, crop: float | None = None
) -> pd.DataFrame:
    """The path through the picked points on ``mesh``, as ``prosip annotate`` makes it; with
    ``crop`` [m], read on the faces within that of the path only (all the fit and its reach
    across the edge see, 15 mm each by default, without a kitchen unit's 10 m^2 of cabinet)."""
    on = mesh.closest_points(picks)
    finer, ids = with_vertices_at(mesh, on)
    points = geodesic_through(finer, ids)
    if crop is not None:
        mesh = submesh(mesh, faces_near_path(mesh.vertices, mesh.faces, points, crop))
    curvature = principal_curvatures(mesh, config, HALF_WIDTH)
    return path_table(mesh, curvature, points, 0.001, WINDOW, HALF_WIDTH)


def along(reference: pd.DataFrame, table: pd.DataFrame, column: str) -> FloatArray:
    """``table``'s column at the reference path's normalised arc lengths."""
    return np.interp(reference["s"], table["s"], table[column])


def relative_difference(reference: pd.DataFrame, table: pd.DataFrame) -> float:
    """Median |kappa1_tool / reference - 1| along the path."""
    ref = reference["kappa1_tool"].to_numpy()
    return float(np.median(np.abs(along(reference, table, "kappa1_tool") / ref - 1.0)))


def pose_difference(a: pd.DataFrame, b: pd.DataFrame) -> tuple[float, float]:
    """Median position [mm] and rotation [deg] difference of the tool poses of motion tables,
    ``b`` taken at ``a``'s nearest normalised arc length."""
    nearest = np.abs(b["s"].to_numpy()[None, :] - a["s"].to_numpy()[:, None]).argmin(axis=1)
    Ta, Tb = poses_from_table(a, "tool"), poses_from_table(b, "tool")[nearest]
    delta = invert_transform(Ta) @ Tb
    position = np.linalg.norm(delta[:, :3, 3], axis=1) * 1e3
    cos = np.clip((np.trace(delta[:, :3, :3], axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0)
    return float(np.median(position)), float(np.median(np.rad2deg(np.arccos(cos))))


def cells(x: float, fmt: str = "{:.3f}") -> str:
    return "-" if np.isnan(x) else fmt.format(x)


class Motions:
    """ProSIP's and the constant's motions on a path table, from a finished run's models, and
    a motion planned and simulated on a mesh as the run's dataset places its object."""

    def __init__(self, results: Path) -> None:
        self.model = load_model(sorted((results / "models").glob("*.npz")))
        features = pd.read_parquet(results / "dataset/features.parquet")
        self.constant = fit_constant(features, STYLE.name)
        # results/<ds> of a project whose dataset is data/<ds>
        self.description = read_description(results.parents[1] / "data" / results.name)
        platform = settings_from_dict(PlatformConfig, self.description.platform, "robot")
        self.platform = build_platform(platform)
        speed = self.model.submodels[0].summary.process_speed
        assert speed is not None, "the run's models record no demonstration speed"
        self.speed = speed

    def cleaned(self, obj: str, mesh: Mesh, motion: pd.DataFrame) -> tuple[float, float]:
        """The cleaned fractions of the target band and the sponge-wide band of a motion
        table on ``mesh``, planned and simulated as ``prosip plan`` and ``simulate`` do."""
        T_robot_object = self.description.T_robot_object(obj)
        metrics = simulated_metrics(
            self.platform, mesh, motion, T_robot_object, self.speed, SIMULATION
        )
        return (
            metrics.band_cleaned_fraction or 0.0,
            metrics.sponge_band_cleaned_fraction or 0.0,
        )

    def __call__(self, path: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame, float]:
        motion = generate(self.model, path, aggregation="intent", series=STYLE.name)
        constant = predict_constant(self.constant, len(path))
        return (
            motion_table(path, motion.xi, motion.cov),
            motion_table(path, constant.xi, constant.cov),
            float(motion.extrapolated.mean()),
        )


def sink_rows(
    name: str,
    faces: list[int],
    motions: Motions | None,
    refine: bool,
    readers: dict[str, SurfaceConfig],
    region: float | None = None,
) -> list[list[str]]:
    spec = SINKS[name]
    fine = Mesh(*make_sink(spec))
    picks = fine.vertices[np.asarray(edge_picks(spec, "front_edge", 0.35, (235.0, 305.0)))]
    share = 1.0
    if region is not None:  # the part near the path, decimated as the whole sink would be
        whole = len(fine.faces)
        fine = submesh(fine, faces_near_path(fine.vertices, fine.faces, picks, region))
        share = len(fine.faces) / whole
    meshes: dict[str, Callable[[], Mesh]] = {"reference": lambda: fine}
    if refine:
        meshes["refined"] = lambda: subdivided(fine)
    for n in faces:
        meshes[f"{n // 1000}k"] = lambda n=n: decimated(fine, round(n * share))  # type: ignore[misc]
    reference = {k: annotated(fine, picks, c) for k, c in readers.items()}
    truth = None
    ref_cleaned = float("nan")
    if motions is not None:
        ref_motion, _, _ = motions(reference["sponge"])
        ref_cleaned = motions.cleaned(name, fine, ref_motion)[1]
        eta = reference["sponge"][["eta_px", "eta_py", "eta_pz"]].to_numpy()
        xi, _ = true_xi(fine, true_curvature(fine, HALF_WIDTH), eta, STYLE, FOAM)
        truth = motion_table(reference["sponge"], xi, np.zeros((len(xi), 6, 6)))
    rows = []
    for label, make in meshes.items():
        mesh = make()
        tables = {k: annotated(mesh, picks, c) for k, c in readers.items()}
        row = [name, label, f"{len(mesh.faces)}"]
        row += [cells(relative_difference(reference[k], tables[k])) for k in readers]
        if motions is not None and truth is not None:
            motion, constant, outside = motions(tables["sponge"])
            to_fine = pose_difference(ref_motion, motion)
            to_truth = pose_difference(truth, motion)
            constant_to_truth = pose_difference(truth, constant)
            row += [f"{v:.2f}" for v in (*to_fine, *to_truth, *constant_to_truth)]
            target, sponge = motions.cleaned(name, mesh, motion)
            row += [f"{outside:.2f}", f"{target:.3f}", f"{sponge:.3f}"]
            row += [f"{sponge - ref_cleaned:+.3f}"]
        rows.append(row)
        print(f"{name} {label}: {len(mesh.faces)} faces", file=sys.stderr)
    return rows


def real_rows(
    realdata: Path, motions: Motions | None, readers: dict[str, SurfaceConfig]
) -> list[list[str]]:
    rows = []
    for obj in OBJECTS:
        given = load_mesh(realdata / "meshes" / obj.file, obj.scale).mesh
        picks = np.asarray(obj.points)
        reference = annotated(given, picks, readers["sponge"], REAL_CROP)
        for label, mesh in (
            ("as given", given),
            ("refined 4x", subdivided(given)),
            ("decimated 2x", decimated(given, len(given.faces) // 2)),
        ):
            table = annotated(mesh, picks, readers["sponge"], REAL_CROP)
            outside = motions(table)[2] if motions is not None else float("nan")
            rows.append(
                [
                    obj.name,
                    label,
                    f"{len(mesh.faces)}",
                    f"{float(np.median(table['kappa1_tool'])):.3f}",
                    cells(relative_difference(reference, table)),
                    cells(outside, "{:.2f}"),
                ]
            )
        print(f"{obj.name}: done", file=sys.stderr)
    return rows


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--results", help="a finished run's results folder (results/demo)")
    parser.add_argument("--realdata", default=str(Path(__file__).parents[2] / "shared/realdata"))
    parser.add_argument("--sinks", nargs="*", default=list(SINKS), choices=list(SINKS))
    parser.add_argument("--faces", nargs="*", type=int, default=[60000, 20000, 5000, 2000])
    parser.add_argument("--no-real", action="store_true", help="skip the real meshes")
    parser.add_argument(
        "--no-refined", action="store_true", help="skip the 1M-face sinks (several minutes)"
    )
    parser.add_argument(
        "--fit-radius",
        type=float,
        default=SurfaceConfig().fit_radius,
        help="the sponge estimator's fit radius [sponge half-widths] (surface.fit_radius)",
    )
    parser.add_argument(
        "--region",
        type=float,
        help="read each sink within this of the path only [m], decimated to the share of the "
        "faces the whole sink's counts give it (a quick look; the default is the whole sink)",
    )
    args = parser.parse_args(argv)
    if args.results and not (Path(args.results) / "models").is_dir():
        parser.error(f"--results {args.results}: no models/ folder (a finished run's results)")
    motions = Motions(Path(args.results)) if args.results else None
    readers = estimators(args.fit_radius)
    header = ["sink", "mesh", "faces", "kappa1_tool rel. diff sponge", "paper's"]
    if motions is not None:
        header += [
            "prosip vs fine mm",
            "deg",
            "prosip vs truth mm",
            "deg",
            "constant vs truth mm",
            "deg",
            "out of range",
            "cleaned 5 mm band",
            "sponge band",
            "vs fine",
        ]
    rows = [
        row
        for name in args.sinks
        for row in sink_rows(name, args.faces, motions, not args.no_refined, readers, args.region)
    ]
    if rows:
        print_table(header, rows, set(range(2, len(header))))
    realdata = Path(args.realdata)
    if args.no_real:
        return
    if not (realdata / "meshes").is_dir():
        print(f"\nreal meshes skipped: {realdata / 'meshes'} is absent")
        return
    print()
    header = ["object", "mesh", "faces", "kappa1_tool median", "rel. diff", "out of range"]
    print_table(header, real_rows(realdata, motions, readers), {2, 3, 4, 5})


if __name__ == "__main__":
    main()
