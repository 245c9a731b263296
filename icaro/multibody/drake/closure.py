r"""Loop closure of the Drake model: passive joint positions, velocities and accelerations.

Given the actuated sliders q_a, the 12 passive joints q_P of the tree are the root of Drake's weld
residual of the two closures k (leg-side frame A_k onto platform-side frame B_k),

.. math:: r_k(q) = \big(\log R_{A_kB_k},\ p_{A_kB_k}^{A_k}\big) = 0,

(angular; linear), Drake's ordering of spatial vectors, from ``Frame.CalcPose``. Newton's method on
q_P uses Drake's relative spatial-velocity Jacobian
:math:`J_k = \partial V_{A_kB_k}^{A_k} / \partial v` (``CalcJacobianSpatialVelocity`` of B_k
measured and expressed in A_k, rows (angular; linear)): the linear rows are exactly
:math:`\partial p_{A_kB_k}^{A_k}/\partial q`, the angular rows map through the inverse left
Jacobian of SO(3), :math:`\partial \log R / \partial q = J_l^{-1}(\log R)\,J_\omega`.

Once closed, with :math:`J_c` (12 x 15) the stacked :math:`J_k` and :math:`b` the stacked bias
spatial accelerations of B_k in A_k (``CalcBiasSpatialAcceleration`` with respect to v):

.. math:: J_c v = 0, \qquad J_c \dot v + b = 0,

solved for the passive components (no finite differences). Nothing here uses the paper's
closed-form kinematics: :func:`geometric_guess` is only where Newton starts; Drake's residual decides,
and a sample is accepted only when it is below :data:`TOLERANCE`.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.framework import Context

from ..._arrays import as_partial_motion
from ...errors import ClosureError, ReachError
from ...params import Params
from ..newton import close_by_newton
from ..interface import JointState
from .plant import DrakeRobot, build_robot

TOLERANCE = 1e-12
"""Largest admissible |r| component of the closed loops (rad and m)."""

MAX_ITERATIONS = 30

SINGULAR_CONDITION = 1e8
"""Condition number of the passive block of J_c beyond which the state counts as singular."""

_SLACK = 1e-9  # m: rounding slack on the workspace cube and the q_3 stroke
_ORIGIN = np.zeros(3)
_KV = JacobianWrtVariable.kV


class ClosedState(NamedTuple):
    """One assembled sample, tree vectors in the URDF's joint order.

    Attributes:
        q, v, a: joint positions, velocities (or None), accelerations (or None).
        jacobian: J_c, shape (12, 15), rows (angular; linear) per weld, columns in tree order.
        residual: max |r| of the closure, rad / m.
        sensitivity: S_P = dq_P/dq_a = -J_P^{-1} J_A, shape (12, 3) (tree order of the passive joints).
    """

    q: np.ndarray
    v: np.ndarray | None
    a: np.ndarray | None
    jacobian: np.ndarray
    residual: float
    sensitivity: np.ndarray


def geometric_guess(robot: DrakeRobot, params: Params, qa: np.ndarray) -> np.ndarray:
    """A starting point for Newton (only a guess, never the answer), tree order, shape (15,).

    From the parameter set's geometry: the platform at p = q_a - c (1, 1, 1); leg i's link 2 aimed
    at its attachment point D_i = p + R_i e_1, e_1 = -(e/sqrt 2)(0, 1, 1), R_i the rotation of leg
    i's slider joint frame in ``base`` read from Drake's plant, so that in leg i's coordinates
    d_i = R_i^T p + e_1; the U-joint undoes link 1's roll (q4 = -q2, q5 = 0). Newton on Drake's
    residual then decides.
    """
    q = np.zeros(len(robot.joint_names))
    d = robot.leg_rotations_t @ (qa - params.c)  # rows 3i..3i+2: R_i^T p
    e1 = params.e / math.sqrt(2.0)
    for i, (k1, k2, k3, k4, k5) in enumerate(robot.legs):
        y, z = float(d[3 * i + 1]) - e1, float(d[3 * i + 2]) - e1
        angle = math.atan2(y, -z)
        q[k1] = qa[i]
        q[k2] = angle
        q[k3] = math.hypot(y, z)
        q[k4] = -angle
        q[k5] = 0.0
    return q


def set_positions(robot: DrakeRobot, context: Context, q: np.ndarray) -> None:
    """Write tree-order positions q into ``context`` (Drake's slots, by joint name)."""
    if robot.same_order:
        robot.plant.SetPositions(context, q)
        return
    x = np.empty(len(q))
    x[robot.to_drake_q] = q
    robot.plant.SetPositions(context, x)


def set_velocities(robot: DrakeRobot, context: Context, v: np.ndarray) -> None:
    """Write tree-order velocities v into ``context``."""
    if robot.same_order:
        robot.plant.SetVelocities(context, v)
        return
    x = np.empty(len(v))
    x[robot.to_drake_v] = v
    robot.plant.SetVelocities(context, x)


def log_so3(R: np.ndarray) -> np.ndarray:
    """The rotation vector phi of R (R = exp([phi]x)), rad; |phi| <= pi."""
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = R.tolist()
    wx, wy, wz = 0.5 * (r21 - r12), 0.5 * (r02 - r20), 0.5 * (r10 - r01)  # sin(theta) n
    cos = min(1.0, max(-1.0, 0.5 * (r00 + r11 + r22 - 1.0)))
    sin = math.sqrt(wx * wx + wy * wy + wz * wz)
    theta = math.atan2(sin, cos)
    if theta < 1e-8:
        return np.array([wx, wy, wz])  # theta / sin(theta) = 1 to round-off
    if sin > 1e-6:
        f = theta / sin
        return np.array([f * wx, f * wy, f * wz])
    # theta near pi: the axis from the symmetric part (not met near a closure; kept for a poor start)
    B = 0.5 * (R + R.T) - cos * np.eye(3)
    n = B[int(np.argmax(np.diag(B)))]
    n = n / np.linalg.norm(n)
    return theta * n * (1.0 if n @ np.array([wx, wy, wz]) >= 0 else -1.0)


def _inverse_left_jacobian(phi: np.ndarray) -> np.ndarray:
    r""":math:`J_l^{-1}(\phi)`: d(phi)/dt = J_l^{-1} omega for R = exp([phi]x), omega in the fixed frame."""
    theta = float(np.linalg.norm(phi))
    K = np.array([[0.0, -phi[2], phi[1]], [phi[2], 0.0, -phi[0]], [-phi[1], phi[0], 0.0]])
    if theta < 1e-6:
        return np.eye(3) - 0.5 * K + (K @ K) / 12.0
    coef = 1.0 / theta**2 - (1.0 + math.cos(theta)) / (2.0 * theta * math.sin(theta))
    return np.eye(3) - 0.5 * K + coef * (K @ K)


def weld_residual(robot: DrakeRobot, context: Context) -> np.ndarray:
    """r(q) (12,): per weld, (log R_AB, p_AB in A) from ``Frame.CalcPose``, (angular; linear)."""
    r = np.empty(robot.n_constraints)
    for k, (fa, fb) in enumerate(robot.closures):
        X_AB = fb.CalcPose(context, fa).GetAsMatrix34()  # [R_AB | p_AB]
        r[6 * k:6 * k + 3] = log_so3(X_AB[:, :3])
        r[6 * k + 3:6 * k + 6] = X_AB[:, 3]
    return r


def closure_jacobian(robot: DrakeRobot, context: Context) -> np.ndarray:
    """J_c (12, 15): per weld, ``CalcJacobianSpatialVelocity(kV, B, 0, A, A)``, the spatial velocity of
    B_k measured and expressed in A_k, rows (angular; linear), columns in tree order."""
    plant = robot.plant
    J = np.vstack([plant.CalcJacobianSpatialVelocity(context, _KV, fb, _ORIGIN, fa, fa) for fa, fb in robot.closures])
    return J if robot.same_order else J[:, robot.to_drake_v]


def residual_jacobian(r: np.ndarray, jacobian: np.ndarray) -> np.ndarray:
    r"""dr/dq from J_c: the linear rows are J_c's, the angular rows :math:`J_l^{-1}(\log R_{AB})\,J_\omega`."""
    J = jacobian.copy()
    for k in range(0, len(r), 6):
        J[k:k + 3] = _inverse_left_jacobian(r[k:k + 3]) @ jacobian[k:k + 3]
    return J


def bias_accelerations(robot: DrakeRobot, context: Context) -> np.ndarray:
    """b (12,): per weld, the bias spatial acceleration of B_k measured and expressed in A_k, with
    respect to v (``CalcBiasSpatialAcceleration``; (angular; linear)), so that J_c v_dot + b is the
    welds' relative spatial acceleration."""
    plant = robot.plant
    return np.concatenate([spatial_coefficients(plant.CalcBiasSpatialAcceleration(context, _KV, fb, _ORIGIN, fa, fa))
                           for fa, fb in robot.closures])


def spatial_coefficients(vector: object) -> np.ndarray:
    """The 6 coefficients of a Drake spatial vector in Drake's order: (angular; linear), the order
    of the rows of Drake's Jacobians (Pinocchio's spatial vectors are (linear; angular))."""
    return vector.get_coeffs()


def _newton(robot: DrakeRobot, context: Context, q0: np.ndarray, index: int) -> tuple[np.ndarray, float]:
    """Newton on the passive joints from q0 (q_a held; :func:`icaro.multibody.newton.close_by_newton`)
    on Drake's residual and Jacobian; returns (q, max |r|), ``context`` at q.

    Raises ClosureError unless max |r| < TOLERANCE within MAX_ITERATIONS: never an unconverged q.
    """
    def evaluate(q: np.ndarray):
        set_positions(robot, context, q)
        r = weld_residual(robot, context)
        return r, max(map(abs, r.tolist())), lambda: residual_jacobian(r, closure_jacobian(robot, context))

    return close_by_newton(q0, robot.passive, evaluate, tolerance=TOLERANCE, max_iterations=MAX_ITERATIONS,
                           index=index)


def check_workspace(robot: DrakeRobot, qa: np.ndarray, index: int) -> None:
    """ReachError unless every slider lies within its joint limits (the workspace cube), m."""
    for i, (x, (lo, hi)) in enumerate(zip(qa.tolist(), robot.slider_limits)):
        if not lo - _SLACK <= x <= hi + _SLACK:
            raise ReachError(f"sample {index}: slider {i + 1} at {x:.6g} m is outside the workspace cube "
                             f"[{lo:.6g}, {hi:.6g}] m")


def check_stroke(robot: DrakeRobot, q: np.ndarray, index: int) -> None:
    """ReachError unless every leg's q_3 lies within its stroke (the singularity margin), m."""
    for leg, (k, lo, hi) in enumerate(robot.strokes):
        if not lo - _SLACK <= q[k] <= hi + _SLACK:
            raise ReachError(f"sample {index}: leg {leg + 1} needs q3 = {q[k]:.6g} m, outside its stroke "
                             f"[{lo:.6g}, {hi:.6g}] m (reach or singularity margin)")


def close_sample(robot: DrakeRobot, params: Params, context: Context, qa: np.ndarray, *,
                 qda: np.ndarray | None = None, qdda: np.ndarray | None = None, index: int = 0) -> ClosedState:
    r"""Assemble one sample: Newton for q, then v from J_c v = 0 and v̇ from J_c v̇ = -b.

    With :math:`J_c = [J_A\ J_P]` (actuated, passive columns) and the sensitivity
    :math:`S_P = \partial q_P / \partial q_a = -J_P^{-1} J_A`:
    :math:`v_P = S_P \dot q_a`, :math:`\dot v_P = S_P \ddot q_a - J_P^{-1} b`.
    On return ``context`` holds the assembled q (and v when ``qda`` is given).

    Args:
        qa: actuated positions, m, shape (3,).
        qda, qdda: actuated velocities (m/s) and accelerations (m/s^2), or None.
        index: the sample's index, for error messages.

    Raises:
        ReachError: q_a outside the workspace cube, or a leg's q_3 outside its stroke.
        ClosureError: Newton did not converge, or J_c is singular there.
    """
    check_workspace(robot, qa, index)
    q, err = _newton(robot, context, geometric_guess(robot, params, qa), index)
    check_stroke(robot, q, index)
    A, P = robot.actuated, robot.passive
    Jc = closure_jacobian(robot, context)
    JP = Jc[:, P]
    try:
        JP_inv = np.linalg.inv(JP)
    except np.linalg.LinAlgError:
        JP_inv = None
    # 1-norm condition number (cheap once J_P^{-1} is known; within a factor 12 of the 2-norm one)
    cond = math.inf if JP_inv is None else float(np.abs(JP).sum(axis=0).max() * np.abs(JP_inv).sum(axis=0).max())
    if not cond <= SINGULAR_CONDITION:
        raise ClosureError(f"sample {index}: the closure is singular here (condition number of J_c {cond:.3g})")
    sensitivity = -JP_inv @ Jc[:, A]
    v = a = None
    if qda is not None:
        v = np.empty(len(q))
        v[A] = qda
        v[P] = sensitivity @ qda
        if qdda is not None:
            set_velocities(robot, context, v)
            a = np.empty(len(q))
            a[A] = qdda
            a[P] = sensitivity @ qdda - JP_inv @ bias_accelerations(robot, context)
    return ClosedState(q, v, a, Jc, err, sensitivity)


def joint_state(params: Params, qa: object, qda: object | None = None, qdda: object | None = None) -> JointState:
    """All 15 joints of the tree from the actuated ones (Newton closure, J_c, bias; module doc).

    Args:
        qa: m, shape (3,) or (N, 3); qda: m/s, same shape, or None; qdda: m/s^2, or None (needs qda).

    Returns:
        :class:`~icaro.multibody.interface.JointState`, tree vectors in the URDF's joint order.

    Raises:
        InputError, ReachError, ClosureError (naming the sample index).
    """
    a_qa, a_qd, a_qdd, single = as_partial_motion(qa, qda, qdda)
    robot = build_robot(params)
    context = robot.new_context()
    n, nv = a_qa.shape[0], len(robot.joint_names)
    Q = np.empty((n, nv))
    V = np.empty((n, nv)) if a_qd is not None else None
    Acc = np.empty((n, nv)) if a_qdd is not None else None
    res = np.empty(n)
    for k in range(n):
        s = close_sample(robot, params, context, a_qa[k], qda=None if a_qd is None else a_qd[k],
                         qdda=None if a_qdd is None else a_qdd[k], index=k)
        Q[k], res[k] = s.q, s.residual
        if V is not None:
            V[k] = s.v
        if Acc is not None:
            Acc[k] = s.a
    if single:
        return JointState(Q[0], None if V is None else V[0], None if Acc is None else Acc[0], res[0])
    return JointState(Q, V, Acc, res)


__all__ = ["ClosedState", "JointState", "TOLERANCE", "bias_accelerations", "close_sample", "closure_jacobian",
           "geometric_guess", "joint_state", "log_so3", "weld_residual"]
