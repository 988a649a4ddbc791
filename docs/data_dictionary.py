"""Write ``docs/data_dictionary.md``, the data dictionary, from the table schemas:
``python docs/data_dictionary.py`` (a test checks that the committed file is what this makes)."""

from __future__ import annotations

from pathlib import Path

from prosip.io.partitions import PART_NAME
from prosip.project.folders import DataFolder, ResultsFolder
from prosip.tables.dictionary import data_dictionary

__all__ = ["OUT", "dictionary_text"]

OUT = Path(__file__).with_name("data_dictionary.md")


def _locations() -> dict[str, list[str]]:
    """Where the tables of each kind are, as path patterns (from the folder layout)."""
    data, results = DataFolder(Path("data/<ds>")), ResultsFolder(Path("results/<ds>"))
    stages = ("raw", "filtered", "tool", "segmented", "projected", "features")
    files = {stage: [results.trial("demos", "<series>", "<trial>", stage)] for stage in stages}
    files["truth"] = [data.truth("<series>", "<trial>")]
    partition = results.by_trial() / "series=<series>" / "trial=<trial>" / PART_NAME
    files |= {
        "dataset": [results.features(), partition],
        "path": [results.path_table("<object>", "<path>")],
        "motion": [
            results.motion("<object>", "<path>"),
            results.motion("<object>", "<path>", "<method>"),
        ],
        "trajectory": [results.trajectory("<object>", "<path>")],
        "run": [results.simulation_run("<object>", "<path>")],
        "evaluation": [
            results.evaluation("<object>", "<path>"),
            results.report("generalization.csv"),
        ],
        "model_evaluation": [results.model_evaluation("<series>")],
        "model_summary": [results.report("model_evaluation.csv")],
        "validation": [results.report("validation.csv")],
    }
    return {kind: [path.as_posix() for path in paths] for kind, paths in files.items()}


def dictionary_text() -> str:
    """The data dictionary, as the committed file must hold it."""
    return data_dictionary(_locations())


if __name__ == "__main__":
    OUT.write_text(dictionary_text(), encoding="utf-8")
    print(f"wrote {OUT}")
