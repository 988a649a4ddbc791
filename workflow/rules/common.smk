# What the workflow runs on, where its models come from (layouts from prosip.project), and every
# function the rules use: the rule files hold rules only. File names come from
# prosip.project.folders, as in the CLI.
#
# One job graph for one machine and a cluster alike: one job a series runs its trials through
# the dataset stages, and two jobs a path run its stages (its motions, then the robot's), each
# running its verbs one after the other in one `prosip batch` (Python started, its libraries
# imported and the mesh loaded once a job, which is half of what a single stage costs).
import json
import re
import shlex
import sys
from pathlib import Path

from prosip.errors import ProsipError

from prosip.io.sidecar import sidecar_path
from prosip.model.methods.base import SubModelFiles
from prosip.model.methods.prosip import ProsipVariant
from prosip.model.methods.registry import METHODS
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
"""The run's dataset is the demo world: its truth is known (reference stream, scores)."""
DATA = LAYOUT.data
RESULTS = LAYOUT.results
OBJECTS = LAYOUT.objects
TRIALS = LAYOUT.trials
PATHS = LAYOUT.paths
TRAINED_HERE = SOURCE.layout is LAYOUT
"""The models are trained on the run's own demonstrations."""
RECORDED = TRAINED_HERE and bool(TRIALS)
"""This run's own demonstrations (it trained its models on them) get a dataset recording."""

LAYOUTS = {layout.data.name: layout for layout in (LAYOUT, SOURCE.layout) if layout is not None}
ANY = ResultsFolder(RESULTS_ROOT / "{ds}")
"""The results of either dataset of the run: the rules that build a dataset and its models."""
DEMO_LAYOUT = next((l for l in LAYOUTS.values() if str(l.data.root) == DEMO), None)
CURVATURE = config["model"]["curvature"]
AGGREGATION = config["conditioning"]["aggregation"]


def _names(values):
    """A wildcard constraint matching exactly these names."""
    return "|".join(re.escape(v) for v in sorted(set(values))) or "(?!)"


wildcard_constraints:
    ds=_names(LAYOUTS),
    series=_names(s for l in LAYOUTS.values() for s in l.series),
    object="[^/]+",
    path="[^/]+",
    model="[^/]+",
    curvature="object|tool",


# ---------------------------------------------------------------------------- the helpers


def logfile(rule_name, pattern):
    return RESULTS.log(rule_name, pattern)


def benchfile(rule_name, pattern):
    return RESULTS.benchmark(rule_name, pattern)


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


def description(wildcards):
    return layout(wildcards).data.description


def object_mesh(wildcards):
    return layout(wildcards).object_files[wildcards.object]


def target_mesh(wildcards):
    """The mesh of an object of the run's dataset (the paths, plans and simulations are on it)."""
    return LAYOUT.object_files[wildcards.object]


# ---------------------------------------------------------------------- the demonstrations


def trial_source(lay, stream, series, trial):
    """What a trial's stages start from: its tracking export, or (``reference``) the demo
    world's noise-free poses."""
    data = lay.data
    return data.tracking_export(series, trial) if stream == "demos" else data.truth(series, trial)


def series_input(stream):
    """The sources of a series' trials, its object's mesh and curvature, and the description
    (for a ``{ds}/{series}`` rule)."""

    def files(wildcards):
        lay, series = layout(wildcards), wildcards.series
        obj = lay.series_objects[series]
        trials = lay.series_trials(series)
        return {
            "sources": [trial_source(lay, stream, series, t) for t in trials],
            "forces": [lay.data.force_export(series, t) for t in trials if (series, t) in lay.forces],
            "mesh": lay.object_files[obj],
            "surface": lay.results.curvature(obj),
            "description": lay.data.description,
        }

    return files


def series_commands(stream):
    """``prosip demonstration`` of every trial of a series, as ``prosip batch`` options."""

    def commands(wildcards):
        lay, series = layout(wildcards), wildcards.series
        surface = lay.results.curvature(lay.series_objects[series])
        return batch_options(
            command_line(
                "demonstration", trial_source(lay, stream, series, trial),
                "--dataset", lay.data.description, "--series", series, "--trial", trial,
                "--surface", surface, "--out-dir", lay.results.series(stream, series) / trial,
                *force_options(lay, series, trial),
                "--settings", settings("filter", "segmentation", "projection"),
            )  # fmt: skip
            for trial in lay.series_trials(series)
        )

    return commands


def force_options(lay, series, trial):
    """``--ft`` and the trial's force/torque export, when it has one (the reference stream reads
    the same export with the noise-free poses)."""
    if (series, trial) not in lay.forces:
        return ()
    return ("--ft", lay.data.force_export(series, trial))


