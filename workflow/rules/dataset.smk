# Paper Section IV: raw tracking exports -> filtered, transformed, segmented, projected
# demonstrations -> one features table. The same stages run on the demo world's noise-free
# poses ("reference" stream) to check the dataset against the truth.


# These rules build the dataset of either dataset of the run (the one the models come from,
# too): {ds} is its results folder's name.


def trial(stage):
    return ANY.trial("{stream}", "{series}", "{trial}", stage)


def trial_log(rule_name):
    return ANY.log(rule_name, "{stream}/{series}/{trial}")


def trial_benchmark(rule_name):
    return ANY.benchmark(rule_name, "{stream}/{series}/{trial}")


def description(wildcards):
    return layout(wildcards).data.description


rule read_tracking:
    input:
        lambda w: layout(w).data.tracking_export(w.series, w.trial),
    output:
        ANY.trial("demos", "{series}", "{trial}", "raw"),
    log:
        ANY.log("read_tracking", "{series}/{trial}"),
    benchmark:
        ANY.benchmark("read_tracking", "{series}/{trial}")
    shell:
        "prosip read-tracking {input} --out {output} > {log} 2>&1"


def filter_input(wildcards):
    if wildcards.stream == "reference":
        return layout(wildcards).data.truth(wildcards.series, wildcards.trial)
    return layout(wildcards).results.trial("demos", wildcards.series, wildcards.trial, "raw")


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
        description=description,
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
        description=description,
    output:
        trial("segmented"),
    params:
        settings=settings("segmentation"),
        object=series_object,
    log:
        trial_log("segment"),
    benchmark:
        trial_benchmark("segment")
    shell:
        "prosip segment {input.table} --dataset {input.description} --object {params.object} --out {output} --settings '{params.settings}' > {log} 2>&1"


rule project:
    input:
        table=trial("segmented"),
        mesh=series_mesh,
        description=description,
    output:
        trial("projected"),
    params:
        settings=settings("projection"),
        object=series_object,
    log:
        trial_log("project"),
    benchmark:
        trial_benchmark("project")
    shell:
        "prosip project {input.table} --dataset {input.description} --object {params.object} --out {output} --settings '{params.settings}' > {log} 2>&1"


rule surface:
    input:
        mesh=object_mesh,
        description=description,
    output:
        ANY.curvature("{object}"),
    params:
        settings=settings("surface"),
    log:
        ANY.log("surface", "{object}"),
    benchmark:
        ANY.benchmark("surface", "{object}")
    shell:
        "prosip surface --dataset {input.description} --object {wildcards.object} --out {output} --settings '{params.settings}' > {log} 2>&1"


rule features:
    input:
        table=trial("projected"),
        mesh=series_mesh,
        surface=lambda w: layout(w).results.curvature(series_object(w)),
        description=description,
    output:
        trial("features"),
    params:
        object=series_object,
    log:
        trial_log("features"),
    benchmark:
        trial_benchmark("features")
    shell:
        "prosip features {input.table} --dataset {input.description} --object {params.object} --surface {input.surface} --series {wildcards.series} --trial {wildcards.trial} --out {output} > {log} 2>&1"


def trial_features(stream):
    """Every trial's features of a stream, for a {ds} rule."""
    return lambda w: [layout(w).results.trial(stream, s, t, "features") for s, t in layout(w).trials]


rule dataset:
    input:
        trial_features("demos"),
    output:
        ANY.features(),
    log:
        ANY.log("dataset", "dataset"),
    benchmark:
        ANY.benchmark("dataset", "dataset")
    shell:
        "prosip dataset {input} --out {output} > {log} 2>&1"


rule reference_dataset:
    input:
        trial_features("reference"),
    output:
        ANY.features("reference"),
    log:
        ANY.log("dataset", "reference"),
    benchmark:
        ANY.benchmark("dataset", "reference")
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
