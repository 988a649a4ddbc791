# Paper Section V: one sub-model per series and the combined one (k = 0), trained as separate
# jobs, and their leave-one-trial-out comparison with the two baselines.

MODELS = ["all", *sorted(SERIES_OBJECT)]


wildcard_constraints:
    model="[^/]+",


rule train:
    input:
        f"{RESULTS}/dataset/features.parquet",
    output:
        f"{RESULTS}/models/{{model}}.npz",
        f"{RESULTS}/models/{{model}}.json",
    params:
        settings=settings("model"),
    log:
        logfile("train", "{model}"),
    benchmark:
        benchfile("train", "{model}")
    shell:
        "prosip train --features {input} --series {wildcards.model} --out {output[0]} --settings '{params.settings}' > {log} 2>&1"


rule evaluate_model:
    input:
        f"{RESULTS}/dataset/features.parquet",
    output:
        f"{RESULTS}/report/model_evaluation.csv",
    params:
        settings=settings("model"),
        kernel=json.dumps(config["evaluation"]["kernel"], separators=(",", ":")),
    log:
        logfile("evaluate_model", "evaluate_model"),
    benchmark:
        benchfile("evaluate_model", "evaluate_model")
    shell:
        "prosip evaluate-model --features {input} --out {output} --settings '{params.settings}' --kernel-settings '{params.kernel}' --point-stride {config[evaluation][point_stride]} > {log} 2>&1"
