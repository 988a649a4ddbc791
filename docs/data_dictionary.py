"""Write ``docs/data_dictionary.md``, the data dictionary, from the table schemas:
``python docs/data_dictionary.py`` (a test checks that the committed file is what this makes)."""

from __future__ import annotations

from pathlib import Path

from prosip.io.partitions import PART_NAME
from prosip.project.folders import TRIAL_STAGES, DataFolder, ResultsFolder
from prosip.tables.dictionary import data_dictionary
from prosip.tables.schemas import TableKind

__all__ = ["OUT", "dictionary_text"]

OUT = Path(__file__).with_name("data_dictionary.md")


def _locations() -> dict[TableKind, list[str]]:
    """Where the tables of each kind are, as path patterns (from the folder layout)."""
    data, results = DataFolder(Path("data/<ds>")), ResultsFolder(Path("results/<ds>"))
    files = {
        TableKind(stage): [results.trial("demos", "<series>", "<trial>", stage)]
        for stage in TRIAL_STAGES
    }
    files[TableKind.TRUTH] = [data.truth("<series>", "<trial>")]
    partition = results.by_trial() / "series=<series>" / "trial=<trial>" / PART_NAME
    files |= {
        TableKind.DATASET: [results.features(), partition],
        TableKind.PATH: [results.path_table("<object>", "<path>")],
        TableKind.MOTION: [
            results.motion("<object>", "<path>"),
            results.motion("<object>", "<path>", "<method>"),
        ],
        TableKind.TRAJECTORY: [results.trajectory("<object>", "<path>")],
        TableKind.RUN: [results.simulation_run("<object>", "<path>")],
        TableKind.EVALUATION: [
            results.evaluation("<object>", "<path>"),
            results.report("generalization.csv"),
        ],
        TableKind.MODEL_EVALUATION: [results.model_evaluation("<series>")],
        TableKind.MODEL_SUMMARY: [results.report("model_evaluation.csv")],
        TableKind.VALIDATION: [results.report("validation.csv")],
    }
    return {kind: [path.as_posix() for path in paths] for kind, paths in files.items()}


def dictionary_text() -> str:
    """The data dictionary, as the committed file must hold it."""
    return data_dictionary(_locations())


if __name__ == "__main__":
    OUT.write_text(dictionary_text(), encoding="utf-8")
    print(f"wrote {OUT}")
