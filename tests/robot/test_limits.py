"""The limits: checked on construction, peak ratios at and between samples, the worst excess."""

from __future__ import annotations

import numpy as np
import pytest

from prosip.errors import ConfigError
from prosip.robot.limits import Limits, limit_report, worst_excess
from prosip.robot.trajectory import Trajectory
from tests.robot.robots import TCP, manipulator


def test_limit_report_finds_velocity_and_acceleration_peaks_that_fall_between_samples() -> None:
    model = manipulator()
    omega, amplitude, step = 2.0 * np.pi, 0.4, 0.05
    t = np.linspace(0.0, 20 * step, 21)
    # Speed and acceleration both peak half a step after a sample.
    phase = np.tile(omega * (t - 5.5 * step), (6, 1)).T
    q = amplitude * np.sin(phase)
    qd = amplitude * omega * np.cos(phase)
    qdd = -amplitude * omega**2 * np.sin(phase)
    tr = Trajectory(t, t, q, qd, qdd, np.zeros_like(q), np.zeros((len(t), 4, 4)))
    limits = (np.ones(6), np.ones(6), np.full(6, 1e3), 100.0)
    at_samples = limit_report(tr, model, TCP, *limits, oversampling=1)
    between = limit_report(tr, model, TCP, *limits, oversampling=8)
    assert at_samples["velocity"] < 0.995 * amplitude * omega
    assert at_samples["acceleration"] < 0.999 * amplitude * omega**2
    assert between["velocity"] == pytest.approx(amplitude * omega, rel=1e-5)
    assert between["acceleration"] == pytest.approx(amplitude * omega**2, rel=1e-5)


def test_the_worst_excess_names_the_limit_the_joint_and_the_percentage() -> None:
    ratios = {
        "velocity": np.array([0.5, 1.01]),
        "acceleration": np.array([0.9, 1.013, 1.0]),
        "torque": np.array([0.2, 0.3]),
        "tcp_speed": np.array([0.99]),
    }
    assert worst_excess(ratios) == "the acceleration limit of joint 1 by 1.3 %"
    ratios["tcp_speed"] = np.array([1.2])
    assert worst_excess(ratios) == "the tcp_speed limit by 20 %"


@pytest.mark.parametrize(
    ("velocity", "tcp_speed", "match"),
    [
        (np.ones(5), 1.0, r"velocity limits are \[1.0, 1.0, 1.0, 1.0, 1.0\]; expected 6"),
        (np.array([1.0, 1.0, 1.0, 1.0, 1.0, np.inf]), 1.0, "velocity limits"),
        (np.ones(6), 0.0, "tcp_speed is 0.0 m/s"),
    ],
)
def test_a_limit_that_is_not_finite_and_positive_a_joint_is_a_config_error(
    velocity: np.ndarray, tcp_speed: float, match: str
) -> None:
    with pytest.raises(ConfigError, match=match):
        Limits.checked(6, velocity, np.ones(6), np.ones(6), tcp_speed)
