# Paper Section IV: raw tracking exports -> filtered, transformed, segmented, projected
# demonstrations -> one features table. The same stages run on the demo world's noise-free
# poses ("reference" stream), in the same job, to check the dataset against the truth.


# These rules build the dataset of either dataset of the run (the one the models come from,
# too): {ds} is its results folder's name.


STAGES = ("filtered", "tool", "segmented", "projected", "features")
"""The tables of a trial after each stage, made by one `prosip demonstration` job (the tracking
export's trials start with its raw table, `raw`)."""


def trial_tables(stream, stages):
    return [ANY.trial(stream, "{series}", "{trial}", stage) for stage in stages]


def description(wildcards):
    return layout(wildcards).data.description


def series_curvature(wildcards):
    return layout(wildcards).results.curvature(series_object(wildcards))


# Every stage of a trial in one job: starting Python, loading the object's mesh and reading the
# tables between the stages once instead of five times. The stages' verbs (`prosip filter`,
# `prosip segment`, ...) make the same tables one at a time.
rule demonstration:
    input:
        export=lambda w: layout(w).data.tracking_export(w.series, w.trial),
        mesh=series_mesh,
        surface=series_curvature,
        description=description,
    output:
        trial_tables("demos", ("raw", *STAGES)),
    params:
        folder=lambda w: layout(w).results.trial("demos", w.series, w.trial, "raw").parent,
        settings=settings("filter", "segmentation", "projection"),
    log:
        ANY.log("demonstration", "{series}/{trial}"),
    benchmark:
        ANY.benchmark("demonstration", "{series}/{trial}")
    shell:
        "prosip demonstration {input.export} --dataset {input.description} --series {wildcards.series} --trial {wildcards.trial} --surface {input.surface} --out-dir {params.folder} --settings '{params.settings}' > {log} 2>&1"


if GENERATED:

    # In the demo world, a trial's noise-free poses (the "reference" stream) go through the
    # same stages in the same job as its export: one process instead of two, and the same
    # tables as two.
    rule demonstration_and_reference:
        input:
            export=DATA.tracking_export("{series}", "{trial}"),
            truth=DATA.truth("{series}", "{trial}"),
            mesh=lambda w: LAYOUT.object_files[LAYOUT.series_objects[w.series]],
            surface=lambda w: RESULTS.curvature(LAYOUT.series_objects[w.series]),
            description=DATA.description,
        output:
            [RESULTS.trial("demos", "{series}", "{trial}", s) for s in ("raw", *STAGES)],
            [RESULTS.trial("reference", "{series}", "{trial}", s) for s in STAGES],
        params:
            folder=lambda w: RESULTS.trial("demos", w.series, w.trial, "raw").parent,
            reference=lambda w: RESULTS.trial("reference", w.series, w.trial, "raw").parent,
            settings=settings("filter", "segmentation", "projection"),
        log:
            logfile("demonstration_and_reference", "{series}/{trial}"),
        benchmark:
            benchfile("demonstration_and_reference", "{series}/{trial}")
        shell:
            "prosip demonstration {input.export} --dataset {input.description} --series {wildcards.series} --trial {wildcards.trial} --surface {input.surface} --out-dir {params.folder} --reference {input.truth} --reference-dir {params.reference} --settings '{params.settings}' > {log} 2>&1"

    ruleorder: demonstration_and_reference > demonstration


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


def trial_features(stream):
    """Every trial's features of a stream, for a {ds} rule."""
    return lambda w: [layout(w).results.trial(stream, s, t, "features") for s, t in layout(w).trials]


rule dataset:
    input:
        trial_features("demos"),
    output:
        table=ANY.features(),
        by_trial=directory(ANY.by_trial()),
    log:
        ANY.log("dataset", "dataset"),
    benchmark:
        ANY.benchmark("dataset", "dataset")
    shell:
        "prosip dataset {input} --out {output.table} --by-trial {output.by_trial} > {log} 2>&1"


rule reference_dataset:
    input:
        trial_features("reference"),
    output:
        table=ANY.features("reference"),
        by_trial=directory(ANY.by_trial("reference")),
    log:
        ANY.log("reference_dataset", "reference_dataset"),
    benchmark:
        ANY.benchmark("reference_dataset", "reference_dataset")
    shell:
        "prosip dataset {input} --out {output.table} --by-trial {output.by_trial} > {log} 2>&1"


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
