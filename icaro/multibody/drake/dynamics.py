r"""Drake's own closed-loop paths for I.Ca.Ro.: its discrete SAP simulation and its tree inverse dynamics.

- Simulation (:func:`simulate`): Drake's own discrete SAP plant with ``AddWeldConstraint`` welds and
  ``AddJointActuator`` motors (:func:`.plant.build_discrete_plant`; first order in the step),
  started from the state the shared closure assembles (:func:`icaro.multibody.icaro_robot.joint_state`
  on Drake's tree) and checked against the workspace cube and the strokes by
  :mod:`icaro.multibody.icaro_robot`; its residual is Drake's weld residual (:func:`weld_residual`).
- Native answer (:func:`native_inverse_dynamics`): what ``CalcInverseDynamics`` returns at the
  sliders for the tree, ignoring the constraints (:func:`tree_inverse_dynamics` on the plant of
  :mod:`.plant`, the platform's inertia shared a third per leg), at the exact closed-chain state:
  a finding, not a model.

The constrained inverse and forward dynamics are not here: they are the shared algebra's
(:mod:`icaro.multibody.icaro_robot` with Drake's tree, :mod:`.mechanism`). τ_a,i is the force motor
i exerts on slider i along +a_i, N, the convention of the paper model.
"""

from __future__ import annotations

import numpy as np
from pydrake.multibody.tree import Frame, MultibodyForces
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import Context

from ..._arrays import as_force, as_initial_state, as_motion
from ...params import Params
from .. import icaro_robot
from ..interface import Simulation, TauFunction
from .rotation import log_so3
from .plant import DrakeRobot, build_discrete_plant, build_robot

NAME = "drake"


def _drake_order(robot: DrakeRobot, x: np.ndarray, slots: np.ndarray) -> np.ndarray:
    """Tree-order x in Drake's slots (by joint name)."""
    if robot.same_order:
        return x
    out = np.empty(len(x))
    out[slots] = x
    return out


def set_positions(robot: DrakeRobot, context: Context, q: np.ndarray) -> None:
    """Write tree-order positions q into ``context``."""
    robot.plant.SetPositions(context, _drake_order(robot, q, robot.to_drake_q))


def set_velocities(robot: DrakeRobot, context: Context, v: np.ndarray) -> None:
    """Write tree-order velocities v into ``context``."""
    robot.plant.SetVelocities(context, _drake_order(robot, v, robot.to_drake_v))


def weld_residual(closures: tuple[tuple[Frame, Frame], ...], context: Context) -> np.ndarray:
    """r(q) (6 per weld): per weld (A_k, B_k), (log R_AB, p_AB in A) from ``Frame.CalcPose``,
    (angular; linear), Drake's order; rad and m."""
    r = np.empty(6 * len(closures))
    for k, (fa, fb) in enumerate(closures):
        X_AB = fb.CalcPose(context, fa).GetAsMatrix34()  # [R_AB | p_AB]
        r[6 * k:6 * k + 3] = log_so3(X_AB[:, :3])
        r[6 * k + 3:6 * k + 6] = X_AB[:, 3]
    return r


def tree_inverse_dynamics(robot: DrakeRobot, context: Context, vdot: np.ndarray) -> np.ndarray:
    r"""τ_tree = M v̇ + C v - τ_g (tree order, N or N m) at the state in ``context``.

    ``CalcInverseDynamics(context, v̇, forces)`` subtracts the applied ``forces``; gravity is one of
    the plant's force elements, so ``forces`` must come from ``CalcForceElementsContribution``
    (an empty ``MultibodyForces`` would leave gravity out).
    """
    plant = robot.plant
    forces = MultibodyForces(plant)
    plant.CalcForceElementsContribution(context, forces)
    if robot.same_order:
        return plant.CalcInverseDynamics(context, vdot, forces)
    x = np.empty(len(vdot))
    x[robot.to_drake_v] = vdot
    return plant.CalcInverseDynamics(context, x, forces)[robot.to_drake_v]


