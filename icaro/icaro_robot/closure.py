r"""I.Ca.Ro. as one closed-chain robot among others: its description from the parameter set, and
its constrained inverse dynamics and joint states in any engine through the shared algebra
(:mod:`icaro.multibody.closed_chain`), with the two facts of this robot that the generic path does not know.

- **Where Newton starts**: the geometric guess (:func:`geometric_guess`), each leg aimed at its
  attachment point on the platform, which for this translational robot is already the exact
  assembly, so Newton only confirms it (the engine's own residual decides).
- **Where the robot can go**: the sliders within the workspace cube and every leg's passive
  prismatic joint within its stroke (the URDF's limits of ``leg<i>_q1`` and ``leg<i>_q3``), refused
  with :class:`~icaro.errors.ReachError` naming the sample.

The coordinates are the three sliders (``leg<i>_q1``); the structure (12 independent weld rows, no
idle mobility) is analysed once per parameter set and engine at the workspace centre. Units and
signs are the paper's: q_a in m, τ_i the force motor i exerts on slider i along +a_i, N.
Nothing here uses the paper model's kinematics or dynamics.
"""

from __future__ import annotations

import functools
import math
from typing import Callable

import numpy as np

from .._arrays import as_motion, as_partial_motion
from ..errors import ClosureError, ReachError
from ..multibody.closed_chain import ClosedMotion, Structure, analyse, close_motion
from ..multibody.closed_chain import forward_dynamics as _forward_dynamics, inverse_dynamics as _inverse_dynamics
from ..multibody.description import RobotDescription, describe
from ..multibody.tree import TreeModel, per_thread
from ..params import Params
from .protocol import JointState
from .urdf_writer import LEG_ROTATIONS, attachment_offset, urdf_text, yaml_text

_SLACK = 1e-9  # m: rounding slack on the workspace cube and the q_3 stroke


@functools.lru_cache(maxsize=16)
def description(params: Params) -> RobotDescription:
    """I.Ca.Ro.'s tree URDF and closure sidecar (:mod:`.urdf`) as a description, gravity from ``params``."""
    return describe(urdf_text(params), yaml_text(params), gravity=params.gravity)


@functools.lru_cache(maxsize=16)
def _joints(params: Params) -> np.ndarray:
    """(3, 5): the joint-vector index of leg<i>_q<j>."""
    names = description(params).joint_names
    return np.array([[names.index(f"leg{i}_q{j}") for j in range(1, 6)] for i in (1, 2, 3)])


def geometric_guess(params: Params, qa: np.ndarray) -> np.ndarray:
    r"""Newton's starting point (only that), shape (N, 15) in joint order, for q_a of shape (N, 3).

    The platform at p = q_a − c(1, 1, 1); in leg i's coordinates its attachment point is
    d_i = R_iᵀ (p + e_i); link 2 aimed at it: q_2 = atan2(d_y, −d_z), q_3 = |(d_y, d_z)|,
    q_4 = −q_2 (the U-joint undoes link 1's roll), q_5 = 0. R_i and e_i are the URDF generator's.
    """
    col = _joints(params)
    p = qa - params.c
    q = np.zeros((qa.shape[0], description(params).nv))
    for i, R in enumerate(LEG_ROTATIONS):
        d = (p + attachment_offset(params, i + 1)) @ R  # rows: R^T (p + e_i)
        angle = np.arctan2(d[:, 1], -d[:, 2])
        q[:, col[i, 0]] = qa[:, i]
        q[:, col[i, 1]] = angle
        q[:, col[i, 2]] = np.hypot(d[:, 1], d[:, 2])
        q[:, col[i, 3]] = -angle
    return q


def _limits(params: Params, joint: int) -> tuple[np.ndarray, np.ndarray]:
    d = description(params)
    js = [d.joints[k] for k in _joints(params)[:, joint]]
    return np.array([j.lower for j in js]), np.array([j.upper for j in js])


def check_workspace(params: Params, qa: np.ndarray, first: int = 0) -> None:
    """ReachError unless every q_a (N, 3) lies within the sliders' limits (the workspace cube);
    samples are numbered from ``first``."""
    lo, hi = _limits(params, 0)
    bad = np.argwhere((qa < lo - _SLACK) | (qa > hi + _SLACK))
    if bad.size:
        k, i = bad[0]
        raise ReachError(f"sample {k + first}: slider {i + 1} at {qa[k, i]:.6g} m is outside the workspace cube "
                         f"[{lo[i]:.6g}, {hi[i]:.6g}] m")


