r"""I.Ca.Ro. in MuJoCo: its closed-loop model from the URDF and sidecar the generator writes, the engine
protocol's calls (:class:`~icaro.icaro_robot.protocol.Engine`), and MuJoCo's own closed-loop paths for
it: its simulation (:func:`simulate`) and its ``mj_inverse`` at the sliders (a finding).

The model (:func:`robot_from_text`) is the tree of :func:`icaro.multibody.mujoco.spec.tree_spec` (every
URDF link a body, the URDF's inertias untouched) with, in MuJoCo terms:

- gravity ^0g from the parameter set (m/s^2, in {0}); nothing else comes from it;
- contacts off, joint limits off (the model is limit-free, like the paper's); the URDF's slider
  limits kept aside as the workspace cube (:attr:`MujocoRobot.actuated_range`) and joint 3's as its
  stroke (:attr:`MujocoRobot.stroke_range`);
- one site weld per closure (:func:`icaro.multibody.mujoco.spec.add_closure_constraints`), made stiff
  for simulation, MuJoCo's safety clamp of the time constant to 2 timesteps disabled
  (``mjDSBL_REFSAFE``);
- the platform's inertia moved across the welds
  (:func:`icaro.multibody.mujoco.spec.move_inertia_across_welds`): the leaf bodies ``leg2_D`` and
  ``leg3_D`` carry no mass (the URDF hangs the whole platform on leg 1) and MuJoCo refuses to compile
  a moving body without mass; of the platform's mass and inertia 1/3 stays and 1/3 goes to each leaf;
- a motor actuator on each slider with ctrlrange ±max_force from the URDF's effort limit (the
  simulator applies forces through ``qfrc_applied`` instead, unclamped).

:func:`simulate` is MuJoCo's RK4 on those welds, started from the state the shared closure assembles
(:func:`.closure.joint_state` on MuJoCo's tree) and checked against the workspace cube and the strokes
(:mod:`.closure`); its residual is the welds' own error (:func:`weld_error`). The constrained inverse
and forward dynamics are the shared algebra's on MuJoCo's tree (:mod:`.closure`). τ_a,i is the force
motor i exerts on slider i along +a_i, N.
"""

from __future__ import annotations

import copy
import functools
import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass

# The engine never renders: without this, ``import mujoco`` loads its GLFW backend, whose import
# starts a child Python process (a library version check) that a Ctrl-C in the first second of a
# run kills with a "Fatal Python error" on the terminal. A user's own MUJOCO_GL is kept.
os.environ.setdefault("MUJOCO_GL", "disable")

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from .._arrays import as_force, as_initial_state, as_motion  # noqa: E402
from ..errors import ParamsError  # noqa: E402
from ..multibody.mujoco.spec import (SITE_PREFIX, add_closure_constraints, move_inertia_across_welds,  # noqa: E402
                                     tree_spec)
from ..params import Params  # noqa: E402
from . import closure  # noqa: E402
from .protocol import JointState, Simulation, TauFunction  # noqa: E402
from .urdf_writer import closures_from_yaml, tree_joints, urdf_text, yaml_text  # noqa: E402

NAME = "mujoco"


