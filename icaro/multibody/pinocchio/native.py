r"""Pinocchio's own forward path and inverse dynamics on any closed-chain robot: the checks of
``icaro.multibody.pinocchio`` that do not share icaro's closed-chain algebra (the ``native`` module
of :data:`icaro.multibody.tree.ENGINE_MODULE`), run on the :class:`~.tree.PinocchioTree` of
:mod:`.tree`.

:func:`native_forward` integrates ``pin.constraintDynamics`` with one ``RigidConstraintModel`` per
closure (``CONTACT_6D`` for a weld, ``CONTACT_3D`` for a point contact, placed at the two frames,
LOCAL), Baumgarte stabilisation and RK4 (where a joint's subtree is massless, on a copy of the model
whose welded bodies share their inertia, an exact remedy; the :class:`~.tree.PinocchioTree`
itself always keeps the URDF's inertias), with Pinocchio's one set of proximal settings
(:data:`~.constraints.PROXIMAL_MU`, stated in ``FACTS``); :func:`native_acceleration` is one of its
stages; :func:`native_inverse_dynamics` is what Pinocchio's API gives a user who ignores the loops,
``pin.rnea`` on the tree. Findings beside icaro's closed-chain algebra (``FACTS.native_forward``,
``FACTS.native_inverse``). Units: m, rad, s, kg, N, N m.
"""

from __future__ import annotations

import functools

import numpy as np
import pinocchio as pin

from ..._arrays import as_joint_vector, as_time_span
from ..._rk4 import rk4_step
from ...errors import ClosureError, InputError
from ..tree import GeneralisedForce, NativeRun, is_state_dependent
from .constraints import ConstraintDynamics, constraint_models, share_welded_inertia
from .tree import PinocchioModel, PinocchioTree


