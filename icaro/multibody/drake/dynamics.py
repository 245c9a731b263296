r"""Inverse and forward dynamics of the closed-loop robot with Drake's algorithms, and simulation.

Equations of motion of the tree with the weld constraints (J_c and b from :mod:`.closure`):

.. math:: M(q)\,\dot v + C(q, v)\,v - \tau_g(q) = S^\top \tau_a + J_c^\top \lambda,
          \qquad J_c \dot v + b = 0,

S selecting the three actuated sliders; τ_a,i is the force motor i exerts on slider i along +a_i,
N, the convention of the paper model.

- Inverse dynamics (:func:`inverse_dynamics`): the closure gives (q, v, v̇); Drake's
  ``CalcInverseDynamics`` with the force elements' contribution (``CalcForceElementsContribution``,
  which carries gravity: without it gravity is left out) gives τ_tree = M v̇ + C v - τ_g, and the
  15 x 15 system [Sᵀ  J_cᵀ] [τ_a; λ] = τ_tree gives τ_a (solved by block elimination on the
  passive rows, with the closure's J_P⁻¹ already at hand).
- Forward dynamics (:func:`forward_dynamics`): the KKT system of the welded tree from Drake's own
  quantities, ``CalcMassMatrix`` (M), ``CalcBiasTerm`` (C v), ``CalcGravityGeneralizedForces`` (τ_g),
  J_c and b:  [M  J_cᵀ; J_c  0] [v̇; -λ] = [Sᵀ τ_a - C v + τ_g; -b]. Exact, no stabilisation needed.
- Simulation (:func:`simulate`): Drake's own discrete SAP plant with ``AddWeldConstraint`` welds and
  ``AddJointActuator`` motors (:func:`.plant.build_discrete_plant`); first order in the step.
- Native answer (:func:`native_inverse_dynamics`): what ``CalcInverseDynamics`` returns at the
  sliders for the tree, ignoring the constraints: a finding, not a model.
"""

from __future__ import annotations

import numpy as np
from pydrake.multibody.tree import MultibodyForces
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import Context

from ..._arrays import as_force, as_initial_state, as_motion
from ...params import Params
from ..interface import Simulation, TauFunction
from .closure import (bias_accelerations, check_stroke, check_workspace, close_sample, set_positions,
                      set_velocities, weld_residual)
from .plant import DrakeRobot, build_discrete_plant, build_robot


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


