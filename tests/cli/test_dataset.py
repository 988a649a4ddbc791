"""The command line: bad input ends with a clear message naming the file, a non-zero exit and
no output file; good input writes its table."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from prosip.cli import main
from prosip.io.tables import read_table_with_meta, write_table
from prosip.io.tracking.motive import format_motive_csv
from prosip.tables.metadata import TrackedBody, TrialMeta
from prosip.tables.schemas import TableKind
from tests.stored_meta import StoredMeta

EXPORTED = TrialMeta(100.0, TrackedBody("sponge", "take.csv"))
"""The metadata of a pose table read from an export at 100 Hz."""


def _export(tmp_path: Path, n: int = 50) -> tuple[Path, list[str]]:
    """A small valid Motive export of a still rigid body ``sponge``, and its lines."""
    poses = pd.DataFrame(
        {
            "t": np.arange(n) / 100.0,
            "px": 0.1,
            "py": 0.2,
            "pz": 0.3,
            "qw": 1.0,
            "qx": 0.0,
            "qy": 0.0,
            "qz": 0.0,
        }
    )
    text = format_motive_csv(poses, rigid_body="sponge", rate_hz=100.0)
    path = tmp_path / "take.csv"
    path.write_text(text, encoding="utf-8", newline="")
    return path, text.split("\r\n")


def _rewrite(path: Path, lines: list[str]) -> Path:
    path.write_text("\r\n".join(lines), encoding="utf-8", newline="")
    return path


def _run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    code = main(argv)
    return code, capsys.readouterr().err


def test_read_tracking_writes_a_pose_table_with_the_rate(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path, _ = _export(tmp_path)
    out = tmp_path / "raw.parquet"
    code, _ = _run(["read-tracking", str(path), "--out", str(out)], capsys)
    table, meta = read_table_with_meta(out, TableKind.RAW, TrialMeta.from_json)
    assert code == 0
    assert meta == TrialMeta(100.0, TrackedBody("sponge", str(path)))
    assert len(table) == 50 and table["valid"].all()


def _backwards_time(lines: list[str]) -> list[str]:
    cells = lines[20].split(",")
    cells[1] = "0.000000"
    return [*lines[:20], ",".join(cells), *lines[21:]]


def _all_occluded(lines: list[str]) -> list[str]:
    return lines[:7] + [
        ",".join(line.split(",")[:2] + [""] * (len(line.split(",")) - 2))
        for line in lines[7:]
        if line
    ]


@pytest.mark.parametrize(
    ("mutate", "needle"),
    [
        (lambda lines: ["t,x,y", *lines[8:]], "header"),
        (_backwards_time, "row 21"),
        (_all_occluded, "occluded"),
    ],
    ids=["not-motive", "non-monotonic-time", "all-occluded"],
)
def test_read_tracking_refuses_bad_exports_naming_the_file_and_writes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], mutate, needle: str
) -> None:
    path, lines = _export(tmp_path)
    _rewrite(path, mutate(lines))
    out = tmp_path / "raw.parquet"
    code, err = _run(["read-tracking", str(path), "--out", str(out)], capsys)
    assert code == 1
    assert str(path) in err and needle in err
    assert not out.exists()
    assert list(tmp_path.iterdir()) == [path]


def test_read_tracking_refuses_an_unknown_rigid_body_listing_the_known_ones(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path, _ = _export(tmp_path)
    code, err = _run(
        ["read-tracking", str(path), "--out", str(tmp_path / "o.parquet"), "--rigid-body", "mop"],
        capsys,
    )
    assert code == 1 and "mop" in err and "sponge" in err


@pytest.mark.parametrize(
    ("changes", "fault"),
    [
        ({"rate_hz": None}, "its prosip metadata lacks the key 'rate_hz'"),
        ({"rate_hz": "fast"}, "its prosip metadata 'rate_hz' is 'fast'; it must be a number"),
        ({"rate_hz": True}, "its prosip metadata 'rate_hz' is True; it must be a number"),
        ({"source": None}, "its prosip metadata lacks the key 'source'"),
    ],
    ids=["no_rate", "rate_as_text", "rate_as_flag", "export_without_source"],
)
def test_filter_refuses_a_raw_table_whose_metadata_lacks_or_mistypes_a_key(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], changes: dict[str, object], fault: str
) -> None:
    path, _ = _export(tmp_path)
    raw = tmp_path / "raw.parquet"
    assert _run(["read-tracking", str(path), "--out", str(raw)], capsys)[0] == 0
    table, meta = read_table_with_meta(raw, TableKind.RAW, StoredMeta.from_json)
    write_table(table, raw, meta.edited(**changes), kind=TableKind.RAW)
    out = tmp_path / "filtered.parquet"
    code, err = _run(["filter", str(raw), "--out", str(out)], capsys)
    assert code == 1 and err.strip() == f"prosip filter: error: {raw}: {fault}"
    assert not out.exists()


def test_filter_refuses_a_table_with_missing_columns(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    table = tmp_path / "raw.parquet"
    write_table(pd.DataFrame({"t": [0.0, 0.01], "px": [0.0, 0.0]}), table, EXPORTED)
    out = tmp_path / "filtered.parquet"
    code, err = _run(["filter", str(table), "--out", str(out)], capsys)
    assert code == 1 and str(table) in err and "py" in err
    assert not out.exists()


@pytest.mark.parametrize(
    ("vertices", "faces", "needle"),
    [
        (np.zeros((3, 3)), np.zeros((0, 3), dtype=int), "no faces"),
        (np.array([[0, 0, 0], [1, 0, 0], [0, np.nan, 0]]), np.array([[0, 1, 2]]), "vertex 2"),
    ],
    ids=["no-faces", "non-finite-vertex"],
)
def test_stages_refuse_a_broken_mesh_naming_it(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    vertices: np.ndarray,
    faces: np.ndarray,
    needle: str,
) -> None:
    mesh = tmp_path / "broken.ply"
    header = [
        "ply",
        "format ascii 1.0",
        f"element vertex {len(vertices)}",
        *(f"property float {a}" for a in "xyz"),
    ]
    header += [f"element face {len(faces)}", "property list uchar int vertex_indices", "end_header"]
    body = [" ".join(map(str, v)) for v in vertices] + [f"3 {a} {b} {c}" for a, b, c in faces]
    mesh.write_text("\n".join(header + body) + "\n")
    table = tmp_path / "tool.parquet"
    columns = {c: [0.0] for c in ("tool_px", "tool_py", "tool_pz", "tool_qx", "tool_qy", "tool_qz")}
    write_table(
        pd.DataFrame({"part": [0], "t": [0.0], "tool_qw": [1.0], **columns}),
        table,
        EXPORTED,
    )
    (tmp_path / "dataset.yaml").write_text(
        yaml.safe_dump(
            {
                "name": "lab",
                "tool": {"sponge_size": [0.09, 0.06, 0.03]},
                "objects": {"broken": "broken.ply"},
            }
        )
    )
    out = tmp_path / "segmented.parquet"
    where = ["--dataset", str(tmp_path), "--object", "broken"]
    code, err = _run(["segment", str(table), *where, "--out", str(out)], capsys)
    assert code == 1 and str(mesh) in err and needle in err
    assert not out.exists()


@pytest.mark.parametrize(
    ("settings", "message"),
    [
        ('{"filter": {"cutof_hz": 3}}', "filter.cutof_hz is not a setting; valid: max_gap_s"),
        ('{"filter": {"cutoff_hz": "high"}}', "filter.cutoff_hz is 'high'; it must be a number"),
        ('{"filter": {"order": 2.5}}', "filter.order is 2.5; it must be an integer"),
        ('{"filter": {"cutoff_hz": NaN}}', "filter.cutoff_hz is nan; it must be finite"),
        ('{"filter": {"cutoff_hz": -1}}', "filter.cutoff_hz is -1.0; it must be > 0"),
        ('{"filter": {"cutoff_hz": 150}}', "filter.cutoff_hz is 150.0 Hz; it must lie below"),
        ('{"filter": []}', "filter is []; it must be a mapping of settings"),
        (
            '{"projection": {}}',
            "section 'projection', which this verb does not take (it takes filter)",
        ),
        ('{"filter": {', "--settings: is not valid JSON"),
        ("[1, 2]", "--settings: must be a JSON object of sections"),
    ],
)
def test_bad_settings_are_refused_in_one_line_naming_the_key(
    settings: str, message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    table = tmp_path / "raw.parquet"
    write_table(pd.DataFrame({"t": [0.0]}), table, EXPORTED)
    out = tmp_path / "f.parquet"
    code, err = _run(["filter", str(table), "--out", str(out), "--settings", settings], capsys)
    assert code == 1 and message in err and len(err.strip().splitlines()) == 1
    assert not out.exists()
