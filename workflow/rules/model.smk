# Paper Section V: one sub-model per series and the combined one (k = 0), trained as separate
# jobs, the time-indexed ProMP baseline trained the same way, and the leave-one-trial-out
# comparison of ProSIP with both baselines; for either dataset of the run ({ds}).


rule train:
    input:
        ANY.features(),
    output:
        model=ANY.model("{model}"),
        sidecar=sidecar_path(ANY.model("{model}")),
    params:
        settings=settings("model"),
    log:
        ANY.log("train", "{model}"),
    benchmark:
        ANY.benchmark("train", "{model}")
    shell:
        "prosip train --features {input} --series {wildcards.model} --out {output.model} --settings '{params.settings}' > {log} 2>&1"


rule train_promp:
    input:
        ANY.features(),
    output:
        model=ANY.model("{model}", "models_promp"),
        sidecar=sidecar_path(ANY.model("{model}", "models_promp")),
    params:
        settings=settings("model"),
    log:
        ANY.log("train_promp", "{model}"),
    benchmark:
        ANY.benchmark("train_promp", "{model}")
    shell:
        "prosip train --time-indexed --features {input} --series {wildcards.model} --out {output.model} --settings '{params.settings}' > {log} 2>&1"


rule train_curvature:
    # the sub-models with the other curvature scale, for the generalization table
    input:
        ANY.features(),
    output:
        model=ANY.model("{model}", "models_{curvature}"),
        sidecar=sidecar_path(ANY.model("{model}", "models_{curvature}")),
    params:
        settings=settings("model"),
    log:
        ANY.log("train_curvature", "{curvature}/{model}"),
    benchmark:
        ANY.benchmark("train_curvature", "{curvature}/{model}")
    shell:
        "prosip train --curvature {wildcards.curvature} --features {input} --series {wildcards.model} --out {output.model} --settings '{params.settings}' > {log} 2>&1"


# The leave-one-trial-out comparison, one job per held-out series (they run in parallel), then
# pooled per method and series.
rule evaluate_model:
    input:
        ANY.features(),
    output:
        table=ANY.model_evaluation("{series}"),
        metadata=sidecar_path(ANY.model_evaluation("{series}")),
    params:
        settings=settings("model", "evaluation"),
    log:
        ANY.log("evaluate_model", "{series}"),
    benchmark:
        ANY.benchmark("evaluate_model", "{series}")
    shell:
        "prosip evaluate-model --features {input} --series {wildcards.series} --out {output.table} --settings '{params.settings}' > {log} 2>&1"


rule model_evaluation:
    input:
        lambda w: [
            layout(w).results.model_evaluation(series)
            for series in dict.fromkeys(s for s, _ in layout(w).trials)
        ],
    output:
        table=ANY.report("model_evaluation.csv"),
        metadata=sidecar_path(ANY.report("model_evaluation.csv")),
    log:
        ANY.log("model_evaluation", "model_evaluation"),
    benchmark:
        ANY.benchmark("model_evaluation", "model_evaluation")
    shell:
        "prosip report-model-evaluation {input} --out {output.table} > {log} 2>&1"
