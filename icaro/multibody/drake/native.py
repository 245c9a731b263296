r"""Drake's own forward path and inverse dynamics on any closed-chain robot: the checks of
``icaro.multibody.drake`` that do not share icaro's closed-chain algebra (the ``native`` module of
:data:`icaro.multibody.tree.ENGINE_MODULE`), run beside the :class:`~.tree.DrakeTree` of
:mod:`.tree`.

:func:`native_forward` is Drake's discrete SAP plant (:func:`.plant.closed_loop_plant`) with the
closures as constraints. SAP refuses massless bodies ("An internal mass matrix associated with the
joint ... is not positive-definite") and holds welds on light bodies softly: :func:`native_forward`
shares the heavier side's inertia across each 6d closure (:func:`.plant.share_inertia_across_welds`,
exact for a rigid weld). A massless body that is not the leaf of a 6d closure (or that only a 3d
closure holds) still stops the SAP plant: :func:`native_forward` raises ClosureError with Drake's
message. :func:`native_inverse_dynamics` is ``CalcInverseDynamics`` on the tree, which ignores the
closures. Findings beside icaro's closed-chain algebra (:data:`~.tree.FACTS`).
"""

from __future__ import annotations

import functools

import numpy as np
from pydrake.systems.analysis import Simulator

from ..._arrays import as_joint_vector, as_time_span
from ...errors import ClosureError
from ..tree import GeneralisedForce, NativeRun, is_state_dependent
from .tree import DrakeModel, DrakeTree, _one_line
from .plant import closed_loop_plant, share_inertia_across_welds


class _Discrete:
    """Drake's closed-loop discrete plant of a tree at one time step (built by :func:`_discrete`) and a
    prepared Context of it (the inertia shared), immutable: every run works on a Clone of it."""

    def __init__(self, tree: DrakeModel, dt: float, share: bool = True) -> None:
        d = tree.description
        welds = [(c.frame_a, c.frame_b) for c in d.closures if c.kind == "6d"]
        balls = [(c.frame_a, c.frame_b) for c in d.closures if c.kind == "3d"]
        plant = closed_loop_plant(d.tree_urdf, d.gravity, dt, root=d.root, joints=d.joint_names,
                                  welds=welds, balls=balls)
        self.plant = plant
        self.context = plant.CreateDefaultContext()
        if share:
            body = lambda name: plant.GetBodyByName(name).body_frame()  # noqa: E731
            share_inertia_across_welds(plant, self.context, [(body(a), body(b)) for a, b in welds],
                                       heavier_donates=True)
        self.to_drake = np.array([plant.GetJointByName(n).velocity_start() for n in d.joint_names], dtype=int)


@functools.lru_cache(maxsize=8)
def _discrete(tree: DrakeModel, dt: float) -> _Discrete:
    return _Discrete(tree, dt)


def native_forward(tree: DrakeTree, q0: np.ndarray, v0: np.ndarray, tau_of_t: GeneralisedForce, dt: float,
                   duration: float) -> NativeRun:
    r"""Drake's own closed-loop simulation: the discrete SAP plant (:func:`.plant.closed_loop_plant`), step dt.

    6d closures are ``AddWeldConstraint``, 3d ones ``AddBallConstraint``; the generalised forces
    ``tau_of_t(t_k)`` (nv,) enter every joint through the applied generalized force input port,
    held over step k. SAP solves each step implicitly with compliant constraints: first order in dt
    (:data:`~.tree.FACTS`). Across every 6d weld, a share of the heavier side's welded group of
    bodies is moved onto the lighter side (:func:`.plant.share_inertia_across_welds`; exact for a
    rigid weld): SAP refuses massless bodies, and regularises a weld more softly the lighter the
    bodies it holds (docs/closed-chains.md section 6 gives what the share changed on robots/). The
    state starts at (q0, v0) as given.

    Args:
        q0: rad / m, v0: rad/s / m/s, shape (nv,), the description's joint order; dt > 0, duration >= 0, s.

    Returns:
        :class:`NativeRun` with K = round(duration / dt) + 1 samples at t_k = k dt.

    Raises:
        InputError: bad arguments or a force of the wrong shape; ClosureError: Drake's solver fails.
    """
    nv = tree.description.nv
    q0, v0 = as_joint_vector("q0", q0, nv), as_joint_vector("v0", v0, nv)
    dt, duration = as_time_span(dt, duration)
    sim = _discrete(tree.compiled, dt)
    plant, to_drake = sim.plant, sim.to_drake
    context = sim.context.Clone()
    x = np.empty(nv)
    x[to_drake] = q0
    plant.SetPositions(context, x)
    x[to_drake] = v0
    plant.SetVelocities(context, x)
    port = plant.get_applied_generalized_force_input_port()
    simulator = Simulator(plant, context)
    steps = int(round(duration / dt))
    state = is_state_dependent(tau_of_t)
    t = np.arange(steps + 1) * float(dt)
    Q, V = np.empty((steps + 1, nv)), np.empty((steps + 1, nv))
    try:
        simulator.Initialize()
        for k in range(steps + 1):
            Q[k] = plant.GetPositions(context)[to_drake]
            V[k] = plant.GetVelocities(context)[to_drake]
            if k == steps:
                break
            tau = as_joint_vector(f"tau_of_t at step {k} (t = {t[k]:.6g} s)",
                                  tau_of_t(float(t[k]), Q[k], V[k]) if state else tau_of_t(float(t[k])), nv)
            x[to_drake] = tau
            port.FixValue(context, x)
            simulator.AdvanceTo(float(t[k + 1]))
    except RuntimeError as exc:
        raise ClosureError(f"Drake's discrete SAP plant failed at step {k} (t = {t[k]:.6g} s): {_one_line(exc)}"
                           ) from None
    return NativeRun(t, Q, V)


def native_inverse_dynamics(tree: DrakeTree, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Drake's own answer for a closed-chain motion: ``CalcInverseDynamics`` on the tree, (nv,), N / N m.

    Drake's API knows nothing of the closures: every chain carries only its own bodies and no load
    crosses a loop. A finding (:data:`~.tree.FACTS`), far from the closed chain's τ at the motors.
    """
    return tree.inverse_dynamics(q, v, a)


def native_mass_matrix(tree: DrakeTree, q: np.ndarray, dt: float = 1e-3) -> np.ndarray:
    """The discrete plant's mass matrix at q (``CalcMassMatrix`` on its context, whose inertias are
    shared across the welds), (nv, nv), joint order, for :func:`icaro.check.run.regularisation_bound`."""
    nv = tree.description.nv
    q = as_joint_vector("q", q, nv)
    sim = _discrete(tree.compiled, dt)
    context = sim.context.Clone()
    x = np.empty(nv)
    x[sim.to_drake] = q
    sim.plant.SetPositions(context, x)
    M = sim.plant.CalcMassMatrix(context)
    return M[np.ix_(sim.to_drake, sim.to_drake)]


__all__ = ["native_forward", "native_inverse_dynamics", "native_mass_matrix"]
