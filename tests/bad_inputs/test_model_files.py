"""Tampered and broken sub-model files given to ``prosip generate --method prosip``.

The tampered files are written with a valid checksum, as another program (or a bug of ours)
would write them: the values themselves must be refused.
"""

from __future__ import annotations

import json
import re
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from prosip.io.sidecar import sidecar_path
from tests.bad_inputs.conftest import Tamper, assert_refused, rewrite_submodel, run
from tests.chain import Chain, ok

Arrays = dict[str, np.ndarray]
Meta = dict[str, Any]


def _scaled(name: str, factor: float) -> Tamper:
    def tamper(arrays: Arrays, meta: Meta) -> None:
        arrays[name] = arrays[name] * factor

    return tamper


def _entry(name: str, value: float) -> Tamper:
    def tamper(arrays: Arrays, meta: Meta) -> None:
        arrays[name] = arrays[name].copy()
        arrays[name].flat[2] = value

    return tamper


def _widths(value: float) -> Tamper:
    def tamper(arrays: Arrays, meta: Meta) -> None:
        meta["basis"]["widths"] = np.full_like(np.asarray(meta["basis"]["widths"]), value).tolist()

    return tamper


def _process_speed(value: float) -> Tamper:
    def tamper(arrays: Arrays, meta: Meta) -> None:
        meta["training"]["process_speed"] = value

    return tamper


def _setting(name: str, value: object) -> Tamper:
    def tamper(arrays: Arrays, meta: Meta) -> None:
        meta["config"][name] = value

    return tamper


def _not_positive_definite(arrays: Arrays, meta: Meta) -> None:
    arrays["sigma_z"] = -arrays["sigma_z"]


def _shorter_mu_z(arrays: Arrays, meta: Meta) -> None:
    arrays["mu_z"] = arrays["mu_z"][:-1]


TAMPERED: list[tuple[str, Tamper, str]] = [
    ("sigma_y_inf", _entry("sigma_y", np.inf), r"sigma_y\[2\] is inf"),
    ("sigma_y_negative", _entry("sigma_y", -1e-4),
     r"sigma_y\[2\] is -0.0001; it must be in \(0, 1\]"),
    ("mu_z_times_1e200", _scaled("mu_z", 1e200),
     r"mu_z\[\d+\] is .*e\+\d+; it must be finite and at most 1000"),
    ("mu_z_nan", _entry("mu_z", np.nan), r"mu_z\[2\] is nan"),
    ("sigma_z_nan", _entry("sigma_z", np.nan), r"sigma_z\[0, 2\] is nan; it must be finite"),
    ("sigma_z_not_positive_definite", _not_positive_definite, r"sigma_z is not positive definite"),
    ("rbf_widths_zero", _widths(0.0), r"basis widths\[0, 0, 0\] is 0.0; it must be > 0"),
    ("rbf_widths_negative", _widths(-0.1), r"basis widths\[0, 0, 0\] is -0.1; it must be > 0"),
    ("mu_z_of_another_size", _shorter_mu_z, r"array shapes .* do not fit the basis"),
    ("process_speed_50_m_s", _process_speed(50.0),
     r"training.process_speed is 50 m/s; it must be in \(0, 2\]"),
    ("process_speed_zero", _process_speed(0.0), r"training.process_speed is 0 m/s"),
    ("n_basis_not_the_basis", _setting("n_basis", 5),
     r"the basis has 8 RBFs on 1 input\(s\), but the settings say n_basis 5"),
    ("features_not_the_basis", _setting("features", "k1k2"),
     r"the basis has 8 RBFs on 1 input\(s\), but the settings say n_basis 8 on the 2 of "
     r"features 'k1k2'"),
]  # fmt: skip


def _generate(chain: Chain, models: list[Path], out: Path) -> list[str]:
    return [
        "generate",
        "--method",
        "prosip",
        "--models",
        *map(str, models),
        "--path",
        str(chain.path),
        "--out",
        str(out),
    ]


