r"""Loop closure of the Pinocchio model: passive joint positions, velocities and accelerations.

Given the actuated sliders q_a, the 12 passive joints q_P of the tree are the root of the weld
residual of the two closures k (legs 2 and 3 onto the platform),

.. math:: r_k(q) = \log_6\big({}^{0}M_{a_k}^{-1}\,{}^{0}M_{b_k}\big) = 0,

found by Newton's method on q_P with Pinocchio's frame Jacobians (``computeJointJacobians``,
``getFrameJacobian`` LOCAL) and ``Jlog6``:
:math:`\partial r_k = J_{\log}(M)\,(J_b - \mathrm{Ad}_{M^{-1}} J_a)\,\delta q`. Once closed
(the two frames coincide), velocities and accelerations follow from the constraint Jacobian
:math:`J_c = J_b - J_a` (12 x 15, LOCAL) and the drift :math:`\gamma = a_b - a_a` (the frames'
spatial accelerations from ``forwardKinematics(q, v, 0)``, no finite differences):

.. math:: J_c v = 0, \qquad J_c \dot v + \gamma = 0,

solved for the passive components. Nothing here uses the paper's closed-form kinematics: the
geometric starting guess below is only where Newton starts; Pinocchio's residual decides.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from ...errors import ClosureError, InputError, ReachError
from ...params import Params
from ..._arrays import as_states as as_samples, same_shape
from .loader import RobotModel, build_model
from ..interface import JointState
from ..urdf import LEG_ROTATIONS, attachment_offset

TOLERANCE = 1e-12
"""Largest admissible |r| component of the closed loops (rad and m)."""

MAX_ITERATIONS = 30
WARM_START_SPAN = 0.05
"""m: a previous sample whose q_a lies within this (max-norm) is a warm start; else the geometric guess."""

SINGULAR_CONDITION = 1e8
"""Condition number of the passive block of J_c beyond which the state counts as singular."""

_SLACK = 1e-9  # m: rounding slack on the workspace cube and the q_3 stroke


class ClosedState(NamedTuple):
    """One assembled sample: joint vectors of the tree (Pinocchio order, 15 each) and J_c.

    Attributes:
        q: joint positions (m for prismatic, rad for revolute).
        v: joint velocities, or None if not asked for.
        a: joint accelerations, or None if not asked for.
        jacobian: J_c, shape (12, 15), LOCAL at the coinciding weld frames.
        residual: max |r| of the closure, rad / m.
        sensitivity: dq_P/dq_a = -J_cP^{-1} J_cA, shape (12, 3): the tangent the next sample's
            warm start is predicted along.
    """

    q: np.ndarray
    v: np.ndarray | None
    a: np.ndarray | None
    jacobian: np.ndarray
    residual: float
    sensitivity: np.ndarray


def geometric_guess(robot: RobotModel, params: Params, qa: np.ndarray) -> np.ndarray:
    """A starting point for Newton (only that): each leg aimed at its attachment point.

    Places the platform at q_a - c(1,1,1) and points link 2 of each leg at p + e_i, with the U-joint
    undoing link 1's roll. Newton on Pinocchio's residual then decides the configuration.
    """
    q = np.zeros(robot.model.nq)
    p = qa - params.c
    for i, R in enumerate(LEG_ROTATIONS):
        d = R.T @ (p + attachment_offset(params, i + 1))  # leg coordinates
        angle = math.atan2(d[1], -d[2])
        q[5 * i:5 * i + 5] = (qa[i], angle, math.hypot(d[1], d[2]), -angle, 0.0)
    return q


def _residual_and_jacobians(robot: RobotModel, data: pin.Data,
                            q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """r(q), its Jacobian dr/dq, and J_c = J_b - J_a (the constraint Jacobian once r = 0)."""
    model = robot.model
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    r, J, Jc = [], [], []
    for fa, fb in robot.closure_frames:
        M = data.oMf[fa].actInv(data.oMf[fb])  # ^aM_b
        Ja = pin.getFrameJacobian(model, data, fa, pin.ReferenceFrame.LOCAL)
        Jb = pin.getFrameJacobian(model, data, fb, pin.ReferenceFrame.LOCAL)
        r.append(pin.log6(M).vector)
        J.append(pin.Jlog6(M) @ (Jb - M.inverse().action @ Ja))
        Jc.append(Jb - Ja)
    return np.concatenate(r), np.vstack(J), np.vstack(Jc)


def _newton(robot: RobotModel, data: pin.Data, q0: np.ndarray,
            index: int) -> tuple[np.ndarray, float, np.ndarray]:
    """Newton on the passive joints from q0 (q_a held); returns (q, max |r|, J_c at q).

    Raises ClosureError unless max |r| < TOLERANCE within MAX_ITERATIONS: never an unconverged q.
    """
    q = q0.copy()
    P = robot.passive
    err = math.inf
    for _ in range(MAX_ITERATIONS):
        r, J, Jc = _residual_and_jacobians(robot, data, q)
        err = float(np.max(np.abs(r)))
        if err < TOLERANCE:
            return q, err, Jc
        try:
            q[P] -= np.linalg.solve(J[:, P], r)
        except np.linalg.LinAlgError:
            raise ClosureError(f"sample {index}: the closure Jacobian is singular (residual {err:.3g})") from None
        if not np.all(np.isfinite(q)):
            break
    raise ClosureError(f"sample {index}: Newton did not close the loops in {MAX_ITERATIONS} iterations "
                       f"(residual {err:.3g}, tolerance {TOLERANCE:g})")


def _check_workspace(robot: RobotModel, qa: np.ndarray, index: int) -> None:
    model = robot.model
    lo, hi = model.lowerPositionLimit[robot.actuated], model.upperPositionLimit[robot.actuated]
    out = np.flatnonzero((qa < lo - _SLACK) | (qa > hi + _SLACK))
    if out.size:
        i = int(out[0])
        raise ReachError(f"sample {index}: slider {i + 1} at {qa[i]:.6g} m is outside the workspace cube "
                         f"[{lo[i]:.6g}, {hi[i]:.6g}] m")


def _check_stroke(robot: RobotModel, q: np.ndarray, index: int) -> None:
    model = robot.model
    for leg, k in enumerate(range(2, model.nq, 5)):  # q_{3,i}: third joint of each leg
        lo, hi = model.lowerPositionLimit[k], model.upperPositionLimit[k]
        if not lo - _SLACK <= q[k] <= hi + _SLACK:
            raise ReachError(f"sample {index}: leg {leg + 1} needs q3 = {q[k]:.6g} m, outside its stroke "
                             f"[{lo:.6g}, {hi:.6g}] m (reach or singularity margin)")


def close_sample(robot: RobotModel, params: Params, data: pin.Data, qa: np.ndarray, *,
                 qda: np.ndarray | None = None, qdda: np.ndarray | None = None,
                 warm_start: ClosedState | None = None, index: int = 0) -> ClosedState:
    """Assemble one sample: Newton for q, then v from J_c and a from J_c and the drift.

    Args:
        qa: actuated positions, m, shape (3,).
        qda, qdda: actuated velocities (m/s) and accelerations (m/s^2), or None.
        warm_start: the previous sample of a trajectory; used when its q_a lies within
            WARM_START_SPAN, Newton then starts from its q moved along its tangent (first order).
        index: the sample's index, for error messages.

    Raises:
        ReachError: q_a outside the workspace cube, or a leg's q_3 outside its stroke.
        ClosureError: Newton did not converge, or J_c is singular there.
    """
    _check_workspace(robot, qa, index)
    guesses = []
    if warm_start is not None:
        dqa = qa - warm_start.q[robot.actuated]
        if np.max(np.abs(dqa)) <= WARM_START_SPAN:
            q_warm = warm_start.q.copy()
            q_warm[robot.actuated] = qa
            q_warm[robot.passive] += warm_start.sensitivity @ dqa
            guesses.append(q_warm)
    guesses.append(geometric_guess(robot, params, qa))
    error: Exception | None = None
    for guess in guesses:  # a warm start that fails, or lands off the branch, falls back on the guess
        try:
            q, err, Jc = _newton(robot, data, guess, index)
            _check_stroke(robot, q, index)
            break
        except (ClosureError, ReachError) as exc:
            error = exc
    else:
        assert error is not None
        raise error

    model = robot.model
    A, P = robot.actuated, robot.passive
    # J_c from Newton's last evaluation, at the closed configuration (the weld frames coincide).
    JP = Jc[:, P]
    cond = np.linalg.cond(JP)
    if cond > SINGULAR_CONDITION:
        raise ClosureError(f"sample {index}: the closure is singular here (condition number of J_c {cond:.3g})")
    sensitivity = -np.linalg.solve(JP, Jc[:, A])
    v = a = None
    if qda is not None:
        v = np.zeros(model.nv)
        v[A] = qda
        v[P] = sensitivity @ qda
        if qdda is not None:
            pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
            gamma = np.concatenate([
                pin.getFrameAcceleration(model, data, fb, pin.ReferenceFrame.LOCAL).vector
                - pin.getFrameAcceleration(model, data, fa, pin.ReferenceFrame.LOCAL).vector
                for fa, fb in robot.closure_frames])
            a = np.zeros(model.nv)
            a[A] = qdda
            a[P] = -np.linalg.solve(JP, Jc[:, A] @ qdda + gamma)
    return ClosedState(q, v, a, Jc, err, sensitivity)


def joint_state(params: Params, qa: object, qda: object | None = None, qdda: object | None = None) -> JointState:
    """All 15 joints of the tree from the actuated ones (Newton closure, J_c, drift; module doc).

    Samples are solved in order, each warm-started from the previous one (a trajectory).

    Args:
        qa: m, shape (3,) or (N, 3); qda: m/s, same shape, or None; qdda: m/s^2, or None
            (needs qda).

    Raises:
        InputError, ReachError, ClosureError (naming the sample index).
    """
    a_qa, single = as_samples("qa", qa)
    arrays = {"qa": a_qa}
    if qda is not None:
        arrays["qda"] = as_samples("qda", qda)[0]
    if qdda is not None:
        if qda is None:
            raise InputError("argument 'qdda': needs qda as well")
        arrays["qdda"] = as_samples("qdda", qdda)[0]
    same_shape(tuple(arrays), tuple(arrays.values()))
    robot = build_model(params)
    data, _ = robot.create_data()
    n, nv = a_qa.shape[0], robot.model.nv
    Q = np.empty((n, nv))
    V = np.empty((n, nv)) if qda is not None else None
    Acc = np.empty((n, nv)) if qdda is not None else None
    res = np.empty(n)
    warm = None
    for k in range(n):  # sequential: Newton is warm-started from the previous sample
        s = close_sample(robot, params, data, a_qa[k], qda=arrays["qda"][k] if V is not None else None,
                         qdda=arrays["qdda"][k] if Acc is not None else None, warm_start=warm, index=k)
        Q[k], res[k] = s.q, s.residual
        if V is not None:
            V[k] = s.v
        if Acc is not None:
            Acc[k] = s.a
        warm = s
    if single:
        return JointState(Q[0], None if V is None else V[0], None if Acc is None else Acc[0], res[0])
    return JointState(Q, V, Acc, res)


def passive_joint_positions(params: Params, qa: object) -> np.ndarray:
    """Passive joints (q_{2,i}, q_{3,i}, q_{4,i}, q_{5,i}) of legs 1, 2, 3, shape (12,) or (N, 12).

    Radians for joints 2, 4, 5, metres for joint 3; from :func:`joint_state`.
    """
    st = joint_state(params, qa)
    return st.q[..., build_model(params).passive]
