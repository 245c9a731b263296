r"""Loop closure in MuJoCo: passive joint positions, velocities and accelerations from MuJoCo's sites.

For the two welds k (sites a_k on ``leg{i}_D``, b_k on ``platform_D{i}``) the residual is the site
pose error that MuJoCo's kinematics (``mj_kinematics``: ``site_xpos``, ``site_xmat``) gives, in {0}:

.. math:: r_k(q) = \begin{bmatrix} {}^0p_{b_k} - {}^0p_{a_k} \\
          \tfrac12 \operatorname{vee}(W_k - W_k^\top) \end{bmatrix}, \qquad W_k = {}^0R_{b_k}\,{}^0R_{a_k}^\top

(the rotation part is sin θ times the axis of the relative rotation θ: zero at θ = 0, and also at
θ = π, a half-turn about a common axis). So the closure is judged by the weld error
max(|r|, 1 − cos θ_k) (:func:`weld_error`), zero exactly when the frames coincide; near θ = 0 the
second term is θ²/2, far below |r|. Newton on the 12 passive joints q_P uses MuJoCo's site Jacobians (``mj_jacSite``, world
frame, after ``mj_comPos``): ∂r_k/∂q = J_{b_k} − J_{a_k} (exact for the position rows, exact at
r = 0 for the rotation rows). Once closed, J_c = [J_b − J_a]_k (12 x 15) gives

.. math:: J_c v = 0, \qquad J_c \dot v + \dot J_c v = 0,

solved for the passive components, with \dot J_c from ``mj_jacDot`` (after ``mj_comVel``: skipped,
it returns wrong numbers silently). No finite differences.

Starting point: :func:`geometric_guess`, a closed form from the parameter set's geometry (each leg
aimed at its attachment point, the platform translated). It is only where Newton starts; the
engine's own weld error decides (below :data:`TOLERANCE`, else :class:`~icaro.errors.ClosureError`).
On this robot the guess is already the assembled configuration, so Newton usually stops at its first
check: no warm start from the previous sample is used (it would cost iterations).
"""

from __future__ import annotations

from typing import Callable, NamedTuple

import mujoco
import numpy as np

from ...errors import ClosureError, ParamsError, ReachError
from ...params import Params
from ..._arrays import as_partial_motion
from ..newton import close_by_newton
from ..interface import JointState
from ..urdf import LEG_ROTATIONS, attachment_offset  # R_i (eq. 5) and e_i of the generator's geometry
from .model import MujocoRobot, build_model

TOLERANCE = 1e-12
"""Largest admissible weld error max(|r|, 1 − cos θ) of the closed loops (m, and rad for the
rotation part; :func:`weld_error`)."""

MAX_ITERATIONS = 30

SINGULAR_CONDITION = 1e8
"""1-norm condition number of the passive block J_cP beyond which the state counts as singular."""

_SLACK = 1e-9  # m: rounding slack on the workspace cube and the q_3 stroke


def geometric_guess(params: Params, robot: MujocoRobot, qa: np.ndarray) -> np.ndarray:
    r"""Newton's starting point (only that), shape (N, 15) in the URDF's order, for q_a of shape (N, 3).

    The platform at p = q_a − c(1, 1, 1); in leg i's coordinates its attachment point is
    d_i = R_i^T (p + e_i), e_1 = −(e/√2)(0, 1, 1), e_i = R_i e_1; link 2 aimed at it:
    q_2 = atan2(d_y, −d_z), q_3 = |(d_y, d_z)|, q_4 = −q_2 (the U-joint undoes link 1's roll), q_5 = 0.
    R_i and e_i are those of the URDF generator (:mod:`icaro.multibody.urdf`).
    """
    col = _guess_columns(robot)
    p = qa - params.c
    q = np.zeros((qa.shape[0], len(robot.joint_names)))
    for i, R in enumerate(LEG_ROTATIONS):
        d = (p + attachment_offset(params, i + 1)) @ R  # rows: R^T (p + e_i)
        angle = np.arctan2(d[:, 1], -d[:, 2])
        q[:, col[i, 0]] = qa[:, i]
        q[:, col[i, 1]] = angle
        q[:, col[i, 2]] = np.hypot(d[:, 1], d[:, 2])
        q[:, col[i, 3]] = -angle
        q[:, col[i, 4]] = 0.0
    return q


def _guess_columns(robot: MujocoRobot) -> np.ndarray:
    """(3, 5) positions in ``robot.joint_names`` of joints leg<i>_q<j> (the generator's names)."""
    try:
        return np.array([[robot.joint_names.index(f"leg{i}_q{j}") for j in range(1, 6)] for i in (1, 2, 3)])
    except ValueError:
        raise ParamsError("the URDF's joints must be called leg<i>_q<j>, i = 1..3, j = 1..5 "
                          "(the starting guess places them by name)") from None