def check_stroke(params: Params, q: np.ndarray, first: int = 0) -> None:
    """ReachError unless every leg's q_3 (of q, (N, 15)) lies within its stroke (reach, singularity
    margin); samples are numbered from ``first``."""
    lo, hi = _limits(params, 2)
    q3 = q[:, _joints(params)[:, 2]]
    bad = np.argwhere((q3 < lo - _SLACK) | (q3 > hi + _SLACK))
    if bad.size:
        k, leg = bad[0]
        raise ReachError(f"sample {k + first}: leg {leg + 1} needs q3 = {q3[k, leg]:.6g} m, outside its stroke "
                         f"[{lo[leg]:.6g}, {hi[leg]:.6g}] m (reach or singularity margin)")


def tree_and_structure(params: Params, engine: str) -> tuple[TreeModel, Structure]:
    """Engine ``engine``'s tree of I.Ca.Ro., the calling thread's own evaluator (kept per thread,
    :func:`~icaro.multibody.tree.per_thread`, on the engine's cached compiled model), and the
    structure of its closures (``_structure``, cached: it is immutable)."""
    from ..multibody.mechanism import tree_model

    return (per_thread(("icaro_robot", params, engine), lambda: tree_model(description(params), engine)),
            _structure(params, engine))


@functools.lru_cache(maxsize=16)
def _structure(params: Params, engine: str) -> Structure:
    """The structure of I.Ca.Ro.'s closures in engine ``engine``: the 12 weld rows
    independent, the 12 passive joints dependent, no idle mobility (a fact of this robot, so a
    parameter set whose workspace centre is singular is refused sample by sample, not here). The
    structure is analysed at the workspace centre (where the geometric guess closes the loops; the
    engine's Newton confirms it, on a tree of its own); if that configuration is singular, the
    condition number is inf."""
    from ..multibody.closed_chain import close
    from ..multibody.mechanism import tree_model

    d = description(params)
    tree = tree_model(d, engine)
    centre = (params.workspace_center + params.c)[None]
    q = geometric_guess(params, centre)[0]
    none = np.zeros(0, dtype=int)
    try:
        _, J = tree.closure(q)
        rough = analyse(J, d.motor_indices, nv=d.nv, idle=none)
        q, J, _ = close(tree, rough, q, centre[0])
        return analyse(J, d.motor_indices, nv=d.nv, idle=none)
    except ClosureError:
        motors = np.asarray(d.motor_indices, dtype=int)
        rows = np.arange(d.nv - len(motors))
        passive = np.array([j for j in range(d.nv) if j not in set(motors.tolist())], dtype=int)
        return Structure(len(rows), len(rows), rows, none, motors, none, motors, passive, math.inf)


def closed_motion(engine: str, params: Params, qa: np.ndarray, qda: np.ndarray, qdda: np.ndarray, *,
                  first: int = 0, tree_forces: bool = False) -> ClosedMotion:
    """Every sample of a slider motion (N, 3 each) closed in engine ``engine`` from the geometric guess
    (error messages number the samples from ``first``; ``tree_forces``: with the tree's inverse
    dynamics, as :func:`icaro.multibody.closed_chain.close_motion`).

    Raises:
        ReachError: a slider outside the workspace cube, a leg's q_3 outside its stroke.
        ClosureError: a sample that does not close or is singular (naming its index).
    """
    check_workspace(params, qa, first)
    tree, s = tree_and_structure(params, engine)
    motion = close_motion(tree, s, np.zeros(0), qa, qda, qdda, guesses=geometric_guess(params, qa), first=first,
                          tree_forces=tree_forces)
    check_stroke(params, motion.q, first)
    return motion


CHUNK = 4096
"""Samples closed and solved together: the per-sample J_c and J_d⁻¹ of a block (about 2.5 kB a
sample) stay within some 10 MB however long the motion."""


