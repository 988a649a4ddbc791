# What the workflow runs on: the dataset folder, its objects, series and trials.
import json
from pathlib import Path

from prosip.io.layout import dataset_layout

DATASET = config["dataset"].rstrip("/")
GENERATED = config["synth"]["generate"]
LAYOUT = dataset_layout(DATASET, config["synth"]["trials"] if GENERATED else None)
RESULTS = f"results/{LAYOUT.name}"
OBJECTS = LAYOUT.objects
SERIES_OBJECT = LAYOUT.series_objects
TRIALS = LAYOUT.trials
OBJECT_FILES = LAYOUT.object_files


wildcard_constraints:
    stream="demos|reference",
    series="[^/]+",
    trial="[^/]+",
    object="[^/]+",


def settings(section):
    """The JSON of a config section, handed to a stage's --settings."""
    return json.dumps(config[section], separators=(",", ":"))


def mesh_of(wildcards):
    return f"{DATASET}/{OBJECT_FILES[SERIES_OBJECT[wildcards.series]]}"
