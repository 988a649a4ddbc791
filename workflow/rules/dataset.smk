# Paper Section IV: raw tracking exports -> filtered, transformed, segmented, projected
# demonstrations -> one features table, for either dataset of the run ({ds}: the one the models
# come from, too). In the demo world the same stages run on the noise-free poses ("reference"
# stream), to check the dataset against the truth.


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


# One job a series: its trials' `prosip demonstration` commands in one `prosip batch`, every
# stage table of a trial in its folder (prosip.project.folders.TRIAL_STAGES).
rule demonstrations:
    input:
        unpack(series_input("demos")),
    output:
        directory(ANY.series("demos", "{series}")),
    params:
        commands=series_commands("demos"),
    log:
        ANY.log("demonstrations", "{series}"),
    benchmark:
        ANY.benchmark("demonstrations", "{series}")
    shell:
        "prosip batch {params.commands} > {log} 2>&1"


rule reference_demonstrations:
    input:
        unpack(series_input("reference")),
    output:
        directory(ANY.series("reference", "{series}")),
    params:
        commands=series_commands("reference"),
    log:
        ANY.log("reference_demonstrations", "{series}"),
    benchmark:
        ANY.benchmark("reference_demonstrations", "{series}")
    shell:
        "prosip batch {params.commands} > {log} 2>&1"


rule dataset:
    input:
        series_folders("demos"),
    output:
        table=ANY.features(),
        by_trial=directory(ANY.by_trial()),
    params:
        features=lambda w: trial_tables(layout(w), "demos", "features"),
    log:
        ANY.log("dataset", "dataset"),
    benchmark:
        ANY.benchmark("dataset", "dataset")
    shell:
        "prosip dataset {params.features} --out {output.table} --by-trial {output.by_trial} > {log} 2>&1"


rule reference_dataset:
    input:
        series_folders("reference"),
    output:
        table=ANY.features("reference"),
        by_trial=directory(ANY.by_trial("reference")),
    params:
        features=lambda w: trial_tables(layout(w), "reference", "features"),
    log:
        ANY.log("reference_dataset", "reference_dataset"),
    benchmark:
        ANY.benchmark("reference_dataset", "reference_dataset")
    shell:
        "prosip dataset {params.features} --out {output.table} --by-trial {output.by_trial} > {log} 2>&1"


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
