r"""Inverse and forward dynamics of the closed-loop robot from MuJoCo's quantities, and simulation.

Equations of motion of the tree with the weld constraints (J_c, \dot J_c v from :mod:`.closure`):

.. math:: M(q)\,\dot v + b(q, v) = S^\top \tau_a + J_c^\top \lambda, \qquad J_c \dot v + \dot J_c v = 0,

S selecting the three actuated sliders; τ_a,i is the force motor i exerts on slider i along +a_i,
N, the convention of the paper model (docs/model.md section 4).

- Inverse dynamics: the closure gives (q, v, \dot v); ``mj_rne`` (after ``mj_comPos`` and
  ``mj_comVel``: without them it returns wrong numbers silently) gives τ_tree = M \dot v + b (plus armature · \dot v, which ``mj_rne`` leaves out;
  zero here), and the square system [S^T  J_c^T] [τ_a; λ] = τ_tree gives τ_a. It is solved by
  block elimination: the passive rows give λ = J_cP^{-T} τ_tree,P, the actuated rows
  τ_a = τ_tree,A − J_cA^T λ = τ_tree,A + (∂q_P/∂q_a)^T τ_tree,P.
- Forward dynamics: the exact KKT system of the welded tree from MuJoCo's own M (``mj_makeM``,
  ``mj_fullM``), b (``mj_rne`` without acceleration) and J_c, \dot J_c v,
  [M  J_c^T; J_c  0] [\dot v; −λ] = [S^T τ_a − b; −\dot J_c v]; not MuJoCo's soft-constraint solver.
- Simulation: MuJoCo's own integrator (RK4, ``mj_forward`` + ``mj_RungeKutta``) with its own,
  soft but stiff, weld constraints (:data:`.model.WELD_SOLREF`, :data:`.model.WELD_SOLIMP`).
- :func:`native_inverse_dynamics`: what ``mj_inverse`` says at the sliders (a finding, not the
  engine's answer; see its docstring).
"""

from __future__ import annotations

import copy

import mujoco
import numpy as np

from ...params import Params
from ..._arrays import as_force, as_initial_state, as_motion
from ..interface import Simulation, TauFunction
from .closure import Workspace, assemble, check_stroke, check_workspace, weld_error
from .model import build_model


def inverse_dynamics(params: Params, qa: object, qda: object, qdda: object) -> np.ndarray:
    r"""Actuator forces τ_a for a motion of the sliders: ``mj_rne`` on the tree + the closure.

    Solves :math:`[S^\top\ J_c^\top]\,[\tau_a;\ \lambda] = \mathrm{rne}(q, v, \dot v)` per sample
    (block elimination, module docstring), ``mj_rne`` running in the closure's second pass, where
    ``mj_comPos`` and ``mj_comVel`` have run on the sample (:func:`.closure.assemble`).

    Args:
        params: the parameter set (its URDF + YAML, and its gravity).
        qa: slider positions q_{1,i}, m, shape (3,) or (N, 3).
        qda: slider velocities, m/s, same shape.
        qdda: slider accelerations, m/s^2, same shape.

    Returns:
        τ_a, N, the force motor i exerts on slider i along +a_i; the shape of ``qa``.

    Raises:
        InputError: wrong shapes or non-finite values.
        ReachError / ClosureError: a sample the closure cannot reach (message names its index).
    """
    a_qa, a_qd, a_qdd, single = as_motion(qa, qda, qdda)
    robot = build_model(params)
    ws = Workspace(robot)
    m, d = ws.model, ws.data
    T = np.empty((a_qa.shape[0], m.nv))
    qacc, rne = d.qacc, mujoco.mj_rne

    def tree_forces(k: int, a: np.ndarray | None) -> None:  # M a + c(q, v), gravity included
        qacc[:] = a
        rne(m, d, 1, T[k])

    s = assemble(ws, params, a_qa, a_qd, a_qdd, visit=tree_forces)
    T += m.dof_armature * s.a  # mj_rne leaves the armature out (zero in this URDF)
    tau = T[:, robot.actuated_dof] + np.einsum("nij,ni->nj", s.sensitivity, T[:, robot.passive_dof])
    return tau[0] if single else tau


