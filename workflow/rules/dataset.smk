# Paper Section IV: raw tracking exports -> filtered, transformed, segmented, projected
# demonstrations -> one features table. The same stages run on the demo world's noise-free
# poses ("reference" stream) to check the dataset against the truth.


def logfile(rule_name, pattern):
    return f"{RESULTS}/logs/{rule_name}/{pattern}.log"


def benchfile(rule_name, pattern):
    return f"{RESULTS}/benchmarks/{rule_name}/{pattern}.tsv"


if GENERATED:

    rule synth:
        output:
            f"{DATASET}/dataset.yaml",
            [f"{DATASET}/objects/{o}.ply" for o in OBJECTS],
            [f"{DATASET}/demos/{s}/{t}.csv" for s, t in TRIALS],
            [f"{DATASET}/truth/{s}/{t}.parquet" for s, t in TRIALS],
        params:
            trials=" ".join(map(str, config["synth"]["trials"])),
        log:
            logfile("synth", "synth"),
        benchmark:
            benchfile("synth", "synth")
        shell:
            "prosip synth {DATASET} --seed {config[synth][seed]} --trials {params.trials} --rate-hz {config[synth][rate_hz]} --length-units {config[synth][length_units]} > {log} 2>&1"


rule read_tracking:
    input:
        f"{DATASET}/demos/{{series}}/{{trial}}.csv",
    output:
        f"{RESULTS}/demos/{{series}}/{{trial}}/raw.parquet",
    log:
        logfile("read_tracking", "{series}/{trial}"),
    benchmark:
        benchfile("read_tracking", "{series}/{trial}")
    shell:
        "prosip read-tracking {input} --out {output} > {log} 2>&1"


def filter_input(wildcards):
    if wildcards.stream == "reference":
        return f"{DATASET}/truth/{wildcards.series}/{wildcards.trial}.parquet"
    return f"{RESULTS}/demos/{wildcards.series}/{wildcards.trial}/raw.parquet"


rule filter:
    input:
        filter_input,
    output:
        f"{RESULTS}/{{stream}}/{{series}}/{{trial}}/filtered.parquet",
    params:
        settings=settings("filter"),
    log:
        logfile("filter", "{stream}/{series}/{trial}"),
    benchmark:
        benchfile("filter", "{stream}/{series}/{trial}")
    shell:
        "prosip filter {input} --out {output} --settings '{params.settings}' > {log} 2>&1"


rule transform:
    input:
        table=f"{RESULTS}/{{stream}}/{{series}}/{{trial}}/filtered.parquet",
        description=f"{DATASET}/dataset.yaml",
    output:
        f"{RESULTS}/{{stream}}/{{series}}/{{trial}}/tool.parquet",
    log:
        logfile("transform", "{stream}/{series}/{trial}"),
    benchmark:
        benchfile("transform", "{stream}/{series}/{trial}")
    shell:
        "prosip transform {input.table} --dataset {input.description} --series {wildcards.series} --out {output} > {log} 2>&1"


rule segment:
    input:
        table=f"{RESULTS}/{{stream}}/{{series}}/{{trial}}/tool.parquet",
        mesh=mesh_of,
    output:
        f"{RESULTS}/{{stream}}/{{series}}/{{trial}}/segmented.parquet",
    params:
        settings=settings("segmentation"),
    log:
        logfile("segment", "{stream}/{series}/{trial}"),
    benchmark:
        benchfile("segment", "{stream}/{series}/{trial}")
    shell:
        "prosip segment {input.table} --mesh {input.mesh} --out {output} --settings '{params.settings}' > {log} 2>&1"


rule project:
    input:
        table=f"{RESULTS}/{{stream}}/{{series}}/{{trial}}/segmented.parquet",
        mesh=mesh_of,
    output:
        f"{RESULTS}/{{stream}}/{{series}}/{{trial}}/projected.parquet",
    params:
        settings=settings("projection"),
    log:
        logfile("project", "{stream}/{series}/{trial}"),
    benchmark:
        benchfile("project", "{stream}/{series}/{trial}")
    shell:
        "prosip project {input.table} --mesh {input.mesh} --out {output} --settings '{params.settings}' > {log} 2>&1"


rule surface:
    input:
        lambda wildcards: f"{DATASET}/{OBJECT_FILES[wildcards.object]}",
    output:
        f"{RESULTS}/objects/{{object}}/curvature.npz",
    log:
        logfile("surface", "{object}"),
    benchmark:
        benchfile("surface", "{object}")
    shell:
        "prosip surface {input} --out {output} --radius {config[surface][radius]} --bounds-quantile {config[surface][bounds_quantile]} > {log} 2>&1"


rule features:
    input:
        table=f"{RESULTS}/{{stream}}/{{series}}/{{trial}}/projected.parquet",
        mesh=mesh_of,
        surface=lambda wildcards: f"{RESULTS}/objects/{SERIES_OBJECT[wildcards.series]}/curvature.npz",
    output:
        f"{RESULTS}/{{stream}}/{{series}}/{{trial}}/features.parquet",
    params:
        object=lambda wildcards: SERIES_OBJECT[wildcards.series],
    log:
        logfile("features", "{stream}/{series}/{trial}"),
    benchmark:
        benchfile("features", "{stream}/{series}/{trial}")
    shell:
        "prosip features {input.table} --mesh {input.mesh} --surface {input.surface} --series {wildcards.series} --trial {wildcards.trial} --object {params.object} --out {output} > {log} 2>&1"


def collected(stream):
    return [f"{RESULTS}/{stream}/{s}/{t}/features.parquet" for s, t in TRIALS]


rule dataset:
    input:
        collected("demos"),
    output:
        f"{RESULTS}/dataset/features.parquet",
    log:
        logfile("dataset", "dataset"),
    benchmark:
        benchfile("dataset", "dataset")
    shell:
        "prosip dataset {input} --out {output} > {log} 2>&1"


rule reference_dataset:
    input:
        collected("reference"),
    output:
        f"{RESULTS}/reference/features.parquet",
    log:
        logfile("dataset", "reference"),
    benchmark:
        benchfile("dataset", "reference")
    shell:
        "prosip dataset {input} --out {output} > {log} 2>&1"


rule check_reference:
    input:
        features=f"{RESULTS}/dataset/features.parquet",
        reference=f"{RESULTS}/reference/features.parquet",
        truth=[f"{DATASET}/truth/{s}/{t}.parquet" for s, t in TRIALS],
    output:
        f"{RESULTS}/dataset/reference_check.json",
    log:
        logfile("check_reference", "check_reference"),
    benchmark:
        benchfile("check_reference", "check_reference")
    shell:
        "prosip check-reference --features {input.features} --reference {input.reference} --truth {DATASET}/truth --rate-hz {config[filter][target_rate_hz]} --out {output} > {log} 2>&1"


rule figure_dataset:
    input:
        f"{RESULTS}/dataset/features.parquet",
    output:
        f"{RESULTS}/report/dataset.png",
    log:
        logfile("figure_dataset", "figure_dataset"),
    benchmark:
        benchfile("figure_dataset", "figure_dataset")
    shell:
        "prosip figure-dataset {input} --out {output} > {log} 2>&1"
