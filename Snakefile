# prosip: the ProSIP chain from raw tracking exports to validated robot trajectories (README).
from snakemake.utils import min_version, validate

min_version("9.0")


configfile: "config.yaml"


validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/synth.smk"
include: "workflow/rules/dataset.smk"
include: "workflow/rules/model.smk"
include: "workflow/rules/paths.smk"
include: "workflow/rules/robot.smk"
include: "workflow/rules/report.smk"


TRAINED_HERE = SOURCE.layout is LAYOUT


rule all:
    input:
        [RESULTS.features(), RESULTS.report("dataset.png")] if TRAINED_HERE else [],
        [RESULTS.report("model_evaluation.csv"), *SOURCE.files()] if TRAINED_HERE else [],
        [RESULTS.motion(o, p) for o, p in PATHS],
        [RESULTS.report("validation.csv")] if PATHS else [],
        [RESULTS.report("generalization.csv")] if GENERATED else [],
        [RESULTS.report("motion_xi.png")] if GENERATED else [],
        [DATA.mesh(o) for o in OBJECTS] if GENERATED else [],
        [RESULTS.reference_check] if GENERATED else [],
    default_target: True
