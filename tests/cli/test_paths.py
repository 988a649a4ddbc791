"""The path verbs of the command line: annotate, and its refusals of bad path files."""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path
from typing import SupportsIndex

import numpy as np
import pytest
import yaml
from numpy.typing import NDArray

from prosip.cli import common, main
from prosip.dataset.annotation import path_table
from prosip.dataset.projection import ProjectionConfig
from prosip.geometry import ridge
from prosip.geometry.curvature import SurfaceConfig, principal_curvatures
from prosip.geometry.geodesic import geodesic_through
from prosip.geometry.mesh import Mesh
from prosip.io.mesh import write_mesh
from prosip.io.tables import read_table, read_table_with_meta
from prosip.project import objects, polylines
from prosip.project.description import DatasetDescription
from prosip.project.objects import load_mesh
from prosip.project.pathfile import format_path_spec
from prosip.tables.metadata import PathMeta
from prosip.tables.schemas import TableKind
from tests.dataset.shapes import cylinder

FloatArray = NDArray[np.float64]

POSE = {"position": [0.0, 0.0, 0.0], "quaternion_wxyz": [1.0, 0.0, 0.0, 0.0]}


@pytest.fixture
def dataset(tmp_path: Path) -> Path:
    """A dataset with a cylinder, a copy of it rotated, and two separate cylinders in one mesh."""
    tube = cylinder()
    write_mesh(tmp_path / "objects/tube.ply", tube.vertices, tube.faces)
    turned = tube.vertices @ np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]).T
    write_mesh(tmp_path / "objects/turned.ply", turned, tube.faces)
    apart = np.vstack([tube.vertices, tube.vertices + np.array([0.0, 0.5, 0.0])])
    write_mesh(
        tmp_path / "objects/pair.ply",
        apart,
        np.vstack([tube.faces, tube.faces + len(tube.vertices)]),
    )
    description = {
        "name": "lab",
        "rigid_body": "sponge",
        "training_object": "tube",
        "tool": {"sponge_size": [0.09, 0.06, 0.03], "T_body_tool": POSE},
        "sessions": {"s": {"T_object_tracking": POSE}},
        "objects": {o: f"objects/{o}.ply" for o in ("tube", "turned", "pair")},
        "series": {"ltr": {"object": "tube", "session": "s"}},
    }
    (tmp_path / "dataset.yaml").write_text(yaml.safe_dump(description))
    return tmp_path


def _path_file(dataset: Path, obj: str, name: str, **spec: object) -> Path:
    file = dataset / "paths" / obj / f"{name}.yaml"
    file.parent.mkdir(parents=True, exist_ok=True)
    file.write_text(format_path_spec("ltr", **spec))  # type: ignore[arg-type]
    return file


def _annotate(
    dataset: Path, file: Path, out: Path, capsys: pytest.CaptureFixture[str]
) -> tuple[int, str]:
    code = main(
        ["annotate", "--dataset", str(dataset), "--path-file", str(file), "--out", str(out)]
    )
    return code, capsys.readouterr().err


SECTIONS, RINGS = 192, 101  # the test cylinder's vertices per ring, and rings along its axis


def _ring_vertex(k: int, ring: int) -> int:
    """Vertex k of a ring of the test cylinder."""
    return ring * SECTIONS + k


