r"""MuJoCo's own closed-loop paths for I.Ca.Ro.: its simulation and its ``mj_inverse``.

- :func:`simulate`: MuJoCo's own integrator (RK4, ``mj_forward`` + ``mj_RungeKutta``) with its own,
  soft but stiff, site welds (:data:`.model.WELD_SOLREF`, :data:`.model.WELD_SOLIMP`) on the robot
  model of :mod:`.model` (the platform's inertia moved across the welds, which MuJoCo needs to
  compile), started from the state the shared closure assembles
  (:func:`icaro.multibody.icaro_robot.joint_state` on MuJoCo's tree) and checked against the
  workspace cube and the strokes by :mod:`icaro.multibody.icaro_robot`; its residual is the welds'
  own error (:func:`weld_error`).
- :func:`native_inverse_dynamics`: what ``mj_inverse`` says at the sliders at the exact closed-chain
  state (a finding, not the engine's answer; see its docstring).

The constrained inverse and forward dynamics are not here: they are the shared algebra's
(:mod:`icaro.multibody.icaro_robot` with MuJoCo's tree, :mod:`.mechanism`). τ_a,i is the force
motor i exerts on slider i along +a_i, N, the convention of the paper model (docs/model.md section 4).
"""

from __future__ import annotations

import copy

import mujoco
import numpy as np

from ...params import Params
from ..._arrays import as_force, as_initial_state, as_motion
from .. import icaro_robot
from ..interface import Simulation, TauFunction
from .model import build_model

NAME = "mujoco"


def native_inverse_dynamics(params: Params, qa: object, qda: object, qdda: object) -> np.ndarray:
    r"""What MuJoCo's own ``mj_inverse`` returns at the sliders: a finding, not the right answer.

    The state (q, v, \dot v) is the exact closed-chain one (the shared closure on MuJoCo's tree), so the welds
    hold to round-off; MuJoCo's soft welds then carry (almost) no force in its inverse constraint
    model, and ``qfrc_inverse`` at the sliders is each leg's own tree dynamics (with the platform's
    inertia split as :mod:`.model` does), not the closed chain's: users of ``mj_inverse`` on a
    closed chain get this silently. The projection of :func:`inverse_dynamics` is the fix.

    Args / Returns / Raises: as :func:`inverse_dynamics` (N, shape of ``qa``).
    """
    a_qa, a_qd, a_qdd, single = as_motion(qa, qda, qdda)
    robot = build_model(params)
    m = robot.model
    d = mujoco.MjData(m)
    motion = icaro_robot.closed_motion(NAME, params, a_qa, a_qd, a_qdd)
    idx = robot.qpos_index
    tau = np.empty_like(a_qa)
    for k in range(a_qa.shape[0]):
        d.qpos[idx], d.qvel[idx], d.qacc[idx] = motion.q[k], motion.v[k], motion.a[k]
        mujoco.mj_inverse(m, d)
        tau[k] = d.qfrc_inverse[robot.actuated_dof]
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
        qa0: m, shape (3,); qda0: m/s, shape (3,) (the shared closure assembles the tree from them).
        dt: s, step; duration: s.

    Returns:
        :class:`~icaro.multibody.interface.Simulation`: tau[k] is the force held over the step from
        t[k] (sampled at t[k] + dt/2), qdda[k] MuJoCo's qacc at sample k under it, q and v in the
        URDF's joint order, residual the site welds' error (m / rad, :func:`weld_error`): how
        far the soft welds give.

    Raises:
        InputError: bad arguments or a non-finite force; ReachError: the motion leaves the
            workspace cube or a leg's stroke (names the step); ClosureError: the start.
    """
    qa0, qda0, dt, duration = as_initial_state(qa0, qda0, dt, duration)
    robot = build_model(params)
    start = icaro_robot.joint_state(NAME, params, qa0, qda0)

    m = copy.copy(robot.model)  # the cached model stays untouched
    m.opt.timestep = float(dt)
    m.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    d = mujoco.MjData(m)
    idx = robot.qpos_index
    d.qpos[idx], d.qvel[idx] = start.q, start.v
    A = robot.actuated_dof
    # the workspace cube and the strokes as one box on six joints: a cheap test per step, the
    # detailed checks (which name the joint) only when it fails
    box = np.concatenate([A, robot.stroke_dof])
    box_lo = np.concatenate([robot.actuated_range[:, 0], robot.stroke_range[:, 0]])
    box_hi = np.concatenate([robot.actuated_range[:, 1], robot.stroke_range[:, 1]])
    mid, half = (box_lo + box_hi) / 2, (box_hi - box_lo) / 2 + 1e-9
    sites = np.array([s for pair in robot.closure_sites for s in pair], dtype=int)  # a_0, b_0, a_1, b_1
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
            icaro_robot.check_workspace(params, out_q[k:k + 1, A], k)
            icaro_robot.check_stroke(params, out_q[k:k + 1, idx], k)
        if k == steps:
            break
        mujoco.mj_RungeKutta(m, d, 4)
    res = weld_error(xpos, xmat)
    return Simulation(np.arange(K) * dt, out_q[:, A], out_v[:, A], out_a, out_tau, out_q[:, idx], out_v[:, idx], res)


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
    a_1, b_1: per weld [p_b − p_a; ½ vee(W − Wᵀ)], W = R_b R_aᵀ, in {0} .
    Zero also for a half-turn (θ = π): judge a closure by :func:`weld_error`."""
    return _residual_and_gap(site_xpos, site_xmat)[0]


def weld_error(site_xpos: np.ndarray, site_xmat: np.ndarray) -> np.ndarray:
    """max(|r|, 1 − cos θ_k) per sample (N,), m / rad: zero exactly when every weld's frames
    coincide (:func:`weld_residual` alone is zero at θ = π too); arguments as there."""
    r, gap = _residual_and_gap(site_xpos, site_xmat)
    return np.maximum(np.max(np.abs(r), axis=1), np.max(gap, axis=1))


__all__ = ["Simulation", "native_inverse_dynamics", "simulate", "weld_error", "weld_residual"]
