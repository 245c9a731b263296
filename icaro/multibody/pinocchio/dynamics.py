r"""Inverse and forward dynamics of the closed-loop robot with Pinocchio's algorithms, and simulation.

Equations of motion of the tree with the weld constraints (J_c from :mod:`.closure`):

.. math:: M(q)\,\dot v + b(q, v) = S^\top \tau_a + J_c^\top \lambda, \qquad J_c \dot v + \gamma = 0,

S selecting the three actuated sliders; τ_a,i is the force motor i exerts on slider i along +a_i,
N, the convention of the paper model (docs/model.md section 4).

- Inverse dynamics: the closure gives (q, v, \dot v); ``pin.rnea`` gives
  τ_tree = M \dot v + b, and the 15 x 15 system [S^T  J_c^T] [τ_a; λ] = τ_tree gives τ_a (solved by
  blocks with the closure's J_cP^{-1}).
- Forward dynamics: ``pin.constraintDynamics`` (Pinocchio's proximal KKT solver) with τ = S^T τ_a
  and the welds' Baumgarte stabilisation (:data:`.loader.BAUMGARTE_OMEGA`).
"""

from __future__ import annotations


import numpy as np
import pinocchio as pin

from ...errors import ClosureError
from ...params import Params
from ..._arrays import as_force, as_initial_state, as_motion
from ..interface import Simulation, TauFunction
from .closure import close_sample, _check_stroke, _check_workspace
from .loader import RobotModel, build_model

PROXIMAL_ACCURACY = 1e-13
PROXIMAL_MU = 0.0  # the 12 weld rows are independent away from singularities: no regularisation needed
PROXIMAL_MAX_ITER = 10


def _proximal() -> pin.ProximalSettings:
    return pin.ProximalSettings(PROXIMAL_ACCURACY, PROXIMAL_MU, PROXIMAL_MAX_ITER)


