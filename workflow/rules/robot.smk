# Paper V-D and VI-B.3: every generated motion planned for the 9-DoF platform (IK, TOPP-RA) and
# checked in a MuJoCo simulation of the robot cleaning the object.


rule plan:
    input:
        motion=f"{RESULTS}/motions/{{object}}/{{path}}.parquet",
        features=f"{RESULTS}/dataset/features.parquet",
        description=f"{DATASET}/dataset.yaml",
    output:
        f"{RESULTS}/trajectories/{{object}}/{{path}}.parquet",
    params:
        settings=settings("robot"),
    log:
        logfile("plan", "{object}/{path}"),
    benchmark:
        benchfile("plan", "{object}/{path}")
    shell:
        "prosip plan --dataset {input.description} --motion {input.motion} --features {input.features} --settings '{params.settings}' --out {output} > {log} 2>&1"


rule simulate:
    input:
        trajectory=f"{RESULTS}/trajectories/{{object}}/{{path}}.parquet",
        description=f"{DATASET}/dataset.yaml",
        mesh=lambda w: f"{DATASET}/{OBJECT_FILES[w.object]}",
    output:
        f"{RESULTS}/validation/{{object}}/{{path}}.json",
    params:
        settings=settings("simulation"),
    log:
        logfile("simulate", "{object}/{path}"),
    benchmark:
        benchfile("simulate", "{object}/{path}")
    shell:
        "prosip simulate --dataset {input.description} --object {wildcards.object} --trajectory {input.trajectory} --settings '{params.settings}' --out {output} > {log} 2>&1"


rule validation:
    input:
        [f"{RESULTS}/validation/{o}/{p}.json" for o, p in PATHS],
    output:
        table=f"{RESULTS}/report/validation.csv",
        markdown=f"{RESULTS}/report/validation.md",
    log:
        logfile("validation", "validation"),
    benchmark:
        benchfile("validation", "validation")
    shell:
        "prosip report-validation {input} --out {output.table} --markdown {output.markdown} > {log} 2>&1"
