"""MuJoCo validation of a planned cleaning trajectory.

Modules: ``scene`` (the platform with a compliant sponge, actuators, and the object as one thin
prism per face near the path), ``controller`` (servoed linear axes and a task-space impedance on
the arm), ``cleaning`` (the cleaned surface and the faces near a path), ``clearance`` (the arm's
links against the whole object), ``validation`` (run the simulation and reduce it to metrics),
``metrics`` (the metrics and their JSON record) and ``report`` (a row of the validation table).
"""

from prosip.sim.cleaning import cleaned_faces, faces_near_path
from prosip.sim.controller import (
    ControllerGains,
    Reference,
    TaskSpaceImpedance,
    reference_at_steps,
)
from prosip.sim.metrics import ValidationMetrics, metrics_from_record, record_from_metrics
from prosip.sim.scene import GeomRole, Scene, SceneConfig, SpongeFriction, build_scene
from prosip.sim.validation import (
    SimulationRun,
    Validation,
    ValidationConfig,
    simulate,
    validate_trajectory,
    validation_metrics,
)

__all__ = [
    "ControllerGains",
    "GeomRole",
    "Reference",
    "Scene",
    "SceneConfig",
    "SimulationRun",
    "SpongeFriction",
    "TaskSpaceImpedance",
    "Validation",
    "ValidationConfig",
    "ValidationMetrics",
    "build_scene",
    "cleaned_faces",
    "faces_near_path",
    "metrics_from_record",
    "record_from_metrics",
    "reference_at_steps",
    "simulate",
    "validate_trajectory",
    "validation_metrics",
]
