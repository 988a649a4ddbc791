"""Provenance: the same inputs give the same record wherever they are, the settings hash is
the SHA-256 of their canonical JSON, and settings and sources accumulate down the chain."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

from prosip import __version__
from prosip.dataset.filtering import FilterConfig
from prosip.geometry.curvature import Curvature
from prosip.io.checkout import head_commit
from prosip.io.csv_tables import write_csv_table
from prosip.io.curvature import write_curvature
from prosip.io.jsonfile import write_json
from prosip.io.provenance import file_record, make_provenance, read_provenance, recorded_path
from prosip.io.sidecar import sidecar_path
from prosip.io.tables import write_table
from prosip.tables.metadata import TrackedBody, TrialMeta
from prosip.tables.provenance import PROVENANCE_KEY, FileRecord
from prosip.tables.schemas import TableKind

TABLE = pd.DataFrame({"t": [0.0, 0.5], "x": [1.0, 2.0]})


def _stage(inputs: list[str], out: str, settings: dict[str, object] | None = None) -> None:
    made = make_provenance("stage", settings, inputs, {"series": "ltr"})
    write_table(TABLE, out, TrialMeta(100.0, TrackedBody("body", "export.csv")), provenance=made)


def _chain_in(folder: Path, monkeypatch: pytest.MonkeyPatch) -> bytes:
    """An export -> a table -> a table with a description, in ``folder``; the last's bytes."""
    monkeypatch.chdir(folder)
    Path("export.csv").write_text("t,x\n0,1\n")
    Path("dataset.yaml").write_text("name: lab\n")
    _stage(["export.csv"], "first.parquet", {"filter": FilterConfig()})
    _stage(["first.parquet", "dataset.yaml"], "second.parquet", {"projection": {"window": 5}})
    return Path("second.parquet").read_bytes()


def test_the_same_chain_in_two_folders_writes_the_same_bytes(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    (tmp_path / "a").mkdir(), (tmp_path / "b").mkdir()
    assert _chain_in(tmp_path / "a", monkeypatch) == _chain_in(tmp_path / "b", monkeypatch)


def test_settings_and_sources_accumulate_down_the_chain(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    _chain_in(tmp_path, monkeypatch)
    made = read_provenance("second.parquet")
    assert made is not None
    assert (made.stage, made.prosip_version, dict(made.arguments)) == (
        "stage", __version__, {"series": "ltr"}
    )  # fmt: skip
    assert set(made.settings) == {"filter", "projection"}
    assert made.settings["filter"]["cutoff_hz"] == FilterConfig().cutoff_hz
    assert [f.path for f in made.inputs] == ["first.parquet", "dataset.yaml"]
    export = Path("export.csv").read_bytes()
    assert made.sources[1] == FileRecord(
        "export.csv", len(export), hashlib.sha256(export).hexdigest()
    )
    assert [f.path for f in made.sources] == ["dataset.yaml", "export.csv"]


def test_the_settings_hash_is_the_sha256_of_their_canonical_json(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    _chain_in(tmp_path, monkeypatch)
    made = read_provenance("second.parquet")
    assert made is not None
    canonical = json.dumps(made.settings, sort_keys=True, separators=(",", ":"))
    assert made.settings_sha256 == hashlib.sha256(canonical.encode()).hexdigest()


def test_a_section_the_inputs_were_made_with_in_two_ways_records_both(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    Path("export.csv").write_text("t\n0\n")
    _stage(["export.csv"], "a.parquet", {"filter": {"cutoff_hz": 5.0}})
    _stage(["export.csv"], "b.parquet", {"filter": {"cutoff_hz": 8.0}})
    merged = make_provenance("dataset", None, ["b.parquet", "a.parquet"])
    assert merged.settings == {"filter": [{"cutoff_hz": 5.0}, {"cutoff_hz": 8.0}]}
    assert [f.path for f in merged.sources] == ["export.csv"]


def test_a_path_is_recorded_as_given_relative_to_the_working_folder_or_by_name(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    assert recorded_path("results/demo/x.parquet") == "results/demo/x.parquet"
    assert recorded_path(tmp_path / "data" / "a.csv") == "data/a.csv"
    assert recorded_path(Path("/elsewhere/lab/a.csv")) == "a.csv"


def test_a_rewritten_input_is_hashed_again(tmp_path: Path) -> None:
    path = tmp_path / "export.csv"
    path.write_text("t\n0\n")
    first = file_record(path)
    path.write_text("t\n0\n1\n")
    assert file_record(path).sha256 == hashlib.sha256(b"t\n0\n1\n").hexdigest() != first.sha256


def test_a_table_without_provenance_has_none(tmp_path: Path) -> None:
    TABLE.to_parquet(tmp_path / "mine.parquet")
    assert read_provenance(tmp_path / "mine.parquet") is None
    assert read_provenance(tmp_path / "export.csv") is None


def test_every_format_stores_the_provenance_under_the_one_key_and_reads_it_back(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    Path("export.csv").write_text("t\n0\n")
    made = make_provenance("stage", {"filter": {"cutoff_hz": 5.0}}, ["export.csv"])
    write_table(TABLE, "table.parquet", provenance=made)
    write_json("record.json", {"duration_s": 1.0}, provenance=made)
    summary = pd.DataFrame({"method": ["prosip"], "series": ["ltr"], "n_trials": [3]})
    write_csv_table(summary, "summary.csv", TableKind.MODEL_SUMMARY, made, "%.6g")
    flat = np.zeros(3)
    curvature = Curvature(flat, flat, np.eye(3), np.eye(3))
    write_curvature("surface.npz", curvature, provenance=made)
    stored = made.to_json()
    metadata = pq.read_schema("table.parquet").metadata
    assert PROVENANCE_KEY == "prosip.provenance"
    assert json.loads(metadata[PROVENANCE_KEY.encode()]) == stored
    assert json.loads(Path("record.json").read_text())[PROVENANCE_KEY] == stored
    assert json.loads(sidecar_path("summary.csv").read_text())[PROVENANCE_KEY] == stored
    with np.load("surface.npz") as archive:
        assert json.loads(str(archive[PROVENANCE_KEY])) == stored
    for name in ("table.parquet", "record.json", "summary.csv", "surface.npz"):
        assert read_provenance(name) == made, name


SHA = "0123456789abcdef0123456789abcdef01234567"


def test_the_commit_is_read_from_a_checkout_a_worktree_or_packed_refs(tmp_path: Path) -> None:
    assert head_commit(tmp_path / ".git") is None  # no checkout
    git = tmp_path / "repo" / ".git"
    (git / "refs" / "heads").mkdir(parents=True)
    (git / "HEAD").write_text("ref: refs/heads/main\n")
    (git / "refs" / "heads" / "main").write_text(SHA + "\n")
    assert head_commit(git) == SHA
    (git / "refs" / "heads" / "main").unlink()
    (git / "packed-refs").write_text(f"# pack-refs with: peeled\n{SHA} refs/heads/main\n")
    assert head_commit(git) == SHA
    worktree = git / "worktrees" / "h"
    worktree.mkdir(parents=True)
    (worktree / "HEAD").write_text("ref: refs/heads/main\n")
    (worktree / "commondir").write_text("../..\n")
    (tmp_path / "h").mkdir()
    (tmp_path / "h" / ".git").write_text(f"gitdir: {worktree}\n")
    assert head_commit(tmp_path / "h" / ".git") == SHA