def test_annotate_writes_a_path_through_the_picked_vertices(
    dataset: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    picks = [_ring_vertex(0, 2), _ring_vertex(0, 30), _ring_vertex(0, 60)]
    file = _path_file(dataset, "tube", "along", vertices=picks)
    out = tmp_path / "along.parquet"
    code, err = _annotate(dataset, file, out, capsys)
    assert code == 0, err
    columns = ["s", "kappa1", "eta_px", "face"]
    table, meta = read_table_with_meta(out, TableKind.PATH, PathMeta.from_json, columns)
    assert meta == PathMeta(str(file), "ltr", ()) and set(table["object"]) == {"tube"}
    assert np.all(np.diff(table["s"]) > 0)


def test_annotate_loads_the_mesh_once_for_its_path_and_its_table(
    dataset: Path,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    loads: list[str] = []
    load = objects.object_mesh

    def counted(description: DatasetDescription, obj: str) -> objects.ObjectMesh:
        loads.append(obj)
        return load(description, obj)

    monkeypatch.setattr(objects, "object_mesh", counted)
    monkeypatch.setattr(common, "_LOADED", {})
    file = _path_file(dataset, "tube", "along", vertices=[_ring_vertex(0, 2), _ring_vertex(0, 30)])
    code, err = _annotate(dataset, file, tmp_path / "along.parquet", capsys)
    assert code == 0, err
    assert loads == ["tube"]


def test_a_configured_tangent_window_reaches_the_path_features(
    dataset: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # round the tube and up it: the kink at the middle pick makes the tangent depend on the window
    picks = [_ring_vertex(0, 20), _ring_vertex(40, 20), _ring_vertex(40, 60)]
    file = _path_file(dataset, "tube", "kinked", vertices=picks)
    tables = {}
    for window in (ProjectionConfig().tangent_window, 0.02):
        out = tmp_path / f"{window}.parquet"
        settings = json.dumps({"projection": {"tangent_window": window}})
        args = ["--dataset", str(dataset), "--path-file", str(file), "--out", str(out)]
        code = main(["annotate", *args, "--settings", settings])
        assert code == 0, capsys.readouterr().err
        tables[window] = read_table(out)
        # exactly the features that the projection stage's window gives
        mesh = load_mesh(dataset / "objects/tube.ply").mesh
        points = geodesic_through(mesh, picks)
        expected = path_table(
            mesh, principal_curvatures(mesh, SurfaceConfig(), 0.03), points, 0.001, window, 0.03
        )
        np.testing.assert_array_equal(tables[window]["phi"], expected["phi"])
        np.testing.assert_array_equal(tables[window]["eta_qw"], expected["eta_qw"])
    default, wide = tables.values()
    assert np.abs(default["phi"] - wide["phi"]).max() > 0.01


@pytest.mark.parametrize(
    ("settings", "radius"), [(None, 0.015), ({"surface": {"fit_radius": 1.0}}, 0.03)]
)
def test_a_path_that_follows_the_ridge_is_fitted_within_the_chains_fit_radius(
    dataset: Path,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    settings: dict[str, object] | None,
    radius: float,
) -> None:
    radii: list[float] = []

    def recorded(mesh: Mesh, vertex_ids: Iterable[SupportsIndex], fit: float) -> FloatArray:
        radii.append(fit)
        return ridge.ridge_through(mesh, vertex_ids, fit)

    monkeypatch.setattr(polylines, "ridge_through", recorded)
    picks = [_ring_vertex(0, 2), _ring_vertex(40, 50), _ring_vertex(0, 98)]
    file = _path_file(dataset, "tube", "rim", vertices=picks, follow="ridge")
    out = tmp_path / "rim.parquet"
    extra = ["--settings", json.dumps(settings)] if settings else []
    args = ["--dataset", str(dataset), "--path-file", str(file), "--out", str(out), *extra]
    assert main(["annotate", *args]) == 0, capsys.readouterr().err
    # the sponge's half-width is 0.03 m; surface.fit_radius is 0.5 of it unless set
    assert radii == [pytest.approx(radius)]
    ends = read_table(out)[["eta_px", "eta_py", "eta_pz"]].to_numpy()[[0, -1]]
    tube = load_mesh(dataset / "objects/tube.ply").mesh
    np.testing.assert_allclose(ends, tube.vertices[[picks[0], picks[-1]]], atol=1e-9)


def test_a_path_file_following_an_unknown_line_is_refused_naming_it(
    dataset: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    file = dataset / "paths/tube/crest.yaml"
    file.parent.mkdir(parents=True, exist_ok=True)
    file.write_text("series: ltr\nvertices: [5, 400]\nfollow: crest\n")
    out = tmp_path / "crest.parquet"
    code, err = _annotate(dataset, file, out, capsys)
    assert code == 1 and not out.exists()
    assert f"{file}: at follow: 'crest' is not one of ['geodesic', 'ridge']" in err


@pytest.mark.parametrize("follow", ["geodesic", "ridge"])
def test_a_transferred_path_follows_its_source_onto_the_moved_object(
    dataset: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], follow: str
) -> None:
    picks = [_ring_vertex(3, 2), _ring_vertex(3, 60)]
    _path_file(dataset, "tube", "along", vertices=picks, follow=follow)
    moved = _path_file(dataset, "turned", "along", transfer=("tube", "along"))
    assert (
        _annotate(dataset, dataset / "paths/tube/along.yaml", tmp_path / "a.parquet", capsys)[0]
        == 0
    )
    assert _annotate(dataset, moved, tmp_path / "b.parquet", capsys)[0] == 0
    a = read_table(tmp_path / "a.parquet")
    b = read_table(tmp_path / "b.parquet")
    rotated = (
        a[["eta_px", "eta_py", "eta_pz"]].to_numpy()
        @ np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]).T
    )
    np.testing.assert_allclose(b[["eta_px", "eta_py", "eta_pz"]].to_numpy(), rotated, atol=1e-9)


@pytest.mark.parametrize(
    ("obj", "picks", "needle"),
    [
        ("tube", [5, 10**7], "10000000"),
        ("pair", [_ring_vertex(0, 2), SECTIONS * RINGS + _ring_vertex(0, 2)], "component"),
        ("teapot", [1, 2], "teapot"),
    ],
    ids=["out-of-range", "different-components", "missing-object"],
)
def test_annotate_refuses_bad_picks_naming_the_path_file_and_writes_nothing(
    dataset: Path,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    obj: str,
    picks: list[int],
    needle: str,
) -> None:
    file = _path_file(dataset, obj, "bad", vertices=picks)
    out = tmp_path / "bad.parquet"
    code, err = _annotate(dataset, file, out, capsys)
    assert code == 1 and str(file) in err and needle in err
    assert not out.exists()


def test_a_path_file_with_a_single_vertex_is_refused(
    dataset: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    file = dataset / "paths/tube/one.yaml"
    file.parent.mkdir(parents=True, exist_ok=True)
    file.write_text("series: ltr\nvertices: [5]\n")
    code, err = _annotate(dataset, file, tmp_path / "one.parquet", capsys)
    assert code == 1 and str(file) in err


def test_a_path_by_points_is_snapped_to_the_surface(
    dataset: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # points a little above the tube's top line (its radius is 0.02 m): snapped onto it
    points = [[-0.05, 0.0, 0.0205], [0.0, 0.0, 0.0203], [0.05, 0.0, 0.0201]]
    file = _path_file(dataset, "tube", "top", points=points)
    out = tmp_path / "top.parquet"
    code, err = _annotate(dataset, file, out, capsys)
    assert code == 0, err
    columns = ["eta_px", "eta_pz"]
    table, meta = read_table_with_meta(out, TableKind.PATH, PathMeta.from_json, columns)
    assert "3 picked points snapped to the surface" in err
    # each point's height above the faceted tube, not its distance to a vertex
    np.testing.assert_allclose(meta.snap_distances, [5e-4, 3e-4, 1e-4], atol=2e-5)
    np.testing.assert_allclose(table["eta_pz"], 0.02, atol=2e-4)
    assert table["eta_px"].iloc[0] < -0.04 and table["eta_px"].iloc[-1] > 0.04


def test_a_point_far_from_the_object_is_refused_naming_it(
    dataset: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    points = [[-0.05, 0.0, 0.02], [0.0, 0.0, 0.2]]  # the second is 18 cm above the tube
    file = _path_file(dataset, "tube", "off", points=points)
    out = tmp_path / "off.parquet"
    code, err = _annotate(dataset, file, out, capsys)
    assert code == 1 and not out.exists()
    assert str(file) in err and "point 1 [0.0, 0.0, 0.2] is 180.00 mm from the surface" in err
