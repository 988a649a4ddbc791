# What the workflow runs on and where its models come from (layouts from prosip.project), and
# the helpers every rule uses. File names come from prosip.project.folders, as in the CLI.
import json
import re
import shlex
import sys
from pathlib import Path

from prosip.errors import ProsipError

from prosip.io.csv_tables import csv_metadata_path
from prosip.io.record import sidecar_path
from prosip.project.folders import RESULTS_ROOT, DataFolder, ResultsFolder
from prosip.project.layout import discover_layout
from prosip.project.sources import model_source
from prosip.synth.world import demo_layout

DEMO = config["demo"].rstrip("/")


def dataset_layout(folder):
    """The layout of a dataset folder (the demo world's is known before it is generated), or
    None for a folder that is no dataset."""
    folder = folder.rstrip("/")
    if folder == DEMO:
        return demo_layout(folder, tuple(config["synth"]["trials"]))
    return discover_layout(folder) if DataFolder(Path(folder)).description.is_file() else None


try:
    LAYOUT = dataset_layout(config["dataset"]) or discover_layout(config["dataset"])
    # The models: trained on this dataset's demonstrations (models: null), on another
    # dataset's (models: its folder; its dataset and training rules run first), or read from
    # a folder of sub-model files (models: that folder).
    SOURCE = model_source(config["models"], LAYOUT, dataset_layout)
except ProsipError as error:
    sys.exit(f"prosip workflow: error: {error}")
GENERATED = str(LAYOUT.data.root) == DEMO
DATA = LAYOUT.data
RESULTS = LAYOUT.results
OBJECTS = LAYOUT.objects
TRIALS = LAYOUT.trials
PATHS = LAYOUT.paths

LAYOUTS = {layout.data.name: layout for layout in (LAYOUT, SOURCE.layout) if layout is not None}
ANY = ResultsFolder(RESULTS_ROOT / "{ds}")
"""The results of either dataset of the run: the rules that build a dataset and its models."""
MODELS = SOURCE.names
DEMO_LAYOUT = next((l for l in LAYOUTS.values() if str(l.data.root) == DEMO), None)
# The generalization table compares ProSIP with both curvature scales and both aggregations;
# the configured pair is the motion that is planned and simulated.
CURVATURE = config["model"]["curvature"]
AGGREGATION = config["conditioning"]["aggregation"]
VARIANTS = [
    (c, a)
    for c in ("object", "tool")
    for a in ("paper", "intent")
    if (c, a) != (CURVATURE, AGGREGATION)
]


wildcard_constraints:
    ds="|".join(re.escape(name) for name in LAYOUTS),
    stream="demos|reference",
    series="[^/]+",
    trial="[^/]+",
    object="[^/]+",
    path="[^/]+",
    model="[^/]+",
    curvature="object|tool",
    aggregation="paper|intent",


def logfile(rule_name, pattern):
    return RESULTS.log(rule_name, pattern)


def benchfile(rule_name, pattern):
    return RESULTS.benchmark(rule_name, pattern)


BATCH_JOBS = config["job_grouping"] == "batched"
"""``batched``: one job runs every trial of a series through the dataset stages, and two jobs the
stages of a path, its motions and then the robot's (Python started, its libraries imported and
the meshes loaded once a job, each verb run in one ``prosip batch``); ``split``: one job a trial
and one a stage of a path (the Slurm profile's: many small jobs for many nodes). The outputs
are the same byte for byte."""


def command_line(verb, *arguments):
    """One ``prosip`` verb and its arguments as one quoted command line (without ``prosip``)."""
    return shlex.join(map(str, (verb, *arguments)))


def batch_options(commands):
    """The ``-c '<command>'`` options of one ``prosip batch`` running each command in turn."""
    return " ".join(f"-c {shlex.quote(c)}" for c in commands)


def settings(*sections):
    """The JSON of config sections, handed to a verb's --settings."""
    return json.dumps({s: config[s] for s in sections}, separators=(",", ":"))


def layout(wildcards):
    """The layout of the dataset of a ``{ds}`` rule's job."""
    return LAYOUTS[wildcards.ds]


def object_mesh(wildcards):
    return layout(wildcards).object_files[wildcards.object]


def target_mesh(wildcards):
    """The mesh of an object of the run's dataset (the paths, plans and simulations are on it)."""
    return LAYOUT.object_files[wildcards.object]


def models_of(curvature):
    """The folder kind of the sub-models with a curvature scale (the configured one: models)."""
    return "models" if curvature == CURVATURE else f"models_{curvature}"


def variant(curvature, aggregation):
    """The method name of a ProSIP variant's motion."""
    return f"prosip-{curvature}-{aggregation}"
