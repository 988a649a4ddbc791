# Paper V-C and VI-B: new surface paths on (unseen) objects, the motions the models and the
# baselines generate on them, and, in the demo world, their errors against the demonstrator's
# own motion.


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


rule annotate:
    input:
        unpack(annotate_input),
    output:
        RESULTS.path_table("{object}", "{path}"),
    params:
        settings=settings("paths", "projection", "surface"),
    log:
        logfile("annotate", "{object}/{path}"),
    benchmark:
        benchfile("annotate", "{object}/{path}")
    shell:
        "prosip annotate --dataset {input.description} --path-file {input.path} --surface {input.surface} --settings '{params.settings}' --out {output} > {log} 2>&1"


rule condition:
    input:
        models=SOURCE.files(),
        path=RESULTS.path_table("{object}", "{path}"),
    output:
        RESULTS.motion("{object}", "{path}"),
    params:
        settings=settings("conditioning"),
    log:
        logfile("condition", "{object}/{path}"),
    benchmark:
        benchfile("condition", "{object}/{path}")
    shell:
        "prosip condition --models {input.models} --path {input.path} --settings '{params.settings}' --out {output} > {log} 2>&1"


BASELINES = ["promp_time", "kernel_regression", "constant"]


def comparison_commands(wildcards, input, output):
    """The verbs that make the path's comparison motions (the other ProSIP variants and the
    baselines), each as its own rule would run it, for one ``prosip batch``."""
    path = input.path
    commands = [
        ["condition", "--models", *SOURCE.files(models_of(c)), "--path", path,
         "--aggregation", a, "--out", output[i]]
        for i, (c, a) in enumerate(VARIANTS)
    ]  # fmt: skip
    promp, kernel, constant = output[len(VARIANTS) :]
    commands += [
        ["condition", "--models", *SOURCE.files("models_promp"), "--path", path,
         "--settings", settings("conditioning"), "--out", promp],
        ["predict-kernel", "--features", *SOURCE.features, "--path", path,
         "--settings", settings("model", "evaluation"), "--out", kernel],
        ["predict-constant", "--features", *SOURCE.features, "--path", path, "--out", constant],
    ]  # fmt: skip
    return " ".join(f"-c {shlex.quote(shlex.join(map(str, c)))}" for c in commands)


# The motions the generalization table compares with the configured one, in one process per
# path: they are made in a second each, so starting Python for each would take longer.
rule comparison_motions:
    input:
        models=sorted({str(f) for c, _ in VARIANTS for f in SOURCE.files(models_of(c))}),
        promp=SOURCE.files("models_promp"),
        features=SOURCE.features,
        path=RESULTS.path_table("{object}", "{path}"),
    output:
        [RESULTS.motion("{object}", "{path}", variant(c, a)) for c, a in VARIANTS],
        [RESULTS.motion("{object}", "{path}", m) for m in BASELINES],
    params:
        commands=comparison_commands,
    log:
        logfile("comparison_motions", "{object}/{path}"),
    benchmark:
        benchfile("comparison_motions", "{object}/{path}")
    shell:
        "prosip batch {params.commands} > {log} 2>&1"


def evaluated_motions(wildcards):
    """Every method's motion on the path, by method name."""
    key = (wildcards.object, wildcards.path)
    methods = ["prosip", *(variant(c, a) for c, a in VARIANTS), *BASELINES]
    return {m: RESULTS.motion(*key, m) for m in methods}


rule evaluate:
    input:
        unpack(evaluated_motions),
        path_file=DATA.path_file("{object}", "{path}"),
        path=RESULTS.path_table("{object}", "{path}"),
        surface=RESULTS.curvature("{object}"),
        mesh=target_mesh,
        description=DATA.description,
    output:
        RESULTS.evaluation("{object}", "{path}"),
        csv_metadata_path(RESULTS.evaluation("{object}", "{path}")),
    params:
        settings=settings("projection"),
        motions=lambda w: " ".join(f"{m}={f}" for m, f in evaluated_motions(w).items()),
    log:
        logfile("evaluate", "{object}/{path}"),
    benchmark:
        benchfile("evaluate", "{object}/{path}")
    shell:
        "prosip evaluate --dataset {input.description} --path-file {input.path_file} --path {input.path} --surface {input.surface} --motion {params.motions} --settings '{params.settings}' --out {output[0]} > {log} 2>&1"
