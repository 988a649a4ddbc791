"""A robot model with its TCP frame, evaluated at many states: TCP poses, TCP speeds, torques.

The timing and its limit checks evaluate the same three quantities at every waypoint,
gridpoint and sample; :class:`Chain` checks the model and frame once and holds the scratch
``pin.Data`` they share.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from prosip.errors import ConfigError

__all__ = ["Chain"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class Chain:
    """A robot model (every joint with nq = nv) and the index of its TCP frame.

    Attributes:
        model: the robot.
        data: scratch data of ``model``, overwritten by every call.
        frame_id: the TCP frame's index in ``model.frames``.
    """

    model: pin.Model
    data: pin.Data
    frame_id: int

    @classmethod
    def of(cls, model: pin.Model, tcp_frame: str) -> Chain:
        """The chain of ``model`` to its frame ``tcp_frame``.

        Raises:
            ConfigError: the frame is unknown, or the model has a joint with nq != nv.
        """
        if not model.existFrame(tcp_frame):
            names = ", ".join(frame.name for frame in model.frames)
            raise ConfigError(f"the model has no frame {tcp_frame!r}; its frames: {names}")
        if model.nq != model.nv:
            raise ConfigError(
                f"the model has nq = {model.nq} != nv = {model.nv}; only joints with one "
                "coordinate per degree of freedom (revolute, prismatic) are supported"
            )
        return cls(model, model.createData(), int(model.getFrameId(tcp_frame)))

    def tcp_poses(self, q: FloatArray) -> FloatArray:
        """(m, 4, 4) pose of the TCP frame in the model's world (the robot base R) at each
        of the (m, dof) q."""
        poses = np.empty((len(q), 4, 4))
        for k, q_ in enumerate(q):
            pin.framesForwardKinematics(self.model, self.data, q_)
            poses[k] = self.data.oMf[self.frame_id].homogeneous
        return poses

    def tcp_speeds(self, q: FloatArray, qd: FloatArray) -> FloatArray:
        """(m,) |J_v(q) qd|: the TCP's translational speed at each (m, dof) state [m/s].

        J_v is the translational Jacobian in world-aligned axes (pin.LOCAL_WORLD_ALIGNED).
        """
        return np.array(
            [
                np.linalg.norm(
                    pin.computeFrameJacobian(
                        self.model, self.data, q_, self.frame_id, pin.LOCAL_WORLD_ALIGNED
                    )[:3]
                    @ qd_
                )
                for q_, qd_ in zip(q, qd, strict=True)
            ]
        )

    def inverse_dynamics(self, q: FloatArray, qd: FloatArray, qdd: FloatArray) -> FloatArray:
        """(m, dof) joint torques and forces pin.rnea [N m, N] at each of the (m, dof) states."""
        return np.array(
            [pin.rnea(self.model, self.data, *state) for state in zip(q, qd, qdd, strict=True)]
        ).reshape(q.shape)

    def dof_names(self) -> list[str]:
        """The name of the joint each velocity coordinate belongs to."""
        model = self.model
        return [model.names[k] for k in range(1, model.njoints) for _ in range(model.joints[k].nv)]
