# Paper V-C and VI-B: new surface paths on (unseen) objects, the motions the models and the
# baselines generate on them, and, in the demo world, their errors against the demonstrator's
# own motion. Each verb's command line is built by one function, which the rule of its stage
# (job_grouping: split) and a path's batched jobs (workflow/rules/path_stages.smk) both run.


def annotate_input(wildcards):
    """The path file, the object's mesh and curvature, and for a transferred path the path
    file and the mesh it is taken from."""
    key = (wildcards.object, wildcards.path)
    files = {
        "path": DATA.path_file(*key),
        "mesh": LAYOUT.object_files[wildcards.object],
        "surface": RESULTS.curvature(wildcards.object),
        "description": DATA.description,
    }
    if key in LAYOUT.transfers:
        source = LAYOUT.transfers[key]
        files |= {"source": DATA.path_file(*source), "source_mesh": LAYOUT.object_files[source[0]]}
    return files


def annotate_command(obj, path):
    """``prosip annotate``: the path file as a path table."""
    return command_line(
        "annotate", "--dataset", DATA.description, "--path-file", DATA.path_file(obj, path),
        "--surface", RESULTS.curvature(obj),
        "--settings", settings("paths", "projection", "surface"),
        "--out", RESULTS.path_table(obj, path),
    )  # fmt: skip


def condition_command(obj, path):
    """``prosip condition``: the configured ProSIP motion on the path."""
    return command_line(
        "condition", "--models", *SOURCE.files(), "--path", RESULTS.path_table(obj, path),
        "--settings", settings("conditioning"), "--out", RESULTS.motion(obj, path),
    )  # fmt: skip


BASELINES = ["promp_time", "kernel_regression", "constant"]
COMPARED = [*(variant(c, a) for c, a in VARIANTS), *BASELINES]
"""The methods whose motions the generalization table compares with the configured one."""


def comparison_input():
    """The sub-models of the other ProSIP variants and of the ProMP, and the features."""
    return {
        "variant_models": sorted({str(f) for c, _ in VARIANTS for f in SOURCE.files(models_of(c))}),
        "promp": SOURCE.files("models_promp"),
        "features": SOURCE.features,
    }


def comparison_commands(obj, path):
    """The verbs that make the path's comparison motions (the other ProSIP variants and the
    baselines), in the order of ``COMPARED``."""
    table = RESULTS.path_table(obj, path)
    out = lambda method: RESULTS.motion(obj, path, method)
    commands = [
        command_line("condition", "--models", *SOURCE.files(models_of(c)), "--path", table,
                     "--aggregation", a, "--out", out(variant(c, a)))
        for c, a in VARIANTS
    ]  # fmt: skip
    return commands + [
        command_line("condition", "--models", *SOURCE.files("models_promp"), "--path", table,
                     "--settings", settings("conditioning"), "--out", out("promp_time")),
        command_line("predict-kernel", "--features", *SOURCE.features, "--path", table,
                     "--settings", settings("model", "evaluation"),
                     "--out", out("kernel_regression")),
        command_line("predict-constant", "--features", *SOURCE.features, "--path", table,
                     "--out", out("constant")),
    ]  # fmt: skip


def evaluated_motions(obj, path):
    """Every method's motion on the path, by method name."""
    return {m: RESULTS.motion(obj, path, m) for m in ["prosip", *COMPARED]}


def evaluate_command(obj, path):
    """``prosip evaluate``: every method's motion against the demonstrator's own."""
    motions = [f"{m}={f}" for m, f in evaluated_motions(obj, path).items()]
    return command_line(
        "evaluate", "--dataset", DATA.description, "--path-file", DATA.path_file(obj, path),
        "--path", RESULTS.path_table(obj, path), "--surface", RESULTS.curvature(obj),
        "--motion", *motions, "--settings", settings("projection"),
        "--out", RESULTS.evaluation(obj, path),
    )  # fmt: skip


def evaluation_output(obj, path):
    """The evaluation table and its metadata."""
    return [RESULTS.evaluation(obj, path), csv_metadata_path(RESULTS.evaluation(obj, path))]


if not BATCH_JOBS:

    rule annotate:
        input:
            unpack(annotate_input),
        output:
            RESULTS.path_table("{object}", "{path}"),
        params:
            command=lambda w: annotate_command(w.object, w.path),
        log:
            logfile("annotate", "{object}/{path}"),
        benchmark:
            benchfile("annotate", "{object}/{path}")
        shell:
            "prosip {params.command} > {log} 2>&1"

    rule condition:
        input:
            models=SOURCE.files(),
            path=RESULTS.path_table("{object}", "{path}"),
        output:
            RESULTS.motion("{object}", "{path}"),
        params:
            command=lambda w: condition_command(w.object, w.path),
        log:
            logfile("condition", "{object}/{path}"),
        benchmark:
            benchfile("condition", "{object}/{path}")
        shell:
            "prosip {params.command} > {log} 2>&1"

    # The comparison motions are made in a second each: one process a path, as starting Python
    # for each would take longer.
    rule comparison_motions:
        input:
            **comparison_input(),
            path=RESULTS.path_table("{object}", "{path}"),
        output:
            [RESULTS.motion("{object}", "{path}", m) for m in COMPARED],
        params:
            commands=lambda w: batch_options(comparison_commands(w.object, w.path)),
        log:
            logfile("comparison_motions", "{object}/{path}"),
        benchmark:
            benchfile("comparison_motions", "{object}/{path}")
        shell:
            "prosip batch {params.commands} > {log} 2>&1"

    rule evaluate:
        input:
            unpack(lambda w: evaluated_motions(w.object, w.path)),
            path_file=DATA.path_file("{object}", "{path}"),
            path=RESULTS.path_table("{object}", "{path}"),
            surface=RESULTS.curvature("{object}"),
            mesh=target_mesh,
            description=DATA.description,
        output:
            evaluation_output("{object}", "{path}"),
        params:
            command=lambda w: evaluate_command(w.object, w.path),
        log:
            logfile("evaluate", "{object}/{path}"),
        benchmark:
            benchfile("evaluate", "{object}/{path}")
        shell:
            "prosip {params.command} > {log} 2>&1"
