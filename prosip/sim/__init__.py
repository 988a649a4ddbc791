"""MuJoCo validation of a planned cleaning trajectory.

Modules: ``scene`` (the platform with a compliant sponge, actuators, and the object as one thin
prism per face near the path), ``controller`` (servoed linear axes and a task-space impedance on
the arm), ``cleaning`` (the cleaned surface and the faces near a path) and ``validation`` (run
the simulation and reduce it to metrics).
"""

from prosip.sim.cleaning import cleaned_faces, faces_near_path
from prosip.sim.controller import (
    ControllerGains,
    Reference,
    TaskSpaceImpedance,
    reference_at_steps,
)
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
    "build_scene",
    "cleaned_faces",
    "faces_near_path",
    "reference_at_steps",
    "simulate",
    "validate_trajectory",
    "validation_metrics",
]