def inverse_dynamics(params: Params, qa: object, qda: object, qdda: object) -> np.ndarray:
    r"""Actuator forces τ_a for a motion of the sliders: Drake's tree inverse dynamics + the closure.

    Solves the square system :math:`[S^\top\ J_c^\top]\,[\tau_a;\ \lambda] = \tau_{tree}(q, v, \dot v)`
    per sample (module docstring), after the Newton closure of :mod:`.closure`, by block
    elimination on its rows: the passive rows give :math:`J_P^\top \lambda = \tau_{tree,P}`, the
    actuated ones :math:`\tau_a = \tau_{tree,A} - J_A^\top \lambda = \tau_{tree,A} + S_P^\top
    \tau_{tree,P}` with the closure's sensitivity :math:`S_P = -J_P^{-1} J_A` (the same solve, with
    J_P^{-1} already at hand).

    Args:
        params: the parameter set (gravity; the model comes from its URDF + YAML).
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
    robot = build_robot(params)
    context = robot.new_context()
    A, P = robot.actuated, robot.passive
    n = a_qa.shape[0]
    tau = np.empty((n, len(A)))
    for k in range(n):
        s = close_sample(robot, params, context, a_qa[k], qda=a_qd[k], qdda=a_qdd[k], index=k)
        tau_tree = tree_inverse_dynamics(robot, context, s.a)
        tau[k] = tau_tree[A] + s.sensitivity.T @ tau_tree[P]
    return tau[0] if single else tau


def native_inverse_dynamics(params: Params, qa: object, qda: object, qdda: object) -> np.ndarray:
    """What Drake's ``CalcInverseDynamics`` returns at the sliders for the assembled motion, N.

    The tree's generalised forces at the three actuated joints for the closed-loop (q, v, v̇), with
    gravity, on the tree whose platform inertia is shared a third per leg across the welds (the
    engine's model): Drake's API knows nothing of the welds, so each leg carries only its own bodies
    and its third of the platform, and no weld force passes between the legs. This is the answer a
    user gets silently; reported as a finding, far from the closed-chain τ_a of
    :func:`inverse_dynamics`. Shapes and errors as there.
    """
    a_qa, a_qd, a_qdd, single = as_motion(qa, qda, qdda)
    robot = build_robot(params)
    context = robot.new_context()
    n = a_qa.shape[0]
    tau = np.empty((n, len(robot.actuated)))
    for k in range(n):
        s = close_sample(robot, params, context, a_qa[k], qda=a_qd[k], qdda=a_qdd[k], index=k)
        tau[k] = tree_inverse_dynamics(robot, context, s.a)[robot.actuated]
    return tau[0] if single else tau


def constrained_acceleration(robot: DrakeRobot, context: Context, jacobian: np.ndarray,
                             tau_a: np.ndarray) -> np.ndarray:
    r"""v̇ (tree order) of the welded tree under τ_a at the state in ``context``: the KKT solve.

    .. math:: \begin{bmatrix} M & J_c^\top \\ J_c & 0 \end{bmatrix}
              \begin{bmatrix} \dot v \\ -\lambda \end{bmatrix}
              = \begin{bmatrix} S^\top\tau_a - C v + \tau_g \\ -b \end{bmatrix}

    M from ``CalcMassMatrix``, C v from ``CalcBiasTerm``, τ_g from ``CalcGravityGeneralizedForces``,
    b from ``CalcBiasSpatialAcceleration`` (w.r.t. v), J_c the closure Jacobian at the same q.
    """
    plant = robot.plant
    iv = robot.to_drake_v
    nv, nc = len(iv), jacobian.shape[0]
    M = plant.CalcMassMatrix(context)[np.ix_(iv, iv)]
    rhs = np.empty(nv + nc)
    rhs[:nv] = plant.CalcGravityGeneralizedForces(context)[iv] - plant.CalcBiasTerm(context)[iv]
    rhs[robot.actuated] += tau_a
    rhs[nv:] = -bias_accelerations(robot, context)
    kkt = np.zeros((nv + nc, nv + nc))
    kkt[:nv, :nv] = M
    kkt[:nv, nv:] = jacobian.T
    kkt[nv:, :nv] = jacobian
    return np.linalg.solve(kkt, rhs)[:nv]


def forward_dynamics(params: Params, qa: object, qda: object, tau: object) -> np.ndarray:
    r"""Slider accelerations under actuator forces: the exact KKT solve of the welded tree.

    The state (q, v) of the tree comes from the Newton closure and J_c (:mod:`.closure`); v̇ from
    :func:`constrained_acceleration` (Drake's M, C v, τ_g, J_c and b).

    Args:
        qa: m, qda: m/s, tau: N (force of motor i on slider i along +a_i); shape (3,) or (N, 3).

    Returns:
        q̈_a, m/s^2, the shape of ``qa``.

    Raises:
        InputError, ReachError, ClosureError (naming the sample index).
    """
    a_qa, a_qd, a_tau, single = as_motion(qa, qda, tau, names=("qa", "qda", "tau"))
    robot = build_robot(params)
    context = robot.new_context()
    out = np.empty_like(a_qa)
    for k in range(out.shape[0]):
        s = close_sample(robot, params, context, a_qa[k], qda=a_qd[k], index=k)
        set_velocities(robot, context, s.v)
        out[k] = constrained_acceleration(robot, context, s.jacobian, a_tau[k])[robot.actuated]
    return out[0] if single else out


DEFAULT_TIME_STEP = 1e-3
"""s: a step of Drake's discrete plant at which the SAP welds hold to a few µm (see :func:`simulate`)."""


def simulate(params: Params, qa0: object, qda0: object, tau_of_t: TauFunction, dt: float,
             duration: float) -> Simulation:
    r"""Drake's own simulation of the closed robot: the discrete SAP plant, step ``dt``.

    The plant (:func:`.plant.build_discrete_plant`) has the two closures as ``AddWeldConstraint``
    welds and the sliders driven by ``AddJointActuator``. SAP solves each step implicitly (a
    convex problem in v_{n+1}, then q_{n+1} = q_n + dt v_{n+1}), with each weld a stiff compliant
    constraint: the method is first order in ``dt`` and its welds yield a little by construction
    (``residual``). The state starts assembled by the exact closure of :mod:`.closure`.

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
    start = close_sample(robot, params, robot.new_context(), qa0, qda=qda0)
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
    residual_context = robot.new_context()
    for k in range(K + 1):
        out_q[k] = plant.GetPositions(context)[discrete.to_drake_q]
        out_v[k] = plant.GetVelocities(context)[discrete.to_drake_v]
        if k == K:
            break
        q = out_q[k]
        check_workspace(robot, q[A], k)
        check_stroke(robot, q, k)
        set_positions(robot, residual_context, q)
        res[k] = float(np.max(np.abs(weld_residual(robot, residual_context))))
        t = k * dt
        f = as_force(f"tau_of_t at step {k}", tau_of_t(t, q[A].copy(), out_v[k][A].copy()))
        out_tau[k] = f
        actuation.FixValue(context, f[slot])
        simulator.AdvanceTo((k + 1) * dt)
    qdda = (out_v[1:, A] - out_v[:-1, A]) / dt
    return Simulation(np.arange(K) * dt, out_q[:K, A], out_v[:K, A], qdda, out_tau, out_q[:K], out_v[:K], res)


__all__ = ["DEFAULT_TIME_STEP", "constrained_acceleration", "forward_dynamics", "inverse_dynamics",
           "native_inverse_dynamics", "simulate", "tree_inverse_dynamics"]
