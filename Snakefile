# prosip: the ProSIP chain from raw tracking exports to the dataset (see README.md).
from snakemake.utils import min_version, validate

min_version("9.0")


configfile: "config.yaml"


validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/dataset.smk"
include: "workflow/rules/model.smk"
include: "workflow/rules/paths.smk"
include: "workflow/rules/robot.smk"


rule all:
    input:
        f"{RESULTS}/dataset/features.parquet",
        f"{RESULTS}/report/dataset.png",
        [f"{RESULTS}/models/{m}.npz" for m in MODELS],
        f"{RESULTS}/report/model_evaluation.csv",
        [f"{RESULTS}/motions/{o}/{p}.parquet" for o, p in PATHS],
        f"{RESULTS}/report/validation.csv",
        [f"{RESULTS}/report/generalization.csv"] if GENERATED else [],
        [f"{RESULTS}/report/motion_xi.png"] if GENERATED else [],
        [f"{DATASET}/objects/{o}.ply" for o in OBJECTS] if GENERATED else [],
        [f"{RESULTS}/dataset/reference_check.json"] if GENERATED else [],
    default_target: True
