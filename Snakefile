# prosip: the ProSIP chain from raw tracking exports to validated robot trajectories (README).
import sys
from pathlib import Path

from snakemake.utils import min_version, validate

from prosip.cli.config import check_workflow_config
from prosip.errors import ProsipError

min_version("9.0")


configfile: "config.yaml"


# One line naming the file and the key of a bad setting, before Snakemake's own check (which
# prints the whole schema) and before any rule runs.
try:
    check_workflow_config(
        config,
        Path(workflow.basedir) / "config.yaml",
        workflow.overwrite_configfiles,
        Path(workflow.basedir) / "workflow/schemas/config.schema.yaml",
        workflow.config_settings.config,
    )
except ProsipError as error:
    sys.exit(f"prosip workflow: error: {error}")
validate(config, "workflow/schemas/config.schema.yaml")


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
