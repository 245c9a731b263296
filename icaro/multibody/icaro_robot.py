r"""I.Ca.Ro. as one closed-chain robot among others: its description from the parameter set, and
its constrained inverse dynamics and joint states in any engine through the shared algebra
(:mod:`.closed_chain`), with the two facts of this robot that the generic path does not know.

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

import numpy as np

from ..errors import ReachError
from ..params import Params
from .closed_chain import ClosedMotion, Structure, analyse, close_motion, inverse_dynamics as _inverse_dynamics
from .description import RobotDescription, describe
from .tree import TreeModel
from .urdf import LEG_ROTATIONS, attachment_offset, urdf_text, yaml_text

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


def check_workspace(params: Params, qa: np.ndarray) -> None:
    """ReachError unless every q_a (N, 3) lies within the sliders' limits (the workspace cube)."""
    lo, hi = _limits(params, 0)
    bad = np.argwhere((qa < lo - _SLACK) | (qa > hi + _SLACK))
    if bad.size:
        k, i = bad[0]
        raise ReachError(f"sample {k}: slider {i + 1} at {qa[k, i]:.6g} m is outside the workspace cube "
                         f"[{lo[i]:.6g}, {hi[i]:.6g}] m")


def check_stroke(params: Params, q: np.ndarray) -> None:
    """ReachError unless every leg's q_3 (of q, (N, 15)) lies within its stroke (reach, singularity margin)."""
    lo, hi = _limits(params, 2)
    q3 = q[:, _joints(params)[:, 2]]
    bad = np.argwhere((q3 < lo - _SLACK) | (q3 > hi + _SLACK))
    if bad.size:
        k, leg = bad[0]
        raise ReachError(f"sample {k}: leg {leg + 1} needs q3 = {q3[k, leg]:.6g} m, outside its stroke "
                         f"[{lo[leg]:.6g}, {hi[leg]:.6g}] m (reach or singularity margin)")


@functools.lru_cache(maxsize=16)
def tree_and_structure(params: Params, engine: str) -> tuple[TreeModel, Structure]:
    """Engine ``engine``'s tree of I.Ca.Ro. and the structure at the workspace centre (where the
    geometric guess closes the loops; the engine's Newton confirms it)."""
    from .closed_chain import close
    from .mechanism import tree_model

    d = description(params)
    tree = tree_model(d, engine)
    centre = (params.workspace_center + params.c)[None]
    q = geometric_guess(params, centre)[0]
    _, J = tree.closure(q)
    rough = analyse(J, d.motor_indices, nv=d.nv)
    q, J, _ = close(tree, rough, q, centre[0])
    return tree, analyse(J, d.motor_indices, nv=d.nv)


def closed_motion(engine: str, params: Params, qa: np.ndarray, qda: np.ndarray, qdda: np.ndarray) -> ClosedMotion:
    """Every sample of a slider motion (N, 3 each) closed in engine ``engine`` from the geometric guess.

    Raises:
        ReachError: a slider outside the workspace cube, a leg's q_3 outside its stroke.
        ClosureError: a sample that does not close or is singular (naming its index).
    """
    check_workspace(params, qa)
    tree, s = tree_and_structure(params, engine)
    motion = close_motion(tree, s, np.zeros(0), qa, qda, qdda, guesses=geometric_guess(params, qa))
    check_stroke(params, motion.q)
    return motion


def inverse_dynamics(engine: str, params: Params, qa: np.ndarray, qda: np.ndarray, qdda: np.ndarray) -> np.ndarray:
    r"""τ_a (N, 3), N: :math:`\tau_c = N^\top \tau_{tree}` (:func:`.closed_chain.inverse_dynamics`)
    with engine ``engine``'s tree, along samples closed by :func:`closed_motion`."""
    tree, s = tree_and_structure(params, engine)
    return _inverse_dynamics(tree, s, closed_motion(engine, params, qa, qda, qdda)).tau


__all__ = ["check_stroke", "check_workspace", "closed_motion", "description", "geometric_guess",
           "inverse_dynamics", "tree_and_structure"]
