"""``prosip info --verify``: the claims a file makes about itself are checked, not repeated.
Every file of the chain verifies; each tampering (a unit, a table kind, a value, a checksum, a
sidecar's columns, a model's arrays) is one line naming it, exit 1, and the file untouched."""

from __future__ import annotations

import hashlib
import json
import re
import shutil
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from prosip.cli import main
from prosip.io.arrow_schema import SCHEMA_KEY, UNIT
from prosip.io.record import read_record
from prosip.io.sidecar import sidecar_path
from prosip.model.record import SUBMODEL_FORMAT
from tests.bad_inputs.conftest import rewrite_submodel
from tests.chain import Chain, ok


def _verify(path: Path, capsys: pytest.CaptureFixture[str]) -> tuple[int, str, list[str]]:
    """Exit status, standard output and the lines of standard error of ``info --verify``."""
    code = main(["info", "--verify", str(path)])
    out, err = capsys.readouterr()
    return code, out, [line for line in err.splitlines() if line.strip()]


def _assert_mismatch(
    path: Path, capsys: pytest.CaptureFixture[str], mismatch: str, count: int = 1
) -> None:
    """``info --verify`` exits 1 with ``count`` mismatch lines, one matching ``mismatch``, a
    last line naming the file, and the file's bytes as they were."""
    before = hashlib.sha256(path.read_bytes()).hexdigest()
    code, _, lines = _verify(path, capsys)
    assert code == 1, lines
    found = [line for line in lines if line.startswith(f"{path}: mismatch: ")]
    assert len(found) == count, lines
    assert any(re.search(mismatch, line) for line in found), lines
    verb = "does" if count == 1 else "do"
    assert lines[-1] == f"prosip info: error: {path}: {count} of its claims {verb} not hold " \
        "(listed above)"  # fmt: skip
    assert hashlib.sha256(path.read_bytes()).hexdigest() == before


@pytest.fixture
def at_chain(chain: Chain, monkeypatch: pytest.MonkeyPatch) -> Chain:
    """The chain, with the working folder its provenance's paths are relative to."""
    monkeypatch.chdir(chain.data.parent)
    return chain


def test_every_kind_of_file_the_chain_writes_verifies(
    at_chain: Chain, capsys: pytest.CaptureFixture[str]
) -> None:
    files = [
        at_chain.features,
        at_chain.stage("raw"),
        at_chain.models[0],
        at_chain.path,
        at_chain.motion,
        at_chain.trajectory,
        at_chain.simulation,
        at_chain.simulation_run,
        at_chain.evaluation,
    ]
    for file in files:
        code, out, lines = _verify(file, capsys)
        assert code == 0 and not lines, (file, lines)
        verified = out.splitlines()[-1]
        assert re.fullmatch(r"verified: .*\b(\d+) of \1 checksums.*", verified), (file, out)
        assert "not verified" not in out


def test_plain_info_says_it_verified_nothing(
    at_chain: Chain, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["info", str(at_chain.features)]) == 0
    last = capsys.readouterr().out.splitlines()[-1]
    assert last == f"verified: nothing; these are the file's claims (prosip info --verify " \
        f"{at_chain.features})"  # fmt: skip


def _rewritten(source: Path, copy: Path, edit: Callable[[pa.Table], pa.Table]) -> Path:
    """``source`` written to ``copy`` after ``edit`` (of its data or its schema's metadata)."""
    pq.write_table(edit(pq.read_table(source)), copy)
    return copy


def _field_unit(table: pa.Table, name: str, unit: str) -> pa.Table:
    i = table.schema.get_field_index(name)
    field = table.schema.field(i)
    metadata = {**(field.metadata or {}), UNIT: unit.encode()}
    return table.cast(table.schema.set(i, field.with_metadata(metadata)))


def _kind(table: pa.Table, kind: str) -> pa.Table:
    record = json.loads(table.schema.metadata[SCHEMA_KEY])
    metadata = {**table.schema.metadata, SCHEMA_KEY: json.dumps({**record, "kind": kind}).encode()}
    return table.replace_schema_metadata(metadata)


def _scaled(table: pa.Table, name: str, factor: float) -> pa.Table:
    i = table.schema.get_field_index(name)
    values = pa.array(table.column(name).to_numpy() * factor)
    return table.set_column(i, table.schema.field(i), values)


