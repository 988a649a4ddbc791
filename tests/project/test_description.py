from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from prosip.errors import ConfigError
from prosip.project.description import DatasetDescription, read_description
from prosip.robot.platform import PlatformConfig
from prosip.settings import settings_from_dict

_POSE = {"position": [0.5, 0.0, -0.1], "quaternion_wxyz": [0.0, 0.0, 0.0, 1.0]}


def _description(robot: dict[str, Any] | None = None) -> dict[str, Any]:
    raw: dict[str, Any] = {
        "name": "lab",
        "rigid_body": "sponge",
        "training_object": "sink",
        "tool": {
            "sponge_size": [0.1, 0.07, 0.04],
            "T_body_tool": {"position": [0, 0, 0], "quaternion_wxyz": [1, 0, 0, 0]},
        },
        "sessions": {"s1": {"T_object_tracking": _POSE}},
        "objects": {"sink": "objects/sink.ply"},
        "series": {"ltr": {"object": "sink", "session": "s1"}},
    }
    if robot is not None:
        raw["robot"] = robot
    return raw


def _write(tmp_path: Path, raw: dict[str, Any]) -> Path:
    path = tmp_path / "dataset.yaml"
    path.write_text(yaml.safe_dump(raw), encoding="utf-8")
    return path


def _platform(description: DatasetDescription) -> PlatformConfig:
    """The platform settings the description gives, as the robot reads them."""
    return settings_from_dict(PlatformConfig, description.platform, "robot")


def test_description_without_robot_section_has_the_default_platform(tmp_path: Path) -> None:
    description = read_description(_write(tmp_path, _description()))
    assert _platform(description).gantry_travel == 1.0
    assert _platform(description).sponge_size == (0.1, 0.07, 0.04)
    with pytest.raises(ConfigError, match=r"robot.objects has no pose for object 'sink'"):
        description.T_robot_object("sink")


def test_description_reads_gantry_holder_and_object_poses(tmp_path: Path) -> None:
    robot = {
        "gantry": {"travel": 0.8, "velocity": 0.3, "force": 250.0},
        "holder": {"plate_thickness": 0.02},
        "arm_mount": [0.0, 0.1, 0.2],
        "objects": {"sink": _POSE},
    }
    description = read_description(_write(tmp_path, _description(robot)))
    platform = _platform(description)
    assert (platform.gantry_travel, platform.gantry_velocity) == (0.8, 0.3)
    assert (platform.gantry_force, platform.plate_thickness) == (250.0, 0.02)
    assert platform.arm_mount == (0.0, 0.1, 0.2)
    T = description.T_robot_object("sink")
    # quaternion (0, 0, 0, 1): half a turn about z
    np.testing.assert_allclose(T[:3, :3], np.diag([-1.0, -1.0, 1.0]), atol=1e-12)
    np.testing.assert_allclose(T[:3, 3], [0.5, 0.0, -0.1])


def test_description_refuses_a_negative_gantry_travel(tmp_path: Path) -> None:
    path = _write(tmp_path, _description({"gantry": {"travel": -1.0}}))
    with pytest.raises(ConfigError, match="travel") as error:
        read_description(path)
    assert error.value.path == path


def test_description_refuses_an_unknown_robot_key(tmp_path: Path) -> None:
    path = _write(tmp_path, _description({"gripper": {}}))
    with pytest.raises(ConfigError, match="gripper"):
        read_description(path)


def test_a_dataset_of_objects_and_paths_only_needs_no_demonstration_fields(tmp_path: Path) -> None:
    raw = {
        "name": "mylab",
        "tool": {"sponge_size": [0.09, 0.06, 0.03]},
        "objects": {"basin": {"file": "objects/basin.obj", "units": "mm"}, "tub": "tub.ply"},
    }
    description = read_description(_write(tmp_path, raw))
    assert description.series == {} and description.T_body_tool is None
    assert description.object_scales == {"basin": 0.001, "tub": 1.0}
    assert description.mesh_path("basin") == tmp_path / "objects/basin.obj"
    with pytest.raises(ConfigError, match=r"series 'ltr' is not in the dataset \(none\)"):
        description.calibration("ltr")


def test_series_need_the_fields_that_describe_demonstrations(tmp_path: Path) -> None:
    raw = _description()
    del raw["rigid_body"]
    with pytest.raises(ConfigError, match="rigid_body"):
        read_description(_write(tmp_path, raw))
    raw = _description()
    del raw["tool"]["T_body_tool"]
    with pytest.raises(ConfigError, match="T_body_tool"):
        read_description(_write(tmp_path, raw))


def test_an_object_unit_that_is_not_a_length_unit_is_refused(tmp_path: Path) -> None:
    raw = _description()
    raw["objects"]["sink"] = {"file": "objects/sink.ply", "units": "inch"}
    with pytest.raises(ConfigError, match="at objects/sink"):
        read_description(_write(tmp_path, raw))