def forward_dynamics(params: Params, qa: object, qda: object, tau: object) -> np.ndarray:
    r"""Slider accelerations under actuator forces: the exact KKT system from MuJoCo's M, b, J_c.

    .. math:: \begin{bmatrix} M & J_c^\top \\ J_c & 0 \end{bmatrix}
              \begin{bmatrix} \dot v \\ -\lambda \end{bmatrix} =
              \begin{bmatrix} S^\top \tau_a - b \\ -\dot J_c v \end{bmatrix}

    with M from ``mj_makeM``/``mj_fullM`` (armature included), b from ``mj_rne`` (no acceleration),
    J_c from ``mj_jacSite`` and \dot J_c v from ``mj_jacDot``, at the state the closure assembles.

    Args:
        qa: m, qda: m/s, tau: N (force of motor i on slider i along +a_i); shape (3,) or (N, 3).

    Returns:
        q̈_a, m/s^2, the shape of ``qa``.

    Raises:
        InputError, ReachError, ClosureError (naming the sample index).
    """
    a_qa, a_qd, a_tau, single = as_motion(qa, qda, tau, names=("qa", "qda", "tau"))
    robot = build_model(params)
    ws = Workspace(robot)
    m, d = ws.model, ws.data
    n, nv, nc = a_qa.shape[0], m.nv, robot.n_constraints
    K = np.zeros((n, nv + nc, nv + nc))
    rhs = np.zeros((n, nv + nc))
    bias, M = np.empty(nv), np.empty((nv, nv))

    def mass_and_bias(k: int, a: None) -> None:
        mujoco.mj_makeM(m, d)  # composite-rigid-body M + armature (needs mj_comPos)
        mujoco.mj_fullM(m, d, M)
        K[k, :nv, :nv] = M
        mujoco.mj_rne(m, d, 0, bias)  # c(q, v): gravity, Coriolis, centrifugal
        rhs[k, :nv] = -bias

    s = assemble(ws, params, a_qa, a_qd, visit=mass_and_bias)
    rhs[:, nv:] = -s.drift
    K[:, :nv, nv:] = np.swapaxes(s.jacobian, 1, 2)
    K[:, nv:, :nv] = s.jacobian
    rhs[:, robot.actuated_dof] += a_tau
    out = np.linalg.solve(K, rhs[..., None])[:, robot.actuated_dof, 0]
    return out[0] if single else out


def native_inverse_dynamics(params: Params, qa: object, qda: object, qdda: object) -> np.ndarray:
    r"""What MuJoCo's own ``mj_inverse`` returns at the sliders: a finding, not the right answer.

    The state (q, v, \dot v) is the exact closed-chain one (closure, J_c, \dot J_c v), so the welds
    hold to round-off; MuJoCo's soft welds then carry (almost) no force in its inverse constraint
    model, and ``qfrc_inverse`` at the sliders is each leg's own tree dynamics (with the platform's
    inertia split as :mod:`.model` does), not the closed chain's: users of ``mj_inverse`` on a
    closed chain get this silently. The projection of :func:`inverse_dynamics` is the fix.

    Args / Returns / Raises: as :func:`inverse_dynamics` (N, shape of ``qa``).
    """
    a_qa, a_qd, a_qdd, single = as_motion(qa, qda, qdda)
    robot = build_model(params)
    ws = Workspace(robot)
    m, d = ws.model, ws.data
    tau = np.empty_like(a_qa)

    def mj_inverse(k: int, a: np.ndarray | None) -> None:
        d.qacc[:] = a
        mujoco.mj_inverse(m, d)
        tau[k] = d.qfrc_inverse[robot.actuated_dof]

    assemble(ws, params, a_qa, a_qd, a_qdd, visit=mj_inverse)
    return tau[0] if single else tau