class Workspace:
    """Working buffers of one evaluation (an ``MjData`` and Jacobian arrays): MuJoCo's Data side.

    Every vector here is in MuJoCo's qpos / dof order (``robot.actuated_dof`` etc. index it).
    """

    def __init__(self, robot: MujocoRobot, model: mujoco.MjModel | None = None,
                 data: mujoco.MjData | None = None) -> None:
        m = robot.model if model is None else model  # a copy with other options (the simulator's)
        self.robot = robot
        self.model = m
        self.data = mujoco.MjData(m) if data is None else data
        sites = [s for pair in robot.closure_sites for s in pair]  # a_0, b_0, a_1, b_1
        self.site_ids = np.array(sites, dtype=int)
        n = len(sites)
        self.jac = np.zeros((n, 2, 3, m.nv))      # (site, linear/angular, xyz, dof), world frame
        self.jac_dot = np.zeros((n, 2, 3, m.nv))
        # views made once: mj_jacSite / mj_jacDot write into them
        self._jac_args = [(self.jac[k, 0], self.jac[k, 1], s) for k, s in enumerate(sites)]
        self._jac_dot_args = [(self.jac_dot[k, 0], self.jac_dot[k, 1], self.data.site_xpos[s], int(m.site_bodyid[s]))
                              for k, s in enumerate(sites)]  # site_xpos rows: views, updated in place
        self._qvel = self.data.qvel

    def residual(self) -> tuple[np.ndarray, float]:
        """(r (12,), the weld error) at the current ``site_xpos``/``site_xmat`` (after ``mj_kinematics``)."""
        d = self.data
        r, gap = _residual_and_gap(d.site_xpos[self.site_ids][None], d.site_xmat[self.site_ids][None])
        return r[0], float(max(np.max(np.abs(r)), np.max(gap)))

    def site_jacobians(self) -> np.ndarray:
        """The sites' (linear, angular) Jacobians into ``self.jac`` (needs kinematics + ``mj_comPos``)."""
        m, d = self.model, self.data
        for jp, jr, s in self._jac_args:
            mujoco.mj_jacSite(m, d, jp, jr, s)
        return self.jac

    def closure_jacobian(self) -> np.ndarray:
        """J_c (12, nv), world frame: [J_b − J_a; J^ω_b − J^ω_a] per weld."""
        jac = self.site_jacobians()
        return (jac[1::2] - jac[0::2]).reshape(-1, self.model.nv)

    def closure_bias(self) -> np.ndarray:
        r"""\dot J_c v (12,), world frame (needs kinematics, comPos, qvel and ``mj_comVel``)."""
        m, d, jd = self.model, self.data, self.jac_dot
        for jp, jr, point, body in self._jac_dot_args:
            mujoco.mj_jacDot(m, d, jp, jr, point, body)
        return (jd[1::2] - jd[0::2]).reshape(-1, m.nv) @ self._qvel


