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


rule condition_variant:
    input:
        models=lambda w: SOURCE.files(models_of(w.curvature)),
        path=RESULTS.path_table("{object}", "{path}"),
    output:
        RESULTS.motion("{object}", "{path}", "prosip-{curvature}-{aggregation}"),
    log:
        logfile("condition_variant", "{object}/{path}.{curvature}-{aggregation}"),
    benchmark:
        benchfile("condition_variant", "{object}/{path}.{curvature}-{aggregation}")
    shell:
        "prosip condition --models {input.models} --path {input.path} --aggregation {wildcards.aggregation} --out {output} > {log} 2>&1"


rule condition_promp:
    input:
        models=SOURCE.files("models_promp"),
        path=RESULTS.path_table("{object}", "{path}"),
    output:
        RESULTS.motion("{object}", "{path}", "promp_time"),
    params:
        settings=settings("conditioning"),
    log:
        logfile("condition_promp", "{object}/{path}"),
    benchmark:
        benchfile("condition_promp", "{object}/{path}")
    shell:
        "prosip condition --models {input.models} --path {input.path} --settings '{params.settings}' --out {output} > {log} 2>&1"


rule predict_kernel:
    input:
        features=SOURCE.features,
        path=RESULTS.path_table("{object}", "{path}"),
    output:
        RESULTS.motion("{object}", "{path}", "kernel_regression"),
    params:
        settings=settings("model", "evaluation"),
    log:
        logfile("predict_kernel", "{object}/{path}"),
    benchmark:
        benchfile("predict_kernel", "{object}/{path}")
    shell:
        "prosip predict-kernel --features {input.features} --path {input.path} --settings '{params.settings}' --out {output} > {log} 2>&1"


rule predict_constant:
    input:
        features=SOURCE.features,
        path=RESULTS.path_table("{object}", "{path}"),
    output:
        RESULTS.motion("{object}", "{path}", "constant"),
    log:
        logfile("predict_constant", "{object}/{path}"),
    benchmark:
        benchfile("predict_constant", "{object}/{path}")
    shell:
        "prosip predict-constant --features {input.features} --path {input.path} --out {output} > {log} 2>&1"


BASELINES = ["promp_time", "kernel_regression", "constant"]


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
    params:
        settings=settings("projection"),
        motions=lambda w: " ".join(f"{m}={f}" for m, f in evaluated_motions(w).items()),
    log:
        logfile("evaluate", "{object}/{path}"),
    benchmark:
        benchfile("evaluate", "{object}/{path}")
    shell:
        "prosip evaluate --dataset {input.description} --path-file {input.path_file} --path {input.path} --surface {input.surface} --motion {params.motions} --settings '{params.settings}' --out {output} > {log} 2>&1"
