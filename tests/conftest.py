"""Fixtures shared by the test suite."""

from __future__ import annotations

import fcntl
import os
import pickle
from collections import Counter
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

import pandas as pd
import pytest

from prosip.dataset.features import trial_features
from prosip.dataset.filtering import FilterConfig, filter_trajectory
from prosip.dataset.projection import ProjectionConfig, project
from prosip.dataset.segmentation import SegmentationConfig, segment
from prosip.dataset.transform import tool_in_object
from prosip.geometry.curvature import Curvature, SurfaceConfig, principal_curvatures
from prosip.geometry.mesh import Mesh
from prosip.synth.demonstrator import DemoConfig, Lab
from prosip.synth.world import TRAINING_OBJECT, World, build_world
from tests.chain import Chain, build_chain
from tests.viz.vulkan import install_vulkan
from tests.workflow_runs import small_demo_run

PROJECT_ROOT = Path(__file__).resolve().parents[1]
T = TypeVar("T")


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Spread the suite over workers (``make test``: ``--dist loadgroup``, one worker more
    than the cores) a module at a time, so that a module's fixtures are built once, in an
    order that keeps the cores busy while the small demo world's run (``demo_run``) is made:
    first the slow modules that need no demo_run before their end (the Slurm run, mostly
    waiting for the cluster; the fresh runs set against demo_run), then the slow module that
    builds demo_run (the one that asks for it soonest), then half of the quick modules, then
    the other modules that need demo_run (by then made), then the rest."""
    slow = Counter(item.path for item in items if item.get_closest_marker("slow"))
    tests_before_use: dict[Path, int] = {}  # per module that asks for demo_run
    position: Counter[Path] = Counter()
    for item in items:
        item.add_marker(pytest.mark.xdist_group(item.nodeid.split("::")[0]))
        if "demo_run" in item.fixturenames:
            tests_before_use.setdefault(item.path, position[item.path])
        position[item.path] += 1
    users = set(tests_before_use)
    modules = list(dict.fromkeys(item.path for item in items))
    waiting = [m for m in modules if m in slow and m not in users]
    builders = sorted((m for m in modules if m in slow and m in users), key=tests_before_use.get)
    later = [m for m in modules if m in users and m not in builders[:1]]
    quick = [m for m in modules if m not in slow and m not in users]
    half = len(quick) // 2
    order = [*waiting, *builders[:1], *quick[:half], *later, *quick[half:]]
    rank = {module: k for k, module in enumerate(dict.fromkeys(order))}
    items.sort(key=lambda item: rank[item.path])


def built_once(factory: pytest.TempPathFactory, name: str, build: Callable[[Path], T]) -> T:
    """``build(folder)`` once for the whole session, by whichever pytest worker asks first
    (``make test`` runs one a core, each its own process): the others wait for it, then read
    its pickled result; ``folder`` is the session's ``<name>/``, shared by the workers."""
    base = factory.getbasetemp()
    root = base.parent if "PYTEST_XDIST_WORKER" in os.environ else base
    made = root / f"{name}.pickle"
    with (root / f"{name}.lock").open("w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if made.exists():
            result: T = pickle.loads(made.read_bytes())
            return result
        folder = root / name
        folder.mkdir()
        result = build(folder)
        made.with_suffix(".partial").write_bytes(pickle.dumps(result))
        made.with_suffix(".partial").replace(made)
        return result


@pytest.fixture(scope="session")
def realdata() -> Path:
    """The shared folder of real third-party files, ``../shared/realdata`` from the project root.

    Tests that need it are skipped when it is absent, so that a fresh clone still passes.
    """
    folder = PROJECT_ROOT.parent / "shared" / "realdata"
    if not folder.is_dir():
        pytest.skip(f"real data folder {folder} (../shared/realdata beside the project) is absent")
    return folder


@pytest.fixture(scope="session")
def demo_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A project copy in which the small demo world went through the workflow on two cores,
    once per session (the slow tests: end to end, resumed, through Slurm, the benchmarks);
    with a Vulkan driver installed first where it can be, for the paths' pictures."""
    install_vulkan()
    return built_once(tmp_path_factory, "demo_run", small_demo_run)


@pytest.fixture(scope="session")
def small_world(tmp_path_factory: pytest.TempPathFactory) -> World:
    """The demo world with one trial per series (seeded), built once per test session."""
    return built_once(
        tmp_path_factory, "small_world", lambda _: build_world(DemoConfig(trials=(1, 1, 1, 1)), 3)
    )


def recording_features(
    table: pd.DataFrame, lab: Lab, rate_hz: float, mesh: Mesh, curvature: Curvature
) -> pd.DataFrame:
    """The features table of one recording (a tracking-frame pose table at ``rate_hz`` [Hz])
    on ``mesh``, through every dataset stage with the default settings."""
    config = FilterConfig()
    filtered = filter_trajectory(table, rate_hz, config)
    tool = tool_in_object(filtered, lab.T_object_tracking, lab.T_body_tool)
    segmented = segment(tool, mesh, config.target_rate_hz, SegmentationConfig())
    projected = project(segmented, mesh, ProjectionConfig())
    return trial_features(projected, mesh, curvature, lab.half_width)


def dataset_of(world: World, raw: dict[tuple[str, str], pd.DataFrame]) -> pd.DataFrame:
    """The features table of recordings of ``world`` (tracking-frame pose tables at 240 Hz,
    keyed by series and trial), through every dataset stage with the default settings."""
    mesh = Mesh(*world.objects[TRAINING_OBJECT])
    curvature = principal_curvatures(mesh, SurfaceConfig(), 0.5 * world.lab.sponge_size[1])
    tables = [
        recording_features(table, world.lab, world.rate_hz, mesh, curvature).assign(
            series=series, trial=trial
        )
        for (series, trial), table in raw.items()
    ]
    return pd.concat(tables, ignore_index=True)


@pytest.fixture(scope="session")
def small_reference(small_world: World, tmp_path_factory: pytest.TempPathFactory) -> pd.DataFrame:
    """The features table of the small world's noise-free recordings, made once per session."""
    truth = {(d.series, d.trial): d.truth for d in small_world.demos}
    return built_once(tmp_path_factory, "small_reference", lambda _: dataset_of(small_world, truth))


@pytest.fixture(scope="session")
def chain(tmp_path_factory: pytest.TempPathFactory) -> Chain:
    """A small valid chain of every verb's inputs and outputs (tests/chain.py), built once per
    session."""
    return built_once(tmp_path_factory, "chain", build_chain)
