"""The README's own-data commands, run as a user would in the small demo world's project
(``demo_run``): a user's mesh in millimetres, placed, cleaned with the demo world's models; a
copy of it out of reach fails alone."""

from __future__ import annotations

import html
import subprocess
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pytest
import yaml

from prosip.io.mesh import write_mesh
from prosip.io.viewer import vulkan_drivers
from prosip.project.pathfile import format_path_spec
from prosip.synth.sink import SinkSpec, make_sink, sink_profile, sink_surface_point
from tests.workflow_runs import ROOT, run_env


def _readme_command(start: str) -> str:
    """The README's command line that starts with ``start``."""
    lines = [line.strip() for line in (ROOT / "README.md").read_text().splitlines()]
    found = [line for line in lines if line.startswith(start)]
    assert found, f"the README has no command starting {start!r}"
    return found[0]


def _shell(command: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        command, shell=True, cwd=cwd, env=run_env(), capture_output=True, text=True, check=False
    )


def _own_dataset(root: Path) -> None:
    """data/mylab: one sink as an OBJ in millimetres, no demonstrations, a path by points."""
    spec = SinkSpec(
        a=0.2,
        b=0.15,
        B=0.225,
        D=0.13,
        z_top=0.18,
        r_in=0.012,
        R_edge=0.018,
        n_theta=160,
        fine_spacing=0.003,
        coarse_spacing=0.01,
    )
    vertices, faces = make_sink(spec)
    write_mesh(root / "objects/basin.obj", vertices * 1000.0, faces)
    start, end = sink_profile(spec).parts["front_edge"]
    theta = np.deg2rad([260.0, 270.0, 280.0])
    points = sink_surface_point(spec, theta, np.full(3, start + 0.35 * (end - start)))
    path = root / "paths/basin/front.yaml"
    path.parent.mkdir(parents=True)
    path.write_text(format_path_spec("front_edge_ltr", points=(points * 1000.0).round(3)))
    description = {
        "name": "mylab",
        "tool": {"sponge_size": [0.09, 0.06, 0.03]},
        "objects": {"basin": {"file": "objects/basin.obj", "units": "mm"}},
    }
    (root / "dataset.yaml").write_text(yaml.safe_dump(description, sort_keys=False))


def _far_copy(root: Path, description: dict[str, Any]) -> None:
    """A second basin 3 m further along R's x, out of the robot's reach, with the same path."""
    description["objects"]["far"] = description["objects"]["basin"]
    placed = description["robot"]["objects"]
    pose = placed["basin"]
    placed["far"] = {**pose, "position": [pose["position"][0] + 3.0, *pose["position"][1:]]}
    (root / "paths/far").mkdir()
    (root / "paths/far/front.yaml").write_text((root / "paths/basin/front.yaml").read_text())


@pytest.mark.slow
def test_the_readmes_own_data_commands_clean_a_users_object_with_the_demo_models(
    demo_run: Path,
) -> None:
    mylab = demo_run / "data/mylab"
    _own_dataset(mylab)
    placed = _shell(_readme_command("prosip place --dataset data/mylab --object"), demo_run)
    assert placed.returncode == 0, placed.stderr
    assert "reaches every point" in placed.stderr
    description = yaml.safe_load((mylab / "dataset.yaml").read_text())
    description |= yaml.safe_load(placed.stdout)  # the README: add it to dataset.yaml
    _far_copy(mylab, description)
    (mylab / "dataset.yaml").write_text(yaml.safe_dump(description, sort_keys=False))
    run = _shell(
        _readme_command("snakemake --cores all --config dataset=data/mylab models="), demo_run
    )
    assert run.returncode == 0, run.stderr[-3000:]
    results = demo_run / "results/mylab"
    motion = pd.read_parquet(results / "motions/basin/front.parquet")
    assert len(motion) > 10 and not motion["extrapolated"].all()
    assert (results / "trajectories/basin/front.parquet").is_file()
    validation = pd.read_csv(results / "report/validation.csv", keep_default_na=False)
    assert list(zip(validation["object"], validation["path"], strict=True)) == [
        ("basin", "front"),
        ("far", "front"),
    ]
    assert float(validation["contact_fraction"].iloc[0]) > 0.5
    # the path out of reach fails alone: the others' results and the page name it
    failure = validation["failure"].iloc[1]
    assert failure.startswith("prosip plan: error: ") and "reach" in failure, failure
    page = (results / "report/index.html").read_text()
    assert "far / front" in page and html.escape(failure) in page
    assert not (results / "recordings/far/front.rrd").exists()
    if vulkan_drivers():  # the picture of the path that worked, on the page
        assert (results / "recordings/basin/front.png").stat().st_size > 10_000
        assert page.count("data:image/png;base64,") >= 1
    # the share of the path outside the training range, where users look: the table, the
    # report page and the console at the end of the run
    fraction = float(validation["out_of_range"].iloc[0])
    outside = f"basin/front: {fraction:.0%} outside the training range"
    assert outside in run.stdout + run.stderr, run.stdout[-2000:]
    assert "<th>out_of_range</th>" in (results / "report/index.html").read_text()
    assert not (demo_run / "results/mylab/dataset").exists()  # nothing was trained on mylab