def inverse_dynamics(engine: str, params: Params, qa: object, qda: object, qdda: object) -> np.ndarray:
    r"""τ_a, N, the shape of ``qa`` ((3,) or (N, 3)): :math:`\tau_c = N^\top \tau_{tree}`
    (:func:`icaro.multibody.closed_chain.inverse_dynamics`) with engine ``engine``'s tree, along samples closed by
    :func:`closed_motion`, in blocks of :data:`CHUNK` samples (error messages name the sample's
    index in the whole motion). The ``inverse_dynamics`` of every engine's I.Ca.Ro. module.

    Raises:
        InputError: wrong shapes or non-finite values (before any work); ReachError, ClosureError.
    """
    a_qa, a_qd, a_qdd, single = as_motion(qa, qda, qdda)
    tree, s = tree_and_structure(params, engine)
    out = np.empty((a_qa.shape[0], 3))
    for start in range(0, a_qa.shape[0], CHUNK):
        sl = slice(start, start + CHUNK)
        motion = closed_motion(engine, params, a_qa[sl], a_qd[sl], a_qdd[sl], first=start, tree_forces=True)
        out[sl] = _inverse_dynamics(tree, s, motion).tau
    return out[0] if single else out


def forward_dynamics(engine: str, params: Params, qa: object, qda: object, tau: object) -> np.ndarray:
    r"""q̈_a, m/s², the shape of ``qa``: the mechanism's forward dynamics
    :math:`(N^\top M N)\,\ddot q_a = \tau_a - N^\top(b + M \dot v_0)`
    (:func:`icaro.multibody.closed_chain.forward_dynamics`) with engine ``engine``'s tree, at the states
    :func:`closed_motion` closes (q_a in m, q̇_a in m/s, τ_a in N). The ``forward_dynamics`` of every
    engine's I.Ca.Ro. module.

    Raises:
        InputError; ReachError; ClosureError (a singular state or NᵀMN), naming the sample.
    """
    a_qa, a_qd, a_tau, single = as_motion(qa, qda, tau, names=("qa", "qda", "tau"))
    tree, s = tree_and_structure(params, engine)
    motion = closed_motion(engine, params, a_qa, a_qd, np.zeros_like(a_qa))
    out = _forward_dynamics(tree, s, motion.q, motion.v, a_tau, jacobian=motion.jacobian,
                            dependent_inverse=motion.dependent_inverse)
    return out[0] if single else out


def joint_state(engine: str, params: Params, qa: object, qda: object | None = None,
                qdda: object | None = None) -> JointState:
    """The tree's 15 joints closed on the sliders (:func:`closed_motion`), joint order; v and a
    only if ``qda`` (and ``qdda``) are given; residual the engine's max |r| (m, rad) per sample.
    The ``joint_state`` of every engine's I.Ca.Ro. module.

    Raises:
        InputError, ReachError, ClosureError (naming the sample index).
    """
    a_qa, a_qd, a_qdd, single = as_partial_motion(qa, qda, qdda)
    zero = np.zeros_like(a_qa)
    m = closed_motion(engine, params, a_qa, zero if a_qd is None else a_qd, zero if a_qdd is None else a_qdd)
    q, v, a = m.q, (None if qda is None else m.v), (None if qdda is None else m.a)
    if single:
        return JointState(q[0], None if v is None else v[0], None if a is None else a[0], m.residual[0])
    return JointState(q, v, a, m.residual)


def engine_calls(engine: str) -> tuple[Callable[..., np.ndarray], Callable[..., np.ndarray], Callable[..., JointState]]:
    """``inverse_dynamics(params, qa, qda, qdda)``, ``forward_dynamics(params, qa, qda, tau)`` and
    ``joint_state(params, qa, qda=None, qdda=None)`` of :func:`inverse_dynamics`,
    :func:`forward_dynamics` and :func:`joint_state` with ``engine`` bound: the three calls every
    engine's I.Ca.Ro. module exports as its own (:class:`~icaro.icaro_robot.protocol.Engine`)."""
    calls = []
    for shared in (inverse_dynamics, forward_dynamics, joint_state):
        call = functools.wraps(shared)(functools.partial(shared, engine))
        call.__doc__ = f"{shared.__name__} of I.Ca.Ro. on {engine}'s tree: :func:`icaro.icaro_robot.closure.{shared.__name__}`."
        calls.append(call)
    return tuple(calls)  # type: ignore[return-value]


__all__ = ["CHUNK", "check_stroke", "check_workspace", "closed_motion", "description", "engine_calls", "forward_dynamics",
           "geometric_guess", "inverse_dynamics", "joint_state", "tree_and_structure"]
