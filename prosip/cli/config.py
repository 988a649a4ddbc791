"""``config.yaml`` as one typed tree, :class:`WorkflowConfig`, and the one check of the
workflow's configuration, which the Snakefile runs before any rule.

Every default, range and description of the workflow's settings lives in the settings
dataclasses: the sections' classes and the few keys of the workflow itself here.
``workflow/schemas/config.schema.yaml`` is made from them (``prosip config-schema``), and
nothing reads it back. Importing this module imports every stage (MuJoCo among them): the verbs
import it when they run.
"""

from __future__ import annotations

import typing
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from prosip.dataset.annotation import PathsConfig
from prosip.dataset.filtering import FilterConfig
from prosip.dataset.projection import ProjectionConfig
from prosip.dataset.segmentation import SegmentationConfig
from prosip.errors import ConfigError, SettingError
from prosip.geometry.curvature import SurfaceConfig
from prosip.model.aggregation import ConditioningConfig
from prosip.model.config import ModelConfig
from prosip.model.evaluation import EvaluationConfig
from prosip.robot.planning import PlanConfig
from prosip.settings import (
    Settings,
    dict_from_settings,
    json_schema,
    setting,
    settings_from_dict,
)
from prosip.sim.validation import ValidationConfig
from prosip.synth.world import SynthConfig

__all__ = [
    "SCHEMA_FILE",
    "WorkflowConfig",
    "check_workflow_config",
    "schema_text",
    "section_classes",
]

SCHEMA_FILE = Path("workflow/schemas/config.schema.yaml")
"""Where the schema made from :class:`WorkflowConfig` is committed, in the project folder."""


@dataclass(frozen=True)
class WorkflowConfig(Settings):
    """prosip workflow configuration (config.yaml)

    The first four keys say what the workflow runs on and how it groups its jobs; every other
    one is a section of settings, read by the verbs of its stage (``--settings``).
    """

    dataset: str = setting(
        "data/demo",
        doc="dataset folder holding dataset.yaml, objects/, demos/ (results go to "
        "results/<its name>)",
    )
    demo: str = setting(
        "data/demo",
        doc="the folder of the demo world; when `dataset` is this folder, the first rule "
        "generates it with `prosip synth`",
    )
    models: str | None = setting(
        None,
        doc="where the models come from; null trains them on the dataset's own "
        "demonstrations, a dataset folder trains them on that dataset's, any other folder is "
        "read as a folder of sub-model files",
    )
    synth: SynthConfig = setting(factory=SynthConfig, doc="the demo world (prosip synth)")
    filter: FilterConfig = setting(
        factory=FilterConfig,
        doc="gap filling, filtering and downsampling of the tracked recordings (paper IV-A.1)",
    )
    segmentation: SegmentationConfig = setting(
        factory=SegmentationConfig,
        doc="free motion and interaction of every demonstration (paper IV-A.3)",
    )
    projection: ProjectionConfig = setting(
        factory=ProjectionConfig,
        doc="projection of the interaction onto the surface (paper IV-A.4)",
    )
    surface: SurfaceConfig = setting(
        factory=SurfaceConfig, doc="the objects' principal curvatures and their normalisation"
    )
    paths: PathsConfig = setting(
        factory=PathsConfig,
        doc="new surface paths (data/<ds>/paths/<object>/<path>.yaml) as tables",
    )
    model: ModelConfig = setting(factory=ModelConfig, doc="the ProSIP model (paper Section V)")
    conditioning: ConditioningConfig = setting(
        factory=ConditioningConfig, doc="generating a motion on a path (paper V-C)"
    )
    evaluation: EvaluationConfig = setting(
        factory=EvaluationConfig,
        doc="leave-one-trial-out comparison of ProSIP with the baselines",
    )
    robot: PlanConfig = setting(
        factory=PlanConfig,
        doc="planning the generated motions for the 9-DoF platform (the platform itself is in "
        "dataset.yaml)",
    )
    simulation: ValidationConfig = setting(
        factory=ValidationConfig,
        doc="the MuJoCo validation of every trajectory (paper V-D, VI-B.3)",
    )


def section_classes() -> dict[str, type[Settings]]:
    """The settings class of every section, in the order of ``config.yaml``."""
    hints = typing.get_type_hints(WorkflowConfig)
    return {
        name: hint
        for name, hint in hints.items()
        if isinstance(hint, type) and issubclass(hint, Settings)
    }


def schema_text() -> str:
    """``workflow/schemas/config.schema.yaml`` as it must be committed."""
    header = (
        "# Generated from the settings dataclasses (prosip/cli/config.py: WorkflowConfig) by\n"
        f"#   prosip config-schema --out {SCHEMA_FILE.as_posix()}\n"
        "# Do not edit: change a setting's default, range or description in its dataclass.\n"
    )
    body = yaml.dump(json_schema(WorkflowConfig), Dumper=_SchemaDumper, sort_keys=False, width=88)
    return header + body


class _SchemaDumper(yaml.SafeDumper):
    """YAML with lists of plain values on one line (``default: [12, 11, 11, 11]``)."""


def _list(dumper: yaml.SafeDumper, values: list[Any]) -> yaml.Node:
    flow = not any(isinstance(value, dict | list) for value in values)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", values, flow_style=flow)


