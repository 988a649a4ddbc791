# What the workflow runs on (the dataset folder's layout, from prosip.project) and the helpers
# every rule uses. File names come from prosip.project.folders, as in the CLI.
import json

from prosip.io.record import sidecar_path
from prosip.project.layout import discover_layout
from prosip.synth.world import demo_layout

DATASET = config["dataset"].rstrip("/")
# The demo world is generated (rule synth) when it is the dataset the workflow runs on.
GENERATED = DATASET == config["demo"].rstrip("/")
LAYOUT = (
    demo_layout(DATASET, tuple(config["synth"]["trials"]))
    if GENERATED
    else discover_layout(DATASET)
)
DATA = LAYOUT.data
RESULTS = LAYOUT.results
OBJECTS = LAYOUT.objects
TRIALS = LAYOUT.trials
PATHS = LAYOUT.paths
MODELS = ["all", *sorted(LAYOUT.series_objects)]


wildcard_constraints:
    stream="demos|reference",
    series="[^/]+",
    trial="[^/]+",
    object="[^/]+",
    path="[^/]+",
    model="[^/]+",


def logfile(rule_name, pattern):
    return RESULTS.log(rule_name, pattern)


def benchfile(rule_name, pattern):
    return RESULTS.benchmark(rule_name, pattern)


def settings(*sections):
    """The JSON of config sections, handed to a verb's --settings."""
    return json.dumps({s: config[s] for s in sections}, separators=(",", ":"))


def series_object(wildcards):
    return LAYOUT.series_objects[wildcards.series]


def series_mesh(wildcards):
    return LAYOUT.object_files[series_object(wildcards)]


def object_mesh(wildcards):
    return LAYOUT.object_files[wildcards.object]