@dataclass(frozen=True, eq=False)
class MujocoRobot:
    """The closed-loop robot in MuJoCo (constants; per-call buffers are ``mujoco.MjData(robot.model)``).

    Attributes:
        model: the compiled ``mujoco.MjModel``: 15 one-dof joints (nq == nv == 15), two site welds.
        spec: the ``mujoco.MjSpec`` it was compiled from (``spec.to_xml()`` to inspect it).
        joint_names: the 15 movable joints in the URDF's order (the order of every q, v of icaro).
        qpos_index: MuJoCo's qpos (== dof) address of each joint of ``joint_names``, shape (15,).
        actuated: positions in ``joint_names`` of the sliders, in the order of qa (shape (3,)).
        passive: positions in ``joint_names`` of the 12 passive joints.
        actuated_dof, stroke_dof: the same joints' MuJoCo qpos (== dof) addresses;
            every internal vector is in MuJoCo's order, the public ones in the URDF's.
        closure_sites: (leg-side site id, platform-side site id) per weld.
        actuated_range: (3, 2) the URDF's slider limits, m: the workspace cube in slider coordinates.
        stroke_index: positions in ``joint_names`` of joint 3 of each leg, shape (3,).
        stroke_range: (3, 2) the URDF's limits of joint 3, m: singularity margin and reach.
    """

    model: mujoco.MjModel
    spec: mujoco.MjSpec
    joint_names: tuple[str, ...]
    qpos_index: np.ndarray
    actuated: np.ndarray
    passive: np.ndarray
    closure_sites: tuple[tuple[int, int], ...]
    actuated_range: np.ndarray
    stroke_index: np.ndarray
    stroke_range: np.ndarray

    @property
    def actuated_dof(self) -> np.ndarray:
        return self.qpos_index[self.actuated]

    @property
    def stroke_dof(self) -> np.ndarray:
        return self.qpos_index[self.stroke_index]


def spec_from_text(urdf: str, sidecar: str, gravity: np.ndarray, *, source: str = "<text>",
                   move_inertia: bool = True, site_welds: bool = True) -> mujoco.MjSpec:
    """The ``MjSpec`` of the closed-loop robot (module docstring), not yet compiled.

    Args:
        urdf, sidecar: the URDF of the spanning tree and its YAML sidecar.
        gravity: m/s^2, shape (3,), in {0}.
        move_inertia: False only to show why it is needed (the spec then fails to compile).
        site_welds: False only to show why sites are needed: body-based welds instead, whose
            relative pose MuJoCo takes from qpos0.
    """
    tree_joints(urdf, source=source)  # a text that is no URDF: refused here, naming the file
    spec = tree_spec(urdf, gravity, source=source, error=ParamsError)
    pairs, _ = closures_from_yaml(sidecar, source=source)
    spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_REFSAFE
    if move_inertia:
        move_inertia_across_welds(spec, pairs, source=source)
    add_closure_constraints(spec, [(a, b, "6d") for a, b in pairs], source=source, site_welds=site_welds)
    return spec


def _limits(root: ET.Element, name: str, source: str) -> tuple[float, float]:
    for j in root.iter("joint"):
        if j.get("name") == name:
            lim = j.find("limit")
            if lim is None or lim.get("lower") is None or lim.get("upper") is None:
                break
            return float(lim.get("lower")), float(lim.get("upper"))
    raise ParamsError(f"{source}: joint {name!r} needs <limit lower upper> (the workspace / stroke)")


def robot_from_text(urdf: str, sidecar: str, gravity: np.ndarray, *, source: str = "<text>") -> MujocoRobot:
    """Build and compile the :class:`MujocoRobot` from URDF and YAML texts.

    Raises:
        ParamsError: a file MuJoCo cannot read or compile, a closure frame or motor not in the URDF,
            or closures that would not determine the passive joints.
    """
    spec = spec_from_text(urdf, sidecar, gravity, source=source)
    pairs, motors = closures_from_yaml(sidecar, source=source)
    names, root = tree_joints(urdf, source=source)
    # motors as actuators (not used by the simulator, which applies qfrc_applied; a user's handle)
    effort = {j.get("name"): j.find("limit").get("effort") for j in root.iter("joint")
              if j.find("limit") is not None and j.find("limit").get("effort") is not None}
    for name in motors:
        if name not in names:
            raise ParamsError(f"{source}: actuated joint {name!r} is not in the URDF")
        act = spec.add_actuator(name=f"motor_{name}", target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_motor()
        if name in effort:
            f = float(effort[name])
            act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
            act.ctrlrange = [-f, f]
    try:
        model = spec.compile()
    except ValueError as exc:
        raise ParamsError(f"{source}: MuJoCo cannot compile the robot ({str(exc).splitlines()[0]})") from None
    if model.nq != model.nv or model.njnt != len(names):
        raise ParamsError(f"{source}: expected one-dof joints only, got nq={model.nq}, nv={model.nv}")
    qpos_index = np.array([model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n)]
                           for n in names], dtype=int)
    actuated = np.array([names.index(n) for n in motors], dtype=int)
    passive = np.array([k for k in range(len(names)) if k not in set(actuated)], dtype=int)
    if len(passive) != 6 * len(pairs):
        raise ParamsError(f"{source}: {len(passive)} passive joints for {6 * len(pairs)} closure equations; "
                          "the closure would not determine them")
    sites = tuple(tuple(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, SITE_PREFIX + n) for n in pair)
                  for pair in pairs)
    # joint 3 of each leg: the passive prismatic joint (the stroke q_3), by its name leg<i>_q3
    strokes = [k for k, n in enumerate(names) if n.endswith("_q3")]
    return MujocoRobot(
        model=model, spec=spec, joint_names=tuple(names), qpos_index=qpos_index, actuated=actuated,
        passive=passive, closure_sites=sites,
        actuated_range=np.array([_limits(root, n, source) for n in motors]),
        stroke_index=np.array(strokes, dtype=int),
        stroke_range=np.array([_limits(root, names[k], source) for k in strokes]))