_SchemaDumper.add_representer(list, _list)


def check_workflow_config(
    config: Mapping[str, Any],
    workflow_file: Path,
    given: Sequence[Path],
    command_line: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """The workflow's configuration read into :class:`WorkflowConfig`, as plain values with
    every default filled in; refused, before any rule runs, if a stage would refuse it.

    Snakemake merges ``config.yaml`` (``workflow_file``), the ``--configfile`` files
    (``given``) and ``--config`` (``command_line``) into ``config``. The given files together
    must be complete (one whole file, or a whole file and others that override some of it): a
    key they lack would silently take ``config.yaml``'s value, and a file cut short looks like
    a valid one. Single settings are changed with ``--config``.

    Returns:
        every key of :class:`WorkflowConfig`, those of ``config`` first in its order and then
        the defaults it lacks (as Snakemake's schema validation filled them in), so that the
        rules' ``--settings`` read as they did.

    Raises:
        ConfigError: one line naming the file the faulty key comes from (``--config`` for the
            command line) and the key: a given file that is not YAML or lacks a key of
            ``config.yaml``, an unknown key, a value of the wrong type, out of range or not
            finite.
    """
    from prosip.io.yamlfile import read_yaml

    template = read_yaml(workflow_file, "workflow configuration", {"type": "object"})
    sources: list[tuple[str, Mapping[str, Any]]] = [(str(workflow_file), template)]
    files = [
        (str(path), read_yaml(path, "configuration file", {"type": "object"})) for path in given
    ]
    _check_complete(template, files, workflow_file)
    sources.extend(files)
    sources.append(("--config", command_line or {}))
    try:
        checked = settings_from_dict(WorkflowConfig, config, "")
    except SettingError as error:
        blamed = _source_of(sources, _key_path(error))
        raise ConfigError(_shortened(str(error)), path=blamed) from None
    return _ordered_as(config, dict_from_settings(checked))


def _check_complete(
    template: Mapping[str, Any], files: Sequence[tuple[str, Any]], workflow_file: Path
) -> None:
    """Refuse ``--configfile`` files that together lack a key of ``config.yaml``."""
    merged: dict[str, Any] = {}
    for _, raw in files:
        merged = _merged(merged, raw)
    missing = _missing_keys(template, merged) if files else []
    if missing:
        raise ConfigError(
            f"lacks {', '.join(missing[:5])}{' ...' if len(missing) > 5 else ''} of "
            f"{workflow_file.name}: the --configfile files replace it whole (copy it and edit "
            "the copy); to change single settings use --config key=value",
            path=files[-1][0],
        )


def _key_path(error: SettingError) -> list[str]:
    """The keys from the top of the configuration to the faulty one (``synth.trials[2]``:
    ``["synth", "trials"]``)."""
    keys = [*error.owner.split("."), error.key.partition("[")[0]]
    return [key for key in keys if key]


def _shortened(problem: str, limit: int = 200) -> str:
    """A problem on one line of at most ``limit`` characters (a message quotes whole values)."""
    line = " ".join(problem.split())
    return line if len(line) <= limit else line[: limit - 3] + "..."


def _ordered_as(given: Mapping[str, Any], plain: dict[str, Any]) -> dict[str, Any]:
    """``plain`` with the keys of ``given`` first, in its order (nested mappings alike), then
    the others in their own order."""
    ordered = {
        key: _ordered_as(given[key], plain[key])
        if isinstance(plain[key], dict) and isinstance(given[key], Mapping)
        else plain[key]
        for key in given
    }
    return ordered | {key: value for key, value in plain.items() if key not in ordered}


def _merged(base: Mapping[str, Any], update: Mapping[str, Any]) -> dict[str, Any]:
    """``base`` updated by ``update``, mappings merged key by key (as Snakemake does)."""
    merged = dict(base)
    for key, value in update.items():
        old = merged.get(key)
        both = isinstance(old, Mapping) and isinstance(value, Mapping)
        merged[key] = _merged(old, value) if both else value  # type: ignore[arg-type]
    return merged


def _missing_keys(
    template: Mapping[str, Any], raw: Mapping[str, Any], where: str = ""
) -> list[str]:
    """The keys (``section.key``) of ``template`` that ``raw`` lacks, depth first."""
    missing = []
    for key, value in template.items():
        name = f"{where}.{key}" if where else str(key)
        if key not in raw:
            missing.append(name)
        elif isinstance(value, Mapping) and isinstance(raw[key], Mapping):
            missing.extend(_missing_keys(value, raw[key], name))
    return missing


def _source_of(sources: Sequence[tuple[str, Mapping[str, Any]]], key_path: Sequence[str]) -> str:
    """The last source that sets the deepest part of ``key_path`` (the one that wins)."""
    for depth in range(len(key_path), 0, -1):
        for name, raw in reversed(sources):
            if _has(raw, key_path[:depth]):
                return name
    return sources[0][0]


def _has(raw: Any, keys: Sequence[str]) -> bool:
    for key in keys:
        if not isinstance(raw, Mapping) or key not in raw:
            return False
        raw = raw[key]
    return True
