# Paper Section IV: raw tracking exports -> filtered, transformed, segmented, projected
# demonstrations -> one features table. The same stages run on the demo world's noise-free
# poses ("reference" stream) to check the dataset against the truth.


def trial(stage):
    return RESULTS.trial("{stream}", "{series}", "{trial}", stage)


def trial_log(rule_name):
    return logfile(rule_name, "{stream}/{series}/{trial}")


def trial_benchmark(rule_name):
    return benchfile(rule_name, "{stream}/{series}/{trial}")


rule read_tracking:
    input:
        DATA.tracking_export("{series}", "{trial}"),
    output:
        RESULTS.trial("demos", "{series}", "{trial}", "raw"),
    log:
        logfile("read_tracking", "{series}/{trial}"),
    benchmark:
        benchfile("read_tracking", "{series}/{trial}")
    shell:
        "prosip read-tracking {input} --out {output} > {log} 2>&1"


def filter_input(wildcards):
    if wildcards.stream == "reference":
        return DATA.truth(wildcards.series, wildcards.trial)
    return RESULTS.trial("demos", wildcards.series, wildcards.trial, "raw")


rule filter:
    input:
        filter_input,
    output:
        trial("filtered"),
    params:
        settings=settings("filter"),
    log:
        trial_log("filter"),
    benchmark:
        trial_benchmark("filter")
    shell:
        "prosip filter {input} --out {output} --settings '{params.settings}' > {log} 2>&1"


rule transform:
    input:
        table=trial("filtered"),
        description=DATA.description,
    output:
        trial("tool"),
    log:
        trial_log("transform"),
    benchmark:
        trial_benchmark("transform")
    shell:
        "prosip transform {input.table} --dataset {input.description} --series {wildcards.series} --out {output} > {log} 2>&1"


rule segment:
    input:
        table=trial("tool"),
        mesh=series_mesh,
    output:
        trial("segmented"),
    params:
        settings=settings("segmentation"),
    log:
        trial_log("segment"),
    benchmark:
        trial_benchmark("segment")
    shell:
        "prosip segment {input.table} --mesh {input.mesh} --out {output} --settings '{params.settings}' > {log} 2>&1"


rule project:
    input:
        table=trial("segmented"),
        mesh=series_mesh,
    output:
        trial("projected"),
    params:
        settings=settings("projection"),
    log:
        trial_log("project"),
    benchmark:
        trial_benchmark("project")
    shell:
        "prosip project {input.table} --mesh {input.mesh} --out {output} --settings '{params.settings}' > {log} 2>&1"


rule surface:
    input:
        object_mesh,
    output:
        RESULTS.curvature("{object}"),
    params:
        settings=settings("surface"),
    log:
        logfile("surface", "{object}"),
    benchmark:
        benchfile("surface", "{object}")
    shell:
        "prosip surface {input} --out {output} --settings '{params.settings}' > {log} 2>&1"


rule features:
    input:
        table=trial("projected"),
        mesh=series_mesh,
        surface=lambda wildcards: RESULTS.curvature(series_object(wildcards)),
    output:
        trial("features"),
    params:
        object=series_object,
    log:
        trial_log("features"),
    benchmark:
        trial_benchmark("features")
    shell:
        "prosip features {input.table} --mesh {input.mesh} --surface {input.surface} --series {wildcards.series} --trial {wildcards.trial} --object {params.object} --out {output} > {log} 2>&1"


rule dataset:
    input:
        [RESULTS.trial("demos", s, t, "features") for s, t in TRIALS],
    output:
        RESULTS.features(),
    log:
        logfile("dataset", "dataset"),
    benchmark:
        benchfile("dataset", "dataset")
    shell:
        "prosip dataset {input} --out {output} > {log} 2>&1"


rule reference_dataset:
    input:
        [RESULTS.trial("reference", s, t, "features") for s, t in TRIALS],
    output:
        RESULTS.features("reference"),
    log:
        logfile("dataset", "reference"),
    benchmark:
        benchfile("dataset", "reference")
    shell:
        "prosip dataset {input} --out {output} > {log} 2>&1"


rule check_reference:
    input:
        features=RESULTS.features(),
        reference=RESULTS.features("reference"),
        description=DATA.description,
        truth=[DATA.truth(s, t) for s, t in TRIALS],
    output:
        RESULTS.reference_check,
    params:
        settings=settings("filter"),
    log:
        logfile("check_reference", "check_reference"),
    benchmark:
        benchfile("check_reference", "check_reference")
    shell:
        "prosip check-reference --features {input.features} --reference {input.reference} --dataset {input.description} --settings '{params.settings}' --out {output} > {log} 2>&1"
