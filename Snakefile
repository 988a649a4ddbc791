# prosip: the ProSIP chain from raw tracking exports to validated robot trajectories (README).
import sys
from pathlib import Path

from snakemake.utils import min_version

from prosip.cli.config import check_workflow_config
from prosip.errors import ProsipError

min_version("9.0")


configfile: "config.yaml"


# The configuration read into the settings dataclasses (prosip/cli/config.py: WorkflowConfig),
# where every default lives: one line naming the file and the key of a bad setting, before any
# rule runs; then every setting a config file leaves out takes its default.
try:
    config.update(
        check_workflow_config(
            config,
            Path(workflow.basedir) / "config.yaml",
            workflow.overwrite_configfiles,
            workflow.config_settings.config,
        )
    )
except ProsipError as error:
    sys.exit(f"prosip workflow: error: {error}")


include: "workflow/rules/common.smk"
include: "workflow/rules/synth.smk"
include: "workflow/rules/dataset.smk"
include: "workflow/rules/model.smk"
include: "workflow/rules/paths.smk"
include: "workflow/rules/robot.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/record.smk"
include: "workflow/rules/path_stages.smk"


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
        [RESULTS.dataset_recording] if RECORDED else [],
        [RESULTS.recording(o, p) for o, p in PATHS],
        RESULTS.report("index.html"),
    default_target: True