def _residual_and_gap(site_xpos: np.ndarray, site_xmat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(r (N, 12), 1 − cos θ per weld (N, welds)), W = R_b R_aᵀ, 1 − cos θ = (3 − tr W)/2."""
    n = site_xpos.shape[0]
    P = site_xpos.reshape(n, -1, 2, 3)
    R = site_xmat.reshape(n, -1, 2, 3, 3)
    W = R[:, :, 1] @ np.swapaxes(R[:, :, 0], -1, -2)
    w = 0.5 * (W[..., [2, 0, 1], [1, 2, 0]] - W[..., [1, 2, 0], [2, 0, 1]])
    gap = 0.5 * (3.0 - np.trace(W, axis1=-2, axis2=-1))
    return np.concatenate([P[:, :, 1] - P[:, :, 0], w], axis=-1).reshape(n, -1), gap


def weld_residual(site_xpos: np.ndarray, site_xmat: np.ndarray) -> np.ndarray:
    """r (N, 12) from sites' positions (N, 4, 3) and rotation matrices (N, 4, 9), ordered a_0, b_0,
    a_1, b_1: per weld [p_b − p_a; ½ vee(W − Wᵀ)], W = R_b R_aᵀ, in {0} (module docstring).
    Zero also for a half-turn (θ = π): judge a closure by :func:`weld_error`."""
    return _residual_and_gap(site_xpos, site_xmat)[0]


def weld_error(site_xpos: np.ndarray, site_xmat: np.ndarray) -> np.ndarray:
    """max(|r|, 1 − cos θ_k) per sample (N,), m / rad: zero exactly when every weld's frames
    coincide (:func:`weld_residual` alone is zero at θ = π too); arguments as there."""
    r, gap = _residual_and_gap(site_xpos, site_xmat)
    return np.maximum(np.max(np.abs(r), axis=1), np.max(gap, axis=1))


class Assembled(NamedTuple):
    """Assembled samples, in MuJoCo's qpos / dof order (``robot.qpos_index`` maps the URDF's onto it).

    Attributes:
        q (N, 15); v (N, 15) or None; a (N, 15) or None.
        jacobian: J_c (N, 12, 15), world frame.
        sensitivity: ∂q_P/∂q_a = −J_cP^{-1} J_cA (N, 12, 3): also maps passive forces onto the sliders.
        drift: \\dot J_c v (N, 12), world frame, or None when the second pass did not run.
        residual: the weld error per sample (N,), m / rad (:func:`weld_error`).
    """

    q: np.ndarray
    v: np.ndarray | None
    a: np.ndarray | None
    jacobian: np.ndarray
    sensitivity: np.ndarray
    drift: np.ndarray | None
    residual: np.ndarray


Visitor = Callable[[int, "np.ndarray | None"], None]
"""``visit(k, a_k)``: called by :func:`assemble` with the MjData at sample k (module doc)."""


def check_workspace(robot: MujocoRobot, qa: np.ndarray, first: int = 0) -> None:
    """ReachError unless every q_a (N, 3) lies in the URDF's slider limits (the workspace cube);
    names the first offending sample (index offset by ``first``)."""
    lo, hi = robot.actuated_range[:, 0], robot.actuated_range[:, 1]
    out = (qa < lo - _SLACK) | (qa > hi + _SLACK)
    if out.any():
        k, i = (int(x) for x in np.argwhere(out)[0])
        raise ReachError(f"sample {k + first}: slider {i + 1} at {qa[k, i]:.6g} m is outside the workspace cube "
                         f"[{lo[i]:.6g}, {hi[i]:.6g}] m")


def check_stroke(robot: MujocoRobot, q: np.ndarray, first: int = 0) -> None:
    """ReachError unless every leg's q_3 lies in the URDF's limits of joint 3 (reach, singularity
    margin); q (N, 15) in MuJoCo's order; names the first offending sample."""
    q3 = q[:, robot.stroke_dof]
    lo, hi = robot.stroke_range[:, 0], robot.stroke_range[:, 1]
    out = (q3 < lo - _SLACK) | (q3 > hi + _SLACK)
    if out.any():
        k, leg = (int(x) for x in np.argwhere(out)[0])
        raise ReachError(f"sample {k + first}: leg {leg + 1} needs q3 = {q3[k, leg]:.6g} m, outside its stroke "
                         f"[{lo[leg]:.6g}, {hi[leg]:.6g}] m (reach or singularity margin)")


def newton(ws: Workspace, q0: np.ndarray, index: int) -> tuple[np.ndarray, np.ndarray, float]:
    """Newton on the passive joints from q0 (MuJoCo order, q_a held;
    :func:`icaro.multibody.newton.close_by_newton`) on MuJoCo's site residual and ``mj_jacSite``:
    (q, J_c at q, weld error).

    Raises ClosureError unless the weld error < TOLERANCE within MAX_ITERATIONS: never an unconverged q.
    """
    m, d = ws.model, ws.data
    last: dict[str, np.ndarray] = {}

    def evaluate(q: np.ndarray):
        d.qpos[:] = q
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)  # cdof and subtree com: what mj_jacSite needs
        r, err = ws.residual()
        last["Jc"] = Jc = ws.closure_jacobian()
        return r, err, lambda: Jc

    q, err = close_by_newton(q0, ws.robot.passive_dof, evaluate, tolerance=TOLERANCE,
                             max_iterations=MAX_ITERATIONS, index=index)
    return q, last["Jc"], err


