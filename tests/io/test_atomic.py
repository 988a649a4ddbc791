"""Outputs kept apart from a verb's inputs and from each other, folders and sidecars replaced
only when prosip wrote them (prosip.io.atomic, prosip.io.sidecar)."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from prosip.errors import OutputError
from prosip.io.atomic import MANIFEST, atomic_folder, check_apart, check_replaceable
from prosip.io.csv_tables import write_csv_table
from prosip.io.provenance import make_provenance
from prosip.io.record import RecordFormat, write_record
from prosip.io.sidecar import sidecar_path
from prosip.tables.schemas import TableKind

FORMAT = RecordFormat("prosip test record", 1, "test record", ("a",))
SUMMARY = pd.DataFrame(
    {"method": ["prosip"], "series": ["ltr"], "n_trials": [3], "n_points": [300],
     "log_lik": [12.5], "rmse_xi": [0.001], "rmse_d": [0.0005], "rmse_q": [0.01]}
)  # fmt: skip
MADE = make_provenance("report-model-evaluation")


@pytest.fixture
def table(tmp_path: Path) -> Path:
    file = tmp_path / "data" / "raw.parquet"
    file.parent.mkdir()
    file.write_bytes(b"raw")
    return file


def test_an_output_reached_through_a_symbolic_link_to_an_input_is_refused(
    table: Path, tmp_path: Path
) -> None:
    link = tmp_path / "link.parquet"
    link.symlink_to(table)
    with pytest.raises(OutputError, match=r"--out names the file given as input \(.*raw"):
        check_apart({"--out": link}, {"input": table})


def test_a_folder_output_replaced_whole_holding_an_input_is_refused_a_file_beside_it_not(
    table: Path,
) -> None:
    with pytest.raises(OutputError, match="--by-trial holds the file given as inputs"):
        check_apart({"--by-trial": table.parent}, {"inputs [0]": table}, folders={"--by-trial"})
    check_apart({"--out": table.parent / "features.parquet"}, {"--dataset": table.parent})


def test_outputs_that_coincide_or_nest_are_refused(tmp_path: Path) -> None:
    out = tmp_path / "results"
    with pytest.raises(OutputError, match="--run-out and --out name the same output"):
        check_apart({"--out": out / "a.json", "--run-out": out / "x/../a.json"}, {})
    with pytest.raises(OutputError, match="--out and --by-trial name the same output"):
        check_apart({"--by-trial": out, "--out": out / "features.parquet"}, {}, {"--by-trial"})
    check_apart({"--out": out / "a.json", "--run-out": out / "a.parquet"}, {})


def test_a_replaced_folder_lists_its_files_and_is_replaced_again(tmp_path: Path) -> None:
    folder = tmp_path / "by_trial"
    for content in ("first", "second"):
        if folder.is_dir():  # what Snakemake leaves in a directory output
            (folder / ".snakemake_timestamp").touch()
        with atomic_folder(folder) as tmp:
            (tmp / "series=a").mkdir()
            (tmp / "series=a" / "part-0.parquet").write_text(content)
    assert (folder / "series=a" / "part-0.parquet").read_text() == "second"
    assert json.loads((folder / MANIFEST).read_text()) == {"files": ["series=a/part-0.parquet"]}


@pytest.mark.parametrize("manifest", [None, '{"files": ["part-0.parquet"]}', "not json"])
def test_a_folder_holding_a_file_prosip_did_not_write_is_not_replaced(
    tmp_path: Path, manifest: str | None
) -> None:
    folder = tmp_path / "by_trial"
    folder.mkdir()
    (folder / "part-0.parquet").write_text("ours")
    (folder / "notes.txt").write_text("a user's notes")
    if manifest is not None:
        (folder / MANIFEST).write_text(manifest)
    with (
        pytest.raises(OutputError, match=r"holds notes\.txt.*which prosip did not write"),
        atomic_folder(folder),
    ):
        pass
    assert (folder / "notes.txt").read_text() == "a user's notes"
    check_replaceable(tmp_path / "absent")  # nothing there: nothing to lose


@pytest.mark.parametrize(
    ("write", "key"),
    [
        (lambda path: write_record(path, FORMAT, {"a": np.zeros(2)}, {}), "format"),
        (lambda path: write_csv_table(SUMMARY, path, TableKind.MODEL_SUMMARY, MADE, "%.6g"),
         "prosip.schema"),
    ],
)  # fmt: skip
def test_a_sidecar_is_not_written_over_a_file_prosip_did_not_write(
    tmp_path: Path, write: Callable[[Path], object], key: str
) -> None:
    out = tmp_path / ("m.npz" if key == "format" else "summary.csv")
    theirs = sidecar_path(out)
    theirs.write_text('{"author": "someone else"}')
    with pytest.raises(OutputError, match=f"is not a sidecar prosip wrote .it has no '{key}'"):
        write(out)
    assert theirs.read_text() == '{"author": "someone else"}' and not out.exists()
    theirs.unlink()
    write(out)
    write(out)  # its own sidecar it replaces
    assert key in json.loads(theirs.read_text())
