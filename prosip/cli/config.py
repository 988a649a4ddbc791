"""The sections of ``config.yaml``, the settings class each one is read into, and the check of
the workflow's configuration that the Snakefile runs before any rule."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from prosip.errors import ConfigError, SettingError
from prosip.settings import Settings, settings_from_dict

__all__ = ["WORKFLOW_KEYS", "check_workflow_config", "section_classes"]

WORKFLOW_KEYS = ("dataset", "demo", "models")
"""Top-level keys that are no stage's settings: what the workflow runs on."""


def section_classes() -> dict[str, type[Settings]]:
    """The settings class of every section, in the order of ``config.yaml`` (imported when
    asked for: the simulation's settings bring in MuJoCo)."""
    from prosip.dataset.annotation import PathsConfig
    from prosip.dataset.filtering import FilterConfig
    from prosip.dataset.projection import ProjectionConfig
    from prosip.dataset.segmentation import SegmentationConfig
    from prosip.geometry.curvature import SurfaceConfig
    from prosip.model.aggregation import ConditioningConfig
    from prosip.model.config import ModelConfig
    from prosip.model.evaluation import EvaluationConfig
    from prosip.robot.planning import PlanConfig
    from prosip.sim.validation import ValidationConfig
    from prosip.synth.world import SynthConfig

    return {
        "synth": SynthConfig,
        "filter": FilterConfig,
        "segmentation": SegmentationConfig,
        "projection": ProjectionConfig,
        "surface": SurfaceConfig,
        "paths": PathsConfig,
        "model": ModelConfig,
        "conditioning": ConditioningConfig,
        "evaluation": EvaluationConfig,
        "robot": PlanConfig,
        "simulation": ValidationConfig,
    }


def check_workflow_config(
    config: Mapping[str, Any],
    workflow_file: Path,
    given: Sequence[Path],
    schema: Path,
    command_line: Mapping[str, Any] | None = None,
) -> None:
    """Refuse a workflow configuration that a stage would refuse, before any rule runs.

    Snakemake merges ``config.yaml`` (``workflow_file``), the ``--configfile`` files
    (``given``) and ``--config`` (``command_line``) into ``config``. The given files together
    must be complete (one whole file, or a whole file and others that override some of it): a
    key they lack would silently take ``config.yaml``'s value, and a file cut short looks like
    a valid one. Single settings are changed with ``--config``.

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
    sources.extend(files)
    sources.append(("--config", command_line or {}))
    fault = _fault(config, read_yaml(schema, "workflow schema", {"type": "object"}))
    if fault is not None:
        keys, problem = fault
        where = f"{'.'.join(keys)}: " if keys else ""
        raise ConfigError(f"{where}{_shortened(problem)}", path=_source_of(sources, keys))


def _shortened(problem: str, limit: int = 200) -> str:
    """A problem on one line of at most ``limit`` characters (jsonschema quotes whole values)."""
    line = " ".join(problem.split())
    return line if len(line) <= limit else line[: limit - 3] + "..."


def _fault(config: Mapping[str, Any], schema: dict[str, Any]) -> tuple[list[str], str] | None:
    """The first fault of the merged configuration (its key path and what is wrong): against
    the schema, a non-finite number, or a value a section's settings refuse."""
    from prosip.io.yamlfile import non_finite, schema_fault

    found = schema_fault(config, schema)
    if found is not None:
        keys, err = found
        if (
            err.validator == "additionalProperties"
            and isinstance(err.instance, Mapping)
            and isinstance(err.schema, Mapping)
        ):
            valid = err.schema.get("properties", {})
            unknown = sorted(str(key) for key in err.instance if key not in valid)
            return [*keys, unknown[0]], f"is not a setting; valid: {', '.join(valid)}"
        return keys, err.message
    number = non_finite(config)
    if number is not None:
        return number[0], f"{number[1]} is not a finite number"
    for section, cls in section_classes().items():
        try:
            settings_from_dict(cls, config.get(section, {}), section)
        except SettingError as error:
            return [*error.owner.split("."), *([error.key] if error.key else [])], error.problem
    return None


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