@functools.lru_cache(maxsize=16)
def build_model(params: Params) -> MujocoRobot:
    """The :class:`MujocoRobot` of ``params``, from the URDF and YAML the generator writes for it.

    Cached per Params object (hashable by identity; a Params is immutable): one compile per set.
    """
    return robot_from_text(urdf_text(params), yaml_text(params), params.gravity, source=params.source)


def native_inverse_dynamics(params: Params, qa: object, qda: object, qdda: object) -> np.ndarray:
    r"""What MuJoCo's own ``mj_inverse`` returns at the sliders: a finding, not the right answer.

    The state (q, v, \dot v) is the exact closed-chain one (the shared closure on MuJoCo's tree), so the welds
    hold to round-off; MuJoCo's soft welds then carry (almost) no force in its inverse constraint
    model, and ``qfrc_inverse`` at the sliders is each leg's own tree dynamics (with the platform's
    inertia split as :func:`robot_from_text` does), not the closed chain's: users of ``mj_inverse`` on a
    closed chain get this silently. The projection of :func:`inverse_dynamics` is the fix.

    Args / Returns / Raises: as :func:`inverse_dynamics` (N, shape of ``qa``).
    """
    a_qa, a_qd, a_qdd, single = as_motion(qa, qda, qdda)
    robot = build_model(params)
    m = robot.model
    d = mujoco.MjData(m)
    motion = closure.closed_motion(NAME, params, a_qa, a_qd, a_qdd)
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
    0.5 ms, damping ratio 1, impedance 0.9999 (:mod:`icaro.multibody.mujoco.spec`). The actuator forces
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
        :class:`~icaro.icaro_robot.protocol.Simulation`: tau[k] is the force held over the step from
        t[k] (sampled at t[k] + dt/2), qdda[k] MuJoCo's qacc at sample k under it, q and v in the
        URDF's joint order, residual the site welds' error (m / rad, :func:`weld_error`): how
        far the soft welds give.

    Raises:
        InputError: bad arguments or a non-finite force; ReachError: the motion leaves the
            workspace cube or a leg's stroke (names the step); ClosureError: the start.
    """
    qa0, qda0, dt, duration = as_initial_state(qa0, qda0, dt, duration)
    robot = build_model(params)
    start = closure.joint_state(NAME, params, qa0, qda0)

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
            closure.check_workspace(params, out_q[k:k + 1, A], k)
            closure.check_stroke(params, out_q[k:k + 1, idx], k)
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


inverse_dynamics, forward_dynamics, joint_state = closure.engine_calls(NAME)


__all__ = ["NAME", "JointState", "MujocoRobot", "Simulation", "build_model", "forward_dynamics", "inverse_dynamics",
           "joint_state", "native_inverse_dynamics", "robot_from_text", "simulate", "weld_error", "weld_residual"]