def series_folders(stream):
    """Every series folder of a stream (for a ``{ds}`` rule)."""
    return lambda w: [layout(w).results.series(stream, s) for s in layout(w).series]


def trial_tables(lay, stream, stage, trials=None):
    """A stage's table of every trial (of ``trials``, default all) of a stream."""
    return [lay.results.trial(stream, s, t, stage) for s, t in (trials or lay.trials)]


def recorded_trials():
    """The object of the dataset recording and its trials: those on the object the first
    series is on (None and none when the run records no dataset)."""
    if not RECORDED:
        return None, []
    recorded = LAYOUT.series_objects[TRIALS[0][0]]
    return recorded, [(s, t) for s, t in TRIALS if LAYOUT.series_objects[s] == recorded]


RECORDED_OBJECT, RECORDED_TRIALS = recorded_trials()


# --------------------------------------------------------------------- the models and paths


REPEATED = ProsipVariant(CURVATURE, AGGREGATION).name
"""The variant whose motion is the configured ProSIP's."""
COMPARED = [name for name in METHODS if name not in ("prosip", REPEATED)]
"""The methods whose motions the generalization table compares with the configured ProSIP:
every registered one but the variant that repeats it, in the registry's order."""


def method_source(name):
    """The option and files ``prosip generate --method NAME`` is trained from: its sub-model
    files (of the folder its curvature scale names) or the features table."""
    trained = METHODS[name].trained_from
    if isinstance(trained, SubModelFiles):
        return "--models", [str(f) for f in SOURCE.files(trained.folder(CURVATURE))]
    return "--features", [str(f) for f in SOURCE.features]


def annotate_input(obj, path):
    """The path file, the object's mesh and curvature, and for a transferred path the path
    file and the mesh it is taken from."""
    files = {
        "path": DATA.path_file(obj, path),
        "mesh": LAYOUT.object_files[obj],
        "surface": RESULTS.curvature(obj),
        "description": DATA.description,
    }
    if (obj, path) in LAYOUT.transfers:
        source = LAYOUT.transfers[obj, path]
        files |= {"source": DATA.path_file(*source), "source_mesh": LAYOUT.object_files[source[0]]}
    return files


def comparison_input():
    """The files the comparison methods are trained from."""
    return {"compared": sorted({f for name in COMPARED for f in method_source(name)[1]})}


def path_motions_input(wildcards):
    """What a path's motion stages read that none of them makes."""
    files = annotate_input(wildcards.object, wildcards.path) | {"models": SOURCE.files()}
    return (files | comparison_input()) if GENERATED else files


def path_motions_output(obj, path):
    """A path's table, its configured motion and, in the demo world, the comparison motions
    and their scores."""
    compared = [RESULTS.motion(obj, path, m) for m in COMPARED] + evaluation_output(obj, path)
    return [RESULTS.path_table(obj, path), RESULTS.motion(obj, path), *(compared if GENERATED else [])]


def evaluation_output(obj, path):
    """The evaluation table and its metadata."""
    return [RESULTS.evaluation(obj, path), sidecar_path(RESULTS.evaluation(obj, path))]


def annotate_command(obj, path):
    """``prosip annotate``: the path file as a path table."""
    return command_line(
        "annotate", "--dataset", DATA.description, "--path-file", DATA.path_file(obj, path),
        "--surface", RESULTS.curvature(obj),
        "--settings", settings("paths", "projection", "surface"),
        "--out", RESULTS.path_table(obj, path),
    )  # fmt: skip


def generate_command(obj, path, name):
    """``prosip generate``: method ``name``'s motion on the path, with the settings sections
    the method takes."""
    option, files = method_source(name)
    sections = METHODS[name].sections
    return command_line(
        "generate", "--method", name, option, *files, "--path", RESULTS.path_table(obj, path),
        *(["--settings", settings(*sections)] if sections else []),
        "--out", RESULTS.motion(obj, path, name),
    )  # fmt: skip


def evaluate_command(obj, path):
    """``prosip evaluate``: every method's motion against the demonstrator's own."""
    motions = [f"{m}={RESULTS.motion(obj, path, m)}" for m in ["prosip", *COMPARED]]
    return command_line(
        "evaluate", "--dataset", DATA.description, "--path-file", DATA.path_file(obj, path),
        "--path", RESULTS.path_table(obj, path), "--motion", *motions, "--settings", settings("projection"),
        "--out", RESULTS.evaluation(obj, path),
    )  # fmt: skip


