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
include: "workflow/rules/report.smk"
include: "workflow/rules/record.smk"


rule all:
    input:
        final_targets(),
    default_target: True


# The run's outcome on the console: which paths met every target, and how much of each was the
# model extrapolating.
onsuccess:
    if Path(RESULTS.report("validation.csv")).is_file():
        shell(f"prosip summary {RESULTS.report('validation.csv')}")
