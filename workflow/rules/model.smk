# Paper Section V: one sub-model per series and the combined one (k = 0), trained as separate
# jobs, the time-indexed ProMP baseline trained the same way, and the leave-one-trial-out
# comparison of ProSIP with both baselines.


rule train:
    input:
        RESULTS.features(),
    output:
        RESULTS.model("{model}"),
        sidecar_path(RESULTS.model("{model}")),
    params:
        settings=settings("model"),
    log:
        logfile("train", "{model}"),
    benchmark:
        benchfile("train", "{model}")
    shell:
        "prosip train --features {input} --series {wildcards.model} --out {output[0]} --settings '{params.settings}' > {log} 2>&1"


rule train_promp:
    input:
        RESULTS.features(),
    output:
        RESULTS.model("{model}", "models_promp"),
        sidecar_path(RESULTS.model("{model}", "models_promp")),
    params:
        settings=settings("model"),
    log:
        logfile("train_promp", "{model}"),
    benchmark:
        benchfile("train_promp", "{model}")
    shell:
        "prosip train --time-indexed --features {input} --series {wildcards.model} --out {output[0]} --settings '{params.settings}' > {log} 2>&1"


rule evaluate_model:
    input:
        RESULTS.features(),
    output:
        RESULTS.report("model_evaluation.csv"),
    params:
        settings=settings("model", "evaluation"),
    log:
        logfile("evaluate_model", "evaluate_model"),
    benchmark:
        benchfile("evaluate_model", "evaluate_model")
    shell:
        "prosip evaluate-model --features {input} --out {output} --settings '{params.settings}' > {log} 2>&1"
