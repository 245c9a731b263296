r"""MuJoCo's own forward path and inverse dynamics on any closed-chain robot: the checks of
``icaro.multibody.mujoco`` that do not share icaro's closed-chain algebra (the ``native`` module of
:data:`icaro.multibody.tree.ENGINE_MODULE`), run beside the :class:`~.tree.MujocoTree` of
:mod:`.tree`.

They run on a second model, the *plant* (:func:`plant`): the same tree with MuJoCo's equality
constraints between the sites (``mjEQ_WELD`` for a ``6d`` closure, ``mjEQ_CONNECT`` for ``3d``;
:func:`.spec.add_closure_constraints`), stiff (solref 0.5 ms, ratio 1, MuJoCo's safety clamp
``mjDSBL_REFSAFE`` off; solimp 0.9999). Its constraint solver needs M positive definite, so the
placeholder (:data:`~.spec.PLACEHOLDER`) cannot be written back there: a massless body welded
(6d) to a massive one receives a share of that body's spatial inertia across the weld
(:func:`.spec.move_inertia_across_welds`: exact for the constrained dynamics, welded bodies moving
as one); a massless body with no such weld keeps :data:`~.spec.PLACEHOLDER` (stated in
:data:`~.tree.FACTS`).
"""

from __future__ import annotations

import copy
import functools

import mujoco
import numpy as np

from ..._arrays import as_joint_vector, as_time_span
from ...errors import DescriptionError
from ..tree import GeneralisedForce, NativeRun, is_state_dependent
from .tree import MujocoModel, MujocoTree
from .spec import (MINVAL, add_closure_constraints, compile_spec, move_inertia_across_welds, placeholder_inertias,
                    tree_spec)


def plant(tree: MujocoTree) -> mujoco.MjModel:
    """The plant of ``tree`` (module docstring): its description's tree with MuJoCo's stiff equality
    constraints (an immutable ``MjModel``, cached per compiled tree, :func:`_plant`)."""
    return _plant(tree.compiled)


@functools.lru_cache(maxsize=32)
def _plant(compiled: MujocoModel) -> mujoco.MjModel:
    description = compiled.description
    spec = tree_spec(description.tree_urdf, description.gravity, source=description.source, error=DescriptionError)
    spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_REFSAFE
    closures = [(c.frame_a, c.frame_b, c.kind) for c in description.closures]
    move_inertia_across_welds(spec, closures, minimum=MINVAL, source=description.source)
    placeholder_inertias(spec)  # what no weld could give
    add_closure_constraints(spec, closures, source=description.source, error=DescriptionError)
    return compile_spec(spec, description.source)


def native_forward(tree: MujocoTree, q0: object, v0: object, tau_of_t: GeneralisedForce, dt: float,
                   duration: float) -> NativeRun:
    r"""MuJoCo's own closed-loop simulation: RK4 (``mj_RungeKutta``, step ``dt``) on the plant's
    stiff equality constraints (module docstring), from (q0, v0) (assembled, in joint order).

    The generalised forces ``tau_of_t(t)`` (nv,), joint order, N / N m, enter through
    ``qfrc_applied``, which MuJoCo holds over a whole RK4 step: each step samples them once, at its
    midpoint :math:`t_k + dt/2` (second-order accurate forcing).

    Returns:
        :class:`NativeRun`: t (K,) s, K = round(duration / dt) + 1; q, v (K, nv) in joint order.

    Raises:
        InputError: bad q0, v0, dt, duration, or a force of the wrong shape or not finite (names
            the step and its time).
    """
    nv = tree.description.nv
    q0, v0 = as_joint_vector("q0", q0, nv), as_joint_vector("v0", v0, nv)
    dt, duration = as_time_span(dt, duration)
    m = copy.copy(plant(tree))
    m.opt.timestep = float(dt)
    m.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    d = mujoco.MjData(m)
    dof = tree.dof
    d.qpos[dof], d.qvel[dof] = q0, v0
    steps = int(round(duration / dt))
    state = is_state_dependent(tau_of_t)
    q, v = np.empty((steps + 1, m.nv)), np.empty((steps + 1, m.nv))
    for k in range(steps + 1):
        q[k], v[k] = d.qpos, d.qvel
        if k == steps:
            break
        t = k * dt + dt / 2
        # a state-dependent force is sampled at the midpoint too, the positions moved there at the step's
        # start velocities (second order in dt for forces of t and q; first order in a damper's velocity)
        tau = tau_of_t(t, q[k, dof] + 0.5 * dt * v[k, dof], v[k, dof]) if state else tau_of_t(t)
        d.qfrc_applied[dof] = as_joint_vector(f"tau_of_t at step {k} (t = {t:.6g} s)", tau, nv)
        mujoco.mj_forward(m, d)
        mujoco.mj_RungeKutta(m, d, 4)
    return NativeRun(np.arange(steps + 1) * dt, q[:, dof], v[:, dof])


def native_inverse_dynamics(tree: MujocoTree, q: object, v: object, a: object) -> np.ndarray:
    """What MuJoCo's own ``mj_inverse`` gives on the plant (equality constraints on), (nv,) in joint
    order: a finding, wrong on a closed chain (:data:`FACTS`), not the closed chain's forces."""
    nv = tree.description.nv
    q, v, a = as_joint_vector("q", q, nv), as_joint_vector("v", v, nv), as_joint_vector("a", a, nv)
    m = plant(tree)
    if tree.plant_data is None:  # the evaluator's own (icaro check calls this at every sample)
        tree.plant_data = mujoco.MjData(m)
    d = tree.plant_data
    d.qpos[tree.dof], d.qvel[tree.dof], d.qacc[tree.dof] = q, v, a
    mujoco.mj_inverse(m, d)  # a function of (qpos, qvel, qacc) alone: the data is reused, not carried over
    return d.qfrc_inverse[tree.dof].copy()


def native_mass_matrix(tree: MujocoTree, q: object) -> np.ndarray:
    """The plant's mass matrix at q (``mj_kinematics``, ``mj_comPos``, ``mj_makeM``, ``mj_fullM``), (nv, nv),
    joint order: the tree's with the plant's inertias (the shares across welds, and
    :data:`~.spec.PLACEHOLDER` where no weld gives any), for
    :func:`icaro.check.run.regularisation_bound`."""
    nv = tree.description.nv
    q = as_joint_vector("q", q, nv)
    m = plant(tree)
    d = mujoco.MjData(m)
    d.qpos[tree.dof] = q
    mujoco.mj_kinematics(m, d)
    mujoco.mj_comPos(m, d)
    mujoco.mj_makeM(m, d)
    M = np.empty((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)
    return M[np.ix_(tree.dof, tree.dof)]


__all__ = ["native_forward", "native_inverse_dynamics", "native_mass_matrix", "plant"]