def native_inverse_dynamics(params: Params, qa: object, qda: object, qdda: object) -> np.ndarray:
    """What Drake's ``CalcInverseDynamics`` returns at the sliders for the assembled motion (the shared closure on Drake's tree), N.

    The tree's generalised forces at the three actuated joints for the closed-loop (q, v, v̇), with
    gravity, on the tree whose platform inertia is shared a third per leg across the welds (the
    engine's model): Drake's API knows nothing of the welds, so each leg carries only its own bodies
    and its third of the platform, and no weld force passes between the legs. This is the answer a
    user gets silently; reported as a finding, far from the closed-chain τ_a of
    the engine's ``inverse_dynamics``. Shapes and errors as there.
    """
    a_qa, a_qd, a_qdd, single = as_motion(qa, qda, qdda)
    robot = build_robot(params)
    context = robot.new_context()
    motion = icaro_robot.closed_motion(NAME, params, a_qa, a_qd, a_qdd)
    n = a_qa.shape[0]
    tau = np.empty((n, len(robot.actuated)))
    for k in range(n):
        set_positions(robot, context, motion.q[k])
        set_velocities(robot, context, motion.v[k])
        tau[k] = tree_inverse_dynamics(robot, context, motion.a[k])[robot.actuated]
    return tau[0] if single else tau


DEFAULT_TIME_STEP = 1e-3
"""s: a step of Drake's discrete plant at which the SAP welds hold to a few µm (see :func:`simulate`)."""


def simulate(params: Params, qa0: object, qda0: object, tau_of_t: TauFunction, dt: float,
             duration: float) -> Simulation:
    r"""Drake's own simulation of the closed robot: the discrete SAP plant, step ``dt``.

    The plant (:func:`.plant.build_discrete_plant`) has the two closures as ``AddWeldConstraint``
    welds and the sliders driven by ``AddJointActuator``. SAP solves each step implicitly (a
    convex problem in v_{n+1}, then q_{n+1} = q_n + dt v_{n+1}), with each weld a stiff compliant
    constraint: the method is first order in ``dt`` and its welds yield a little by construction
    (``residual``, :func:`weld_residual`). The state starts assembled by the shared closure.

    The actuator forces ``tau_of_t(t, qa, qda)`` (N, shape (3,)) are held over each step, sampled at
    its start t_k from the state at t_k. ``qdda[k]`` is the step's mean acceleration
    (v_{k+1} - v_k)/dt at the sliders (for the last sample, of one more step).

    Args:
        qa0: m, shape (3,); qda0: m/s, shape (3,).
        dt: s, the discrete plant's time step (:data:`DEFAULT_TIME_STEP` is a good one); duration: s.

    Raises:
        InputError: bad arguments or a non-finite force; ReachError: the motion leaves the
            workspace cube or a leg's stroke (names the step); ClosureError at the start.
    """
    qa0, qda0, dt, duration = as_initial_state(qa0, qda0, dt, duration)
    robot = build_robot(params)
    start = icaro_robot.joint_state(NAME, params, qa0, qda0)
    discrete = build_discrete_plant(params, float(dt))
    plant = discrete.plant
    context = discrete.context.Clone()
    A = robot.actuated
    x = np.empty(len(start.q))
    x[discrete.to_drake_q] = start.q
    plant.SetPositions(context, x)
    x[discrete.to_drake_v] = start.v
    plant.SetVelocities(context, x)
    actuation = plant.get_actuation_input_port()
    motors = [plant.get_joint_actuator(i) for i in plant.GetJointActuatorIndices()]
    # actuator order -> qa order, by joint name
    order = [list(robot.joint_names).index(m.joint().name()) for m in motors]
    slot = [list(A).index(k) for k in order]
    simulator = Simulator(plant, context)
    simulator.Initialize()

    steps = int(round(duration / dt))
    K = steps + 1
    out_q, out_v = np.empty((K + 1, len(start.q))), np.empty((K + 1, len(start.q)))
    out_tau, res = np.empty((K, 3)), np.empty(K)
    for k in range(K + 1):
        out_q[k] = plant.GetPositions(context)[discrete.to_drake_q]
        out_v[k] = plant.GetVelocities(context)[discrete.to_drake_v]
        if k == K:
            break
        q = out_q[k]
        icaro_robot.check_workspace(params, q[None, A], k)
        icaro_robot.check_stroke(params, q[None], k)
        res[k] = float(np.max(np.abs(weld_residual(discrete.closures, context))))
        t = k * dt
        f = as_force(f"tau_of_t at step {k}", tau_of_t(t, q[A].copy(), out_v[k][A].copy()))
        out_tau[k] = f
        actuation.FixValue(context, f[slot])
        simulator.AdvanceTo((k + 1) * dt)
    qdda = (out_v[1:, A] - out_v[:-1, A]) / dt
    return Simulation(np.arange(K) * dt, out_q[:K, A], out_v[:K, A], qdda, out_tau, out_q[:K], out_v[:K], res)


__all__ = ["DEFAULT_TIME_STEP", "native_inverse_dynamics", "simulate", "tree_inverse_dynamics",
           "weld_residual"]
