# Paper V-C and VI-B: new surface paths on (unseen) objects, the motions the models generate on
# them, and, in the demo world, their errors against the demonstrator's own motion.

PATHS = LAYOUT.paths


def path_file(obj, name):
    return f"{DATASET}/paths/{obj}/{name}.yaml"


if GENERATED:

    rule demo_paths:
        input:
            f"{DATASET}/dataset.yaml",
            [f"{DATASET}/objects/{o}.ply" for o in OBJECTS],
        output:
            [path_file(o, p) for o, p in PATHS],
        log:
            logfile("demo_paths", "demo_paths"),
        benchmark:
            benchfile("demo_paths", "demo_paths")
        shell:
            "prosip synth-paths {DATASET} > {log} 2>&1"


rule annotate:
    input:
        path=path_file("{object}", "{path}"),
        # A transferred path reads its source's file: every path file of the dataset is input.
        files=[path_file(o, p) for o, p in PATHS],
        surface=f"{RESULTS}/objects/{{object}}/curvature.npz",
        description=f"{DATASET}/dataset.yaml",
    output:
        f"{RESULTS}/paths/{{object}}/{{path}}.parquet",
    log:
        logfile("annotate", "{object}/{path}"),
    benchmark:
        benchfile("annotate", "{object}/{path}")
    shell:
        "prosip annotate --dataset {input.description} --path-file {input.path} --surface {input.surface} --spacing {config[paths][spacing]} --out {output} > {log} 2>&1"


rule train_promp:
    input:
        f"{RESULTS}/dataset/features.parquet",
    output:
        f"{RESULTS}/models_promp/{{model}}.npz",
        f"{RESULTS}/models_promp/{{model}}.json",
    params:
        settings=json.dumps({**config["model"], "features": "phase"}, separators=(",", ":")),
    log:
        logfile("train_promp", "{model}"),
    benchmark:
        benchfile("train_promp", "{model}")
    shell:
        "prosip train --features {input} --series {wildcards.model} --out {output[0]} --settings '{params.settings}' > {log} 2>&1"


rule condition:
    input:
        models=[f"{RESULTS}/models/{m}.npz" for m in MODELS],
        path=f"{RESULTS}/paths/{{object}}/{{path}}.parquet",
    output:
        f"{RESULTS}/motions/{{object}}/{{path}}.parquet",
    log:
        logfile("condition", "{object}/{path}"),
    benchmark:
        benchfile("condition", "{object}/{path}")
    shell:
        "prosip condition --models {input.models} --path {input.path} --out {output} > {log} 2>&1"


rule condition_promp:
    input:
        models=[f"{RESULTS}/models_promp/{m}.npz" for m in MODELS],
        path=f"{RESULTS}/paths/{{object}}/{{path}}.parquet",
    output:
        f"{RESULTS}/motions/{{object}}/{{path}}.promp_time.parquet",
    log:
        logfile("condition_promp", "{object}/{path}"),
    benchmark:
        benchfile("condition_promp", "{object}/{path}")
    shell:
        "prosip condition --models {input.models} --path {input.path} --out {output} > {log} 2>&1"


rule predict_kernel:
    input:
        features=f"{RESULTS}/dataset/features.parquet",
        path=f"{RESULTS}/paths/{{object}}/{{path}}.parquet",
    output:
        f"{RESULTS}/motions/{{object}}/{{path}}.kernel_regression.parquet",
    params:
        settings=settings("model"),
        kernel=json.dumps(config["evaluation"]["kernel"], separators=(",", ":")),
    log:
        logfile("predict_kernel", "{object}/{path}"),
    benchmark:
        benchfile("predict_kernel", "{object}/{path}")
    shell:
        "prosip predict-kernel --features {input.features} --path {input.path} --settings '{params.settings}' --kernel-settings '{params.kernel}' --out {output} > {log} 2>&1"


rule evaluate:
    input:
        path_file=path_file("{object}", "{path}"),
        path=f"{RESULTS}/paths/{{object}}/{{path}}.parquet",
        surface=f"{RESULTS}/objects/{{object}}/curvature.npz",
        prosip=f"{RESULTS}/motions/{{object}}/{{path}}.parquet",
        promp=f"{RESULTS}/motions/{{object}}/{{path}}.promp_time.parquet",
        kernel=f"{RESULTS}/motions/{{object}}/{{path}}.kernel_regression.parquet",
        description=f"{DATASET}/dataset.yaml",
    output:
        f"{RESULTS}/evaluation/{{object}}/{{path}}.csv",
    log:
        logfile("evaluate", "{object}/{path}"),
    benchmark:
        benchfile("evaluate", "{object}/{path}")
    shell:
        "prosip evaluate --dataset {input.description} --path-file {input.path_file} --path {input.path} --surface {input.surface} --motion prosip={input.prosip} promp_time={input.promp} kernel_regression={input.kernel} --out {output} > {log} 2>&1"


rule generalization:
    input:
        [f"{RESULTS}/evaluation/{o}/{p}.csv" for o, p in PATHS],
    output:
        table=f"{RESULTS}/report/generalization.csv",
        markdown=f"{RESULTS}/report/generalization.md",
    log:
        logfile("generalization", "generalization"),
    benchmark:
        benchfile("generalization", "generalization")
    shell:
        "prosip report-generalization {input} --out {output.table} --markdown {output.markdown} > {log} 2>&1"


if GENERATED:

    rule figure_motions:
        # Paper Fig. 7 and 8: the training edge on the original and on the twisted sink.
        input:
            f"{RESULTS}/motions/sink_a/front_edge_ltr.parquet",
            f"{RESULTS}/motions/sink_a_twisted/front_edge_ltr.parquet",
        output:
            xi=f"{RESULTS}/report/motion_xi.png",
            weights=f"{RESULTS}/report/motion_weights.png",
        log:
            logfile("figure_motions", "figure_motions"),
        benchmark:
            benchfile("figure_motions", "figure_motions")
        shell:
            "prosip figure-motions --motions {input} --labels sink_a sink_a_twisted --xi-out {output.xi} --weights-out {output.weights} > {log} 2>&1"