def native_inverse_dynamics(tree: PinocchioTree, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
    """What Pinocchio's API gives a user who ignores the loops: ``pin.rnea`` on the tree, (nv,).

    A finding, not the closed chain's inverse dynamics: it leaves out the closure forces J_cᵀλ, so
    on a closed chain its values on the motors are not the motor forces (``FACTS.native_inverse``).
    """
    return tree.inverse_dynamics(np.asarray(q, dtype=float), np.asarray(v, dtype=float),
                                 np.asarray(a, dtype=float))


# -- Pinocchio's own closed-loop forward dynamics -----------------------------------------------------

def _subtree_is_inert(model: pin.Model, jid: int) -> bool:
    """True if no body of joint jid's subtree has inertia: M's row and column of jid are zero."""
    return all(not np.any(model.inertias[k].toDynamicParameters()) for k in model.subtrees[jid])


@functools.lru_cache(maxsize=32)
def _forward_model(tree: PinocchioModel) -> tuple[pin.Model, pin.StdVec_RigidConstraintModel, bool]:
    """(model, constraint models, whether the welded inertia was shared) for ``pin.constraintDynamics``,
    cached per compiled tree (immutable: each run makes its own buffers, :func:`_solver`).

    The KKT factorisation of ``pin.constraintDynamics`` pivots on the tree's joint-space inertia from
    the leaves up, so a joint whose subtree carries no inertia (a massless leaf at a weld: I.Ca.Ro.'s
    legs 2 and 3) makes it return NaN (Pinocchio 4.1). Only then is the inertia of welded bodies shared
    (:func:`.constraints.share_welded_inertia`, exact); a joint whose subtree still has none raises.
    """
    model, source = tree.model, tree.description.source
    inert = [j for j in range(1, model.njoints) if _subtree_is_inert(model, j)]
    remedied = bool(inert)
    if inert:
        welds = [(fa, fb) for fa, fb, n in tree.closure_frames if n == 6]
        model = share_welded_inertia(model, welds)
        inert = [j for j in range(1, model.njoints) if _subtree_is_inert(model, j)]
        if inert:
            raise ClosureError(f"{source}: joint {model.names[inert[0]]!r} moves no inertia (its subtree is "
                               "massless) and no weld joins it to a body with inertia; pin.constraintDynamics "
                               "cannot factorise the tree")
    cmodels = constraint_models(model, [(fa, fb, n == 6, f"{c.frame_a}={c.frame_b}")
                                        for (fa, fb, n), c in zip(tree.closure_frames, tree.description.closures)])
    return model, cmodels, remedied


def _solver(tree: PinocchioTree) -> ConstraintDynamics:
    """``pin.constraintDynamics`` on the tree's forward model (:func:`_forward_model`) with Pinocchio's
    proximal settings (:func:`.constraints.proximal_settings`, read at each build), its buffers made once per
    run (:class:`.constraints.ConstraintDynamics`)."""
    model, cmodels, _ = _forward_model(tree.compiled)
    return ConstraintDynamics(model, cmodels, tree.description.source)


def native_acceleration(tree: PinocchioTree, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """One call of Pinocchio's closed-loop forward dynamics (the stage of :func:`native_forward`): v̇ (nv,)
    at (q, v) under the generalised forces τ (nv,), all in the description's order."""
    solve = _solver(tree)
    p = tree.to_pinocchio
    return tree.from_pinocchio(solve(p(np.asarray(q, dtype=float)), p(np.asarray(v, dtype=float)),
                                     p(np.asarray(tau, dtype=float)), "native_acceleration"))


def native_forward(tree: PinocchioTree, q0: np.ndarray, v0: np.ndarray, tau_of_t: GeneralisedForce, dt: float,
                   duration: float) -> NativeRun:
    r"""Pinocchio's own closed-loop forward path: RK4 at dt on (q, v) with ``pin.constraintDynamics``.

    Each stage solves the tree's KKT system with the closures (``FACTS.native_forward``): :math:`M \dot v
    + b = \tau + J^\top\lambda`, :math:`J \dot v = -\gamma - K_d J v - K_p e`, e the constraints' placement
    errors (Baumgarte, :data:`.constraints.BAUMGARTE_OMEGA`), with the proximal settings
    :data:`.constraints.PROXIMAL_ACCURACY`, :data:`.constraints.PROXIMAL_MU`, :data:`.constraints.PROXIMAL_MAX_ITER`. If a joint's subtree is
    massless the welded bodies' inertia is shared first (:func:`_forward_model`, exact).

    Args:
        q0, v0: the initial state (nv,), description order; assembled (r = 0, J_c v0 = 0) for a
            meaningful run.
        tau_of_t: t (s) -> generalised forces on the tree's joints (nv,), description order (or
            tau_of_t(t, q, v) if it is state dependent, :func:`~icaro.multibody.tree.is_state_dependent`).
        dt, duration: s.

    Returns:
        t (K,), q, v (K, nv) in the description's order, K = round(duration / dt) + 1.

    Raises:
        ClosureError: a non-finite acceleration (names the step), or a tree Pinocchio cannot factorise.
        InputError: bad q0, v0, dt or duration, or ``tau_of_t`` gave the wrong number of forces or a
            non-finite one (names the step).
    """
    to_pin, nv = tree.to_pinocchio, tree.model.nv
    q0, v0 = as_joint_vector("q0", q0, nv), as_joint_vector("v0", v0, nv)
    dt, duration = as_time_span(dt, duration)
    solve = _solver(tree)

    state = is_state_dependent(tau_of_t)  # tau_of_t(t, q, v) at each stage, description order

    def accel(t: float, q: np.ndarray, v: np.ndarray, k: int) -> np.ndarray:
        tau = np.asarray(tau_of_t(t, tree.from_pinocchio(q), tree.from_pinocchio(v)) if state else tau_of_t(t),
                         dtype=float).reshape(-1)
        if tau.shape != (nv,) or not np.all(np.isfinite(tau)):
            raise InputError(f"tau_of_t at step {k} (t = {t:.6g} s): expected {nv} finite generalised forces, "
                             f"got {tau.size} values" + ("" if tau.shape != (nv,) else " not all finite"))
        return solve(q, v, to_pin(tau), f"step {k}")

    steps = int(round(duration / dt))
    out_q, out_v = np.empty((steps + 1, nv)), np.empty((steps + 1, nv))
    q, v = to_pin(q0), to_pin(v0)
    for k in range(steps + 1):
        out_q[k], out_v[k] = q, v
        if k == steps:
            break
        # RK4 on (q, v): one-dof joints, nq == nv, so the configuration is Euclidean
        q, v, _ = rk4_step(lambda ts, qs, vs: accel(ts, qs, vs, k), k * dt, q, v, dt)
    if not tree._identity:
        out_q, out_v = out_q[:, tree.index], out_v[:, tree.index]
    return NativeRun(np.arange(steps + 1) * dt, out_q, out_v)

def native_mass_matrix(tree: PinocchioTree, q: np.ndarray) -> np.ndarray:
    """The tree's mass matrix in the model :func:`native_forward` integrates (``pin.crba`` on
    :func:`_forward_model`'s model: the URDF's, or its copy with the welded inertia shared), (nv, nv),
    description order: what :func:`icaro.check.run.regularisation_bound` compares with the tree's."""
    model = _forward_model(tree.compiled)[0]
    data = model.createData()
    M = pin.crba(model, data, tree.to_pinocchio(np.asarray(q, dtype=float)))
    M = np.triu(M) + np.triu(M, 1).T
    return M if tree._identity else M[np.ix_(tree.index, tree.index)]


__all__ = ["native_acceleration", "native_forward", "native_inverse_dynamics", "native_mass_matrix"]
