"""``prosip snapshot``: a path recording rendered by the real Rerun viewer, headless, at three
fractions of its ``t`` timeline. The close-up's camera frames the annotated path (magenta):
in every PNG the path's pixels lie in the middle of the view. Refusals of bad arguments need no
viewer."""

from __future__ import annotations

import dataclasses
import re
import time
from pathlib import Path

import numpy as np
import pytest
from numpy.typing import NDArray
from PIL import Image

from prosip.cli import main
from prosip.io import viewer
from prosip.io.recording import write_recording
from prosip.viz.colours import ANNOTATED_PATH
from prosip.viz.recording_path import PathRecording, path_blueprint, record_path
from tests.viz.examples import path_recording
from tests.viz.vulkan import vulkan_or_skip

FRACTIONS = ("0.25", "0.5", "0.75")
MIDDLE = 0.6  # the central part of the image, of its width and height
TOLERANCE = 60  # how far from pure magenta a pixel of the path may be, per channel
INSIDE = 350  # the least magenta pixels in the middle (measured: 730 to 990 at 1025 x 442)
OUTSIDE = 50  # the most outside it (measured: 0)


def _across(recording: PathRecording) -> PathRecording:
    """The recording of a 0.2 m stroke along y in R (the object turned 90 degrees about z),
    across the view of a camera on the robot's side (-x), the simulated pad following it."""
    T = np.array(recording.T_robot_object, dtype=np.float64)
    T[:3, :3] = [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    motion = recording.motion.copy()
    motion[["eta_px", "tool_px"]] *= 2.0
    run = recording.run.copy()
    run["pad_px"], run["pad_py"], run["pad_pz"] = 0.55, np.linspace(-0.1, 0.1, len(run)), 0.1
    return dataclasses.replace(recording, T_robot_object=T, motion=motion, run=run)


@pytest.fixture(scope="module")
def recording(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = _across(path_recording(40, 300))
    return write_recording(
        tmp_path_factory.mktemp("snapshot") / "stroke.rrd",
        "lab/plate/stroke",
        "lab: plate / stroke",
        path_blueprint(path),
        lambda stream: record_path(stream, path),
    )


@pytest.fixture(scope="module")
def snapshots(recording: Path, tmp_path_factory: pytest.TempPathFactory) -> list[Path]:
    vulkan_or_skip()
    folder = tmp_path_factory.mktemp("png")
    outs = [folder / f"at_{f}.png" for f in FRACTIONS]
    start = time.perf_counter()
    code = main(["snapshot", str(recording), "--at", *FRACTIONS, "--out", *map(str, outs)])
    print(f"snapshot: {time.perf_counter() - start:.1f} s for {len(outs)} PNGs")
    assert code == 0
    return outs


def _pixels(png: Path) -> NDArray[np.int64]:
    return np.asarray(Image.open(png).convert("RGB"), dtype=np.int64)


def _magenta(rgb: NDArray[np.int64]) -> NDArray[np.bool_]:
    """(h, w) the pixels within TOLERANCE of the annotated path's colour in every channel."""
    return np.all(np.abs(rgb - np.array(ANNOTATED_PATH[:3])) <= TOLERANCE, axis=2)


def _middle(shape: tuple[int, ...]) -> NDArray[np.bool_]:
    h, w = shape[:2]
    mask = np.zeros((h, w), dtype=bool)
    dh, dw = round(h * (1 - MIDDLE) / 2), round(w * (1 - MIDDLE) / 2)
    mask[dh : h - dh, dw : w - dw] = True
    return mask


def test_every_snapshot_is_a_picture_not_one_colour(snapshots: list[Path]) -> None:
    for png in snapshots:
        rgb = _pixels(png)
        assert rgb.shape[0] > 200 and rgb.shape[1] > 400
        packed = (rgb[..., 0] << 16) | (rgb[..., 1] << 8) | rgb[..., 2]
        assert len(np.unique(packed)) > 100
        assert rgb.std() > 20


def test_the_close_up_shows_the_annotated_path_in_the_middle(snapshots: list[Path]) -> None:
    for png in snapshots:
        rgb = _pixels(png)
        magenta, middle = _magenta(rgb), _middle(rgb.shape)
        print(f"{png.name}: {magenta[middle].sum()} magenta pixels inside, "
              f"{magenta[~middle].sum()} outside")  # fmt: skip
        assert magenta[middle].sum() >= INSIDE
        assert magenta[~middle].sum() <= OUTSIDE


def test_the_snapshots_follow_the_time_cursor(snapshots: list[Path]) -> None:
    # the sponges move along the path: the first and last pictures differ
    first, last = _pixels(snapshots[0]), _pixels(snapshots[-1])
    assert first.shape == last.shape
    assert np.mean(np.any(first != last, axis=2)) > 0.005


def _refusal(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    """The one line ``prosip snapshot`` refused ``argv`` with (exit status 1)."""
    code = main(["snapshot", *argv])
    lines = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert code == 1, lines
    assert "Traceback" not in "\n".join(lines) and "internal error" not in lines[-1]
    return lines[-1]


@pytest.mark.parametrize(
    ("at", "fault"),
    [
        (["1.5"], r"--at \[0\] is '1\.5': give fractions of the timeline"),
        (["0.5", "nan"], r"--at \[1\] is 'nan'"),
        (["-0.1"], r"--at \[0\] is '-0\.1'"),
        (["half"], r"--at \[0\] is 'half'"),
        (["0.2", "0.4"], r"--at gives 2 fractions and --out 1 files"),
    ],
)
def test_fractions_outside_zero_to_one_or_one_png_short_are_refused(
    at: list[str], fault: str, recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "a.png"
    line = _refusal([str(recording), "--at", *at, "--out", str(out)], capsys)
    assert line.startswith("prosip snapshot: error: ") and re.search(fault, line), line
    assert not out.exists() and not list(tmp_path.iterdir())


def test_a_file_that_is_not_a_recording_is_refused_naming_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    table = tmp_path / "motion.parquet"
    table.write_bytes(b"PAR1 not a recording")
    line = _refusal([str(table), "--at", "0.5", "--out", str(tmp_path / "a.png")], capsys)
    assert line == (
        f"prosip snapshot: error: {table}: is not a Rerun recording: it starts with "
        "b'PAR1', not b'RRF2'"
    )
    missing = _refusal(
        [str(tmp_path / "no.rrd"), "--at", "0", "--out", str(tmp_path / "b.png")], capsys
    )
    assert missing.endswith("no.rrd: does not exist: give a recording (.rrd)")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["motion.parquet"]


def test_an_output_naming_the_recording_or_another_output_is_refused(
    recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    before = recording.read_bytes()
    line = _refusal([str(recording), "--at", "0.5", "--out", str(recording)], capsys)
    assert "--out [0] names the file given as recording" in line
    assert recording.read_bytes() == before
    twice = str(tmp_path / "a.png")
    line = _refusal([str(recording), "--at", "0.2", "0.4", "--out", twice, twice], capsys)
    assert "--out [1] and --out [0] name the same output" in line
    line = _refusal([str(recording), "--at", "0.2", "--out", str(tmp_path / "a.jpg")], capsys)
    assert "--out [0] is not a .png file" in line


def test_without_a_vulkan_driver_the_snapshot_is_refused_saying_what_to_install(
    recording: Path,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr(viewer, "VULKAN_DRIVER_FOLDERS", (str(tmp_path / "icd.d"),))
    monkeypatch.delenv("VK_ICD_FILENAMES", raising=False)
    monkeypatch.delenv("VK_DRIVER_FILES", raising=False)
    out = tmp_path / "a.png"
    line = _refusal([str(recording), "--at", "0.5", "--out", str(out)], capsys)
    assert line.startswith(f"prosip snapshot: error: {recording}: cannot be rendered here")
    assert "install mesa-vulkan-drivers" in line
    assert list(tmp_path.iterdir()) == []


def test_a_view_the_recording_does_not_have_is_refused_listing_its_views(
    snapshots: list[Path], recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "a.png"
    line = _refusal([str(recording), "--at", "0.5", "--out", str(out), "--view", "nope"], capsys)
    assert f"{recording}: has no view 'nope'; its views are: " in line
    assert "'robot and object'" in line
    assert list(tmp_path.iterdir()) == []
