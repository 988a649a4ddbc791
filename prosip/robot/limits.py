"""The limits a timed trajectory must keep, and how far a trajectory is from them.

Every limit is symmetric: |qd| <= velocity, |qdd| <= acceleration, |tau| <= torque per joint,
and the TCP's translational speed <= tcp_speed. A trajectory is measured by its peak ratios
|value| / limit at and between its samples (:mod:`prosip.robot.between_samples`); <= 1 is
within the limit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from prosip.errors import ConfigError
from prosip.robot.between_samples import DenseStates, dense_states
from prosip.robot.chain import Chain
from prosip.robot.trajectory import Trajectory

__all__ = [
    "CORRECTION_SLACK",
    "LIMIT_NAMES",
    "Limits",
    "limit_report",
    "within",
    "worst_excess",
]

FloatArray = NDArray[np.float64]

LIMIT_NAMES = ("velocity", "acceleration", "torque", "tcp_speed")
"""Keys of the peak ratios (:meth:`Limits.ratios`, :func:`limit_report`)."""

CORRECTION_SLACK = 1e-3
"""Shrink a limit or slow down by this fraction beyond the measured excess, so that a peak that
scales with the correction is cleared at once instead of being approached from above."""


@dataclass(frozen=True)
class Limits:
    """Symmetric limits of a robot.

    Attributes:
        velocity: (dof,) joint speed limits |qd| [rad/s, m/s].
        acceleration: (dof,) joint acceleration limits |qdd| [rad/s^2, m/s^2].
        torque: (dof,) joint torque and force limits |tau| [N m, N].
        tcp_speed: TCP speed limit [m/s].
    """

    velocity: FloatArray
    acceleration: FloatArray
    torque: FloatArray
    tcp_speed: float

    @classmethod
    def checked(
        cls,
        dof: int,
        velocity: ArrayLike,
        acceleration: ArrayLike,
        effort: ArrayLike,
        tcp_speed: float,
    ) -> Limits:
        """The limits of a robot with ``dof`` joints, checked.

        Raises:
            ConfigError: a joint limit is not one finite value > 0 a joint, or the TCP speed is
                not finite and > 0.
        """
        arrays = []
        for name, values in (
            ("velocity", velocity),
            ("acceleration", acceleration),
            ("effort", effort),
        ):
            limit = np.asarray(values, dtype=float)
            if limit.shape != (dof,) or not (np.isfinite(limit).all() and (limit > 0).all()):
                raise ConfigError(
                    f"{name} limits are {limit.tolist()}; expected {dof} finite values > 0, "
                    "one a joint"
                )
            arrays.append(limit)
        if not (math.isfinite(tcp_speed) and tcp_speed > 0):
            raise ConfigError(f"tcp_speed is {tcp_speed} m/s; it must be finite and > 0")
        return cls(arrays[0], arrays[1], arrays[2], tcp_speed)

    def scaled(self, factor: float) -> Limits:
        """Every limit times ``factor``."""
        return Limits(
            self.velocity * factor,
            self.acceleration * factor,
            self.torque * factor,
            self.tcp_speed * factor,
        )

    def ratios(self, dense: DenseStates) -> dict[str, FloatArray]:
        """Peak |value| / limit per joint (dof,), and (1,) for the TCP speed, keyed by
        :data:`LIMIT_NAMES`."""
        return {
            "velocity": np.abs(dense.qd).max(axis=0) / self.velocity,
            "acceleration": np.abs(dense.qdd).max(axis=0) / self.acceleration,
            "torque": np.abs(dense.tau).max(axis=0) / self.torque,
            "tcp_speed": np.array([dense.tcp_speed.max() / self.tcp_speed]),
        }


def within(ratios: dict[str, FloatArray]) -> bool:
    """Whether no peak ratio of :meth:`Limits.ratios` exceeds 1."""
    return max(float(r.max()) for r in ratios.values()) <= 1.0


def worst_excess(ratios: dict[str, FloatArray]) -> str:
    """'the acceleration limit of joint 2 by 1.3 %': the largest excess among ``ratios``."""
    name = max(ratios, key=lambda k: float(ratios[k].max()))
    ratio = ratios[name]
    where = "" if name == "tcp_speed" else f" of joint {int(np.argmax(ratio))}"
    return f"the {name} limit{where} by {100.0 * (float(ratio.max()) - 1.0):.2g} %"


def limit_report(
    trajectory: Trajectory,
    model: pin.Model,
    tcp_frame: str,
    velocity: ArrayLike,
    acceleration: ArrayLike,
    effort: ArrayLike,
    tcp_speed: float,
    *,
    oversampling: int = 4,
) -> dict[str, float]:
    """Peak |value| / limit of a trajectory, checked at and between its samples.

    Args:
        trajectory: the sampled trajectory.
        model: the robot it was timed for.
        tcp_frame: name of the TCP frame in ``model``.
        velocity: (dof,) joint speed limits [rad/s, m/s].
        acceleration: (dof,) joint acceleration limits [rad/s^2, m/s^2].
        effort: (dof,) joint torque and force limits [N m, N].
        tcp_speed: TCP speed limit [m/s].
        oversampling: instants checked per sample interval (1: the samples only).

    Returns:
        ``{"velocity", "acceleration", "torque", "tcp_speed"}``: the largest ratio over joints
        and instants; <= 1 means within the limits.

    Raises:
        ConfigError: ``oversampling`` < 1, a malformed limit, an unknown frame or a model with
            a joint with nq != nv.
    """
    if oversampling < 1:
        raise ConfigError(f"oversampling is {oversampling}; it must be >= 1")
    limits = Limits.checked(model.nv, velocity, acceleration, effort, tcp_speed)
    chain = Chain.of(model, tcp_frame)
    ratios = limits.ratios(dense_states(chain, trajectory, oversampling))
    return {name: float(ratios[name].max()) for name in LIMIT_NAMES}