def path_motions_commands(wildcards):
    """The motion stages of a path, in the order they depend on each other."""
    key = (wildcards.object, wildcards.path)
    methods = ["prosip", *COMPARED] if GENERATED else ["prosip"]
    motions = [generate_command(*key, name) for name in methods]
    evaluated = [evaluate_command(*key)] if GENERATED else []
    return batch_options([annotate_command(*key), *motions, *evaluated])


# ------------------------------------------------------------------------------ the robot


def plan_command(obj, path):
    """``prosip plan``: the configured motion as a trajectory of the platform."""
    return command_line(
        "plan", "--dataset", DATA.description, "--motion", RESULTS.motion(obj, path),
        "--models", *SOURCE.files(), "--settings", settings("robot"),
        "--out", RESULTS.trajectory(obj, path),
    )  # fmt: skip


def simulate_command(obj, path):
    """``prosip simulate``: the trajectory run in MuJoCo, its metrics and its run table."""
    return command_line(
        "simulate", "--dataset", DATA.description, "--object", obj,
        "--trajectory", RESULTS.trajectory(obj, path), "--settings", settings("simulation"),
        "--out", RESULTS.validation(obj, path), "--run-out", RESULTS.simulation_run(obj, path),
    )  # fmt: skip


def record_path_command(obj, path):
    """``prosip record-path``: the path's motion, plan and simulation as a Rerun recording."""
    return command_line(
        "record-path", "--dataset", DATA.description, "--object", obj,
        "--motion", RESULTS.motion(obj, path), "--trajectory", RESULTS.trajectory(obj, path),
        "--simulation", RESULTS.simulation_run(obj, path), "--out", RESULTS.recording(obj, path),
    )  # fmt: skip


def path_robot_commands(wildcards):
    """The robot stages of a path, in the order they depend on each other; the first that
    refuses the path writes its failure record in place of the validation record."""
    key = (wildcards.object, wildcards.path)
    commands = batch_options([plan_command(*key), simulate_command(*key), record_path_command(*key)])
    # the page's picture needs a renderer (a Vulkan driver): without one, a warning
    picture = command_line("snapshot", RESULTS.recording(*key), "--at", "0.5", "--out", RESULTS.picture(*key))
    commands += f" -t {shlex.quote(picture)}"
    failure = ["--failure-record", RESULTS.validation(*key)]
    labels = ["--label", f"object={key[0]}", "--label", f"path={key[1]}"]
    return f"{commands} {shlex.join(map(str, [*failure, *labels]))}"


# ----------------------------------------------------------------------------- the report


def report_page_input():
    """The tables, figures and recordings the report page shows, by kind."""
    return {
        "features": [RESULTS.features()] if RECORDED else [],
        "tables": [
            *([RESULTS.report("model_evaluation.csv")] if RECORDED else []),
            *([RESULTS.report("generalization.csv")] if GENERATED else []),
            *([RESULTS.report("validation.csv")] if PATHS else []),
        ],
        "figures": [
            *([RESULTS.report("dataset.png")] if RECORDED else []),
            *([RESULTS.report(f"motion_{f}.png") for f in ("xi", "weights")] if GENERATED else []),
        ],
        "recordings": [RESULTS.dataset_recording] if RECORDED else [],
        # what the robot jobs made beside their validation records (a failed path has none)
        "validations": [RESULTS.validation(o, p) for o, p in PATHS],
    }


def path_recordings():
    """Every path's recording, which its robot job wrote unless the path failed."""
    return [RESULTS.recording(o, p) for o, p in PATHS]


def path_pictures():
    """Every path's picture, which its robot job made unless the path failed or the machine
    cannot render."""
    return [RESULTS.picture(o, p) for o, p in PATHS]


def models_from():
    """Where the run's models came from, for a report page without their training."""
    if TRAINED_HERE:
        return ""
    if SOURCE.layout is not None:
        return f"trained in this run on the demonstrations of {SOURCE.layout.data.root}"
    return f"the sub-model files in {SOURCE.folder}"


def final_targets():
    """What a run makes: ``rule all``'s inputs."""
    return [
        *([RESULTS.features(), RESULTS.report("dataset.png")] if TRAINED_HERE else []),
        *([RESULTS.report("model_evaluation.csv"), *SOURCE.files()] if TRAINED_HERE else []),
        *(RESULTS.motion(o, p) for o, p in PATHS),
        *([RESULTS.report("validation.csv")] if PATHS else []),
        *([RESULTS.report("generalization.csv"), RESULTS.report("motion_xi.png")] if GENERATED else []),
        *([DATA.mesh(o) for o in OBJECTS] if GENERATED else []),
        *([RESULTS.reference_check] if GENERATED else []),
        *([RESULTS.dataset_recording] if RECORDED else []),
        *(RESULTS.validation(o, p) for o, p in PATHS),
        RESULTS.report("index.html"),
    ]