def _copies(chain: Chain, folder: Path) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    for model in chain.models:
        for file in (model, sidecar_path(model)):
            shutil.copyfile(file, folder / file.name)
    return [folder / model.name for model in chain.models]


@pytest.mark.parametrize(
    ("tamper", "fault"), [v[1:] for v in TAMPERED], ids=[v[0] for v in TAMPERED]
)
def test_a_tampered_model_is_refused_naming_its_file_and_the_value(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str], tamper: Tamper, fault: str
) -> None:
    models = _copies(chain, tmp_path / "models")
    rewrite_submodel(models[1], tamper)
    out = tmp_path / "motion.parquet"
    result = run(_generate(chain, models, out), capsys)
    assert_refused(result, "generate", sidecar_path(models[1]), fault, [out])
    # The trained files back, the same command goes on.
    models = _copies(chain, tmp_path / "models")
    ok(*_generate(chain, models, out))


def _sidecar(edit: Callable[[Meta], None]) -> Callable[[Path], Path]:
    def broken(npz: Path) -> Path:
        sidecar = sidecar_path(npz)
        meta = json.loads(sidecar.read_text(encoding="utf-8"))
        edit(meta)
        sidecar.write_text(json.dumps(meta), encoding="utf-8")
        return sidecar

    return broken


def _cut_npz(npz: Path) -> Path:
    npz.write_bytes(npz.read_bytes()[:200])
    return npz


def _garbage_sidecar(npz: Path) -> Path:
    sidecar_path(npz).write_bytes(b"\x00\x01 not json")
    return sidecar_path(npz)


def _no_sidecar(npz: Path) -> Path:
    sidecar_path(npz).unlink()
    return sidecar_path(npz)


BROKEN: list[tuple[str, Callable[[Path], Path], str]] = [
    ("npz_cut_short", _cut_npz, r"checksum|truncated|not a"),
    ("sidecar_garbage", _garbage_sidecar, r"not (valid )?JSON|not a"),
    ("sidecar_missing", _no_sidecar, r"sidecar not found"),
    ("newer_format_version", _sidecar(lambda meta: meta.update(format_version=99)), r"version 99"),
    ("another_format", _sidecar(lambda meta: meta.update(format="prosip-curvature")),
     r"format is 'prosip-curvature', expected 'prosip-submodel'"),
]  # fmt: skip


@pytest.mark.parametrize(("breakage", "fault"), [v[1:] for v in BROKEN], ids=[v[0] for v in BROKEN])
def test_a_broken_model_file_is_refused_naming_it(
    chain: Chain,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    breakage: Callable[[Path], Path],
    fault: str,
) -> None:
    models = _copies(chain, tmp_path / "models")
    named = breakage(models[1])
    out = tmp_path / "motion.parquet"
    assert_refused(run(_generate(chain, models, out), capsys), "generate", named, fault, [out])


def _other_curvature(arrays: Arrays, meta: Meta) -> None:
    meta["config"]["curvature"] = {"object": "tool", "tool": "object"}[meta["config"]["curvature"]]


def test_sub_models_trained_at_another_curvature_scale_are_refused_together(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    models = _copies(chain, tmp_path / "models")
    rewrite_submodel(models[1], _other_curvature)
    out = tmp_path / "motion.parquet"
    result = run(_generate(chain, models, out), capsys)
    assert result.code == 1 and len(result.lines) == 1, result.lines
    assert re.search(r"different curvature \(object, tool\): train them all", result.last)
    assert str(models[1]) in result.last and not out.exists()


def test_two_files_of_the_same_sub_model_are_refused(
    chain: Chain, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    models = _copies(chain, tmp_path / "models")
    out = tmp_path / "motion.parquet"
    result = run(_generate(chain, [models[0], models[0], models[1]], out), capsys)
    assert result.code == 1 and len(result.lines) == 1, result.lines
    assert re.search(r"generate: error: sub-model indices are \[0, 0, 1\]", result.last)
    assert str(models[0]) in result.last and not out.exists()