def assemble(ws: Workspace, params: Params, qa: np.ndarray, qda: np.ndarray | None = None,
             qdda: np.ndarray | None = None, visit: Visitor | None = None) -> Assembled:
    r"""Assemble N samples: positions by Newton from the geometric guess, then v and \dot v from J_c.

    A first pass over the samples evaluates MuJoCo's site poses and Jacobians at the guess (Newton
    runs only where the residual is not yet below TOLERANCE); the linear algebra (J_cP^{-1},
    sensitivities, velocities) is batched over the samples; a second pass (when ``qda`` is given
    and ``qdda`` or ``visit`` is) loads (q_k, v_k), runs ``mj_kinematics``, ``mj_comPos`` and
    ``mj_comVel`` (without which ``mj_jacDot`` and ``mj_rne`` return wrong numbers silently),
    evaluates \dot J_c v and, with ``qdda``, \dot v_P = −J_cP^{-1}(J_cA q̈_a + \dot J_c v); then
    calls ``visit(k, a_k)`` (a_k None without ``qdda``), ``ws.data`` being at that sample.

    Args:
        qa: m, (N, 3); qda: m/s, (N, 3) or None; qdda: m/s^2, (N, 3) or None (needs qda).

    Raises:
        ReachError: q_a outside the workspace cube, or a leg's q_3 outside its stroke.
        ClosureError: Newton did not bring the weld error below TOLERANCE, or J_cP is singular.
    """
    robot, m, d = ws.robot, ws.model, ws.data
    A, P = robot.actuated_dof, robot.passive_dof
    n, nv, ns = qa.shape[0], m.nv, len(ws.site_ids)
    check_workspace(robot, qa)
    Q = np.empty((n, nv))
    Q[:, robot.qpos_index] = geometric_guess(params, robot, qa)
    kinematics, com_pos, com_vel = mujoco.mj_kinematics, mujoco.mj_comPos, mujoco.mj_comVel
    qpos, qvel, site_xpos, site_xmat = d.qpos, d.qvel, d.site_xpos, d.site_xmat  # views, bound once
    every_site = ns == m.nsite
    xpos, xmat = np.empty((n, m.nsite if every_site else ns, 3)), np.empty((n, m.nsite if every_site else ns, 9))
    jac = np.empty((n,) + ws.jac.shape)
    ids = ws.site_ids
    for k in range(n):
        qpos[:] = Q[k]
        kinematics(m, d)
        com_pos(m, d)  # cdof and subtree com: what mj_jacSite needs
        if every_site:
            xpos[k], xmat[k] = site_xpos, site_xmat
        else:
            xpos[k], xmat[k] = site_xpos[ids], site_xmat[ids]
        jac[k] = ws.site_jacobians()
    if every_site:
        xpos, xmat = xpos[:, ids], xmat[:, ids]
    err = weld_error(xpos, xmat)
    Jc = (jac[:, 1::2] - jac[:, 0::2]).reshape(n, -1, nv)
    for k in np.flatnonzero(~(err < TOLERANCE)):  # the guess is usually exact: Newton where it is not
        Q[k], Jc[k], err[k] = newton(ws, Q[k], int(k))
    check_stroke(robot, Q)
    JP = Jc[:, :, P]
    try:
        JP_inv = np.linalg.inv(JP)
    except np.linalg.LinAlgError:
        k = next(k for k in range(n) if np.linalg.matrix_rank(JP[k]) < JP.shape[1])
        raise ClosureError(f"sample {k}: the closure is singular here (J_c has no inverse)") from None
    cond = np.abs(JP).sum(axis=1).max(axis=1) * np.abs(JP_inv).sum(axis=1).max(axis=1)  # 1-norm
    bad = np.flatnonzero(~(cond < SINGULAR_CONDITION))
    if bad.size:
        raise ClosureError(f"sample {bad[0]}: the closure is singular here "
                           f"(condition number of J_c {cond[bad[0]]:.3g})")
    sens = -JP_inv @ Jc[:, :, A]
    V = Acc = gamma = None
    if qda is not None:
        V = np.empty((n, nv))
        V[:, A] = qda
        V[:, P] = np.einsum("nij,nj->ni", sens, qda)
        if qdda is not None or visit is not None:
            gamma = np.empty((n, Jc.shape[1]))
            if qdda is not None:
                Acc = np.empty((n, nv))
                Acc[:, A] = qdda
                a_known = np.einsum("nij,nj->ni", sens, qdda)  # the part of a_P that needs no drift
            for k in range(n):
                qpos[:] = Q[k]
                qvel[:] = V[k]
                kinematics(m, d)
                com_pos(m, d)
                com_vel(m, d)  # cvel, cdof_dot: what mj_jacDot and mj_rne need (else silently wrong)
                g = gamma[k] = ws.closure_bias()
                if Acc is not None:
                    Acc[k, P] = a_known[k] - JP_inv[k] @ g
                if visit is not None:
                    visit(k, None if Acc is None else Acc[k])
    return Assembled(Q, V, Acc, Jc, sens, gamma, err)


def joint_state(params: Params, qa: object, qda: object | None = None, qdda: object | None = None) -> JointState:
    """All 15 joints of the tree, in the URDF's order, from the actuated ones (module doc).

    Args:
        qa: m, shape (3,) or (N, 3); qda: m/s, same shape, or None; qdda: m/s^2, or None (needs qda).

    Raises:
        InputError, ReachError, ClosureError (naming the sample index).
    """
    a_qa, a_qd, a_qdd, single = as_partial_motion(qa, qda, qdda)
    robot = build_model(params)
    s = assemble(Workspace(robot), params, a_qa, a_qd, a_qdd)
    idx = robot.qpos_index
    q, v, a = s.q[:, idx], None if s.v is None else s.v[:, idx], None if s.a is None else s.a[:, idx]
    if single:
        return JointState(q[0], None if v is None else v[0], None if a is None else a[0], s.residual[0])
    return JointState(q, v, a, s.residual)