def simulate(params: Params, qa0: object, qda0: object, tau_of_t: TauFunction, dt: float,
             duration: float) -> Simulation:
    r"""Integrate the closed-loop dynamics with MuJoCo's own integrator and soft, stiff welds.

    MuJoCo's RK4 (``mj_forward`` then ``mj_RungeKutta(m, d, 4)``, i.e. ``mj_step``) with timestep
    ``dt``, on a copy of the engine's model; the welds are MuJoCo's constraints with time constant
    0.5 ms, damping ratio 1, impedance 0.9999 (:mod:`.model`). The actuator forces
    ``tau_of_t(t, qa, qda)`` (N, shape (3,)) enter through ``qfrc_applied``, which MuJoCo holds
    over the whole RK4 step; so each step samples them once, at its midpoint t_k + dt/2 (with the
    sliders' state at t_k), which keeps the forcing second-order accurate.

    Step size: the weld mode (time constant 0.5 ms) must be resolved. Measured along the harmonic
    case over 2 s with the paper's forces: at dt = 0.5 ms the sliders follow to 0.10 µm, the welds
    give 3e-8 m, the slider velocities are within 7e-6 m/s; at dt = 1 ms the positions still follow
    to 0.44 µm but that mode is barely damped by RK4 and MuJoCo's weld velocity error (efc_vel)
    reaches 7e-4 m/s, visible in qda (3e-4 m/s) and qdda (0.8 m/s^2).

    Args:
        qa0: m, shape (3,); qda0: m/s, shape (3,) (the closure assembles the tree from them).
        dt: s, step; duration: s.

    Returns:
        :class:`~icaro.multibody.interface.Simulation`: tau[k] is the force held over the step from
        t[k] (sampled at t[k] + dt/2), qdda[k] MuJoCo's qacc at sample k under it, q and v in the
        URDF's joint order, residual the site welds' error (m / rad, :func:`.closure.weld_error`): how
        far the soft welds give.

    Raises:
        InputError: bad arguments or a non-finite force; ReachError: the motion leaves the
            workspace cube or a leg's stroke (names the step); ClosureError: the start.
    """
    qa0, qda0, dt, duration = as_initial_state(qa0, qda0, dt, duration)
    robot = build_model(params)
    start = assemble(Workspace(robot), params, qa0[None], qda0[None])

    model = copy.copy(robot.model)  # the cached model stays untouched
    model.opt.timestep = float(dt)
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    ws = Workspace(robot, model)
    m, d = ws.model, ws.data
    d.qpos[:], d.qvel[:] = start.q[0], start.v[0]
    A = robot.actuated_dof
    # the workspace cube and the strokes as one box on six joints: a cheap test per step, the
    # detailed checks (which name the joint) only when it fails
    box = np.concatenate([A, robot.stroke_dof])
    box_lo = np.concatenate([robot.actuated_range[:, 0], robot.stroke_range[:, 0]])
    box_hi = np.concatenate([robot.actuated_range[:, 1], robot.stroke_range[:, 1]])
    mid, half = (box_lo + box_hi) / 2, (box_hi - box_lo) / 2 + 1e-9
    sites = ws.site_ids
    steps = int(round(duration / dt))
    K = steps + 1
    out_q, out_v = np.empty((K, m.nq)), np.empty((K, m.nv))
    out_a, out_tau = np.empty((K, 3)), np.empty((K, 3))
    xpos, xmat = np.empty((K, len(sites), 3)), np.empty((K, len(sites), 9))
    for k in range(K):
        t = k * dt
        out = tau_of_t(t + dt / 2, d.qpos[A], d.qvel[A])  # fancy indexing: copies
        f = np.asarray(out, dtype=float) if isinstance(out, np.ndarray) else None
        if f is None or f.shape != (3,) or not np.isfinite(f).all():
            f = as_force(f"tau_of_t at step {k}", out)
        d.qfrc_applied[A] = f
        mujoco.mj_forward(m, d)
        out_q[k], out_v[k], out_a[k], out_tau[k] = d.qpos, d.qvel, d.qacc[A], f
        xpos[k], xmat[k] = d.site_xpos[sites], d.site_xmat[sites]
        if (np.abs(out_q[k, box] - mid) > half).any():
            check_workspace(robot, out_q[k:k + 1, A], k)
            check_stroke(robot, out_q[k:k + 1], k)
        if k == steps:
            break
        mujoco.mj_RungeKutta(m, d, 4)
    res = weld_error(xpos, xmat)
    idx = robot.qpos_index
    return Simulation(np.arange(K) * dt, out_q[:, A], out_v[:, A], out_a, out_tau, out_q[:, idx], out_v[:, idx], res)


__all__ = ["Simulation", "forward_dynamics", "inverse_dynamics", "native_inverse_dynamics", "simulate"]
