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

solved for the passive components with :math:`J_{cP}^{-1}`, computed once per sample.

Where Newton starts: every sample from the geometric guess of :func:`geometric_guess` (each leg
aimed at its attachment point), a closed form of this robot's translational mode, so the first
residual is usually already below :data:`TOLERANCE` and Newton does not iterate (a warm start
from the previous sample of a trajectory would iterate more). The guess is only
a start: Pinocchio's own residual decides, and a sample whose residual is not below
:data:`TOLERANCE` after Newton is refused. Nothing here uses the paper's closed-form kinematics.
"""

from __future__ import annotations

import functools
import math
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from ...errors import ClosureError, ParamsError, ReachError
from ...params import Params
from ..._arrays import as_partial_motion
from .loader import RobotModel, build_model
from ..newton import close_by_newton
from ..interface import JointState
from ..urdf import LEG_ROTATIONS, attachment_offset

TOLERANCE = 1e-12
"""Largest admissible |r| component of the closed loops (rad and m)."""

MAX_ITERATIONS = 30

SINGULAR_CONDITION = 1e8
"""1-norm condition number ‖J_cP‖₁ ‖J_cP⁻¹‖₁ of the passive block of J_c beyond which the state
counts as singular (within a factor 12 of the 2-norm one; the 1-norm one comes with the inverse
the sample needs anyway)."""

_SLACK = 1e-9  # m: rounding slack on the workspace cube and the q_3 stroke
_LOCAL = pin.ReferenceFrame.LOCAL


class ClosedState(NamedTuple):
    """One assembled sample: joint vectors of the tree (Pinocchio order, 15 each) and J_c.

    Attributes:
        q: joint positions (m for prismatic, rad for revolute).
        v: joint velocities, or None if not asked for.
        a: joint accelerations, or None if not asked for.
        jacobian: J_c, shape (12, 15), LOCAL at the coinciding weld frames.
        residual: max |r| of the closure, rad / m.
        sensitivity: dq_P/dq_a = -J_cP^{-1} J_cA, shape (12, 3) (v_P = sensitivity q̇_a).
        passive_inverse: J_cP^{-1}, shape (12, 12): with it the weld forces of an inverse dynamics
            are λ = J_cP^{-T} τ_P (block elimination of [S^T J_c^T]).
    """

    q: np.ndarray
    v: np.ndarray | None
    a: np.ndarray | None
    jacobian: np.ndarray
    residual: float
    sensitivity: np.ndarray
    passive_inverse: np.ndarray


class _Constants(NamedTuple):
    """Per-robot constants of the checks and the guess (read once from the pin.Model, not per sample)."""

    act_lo: tuple[float, ...]
    act_hi: tuple[float, ...]
    stroke: tuple[tuple[int, float, float], ...]  # (q index of q_{3,i}, lower, upper)
    legs: tuple[np.ndarray, ...]  # per leg, the q indices of joints leg<i>_q1 .. leg<i>_q5


@functools.lru_cache(maxsize=16)
def _constants(robot: RobotModel) -> _Constants:
    model = robot.model
    lo, hi = np.array(model.lowerPositionLimit), np.array(model.upperPositionLimit)
    legs = []
    for i in (1, 2, 3):  # by name (the generator's leg<i>_q<j>), not by position in the tree
        names = [f"leg{i}_q{j}" for j in range(1, 6)]
        missing = [n for n in names if not model.existJointName(n)]
        if missing:
            raise ParamsError(f"joint {missing[0]!r} is not in the URDF: the joints must be called leg<i>_q<j>, "
                              "i = 1..3, j = 1..5 (the starting guess places them by name)")
        legs.append(np.array([model.joints[model.getJointId(n)].idx_q for n in names]))
    return _Constants(tuple(float(x) for x in lo[robot.actuated]), tuple(float(x) for x in hi[robot.actuated]),
                      tuple((int(leg[2]), float(lo[leg[2]]), float(hi[leg[2]])) for leg in legs), tuple(legs))


@functools.lru_cache(maxsize=16)
def _guess_constants(params: Params) -> tuple[tuple[tuple[float, ...], tuple[float, float]], ...]:
    """Per leg: the rows 2, 3 of R_i^T (as floats) and the leg coordinates (y, z) of R_i^T (e_i - c(1,1,1))."""
    out = []
    for i, R in enumerate(LEG_ROTATIONS):
        off = R.T @ (attachment_offset(params, i + 1) - params.c)
        out.append((tuple(float(x) for x in R[:, 1]) + tuple(float(x) for x in R[:, 2]),
                    (float(off[1]), float(off[2]))))
    return tuple(out)


def geometric_guess(robot: RobotModel, params: Params, qa: np.ndarray) -> np.ndarray:
    """A starting point for Newton (only that): each leg aimed at its attachment point.

    Places the platform at p = q_a - c(1,1,1) and points link 2 of each leg at D_i = p + e_i
    (in leg coordinates d = R_i^T D_i: q_2 = atan2(d_y, -d_z), q_3 = |(d_y, d_z)|), with the
    U-joint undoing link 1's roll (q_4 = -q_2, q_5 = 0). Newton on Pinocchio's residual then
    decides the configuration.
    """
    x0, x1, x2 = (float(v) for v in qa)
    q = np.zeros(robot.model.nq)
    legs = _constants(robot).legs
    for i, ((r10, r11, r12, r20, r21, r22), (oy, oz)) in enumerate(_guess_constants(params)):
        dy = r10 * x0 + r11 * x1 + r12 * x2 + oy
        dz = r20 * x0 + r21 * x1 + r22 * x2 + oz
        angle = math.atan2(dy, -dz)
        q[legs[i]] = ((x0, x1, x2)[i], angle, math.hypot(dy, dz), -angle, 0.0)
    return q


class _Evaluation(NamedTuple):
    r: np.ndarray        # (12,) the weld residual
    jacobian: np.ndarray  # (12, 15) J_c = J_b - J_a
    parts: tuple          # per weld (^aM_b, J_a, J_b), for Newton's dr/dq if needed


def _evaluate(robot: RobotModel, data: pin.Data, q: np.ndarray) -> _Evaluation:
    """r(q) and J_c = J_b - J_a (the constraint Jacobian once r = 0): one kinematics pass."""
    model = robot.model
    pin.computeJointJacobians(model, data, q)
    n = robot.n_constraints
    r, Jc, parts = np.empty(n), np.empty((n, model.nv)), []
    for k, (fa, fb) in enumerate(robot.closure_frames):
        M = pin.updateFramePlacement(model, data, fa).actInv(pin.updateFramePlacement(model, data, fb))  # ^aM_b
        Ja = pin.getFrameJacobian(model, data, fa, _LOCAL)
        Jb = pin.getFrameJacobian(model, data, fb, _LOCAL)
        r[6 * k:6 * k + 6] = pin.log6(M).vector
        np.subtract(Jb, Ja, out=Jc[6 * k:6 * k + 6])
        parts.append((M, Ja, Jb))
    return _Evaluation(r, Jc, tuple(parts))


def _residual_jacobian(ev: _Evaluation) -> np.ndarray:
    """dr/dq = J_log(M) (J_b - Ad_{M^{-1}} J_a) per weld, stacked (12, 15)."""
    return np.vstack([pin.Jlog6(M) @ (Jb - M.inverse().action @ Ja) for M, Ja, Jb in ev.parts])


def _newton(robot: RobotModel, data: pin.Data, q0: np.ndarray,
            index: int) -> tuple[np.ndarray, float, np.ndarray]:
    """Newton on the passive joints from q0 (q_a held; :func:`icaro.multibody.newton.close_by_newton`)
    on Pinocchio's residual and Jacobians; returns (q, max |r|, J_c at q).

    Raises ClosureError unless max |r| < TOLERANCE within MAX_ITERATIONS: never an unconverged q.
    """
    last = {}

    def evaluate(q: np.ndarray):
        last["ev"] = ev = _evaluate(robot, data, q)
        return ev.r, float(np.max(np.abs(ev.r))), lambda: _residual_jacobian(ev)

    q, err = close_by_newton(q0, robot.passive, evaluate, tolerance=TOLERANCE, max_iterations=MAX_ITERATIONS,
                             index=index)
    return q, err, last["ev"].jacobian


def _check_workspace(robot: RobotModel, qa: np.ndarray, index: int) -> None:
    k = _constants(robot)
    for i, (x, lo, hi) in enumerate(zip(qa.tolist(), k.act_lo, k.act_hi)):
        if not lo - _SLACK <= x <= hi + _SLACK:
            raise ReachError(f"sample {index}: slider {i + 1} at {x:.6g} m is outside the workspace cube "
                             f"[{lo:.6g}, {hi:.6g}] m")


def _check_stroke(robot: RobotModel, q: np.ndarray, index: int) -> None:
    for leg, (k, lo, hi) in enumerate(_constants(robot).stroke):  # q_{3,i}: third joint of each leg
        x = float(q[k])
        if not lo - _SLACK <= x <= hi + _SLACK:
            raise ReachError(f"sample {index}: leg {leg + 1} needs q3 = {x:.6g} m, outside its stroke "
                             f"[{lo:.6g}, {hi:.6g}] m (reach or singularity margin)")


def close_sample(robot: RobotModel, params: Params, data: pin.Data, qa: np.ndarray, *,
                 qda: np.ndarray | None = None, qdda: np.ndarray | None = None, index: int = 0) -> ClosedState:
    """Assemble one sample: Newton from the geometric guess for q, then v from J_c and a from J_c
    and the drift (module docstring).

    Args:
        qa: actuated positions, m, shape (3,).
        qda, qdda: actuated velocities (m/s) and accelerations (m/s^2), or None.
        index: the sample's index, for error messages.

    Raises:
        ReachError: q_a outside the workspace cube, or a leg's q_3 outside its stroke.
        ClosureError: Newton did not converge, or J_c is singular there.
    """
    _check_workspace(robot, qa, index)
    q, err, Jc = _newton(robot, data, geometric_guess(robot, params, qa), index)
    _check_stroke(robot, q, index)

    model = robot.model
    A, P = robot.actuated, robot.passive
    # J_c from Newton's last evaluation, at the closed configuration (the weld frames coincide).
    JP, JA = Jc[:, P], Jc[:, A]
    try:
        JP_inv = np.linalg.inv(JP)
    except np.linalg.LinAlgError:
        JP_inv = None
    cond = math.inf if JP_inv is None else float(np.abs(JP).sum(axis=0).max() * np.abs(JP_inv).sum(axis=0).max())
    if not cond <= SINGULAR_CONDITION:
        raise ClosureError(f"sample {index}: the closure is singular here (condition number of J_c {cond:.3g})")
    sensitivity = -(JP_inv @ JA)
    v = a = None
    if qda is not None:
        v = np.empty(model.nv)
        v[A] = qda
        v[P] = sensitivity @ qda
        if qdda is not None:
            pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
            gamma = np.empty(robot.n_constraints)
            for k, (fa, fb) in enumerate(robot.closure_frames):
                gamma[6 * k:6 * k + 6] = (pin.getFrameAcceleration(model, data, fb, _LOCAL).vector
                                          - pin.getFrameAcceleration(model, data, fa, _LOCAL).vector)
            a = np.empty(model.nv)
            a[A] = qdda
            a[P] = -(JP_inv @ (JA @ qdda + gamma))
    return ClosedState(q, v, a, Jc, err, sensitivity, JP_inv)


def joint_state(params: Params, qa: object, qda: object | None = None, qdda: object | None = None) -> JointState:
    """All 15 joints of the tree from the actuated ones (Newton closure, J_c, drift; module doc).

    Args:
        qa: m, shape (3,) or (N, 3); qda: m/s, same shape, or None; qdda: m/s^2, or None
            (needs qda).

    Raises:
        InputError, ReachError, ClosureError (naming the sample index).
    """
    a_qa, a_qd, a_qdd, single = as_partial_motion(qa, qda, qdda)
    robot = build_model(params)
    data, _ = robot.create_data()
    n, nv = a_qa.shape[0], robot.model.nv
    Q = np.empty((n, nv))
    V = np.empty((n, nv)) if qda is not None else None
    Acc = np.empty((n, nv)) if qdda is not None else None
    res = np.empty(n)
    for k in range(n):
        s = close_sample(robot, params, data, a_qa[k], qda=a_qd[k] if V is not None else None,
                         qdda=a_qdd[k] if Acc is not None else None, index=k)
        Q[k], res[k] = s.q, s.residual
        if V is not None:
            V[k] = s.v
        if Acc is not None:
            Acc[k] = s.a
    if single:
        return JointState(Q[0], None if V is None else V[0], None if Acc is None else Acc[0], res[0])
    return JointState(Q, V, Acc, res)


def passive_joint_positions(params: Params, qa: object) -> np.ndarray:
    """Passive joints (q_{2,i}, q_{3,i}, q_{4,i}, q_{5,i}) of legs 1, 2, 3, shape (12,) or (N, 12).

    Radians for joints 2, 4, 5, metres for joint 3; from :func:`joint_state`.
    """
    st = joint_state(params, qa)
    return st.q[..., build_model(params).passive]