TAMPERED: list[tuple[str, Callable[[pa.Table], pa.Table], str, int]] = [
    ("unit_of_d_z_in_mm", lambda t: _field_unit(t, "d_z", "mm"),
     r"column 'd_z' declares unit 'mm'; in the dataset table \(schema version 2\) its unit is 'm'",
     1),
    ("kind_of_another_table", lambda t: _kind(t, "trajectory"),
     r"lacks column 'q_3' of the trajectory table", 0),
    ("unknown_kind", lambda t: _kind(t, "sponge"), r"table kind 'sponge' is none of prosip's", 1),
    ("d_z_in_millimetres", lambda t: _scaled(t, "d_z", 1e3), r"column 'd_z'.*row", 1),
]  # fmt: skip


@pytest.mark.parametrize(
    ("edit", "mismatch", "count"), [v[1:] for v in TAMPERED], ids=[v[0] for v in TAMPERED]
)
def test_a_tampered_table_is_caught_in_one_line_a_mismatch(
    at_chain: Chain,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    edit: Callable[[pa.Table], pa.Table],
    mismatch: str,
    count: int,
) -> None:
    copy = _rewritten(at_chain.features, tmp_path / "features.parquet", edit)
    if count:
        _assert_mismatch(copy, capsys, mismatch, count)
    else:  # a table of another kind: a line for each column it lacks and each it should not have
        code, _, lines = _verify(copy, capsys)
        assert code == 1 and any(re.search(mismatch, line) for line in lines), lines
        assert len(lines) > 2


def test_an_input_changed_since_it_was_read_is_caught_naming_it(
    chain: Chain,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.chdir(tmp_path)
    shutil.copyfile(chain.export(), tmp_path / "take.csv")
    ok("read-tracking", "take.csv", "--out", "raw.parquet")
    assert _verify(tmp_path / "raw.parquet", capsys)[0] == 0
    with (tmp_path / "take.csv").open("ab") as stream:
        stream.write(b"\r\n")
    _assert_mismatch(
        tmp_path / "raw.parquet",
        capsys,
        r"take.csv: changed since it was read: \d+ bytes, sha256 [0-9a-f]{16}\.\.\. recorded",
    )
    # A named file that is gone is not verified, and said so.
    (tmp_path / "take.csv").unlink()
    code, out, _ = _verify(tmp_path / "raw.parquet", capsys)
    assert code == 0
    assert f"not verified: take.csv: not found from {tmp_path}; its checksum is not verified" in out


def _copied_pair(file: Path, folder: Path) -> Path:
    """``file`` and its sidecar copied into ``folder``; the copy of ``file``."""
    for each in (file, sidecar_path(file)):
        shutil.copyfile(each, folder / each.name)
    return folder / file.name


def test_a_report_sidecar_of_other_columns_is_caught(
    at_chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    copy = _copied_pair(at_chain.evaluation, tmp_path)
    sidecar = sidecar_path(copy)
    meta = json.loads(sidecar.read_text(encoding="utf-8"))
    columns = meta["tableSchema"]["columns"]
    columns[0]["name"] = "renamed"
    sidecar.write_text(json.dumps(meta), encoding="utf-8")
    _assert_mismatch(copy, capsys, r"describes the columns \['renamed', .*; the CSV's header is")


def test_a_report_sidecar_with_another_unit_is_caught(
    at_chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    copy = _copied_pair(at_chain.evaluation, tmp_path)
    sidecar = sidecar_path(copy)
    meta = json.loads(sidecar.read_text(encoding="utf-8"))
    column = next(c for c in meta["tableSchema"]["columns"] if c.get("schema:unitText") == "mm")
    column["schema:unitText"] = "m"
    sidecar.write_text(json.dumps(meta), encoding="utf-8")
    _assert_mismatch(copy, capsys, rf"column '{column['name']}' declares unit 'm'.*is 'mm'")


def test_a_model_archive_replaced_behind_its_sidecar_is_caught(
    at_chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    copy = _copied_pair(at_chain.models[0], tmp_path)
    _, arrays = read_record(copy, SUBMODEL_FORMAT)
    np.savez(copy, **{**arrays, "mu_z": arrays["mu_z"] * 2.0})
    _assert_mismatch(copy, capsys, r"records sha256 [0-9a-f]{16}\.\.\.; the archive's is")


def test_a_model_of_implausible_values_with_a_valid_checksum_is_caught(
    at_chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    copy = _copied_pair(at_chain.models[0], tmp_path)
    rewrite_submodel(copy, lambda arrays, meta: meta["training"].update(process_speed=50.0))
    _assert_mismatch(copy, capsys, r"training.process_speed is 50 m/s")