def inverse_dynamics(params: Params, qa: object, qda: object, qdda: object) -> np.ndarray:
    r"""Actuator forces τ_a for a motion of the sliders: ``pin.rnea`` on the tree + the closure.

    Solves :math:`[S^\top\ J_c^\top]\,[\tau_a;\ \lambda] = \mathrm{rnea}(q, v, \dot v)` per sample
    (``pin.rnea`` with ``model.gravity`` = params.gravity), after the Newton closure of
    :mod:`.closure` (started from its geometric guess), by block elimination with the
    closure's J_cP^{-1}: λ = J_cP^{-T} τ_tree,P, τ_a = τ_tree,A − J_cA^T λ.

    Args:
        params: the parameter set.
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
    model, A, P = robot.model, robot.actuated, robot.passive
    data, _ = robot.create_data()
    tau = np.empty((a_qa.shape[0], len(A)))
    for k in range(a_qa.shape[0]):  # per sample: Newton from the geometric guess (closure module)
        s = close_sample(robot, params, data, a_qa[k], qda=a_qd[k], qdda=a_qdd[k], index=k)
        tau_tree = pin.rnea(model, data, s.q, s.v, s.a)
        # [S^T J_c^T][tau_a; lambda] = tau_tree by blocks: the passive rows give J_cP^T lambda = tau_P,
        # the actuated rows tau_a = tau_A - J_cA^T lambda.
        lam = s.passive_inverse.T @ tau_tree[P]
        tau[k] = tau_tree[A] - s.jacobian[:, A].T @ lam
    return tau[0] if single else tau


def _constrained_acceleration(robot: RobotModel, data: pin.Data, cdatas: pin.StdVec_RigidConstraintData,
                              q: np.ndarray, v: np.ndarray, tau_a: np.ndarray, index: int) -> np.ndarray:
    tau = np.zeros(robot.model.nv)
    tau[robot.actuated] = tau_a
    ddq = pin.constraintDynamics(robot.model, data, q, v, tau, robot.constraint_models, cdatas, _proximal())
    if not np.all(np.isfinite(ddq)):
        raise ClosureError(f"sample {index}: pin.constraintDynamics returned non-finite accelerations "
                           "(a leaf of the tree without inertia?)")
    return np.array(ddq)


def forward_dynamics(params: Params, qa: object, qda: object, tau: object) -> np.ndarray:
    r"""Slider accelerations under actuator forces: ``pin.constraintDynamics`` on the closed tree.

    The state (q, v) of the tree comes from the Newton closure and J_c; ``pin.constraintDynamics``
    solves the KKT system of the welded tree with τ = S^T τ_a (Baumgarte terms vanish on an
    assembled state).

    Args:
        qa: m, qda: m/s, tau: N (force of motor i on slider i along +a_i); shape (3,) or (N, 3).

    Returns:
        q̈_a, m/s^2, the shape of ``qa``.

    Raises:
        InputError, ReachError, ClosureError (naming the sample index).
    """
    a_qa, a_qd, a_tau, single = as_motion(qa, qda, tau, names=("qa", "qda", "tau"))
    robot = build_model(params)
    data, cdatas = robot.create_data()
    pin.initConstraintDynamics(robot.model, data, robot.constraint_models, cdatas)
    out = np.empty_like(a_qa)
    for k in range(a_qa.shape[0]):
        s = close_sample(robot, params, data, a_qa[k], qda=a_qd[k], index=k)
        out[k] = _constrained_acceleration(robot, data, cdatas, s.q, s.v, a_tau[k], k)[robot.actuated]
    return out[0] if single else out



def simulate(params: Params, qa0: object, qda0: object, tau_of_t: TauFunction, dt: float,
             duration: float) -> Simulation:
    r"""Integrate the closed-loop dynamics from an assembled state (RK4 on the tree's (q, v)).

    Each stage calls ``pin.constraintDynamics`` with the welds' Baumgarte stabilisation
    (Kp = ω², Kd = 2ω, :data:`.loader.BAUMGARTE_OMEGA`), which pulls the tree back onto the closed
    loops instead of letting the integration drift off them. The actuator forces are
    ``tau_of_t(t, qa, qda)`` (N, shape (3,)); a function of time alone ignores the last two.

    Args:
        qa0: m, shape (3,); qda0: m/s, shape (3,) (the closure assembles the tree from them).
        dt: s, step; duration: s.

    Raises:
        InputError: bad arguments or a non-finite force; ReachError: the motion leaves the
            workspace cube or a leg's stroke (names the step); ClosureError.
    """
    qa0, qda0, dt, duration = as_initial_state(qa0, qda0, dt, duration)
    robot = build_model(params)
    model, A = robot.model, robot.actuated
    data, cdatas = robot.create_data()
    pin.initConstraintDynamics(model, data, robot.constraint_models, cdatas)
    s = close_sample(robot, params, data, qa0, qda=qda0)
    q, v = s.q, s.v
    steps = int(round(duration / dt))
    K = steps + 1
    out_q, out_v = np.empty((K, model.nq)), np.empty((K, model.nv))
    out_a, out_tau, res = np.empty((K, 3)), np.empty((K, 3)), np.empty(K)

    def force(t: float, q: np.ndarray, v: np.ndarray, k: int) -> np.ndarray:
        return as_force(f"tau_of_t at step {k}", tau_of_t(t, q[A].copy(), v[A].copy()))

    def accel(t: float, q: np.ndarray, v: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
        f = force(t, q, v, k)
        return _constrained_acceleration(robot, data, cdatas, q, v, f, k), f

    for k in range(K):
        t = k * dt
        a1, f = accel(t, q, v, k)
        out_q[k], out_v[k], out_a[k], out_tau[k] = q, v, a1[A], f
        res[k] = _weld_residual(robot, data, q)
        _check_workspace(robot, q[A], k)
        _check_stroke(robot, q, k)
        if k == steps:
            break
        # RK4 on (q, v); every joint is one-dof and Euclidean (nq == nv), so pin.integrate is q + dq.
        v2 = v + a1 * dt / 2
        a2, _ = accel(t + dt / 2, pin.integrate(model, q, v * dt / 2), v2, k)
        v3 = v + a2 * dt / 2
        a3, _ = accel(t + dt / 2, pin.integrate(model, q, v2 * dt / 2), v3, k)
        v4 = v + a3 * dt
        a4, _ = accel(t + dt, pin.integrate(model, q, v3 * dt), v4, k)
        q = pin.integrate(model, q, (v + 2 * v2 + 2 * v3 + v4) * dt / 6)
        v = v + (a1 + 2 * a2 + 2 * a3 + a4) * dt / 6
    return Simulation(np.arange(K) * dt, out_q[:, A], out_v[:, A], out_a, out_tau, out_q, out_v, res)


def _weld_residual(robot: RobotModel, data: pin.Data, q: np.ndarray) -> float:
    pin.framesForwardKinematics(robot.model, data, q)
    return max(float(np.max(np.abs(pin.log6(data.oMf[fa].actInv(data.oMf[fb])).vector)))
               for fa, fb in robot.closure_frames)


__all__ = ["Simulation", "forward_dynamics", "inverse_dynamics", "simulate"]
