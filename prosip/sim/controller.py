"""The compliant controller: servoed linear axes and a task-space impedance on the arm.

The linear axes follow the commanded q_0, q_1 with MuJoCo position actuators (their own
stiffness and damping, implicit in the integrator); the velocity feed-forward is folded into the
servo's set point (kp (q_c + kv/kp qd_c - q) - kv qd = kp (q_c - q) + kv (qd_c - qd)) and the
acceleration feed-forward (M qdd_c) goes to a force actuator next to it. Letting the impedance
drive the axes made them drift to their limits (ROBOT.md).

The seven arm joints are torque-controlled:

    tau = J^T W + qfrc_bias + (M qdd_c)_arm + N^T (k_n (q_c - q) + d_n (qd_c - qd)),

with J the 6x7 arm Jacobian of the rigid ``tcp_rigid`` site and the wrench W = K e + D e_dot,
both in the tool frame: K and D 6x6 diagonal, e the pose error (position, then rotation vector
of R^T R_c), e_dot the twist error. D_i = 2 zeta sqrt(K_i Lambda_ii), Lambda the task-space
inertia of the arm in the tool frame, recomputed as the posture changes: critically damped
per axis for zeta = 1, whatever the posture. The posture term pulls toward the trajectory's
own joints in the null space of J, N = I - J^+ J with the exact pseudoinverse: a damped one
leaks the posture into the task (ROBOT.md).

Where the reference carries a normal force to press with (:attr:`Reference.force`, along the
contact normal n out of the object), the translation along n is force-controlled once the
sponge touches (:class:`ForceGains`): the wrench along n is

    W_n = -(f_c + k_i int (f_c - f) dt + c f_c' / k) - D_n (v . n + f_c' / k),

f the sensed pressing force (low-passed), f_c the command, which starts at the touch force and
moves towards the reference no faster than ``touchdown_rate`` (up at the touchdown, down to 0
as the reference does on the retreat: a guarded touchdown and lift-off), v the TCP's velocity,
D_n critically damping the arm's task-space inertia on the foam pressed flat, k and c that
foam's stiffness and damping (f_c' / k is the speed at which the sponge must sink for the force
to follow the command, c f_c' / k what its damping takes meanwhile). The integral is held
while the command ramps, when the force lags it by design. The damping holds the TCP's own
speed along n, not its speed against the commanded one: the planned approach still moving
down at the touch would otherwise press through the damper (10 N at 20 mm/s) before the
command has risen. The other directions keep the impedance, and push along the commanded
sliding against the friction expected (``friction_feedforward`` times the command).

Beyond ``reach`` past the commanded pose into the object the force law hands over to the
impedance (fully at twice that), so that a sponge that finds no surface is caught. Before the
touch, and without a force in the reference, the impedance holds every direction: the planned
approach ends pressed into the surface by the demonstrated depth, so the impedance makes the
first contact at a few newtons.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.linalg import lapack
from scipy.spatial.transform import Rotation, Slerp

from prosip.errors import ConfigError, InputFormatError
from prosip.settings import Settings, setting
from prosip.sim.scene import Scene

__all__ = ["ControllerGains", "ForceGains", "Reference", "TaskSpaceImpedance", "reference_at_steps"]

FloatArray = NDArray[np.float64]

_SLIDING = 0.01
"""Below this commanded sliding speed [m/s] the friction's feed-forward fades out linearly: a
sponge starting to slide sticks before it slips, and a full push against a drag that is not
there yet shakes it."""


@dataclass(frozen=True)
class ForceGains(Settings):
    """The force control along the contact normal (the module's docstring).

    Attributes:
        touch_force: the sponge touches once it presses with this [N]; the command starts
            there.
        touchdown_rate: the command moves towards the reference at most this fast [N/s].
        integral_gain: k_i [1/s]: the sensed force follows the command with this rate.
        integral_limit: the integral's correction is at most this [N].
        damping_ratio: of D_n against the foam pressed flat [-].
        reach: past the commanded pose into the object by this the force law starts handing
            over to the impedance [m].
        filter_hz: corner of the first-order low-pass on the sensed force [Hz].
        friction_feedforward: the friction coefficient the controller expects: it pushes
            along the commanded sliding with this times the force command, so that the drag
            does not pull the sponge back by drag / K [-]; 0: none.
    """

    touch_force: float = setting(
        1.0, low=0, low_open=True, doc="the sponge touches once it presses with this [N]"
    )
    touchdown_rate: float = setting(
        60.0, low=0, low_open=True, doc="the force command moves at most this fast [N/s]"
    )
    integral_gain: float = setting(10.0, low=0, doc="integral gain of the force error [1/s]")
    integral_limit: float = setting(10.0, low=0, doc="largest correction of the force integral [N]")
    damping_ratio: float = setting(
        1.0, low=0, low_open=True, doc="damping along the normal, against the pressed foam [-]"
    )
    reach: float = setting(
        0.01,
        low=0,
        low_open=True,
        doc="past the commanded pose by this, the force law hands over to the impedance [m]",
    )
    filter_hz: float = setting(
        50.0, low=0, low_open=True, doc="low-pass corner of the sensed force [Hz]"
    )
    friction_feedforward: float = setting(
        0.5,
        low=0,
        high=2.0,
        doc="push along the commanded sliding with this times the force command [-]",
    )


@dataclass(frozen=True)
class ControllerGains(Settings):
    """Gains of the task-space impedance.

    Attributes:
        translation_stiffness: K along the tool's x, y, z [N/m]; soft along z, so that the pad
            stops at the surface with a force of about K_z times the commanded depth.
        rotation_stiffness: K about the tool's x, y, z [N m/rad].
        damping_ratio: zeta of D_i = 2 zeta sqrt(K_i Lambda_ii) [-].
        posture_stiffness: null-space pull toward the commanded joints [N m/rad].
        posture_damping: null-space damping of the joint velocity error [N m s/rad].
        acceleration_feedforward: add M qdd_c to the arm's torques and the axes' forces.
        force: the force control along the contact normal, where the reference has a force.
    """

    translation_stiffness: tuple[float, float, float] = setting(
        (2000.0, 2000.0, 300.0),
        low=0,
        low_open=True,
        doc="impedance along the tool x, y, z [N/m]: soft along the tool normal",
    )
    rotation_stiffness: tuple[float, float, float] = setting(
        (60.0, 60.0, 60.0), low=0, low_open=True, doc="impedance about the tool x, y, z [N m/rad]"
    )
    damping_ratio: float = setting(1.0, low=0, doc="zeta of the task-space damping [-]")
    posture_stiffness: float = setting(
        10.0, low=0, doc="null-space pull towards the commanded joints [N m/rad]"
    )
    posture_damping: float = setting(0.5, low=0, doc="null-space damping [N m s/rad]")
    acceleration_feedforward: bool = setting(
        True, doc="add M qdd of the commanded motion to the torques"
    )
    force: ForceGains = setting(
        factory=ForceGains, doc="force control along the contact normal, with a force to press"
    )

    @property
    def stiffness(self) -> FloatArray:
        """(6,) diagonal of K in the tool frame [N/m, N m/rad]."""
        return np.array([*self.translation_stiffness, *self.rotation_stiffness])


@dataclass(frozen=True)
class Reference:
    """The commanded motion at every simulation step.

    Attributes:
        t: (n,) step times [s].
        q, qd, qdd: (n, 9) joint positions, velocities, accelerations [m, rad; /s; /s^2].
        T_robot_tcp: (n, 4, 4) commanded TCP pose in R.
        twist: (n, 6) commanded TCP velocity in R: linear [m/s], then angular [rad/s].
        normal: (n, 3) the contact normal in R, out of the object (unit).
        force: (n,) the normal force to press with [N], or None: the impedance only.
    """

    t: FloatArray
    q: FloatArray
    qd: FloatArray
    qdd: FloatArray
    T_robot_tcp: FloatArray
    twist: FloatArray
    normal: FloatArray
    force: FloatArray | None = None


def reference_at_steps(
    scene: Scene,
    t: ArrayLike,
    q: ArrayLike,
    qd: ArrayLike,
    qdd: ArrayLike,
    T_robot_tcp: ArrayLike,
    normal: ArrayLike | None = None,
    force: ArrayLike | None = None,
) -> Reference:
    """The trajectory resampled at the scene's timestep, from t[0] to t[-1].

    Joints, the normal and the force are interpolated linearly, the TCP pose by position and
    slerp; at a timestep equal to the trajectory's sampling these are the samples themselves.
    The commanded twist is J(q_c) qd_c of the rigid TCP.

    Args:
        scene: the scene (its timestep and kinematics).
        t: (m,) finite, strictly increasing sample times [s], m >= 2.
        q, qd, qdd: (m, 9) [m, rad; /s; /s^2].
        T_robot_tcp: (m, 4, 4) finite commanded TCP poses in R.
        normal: (m, 3) the contact normal in R, out of the object; None: the commanded
            tool's -z (its face looks into the object).
        force: (m,) finite normal force >= 0 to press with [N]; None: the impedance only.

    Raises:
        InputFormatError: wrong shapes, non-finite or non-increasing t, a non-finite pose or
            one whose rotation part is null or left-handed, a normal of no direction, a force
            that is not finite or negative.
    """
    t, q, qd, qdd, T = (np.asarray(a, dtype=np.float64) for a in (t, q, qd, qdd, T_robot_tcp))
    _check_trajectory(t, q, qd, qdd, T)
    n = -T[:, :3, 2] if normal is None else np.asarray(normal, dtype=np.float64)
    f = None if force is None else np.asarray(force, dtype=np.float64)
    _check_force(n, f, len(t))
    dt = scene.model.opt.timestep
    count = int(np.floor((t[-1] - t[0]) / dt + 1e-9)) + 1
    steps = np.minimum(t[0] + dt * np.arange(count), t[-1])  # rounding must not leave [t0, t-1]

    def joints(values: FloatArray) -> FloatArray:
        return np.stack([np.interp(steps, t, column) for column in values.T], axis=1)

    try:
        commanded = Rotation.from_matrix(T[:, :3, :3])
    except ValueError as err:  # a null or left-handed rotation part
        raise InputFormatError(f"T_robot_tcp holds a matrix that is no rotation: {err}") from err
    rotations = Slerp(t, commanded)(steps).as_matrix()
    poses = np.tile(np.eye(4), (len(steps), 1, 1))
    poses[:, :3, :3] = rotations
    poses[:, :3, 3] = joints(T[:, :3, 3])
    q_s, qd_s = joints(q), joints(qd)
    n_s = joints(n)
    n_s /= np.linalg.norm(n_s, axis=1, keepdims=True)
    f_s = None if f is None else np.interp(steps, t, f)
    return Reference(steps, q_s, qd_s, joints(qdd), poses, _twists(scene, q_s, qd_s), n_s, f_s)


def _twists(scene: Scene, q: FloatArray, qd: FloatArray) -> FloatArray:
    """(n, 6) J(q) qd of the rigid TCP at each row of q, qd: (n, 9)."""
    model = scene.model
    data = mujoco.MjData(model)
    jac = np.zeros((6, model.nv))
    twists = np.empty((len(q), 6))
    for i in range(len(q)):
        data.qpos[scene.qpos_q] = q[i]
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        mujoco.mj_jacSite(model, data, jac[:3], jac[3:], scene.site_rigid_tcp)
        twists[i] = jac[:, scene.dof_q] @ qd[i]
    return twists


class TaskSpaceImpedance:
    """Writes the controls of one step into ``data.ctrl``.

    Call :meth:`apply` between ``mujoco.mj_step1`` (which computes the kinematics, the
    Jacobians' inputs, qfrc_bias and the mass matrix at the current state) and
    ``mujoco.mj_step2``, and :meth:`sense` after ``mujoco.mj_step2`` with the force the
    object pushed the sponge with.

    Args:
        scene: the scene the controller drives.
        gains: impedance and posture gains.
        inertia_every: the task-space inertia behind D is recomputed every this many calls: it
            follows the posture, which changes little in 10 steps (20 ms) at cleaning speeds,
            and recomputing it is a third of the controller's cost.
    """

    def __init__(
        self, scene: Scene, gains: ControllerGains = ControllerGains(), inertia_every: int = 10
    ) -> None:
        if inertia_every < 1:
            raise ConfigError(f"inertia_every is {inertia_every}; it must be >= 1")
        model = scene.model
        self.scene = scene
        self.gains = gains
        self.inertia_every = inertia_every
        self._calls = 0
        self._D = np.zeros(6)
        self._stiffness = gains.stiffness
        servo = scene.actuator_axis_position
        # kv / kp of each axis servo: the set point offset that gives velocity feed-forward
        self._lead = -model.actuator_biasprm[servo, 2] / model.actuator_gainprm[servo, 0]
        self._arm_block = np.ix_(scene.dof_arm, scene.dof_arm)
        self._jac = np.zeros((6, model.nv))
        self._mass = np.zeros((model.nv, model.nv))
        self._qdd = np.zeros(model.nv)
        self._inertial = np.zeros(model.nv)
        self._error = np.zeros(6)
        self._quat = np.zeros(4)
        self._inertia = np.zeros((3, 3))  # translational task-space inertia, tool frame
        # the foam pressed flat: every column's spring and damper in parallel
        self._foam = scene.pad_stiffness * scene.qpos_pad.size
        self._foam_damping = scene.pad_damping * scene.qpos_pad.size
        dt = self._dt = float(model.opt.timestep)
        self._smoothing = dt / (dt + 1.0 / (2.0 * np.pi * gains.force.filter_hz))
        self._sensed = np.zeros(3)  # low-passed force on the sponge, in R [N]
        self.command = 0.0
        """f_c of the last step [N]; 0: not pressing."""
        self._integral = 0.0
        self.pressing = False
        """Whether the normal was force-controlled at the last step."""

    def sense(self, force: FloatArray) -> None:
        """The force (3,) [N] in R the object pushed the sponge with at the last step."""
        self._sensed += self._smoothing * (force - self._sensed)

    def apply(self, data: mujoco.MjData, reference: Reference, k: int) -> None:
        """Set the axes' and the arm's controls for step k of ``reference``."""
        scene, model = self.scene, self.scene.model
        q_c, qd_c = reference.q[k], reference.qd[k]
        inertial = self._feedforward(data, reference.qdd[k])
        data.ctrl[scene.actuator_axis_position] = q_c[:2] + self._lead * qd_c[:2]
        data.ctrl[scene.actuator_axis_force] = inertial[scene.dof_axes]
        R = data.site_xmat[scene.site_rigid_tcp].reshape(3, 3)
        mujoco.mj_jacSite(model, data, self._jac[:3], self._jac[3:], scene.site_rigid_tcp)
        # Jacobian and wrench in the tool frame: J^T W is the same in any frame
        jac_tool = (R.T @ self._jac.reshape(2, 3, -1)).reshape(6, -1)
        J = jac_tool[:, scene.dof_arm]
        twist = jac_tool @ data.qvel
        rate = (reference.twist[k].reshape(2, 3) @ R).ravel() - twist
        error = self._pose_error(data, reference.T_robot_tcp[k], R)
        wrench = self._stiffness * error
        if self._calls % self.inertia_every == 0:
            self._D = self._damping(data, J)
        self._calls += 1
        wrench += self._D * rate
        if reference.force is not None:
            n = R.T @ reference.normal[k]
            self._press(wrench, error, twist, n, reference, k)
            if self.pressing:
                wrench[:3] += self._drag(R.T @ reference.twist[k, :3], n)
        posture = self.gains.posture_stiffness * (q_c[2:] - data.qpos[scene.qpos_arm])
        posture += self.gains.posture_damping * (qd_c[2:] - data.qvel[scene.dof_arm])
        null = posture - _onto_row_space(J, posture)  # N^T posture, N = I - J^+ J
        data.ctrl[scene.actuator_arm] = (
            J.T @ wrench + data.qfrc_bias[scene.dof_arm] + inertial[scene.dof_arm] + null
        )

    def _press(
        self,
        wrench: FloatArray,
        error: FloatArray,
        twist: FloatArray,
        n: FloatArray,
        reference: Reference,
        k: int,
    ) -> None:
        """Replace the impedance's force along the normal n (3,) (tool frame, out of the
        object) in ``wrench`` (6,) by the force law, once the sponge touched; ``error`` (6,)
        is the pose error and ``twist`` (6,) the TCP's velocity, in the tool frame."""
        gains = self.gains.force
        assert reference.force is not None
        sensed = float(self._sensed @ reference.normal[k])
        target = float(reference.force[k])
        if self.command == 0.0:
            if target == 0.0 or sensed < gains.touch_force:
                self.pressing = False
                return
            self.command, self._integral = gains.touch_force, 0.0
        dt = self._dt
        step = gains.touchdown_rate * dt
        previous = self.command
        self.command = min(max(target, previous - step), previous + step)
        if self.command <= 0.0:
            self.command, self.pressing = 0.0, False
            return
        self.pressing = True
        if self.command == target:  # ramping, the force lags by design: no wind-up
            integral = self._integral + gains.integral_gain * (self.command - sensed) * dt
            self._integral = min(max(integral, -gains.integral_limit), gains.integral_limit)
        inertia = float(n @ self._inertia @ n)
        damping = 2.0 * gains.damping_ratio * math.sqrt(self._foam * inertia)
        # the foam pressed flat gives the command's change at this speed along -n: the damper
        # lets the arm move so, or the force lags the command by damping / stiffness (75 ms)
        lead = (self.command - previous) / dt / self._foam
        through = self.command + self._integral + self._foam_damping * lead
        pressed = -through - damping * (float(twist[:3] @ n) + lead)
        impedance = float(wrench[:3] @ n)
        # past the commanded pose into the object, error . n > 0
        handover = min(max(float(error[:3] @ n) / gains.reach - 1.0, 0.0), 1.0)
        wrench[:3] += n * ((1.0 - handover) * pressed + handover * impedance - impedance)

    def _drag(self, velocity: FloatArray, n: FloatArray) -> FloatArray:
        """(3,) the push [N] against the expected friction, along the commanded TCP velocity
        (3,) in the face's plane (normal n (3,)), both in the tool frame."""
        sliding = velocity - (velocity @ n) * n
        speed = max(math.sqrt(float(sliding @ sliding)), _SLIDING)
        push: FloatArray = self.gains.force.friction_feedforward * self.command / speed * sliding
        return push

    def _feedforward(self, data: mujoco.MjData, qdd_c: FloatArray) -> FloatArray:
        """(nv,) M qdd_c, zero when the feed-forward is off."""
        if not self.gains.acceleration_feedforward:
            self._inertial[:] = 0.0
            return self._inertial
        self._qdd[self.scene.dof_q] = qdd_c
        mujoco.mj_mulM(self.scene.model, data, self._inertial, self._qdd)
        return self._inertial

    def _pose_error(self, data: mujoco.MjData, T_c: FloatArray, R: FloatArray) -> FloatArray:
        """(6,) position and rotation-vector error of the command T_c in the tool frame."""
        error = self._error
        error[:3] = R.T @ (T_c[:3, 3] - data.site_xpos[self.scene.site_rigid_tcp])
        mujoco.mju_mat2Quat(self._quat, (R.T @ T_c[:3, :3]).ravel())
        mujoco.mju_quat2Vel(error[3:], self._quat, 1.0)
        return error

    def _damping(self, data: mujoco.MjData, J: FloatArray) -> FloatArray:
        """(6,) D_i = 2 zeta sqrt(K_i Lambda_ii), Lambda = (J M_arm^-1 J^T)^-1 the arm's
        task-space inertia, J: (6, 7) in the tool frame."""
        mujoco.mj_fullM(self.scene.model, data, self._mass)
        inverse = J @ np.linalg.solve(self._mass[self._arm_block], J.T)
        # pinv: at a singularity the task-space inertia along the lost direction is unbounded
        full = np.linalg.pinv(inverse, hermitian=True)
        self._inertia = full[:3, :3]
        inertia = np.diag(full)
        return 2.0 * self.gains.damping_ratio * np.sqrt(self._stiffness * np.maximum(inertia, 0))


def _onto_row_space(J: FloatArray, v: FloatArray) -> FloatArray:
    """J^+ J v (n,) for J (m, n) and v (n,): v projected on J's row space, exactly.

    Where J has full row rank, J^+ J v = J^T (J J^T)^-1 J v, a 6x6 Cholesky solve (a tenth of
    the SVD's cost, which was a fifth of a simulation step); where J J^T is too ill-conditioned
    for that to stay exact, from the SVD (:func:`_row_space`).
    """
    factor, solved, info = lapack.dposv(J @ J.T, J @ v)
    pivots = np.diagonal(factor)
    if info != 0 or pivots.min() < _WELL_CONDITIONED * pivots.max():
        return _row_space(J) @ v
    projected: FloatArray = J.T @ solved
    return projected


_WELL_CONDITIONED = 1e-4
"""Cholesky pivots of J J^T at least this fraction of the largest (a condition number of J
below 1e4): the normal equations lose at most 8 of 16 digits."""


def _row_space(J: FloatArray) -> FloatArray:
    """J^+ J (n, n) of J (m, n) with the exact pseudoinverse: the projector on J's row space,
    from the SVD, so that it stays exact where J loses rank (rcond as ``np.linalg.pinv``)."""
    _, singular, Vt = np.linalg.svd(J, full_matrices=False)
    rows = Vt[singular > 1e-15 * singular[0]]
    return rows.T @ rows


def _check_force(normal: FloatArray, force: FloatArray | None, m: int) -> None:
    if normal.shape != (m, 3):
        raise InputFormatError(f"the contact normal must be ({m}, 3) like t, got {normal.shape}")
    length = np.linalg.norm(normal, axis=1)
    bad = np.flatnonzero(~(np.isfinite(length) & (length > 1e-9)))
    if len(bad):
        raise InputFormatError(f"the contact normal at sample {bad[0]} has no direction")
    if force is None:
        return
    if force.shape != (m,):
        raise InputFormatError(f"the normal force must be ({m},) like t, got {force.shape}")
    bad = np.flatnonzero(~(np.isfinite(force) & (force >= 0)))
    if len(bad):
        raise InputFormatError(
            f"the normal force must be finite and >= 0 [N]; sample {bad[0]} is {force[bad[0]]}"
        )


def _check_trajectory(
    t: FloatArray, q: FloatArray, qd: FloatArray, qdd: FloatArray, T: FloatArray
) -> None:
    m = len(t)
    if t.ndim != 1 or m < 2:
        raise InputFormatError(f"t must be (m,) with m >= 2 samples, got {t.shape}")
    for name, values in (("q", q), ("qd", qd), ("qdd", qdd)):
        if values.shape != (m, 9):
            raise InputFormatError(f"{name} must be ({m}, 9) like t, got {values.shape}")
    if T.shape != (m, 4, 4):
        raise InputFormatError(f"T_robot_tcp must be ({m}, 4, 4) like t, got {T.shape}")
    for name, values in (("t", t), ("T_robot_tcp", T)):
        bad = np.flatnonzero(~np.isfinite(values.reshape(m, -1)).all(axis=1))
        if len(bad):
            raise InputFormatError(f"{name} must be finite; sample {bad[0]} is not")
    bad = np.flatnonzero(np.diff(t) <= 0)
    if len(bad):
        raise InputFormatError(
            f"t must increase strictly; t[{bad[0] + 1}] = {t[bad[0] + 1]} follows "
            f"t[{bad[0]}] = {t[bad[0]]}"
        )
