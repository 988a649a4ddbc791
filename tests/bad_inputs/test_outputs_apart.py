"""No verb writes over what it was given. For every verb, every one of its input arguments and
every one of its output options (read from the parser, so a new verb or option is covered),
the output given the input's path is refused in one line naming both, and the input keeps its
bytes; so are two outputs of one verb given one path."""

from __future__ import annotations

import argparse
import hashlib
import itertools
import re
from collections.abc import Iterator
from pathlib import Path

import pytest

from prosip.cli import NOT_PATHS, OUTPUT_FILES, OUTPUT_FOLDERS, parser
from tests.bad_inputs.conftest import assert_refused, run

OUTPUTS = (*OUTPUT_FILES, *OUTPUT_FOLDERS)


def _verbs() -> dict[str, argparse.ArgumentParser]:
    top = parser()
    sub = next(a for a in top._actions if isinstance(a, argparse._SubParsersAction))
    return dict(sub.choices)


def _arguments(verb: str) -> list[argparse.Action]:
    return [a for a in _verbs()[verb]._actions if a.dest != "help"]


def _takes_a_path(action: argparse.Action) -> bool:
    """An argument that may name an input file: not an output, a name, a choice or a flag."""
    return (
        action.dest not in OUTPUTS
        and action.dest not in NOT_PATHS
        and action.choices is None
        and action.nargs != 0
    )


def _name(action: argparse.Action) -> str:
    """How a message names the argument: its option, or a positional's name."""
    return (action.option_strings or [action.dest])[-1]


def _input_cases() -> Iterator[tuple[str, str, str]]:
    for verb in _verbs():
        if verb == "batch":  # its commands are verbs, each checked as it runs
            continue
        actions = _arguments(verb)
        inputs = [a.dest for a in actions if _takes_a_path(a)]
        outputs = [a.dest for a in actions if a.dest in OUTPUTS]
        yield from ((verb, i, o) for i in inputs for o in outputs)


def _output_pairs() -> Iterator[tuple[str, str, str]]:
    for verb in _verbs():
        outputs = [a.dest for a in _arguments(verb) if a.dest in OUTPUTS]
        yield from ((verb, a, b) for a, b in itertools.combinations(outputs, 2))


def _argv(verb: str, folder: Path, given: dict[str, str]) -> list[str]:
    """A command line of ``verb`` that parses: the arguments in ``given`` with their values,
    every other required one with a file of its own in ``folder`` (or its first choice)."""
    argv = [verb]
    for action in _arguments(verb):
        required = action.required or not action.option_strings
        if action.dest in given:
            value = given[action.dest]
        elif not required or action.nargs == 0:
            continue
        elif action.choices is not None:
            value = str(next(iter(action.choices)))
        elif action.dest in OUTPUTS:
            value = str(folder / f"{action.dest}.out")
        else:
            file = folder / f"{action.dest}.in"
            file.write_text("another input\n")
            value = str(file)
        argv += [*action.option_strings[:1], value]
    return argv


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.mark.parametrize(("verb", "given", "output"), list(_input_cases()))
def test_an_output_given_an_inputs_path_is_refused_and_the_input_kept(
    verb: str, given: str, output: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    actions = {a.dest: a for a in _arguments(verb)}
    file = tmp_path / "mine.parquet"
    file.write_bytes(b"a user's table, not to be lost\n")
    before = _digest(file)
    result = run(_argv(verb, tmp_path, {given: str(file), output: str(file)}), capsys)
    listed = {dest: " [0]" if actions[dest].nargs in ("+", "*") else "" for dest in (given, output)}
    named = re.escape(_name(actions[output]) + listed[output])
    fault = rf"{named} (names|holds) the file given as "
    assert_refused(result, verb, file, fault + re.escape(_name(actions[given]) + listed[given]))
    assert _digest(file) == before


@pytest.mark.parametrize(("verb", "first", "second"), list(_output_pairs()))
def test_two_outputs_of_a_verb_given_one_path_are_refused(
    verb: str, first: str, second: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    actions = {a.dest: a for a in _arguments(verb)}
    same = str(tmp_path / "both")
    result = run(_argv(verb, tmp_path, {first: same, second: same}), capsys)
    names = sorted(map(re.escape, (_name(actions[first]), _name(actions[second]))))
    assert_refused(result, verb, same, rf"({names[0]}|{names[1]}) and .* name the same output")
    assert not Path(same).exists()


def _dataset_cases() -> Iterator[tuple[str, str]]:
    for verb in _verbs():
        dests = [a.dest for a in _arguments(verb)]
        if verb != "batch" and "dataset" in dests:
            yield from ((verb, o) for o in dests if o in OUTPUT_FILES)


@pytest.mark.parametrize(("verb", "output"), list(_dataset_cases()))
def test_an_output_given_a_mesh_the_dataset_names_is_refused_and_the_mesh_kept(
    verb: str, output: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``prosip surface --out objects/basin.obj`` would have written the curvature over the
    user's mesh: the meshes a --dataset names are inputs too."""
    (tmp_path / "objects").mkdir()
    mesh = tmp_path / "objects" / "basin.obj"
    mesh.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    before = _digest(mesh)
    (tmp_path / "dataset.yaml").write_text(
        "name: mylab\ntool: {sponge_size: [0.09, 0.06, 0.03]}\n"
        "objects:\n  basin: {file: objects/basin.obj}\n"
    )
    given = {"dataset": str(tmp_path / "dataset.yaml"), output: str(mesh), "object": "basin"}
    result = run(_argv(verb, tmp_path, given), capsys)
    actions = {a.dest: a for a in _arguments(verb)}
    fault = rf"{re.escape(_name(actions[output]))} names the file given as the mesh of object"
    assert_refused(result, verb, mesh, fault)
    assert _digest(mesh) == before


def test_every_verb_with_an_output_and_an_input_is_covered() -> None:
    covered = {verb for verb, _, _ in _input_cases()}
    expected = {"filter", "train", "generate", "plan", "simulate", "dataset", "annotate"}
    assert expected <= covered and len(list(_input_cases())) > 60


def test_a_by_trial_folder_holding_a_users_file_is_refused_before_anything_is_written(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = tmp_path / "by_trial"
    folder.mkdir()
    notes = folder / "notes.txt"
    notes.write_text("a user's notes")
    rows, out = tmp_path / "rows.parquet", tmp_path / "dataset.parquet"
    rows.write_bytes(b"rows")
    result = run(["dataset", str(rows), "--out", str(out), "--by-trial", str(folder)], capsys)
    fault = r"holds notes\.txt, which prosip did not write"
    assert_refused(result, "dataset", folder, fault, [out])
    assert notes.read_text() == "a user's notes"
