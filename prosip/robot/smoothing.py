"""What the plan smooths along the path before timing it, and why.

A conditioned surface motion carries ripples a few millimetres long: the tool's rotation turns
where the annotated path bends at a picked point and where the surface features are read from
one face to the next. Followed at a wiping speed of 0.1-0.3 m/s, a ripple of 1 degree over
5 mm asks the wrist for tens of rad/s^2, and the time-optimal timing stops and goes at every
one. :func:`smoothed_rotations` takes them out (a Gaussian along the arc length, a few mm).

The linear axes accelerate at 1 m/s^2 where the arm's joints manage 8-16 rad/s^2. Left free,
the minimum-norm IK puts much of the TCP's motion on them (a metre of axis costs as much as a
radian of joint), and they set the pace round every bend. :func:`following_axes` gives them a
slow reference instead, the TCP path smoothed over a longer length, so that the arm takes the
bends: a macro-micro split.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from prosip.geometry.polyline import arc_length

__all__ = ["following_axes", "smoothed_rotations", "smoothing_weights"]

FloatArray = NDArray[np.float64]


def smoothing_weights(s: FloatArray, sigma: float) -> FloatArray:
    """(n, n) the local-linear Gaussian smoother between positions s (n,) [m] along a path.

    Row i fits a straight line to the values around s_i, weighted by a Gaussian of standard
    deviation sigma [m] > 0, and reads it at s_i. Rows sum to 1 and reproduce a linear trend
    exactly, also at the path's ends, where a plain weighted mean would pull the value towards
    the middle by most of a sigma.
    """
    d = s[None, :] - s[:, None]
    w = np.exp(-0.5 * (d / sigma) ** 2)
    s0, s1, s2 = w.sum(axis=1), (w * d).sum(axis=1), (w * d**2).sum(axis=1)
    spread = s0 * s2 - s1**2
    # where the neighbours hardly spread (a lone point), the line is the mean
    line = spread > 1e-12 * s0**2 * sigma**2
    lead = np.where(line, s2, 1.0)[:, None] - np.where(line, s1, 0.0)[:, None] * d
    weights = w * lead
    return np.asarray(weights / weights.sum(axis=1, keepdims=True), dtype=np.float64)


def smoothed_rotations(T: FloatArray, sigma: float) -> FloatArray:
    """Poses (n, 4, 4) with their rotations smoothed along the positions' arc length.

    Each rotation becomes the rotation nearest to the :func:`smoothing_weights` sum of its
    neighbours' over ``sigma`` [m] (a chordal mean); the positions are kept. sigma = 0, or a path
    that does not advance, returns a copy.
    """
    out = np.array(T, dtype=np.float64)
    s = arc_length(out[:, :3, 3])
    if sigma <= 0.0 or s[-1] <= 0.0:
        return out
    mixed = (smoothing_weights(s, sigma) @ out[:, :3, :3].reshape(len(out), 9)).reshape(-1, 3, 3)
    U, _, Vt = np.linalg.svd(mixed)
    # the sign fix keeps a proper rotation where the neighbours spread over a half turn
    D = np.ones((len(out), 3))
    D[:, 2] = np.sign(np.linalg.det(U @ Vt))
    out[:, :3, :3] = (U * D[:, None, :]) @ Vt
    return out


def following_axes(
    model: pin.Model,
    frame_id: int,
    poses: FloatArray,
    q: FloatArray,
    axes: NDArray[np.int64],
    sigma: float,
) -> FloatArray:
    """(n, len(axes)) positions of the linear axes that follow the TCP path, smoothed.

    Each axis (a prismatic joint ahead of the arm, so its direction d in R does not depend on
    q) follows the TCP's position along d, smoothed over ``sigma`` [m] of arc length, keeping
    the mean offset between TCP and axis that the joint path ``q`` (n, dof) has.

    Args:
        model, frame_id: the robot and its TCP frame.
        poses: (n, 4, 4) the TCP poses the joint path ``q`` reaches [m].
        q: (n, dof) a joint path reaching them [m, rad].
        axes: indices of the linear axes in q.
        sigma: the smoothing length [m] > 0.
    """
    data = model.createData()
    J = pin.computeFrameJacobian(model, data, q[0], frame_id, pin.LOCAL_WORLD_ALIGNED)
    directions = J[:3, axes]
    along = poses[:, :3, 3] @ directions
    offset = (along - q[:, axes]).mean(axis=0)
    s = arc_length(poses[:, :3, 3])
    if s[-1] <= 0.0:
        return np.broadcast_to(along.mean(axis=0) - offset, along.shape).copy()
    return np.asarray(smoothing_weights(s, sigma) @ along - offset, dtype=np.float64)
