r"""I.Ca.Ro. on any engine's own closed-loop paths: its engine protocol (:class:`.protocol.Engine`)
built from the engine's adapter alone, for an engine with no module of its own here.

:func:`icaro.icaro_robot.engine` returns ``icaro.icaro_robot.<name>`` where that module exists (the
three engines icaro ships: each keeps the I.Ca.Ro. model and simulation its figures were measured
with); for any other registered engine it returns :func:`protocol`, so a new engine runs I.Ca.Ro.'s
validation once its subpackage and its registry line exist:

- ``inverse_dynamics``, ``forward_dynamics``, ``joint_state``: the shared closed-chain algebra on the
  engine's tree (:func:`.closure.engine_calls`), as for every engine;
- ``simulate`` (:func:`simulate`): the engine's own closed-loop forward path on any robot
  (``icaro.multibody.<name>.native.native_forward``) from the state the shared closure assembles,
  the motors' forces ``tau_of_t(t, q_a, q̇_a)`` on the tree's actuated joints, the motion checked
  against the workspace cube and the strokes (:func:`.closure.check_workspace`,
  :func:`.closure.check_stroke`);
- ``native_inverse_dynamics`` (:func:`native_inverse_dynamics`): the engine's own inverse dynamics
  on the tree (``native.native_inverse_dynamics``) at the closed-chain state, at the sliders: a
  finding, as for the others.

Units and signs are the paper's: q_a in m, τ_i the force motor i exerts on slider i along +a_i, N.
"""

from __future__ import annotations

import functools
from types import SimpleNamespace

import numpy as np

from .._arrays import as_force, as_initial_state, as_motion
from ..multibody import adapter
from ..multibody.closed_chain import forward_dynamics
from ..params import Params
from . import closure
from .protocol import Engine, Simulation, TauFunction


def simulate(engine: str, params: Params, qa0: object, qda0: object, tau_of_t: TauFunction, dt: float,
             duration: float) -> Simulation:
    r"""Engine ``engine``'s own closed-loop forward path for I.Ca.Ro. (module docstring), K =
    round(duration / dt) + 1 samples.

    Returns:
        :class:`~.protocol.Simulation`: ``tau[k]`` the motors' forces at sample k's state, ``qdda[k]``
        the sliders' acceleration there under them (the mechanism's forward dynamics on the engine's
        tree, :func:`icaro.multibody.closed_chain.forward_dynamics`), ``residual`` the engine's closure residual max |r(q)| per sample (m, rad: the
        tree's own, :meth:`~icaro.multibody.tree.TreeModel.residual`).

    Raises:
        InputError: bad arguments or a non-finite force; ReachError: the motion leaves the workspace
            cube or a leg's stroke (naming the sample); ClosureError: the start does not close.
    """
    qa0, qda0, dt, duration = as_initial_state(qa0, qda0, dt, duration)
    tree, structure = closure.tree_and_structure(params, engine)
    motors = np.asarray(closure.description(params).motor_indices, dtype=int)
    start = closure.joint_state(engine, params, qa0, qda0)
    nv = tree.description.nv

    def forces(t: float, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        tau = np.zeros(nv)
        step = int(t / dt + 1e-9)  # the step whose stage this is (its last stage: the next one's start)
        tau[motors] = as_force(f"tau_of_t at step {step}", tau_of_t(t, q[motors].copy(), v[motors].copy()))
        return tau

    forces.state_dependent = True  # type: ignore[attr-defined]
    run = adapter(engine, "native").native_forward(tree, start.q, start.v, forces, dt, duration)
    closure.check_workspace(params, run.q[:, motors])
    closure.check_stroke(params, run.q)
    tau = np.array([forces(t, q, v)[motors] for t, q, v in zip(run.t, run.q, run.v)])
    v_a = run.v[:, motors]
    qdda = forward_dynamics(tree, structure, run.q, run.v, tau)  # the sliders' acceleration at each sample
    residual = np.array([float(np.max(np.abs(tree.residual(q)), initial=0.0)) for q in run.q])
    return Simulation(run.t, run.q[:, motors], v_a, qdda, tau, run.q, run.v, residual)


def native_inverse_dynamics(engine: str, params: Params, qa: object, qda: object, qdda: object) -> np.ndarray:
    """Engine ``engine``'s own inverse dynamics of the tree at the sliders along the closed-chain motion
    (N, the shape of ``qa``): a finding, not the closed chain's forces (the engine's ``FACTS``)."""
    a_qa, a_qd, a_qdd, single = as_motion(qa, qda, qdda)
    tree, _ = closure.tree_and_structure(params, engine)
    motors = np.asarray(closure.description(params).motor_indices, dtype=int)
    motion = closure.closed_motion(engine, params, a_qa, a_qd, a_qdd)
    own = adapter(engine, "native").native_inverse_dynamics
    tau = np.array([np.asarray(own(tree, q, v, a), dtype=float)[motors] for q, v, a in zip(motion.q, motion.v, motion.a)])
    return tau[0] if single else tau


@functools.lru_cache(maxsize=None)
def protocol(engine: str) -> Engine:
    """I.Ca.Ro.'s engine protocol on engine ``engine`` from its adapter alone (module docstring)."""
    inverse, forward, joint_state = closure.engine_calls(engine)
    return SimpleNamespace(  # type: ignore[return-value]
        NAME=engine, inverse_dynamics=inverse, forward_dynamics=forward, joint_state=joint_state,
        simulate=functools.partial(simulate, engine),
        native_inverse_dynamics=functools.partial(native_inverse_dynamics, engine))


__all__ = ["native_inverse_dynamics", "protocol", "simulate"]
