r"""The constrained dynamics of a closed chain in its independent coordinates.

Inverse (:func:`inverse_dynamics`): :math:`\tau_c = N^\top \tau_{tree}`, the closures' force
:math:`J_c^\top\lambda = J_r^\top\lambda_r` and the least-norm λ; forward
(:func:`forward_dynamics`, :func:`state_dynamics`):
:math:`(N^\top M N)\,\ddot q_c = \tau_c - N^\top (b + M \dot v_0)`; :func:`simulate` (RK4 in the
coordinates, the loops closed at every stage); the kinetic energy and the energy balance of a
motion.
"""

from __future__ import annotations

from typing import Callable, NamedTuple

import numpy as np

from ..._arrays import as_time_span
from ..._rk4 import rk4_step
from ...errors import ClosureError, InputError
from ..tree import TreeModel
from .assembly import close
from .continuation import ClosedMotion
from .structure import Structure, _acceleration, _blocks, _condition, _null_basis, _velocity

class Inverse(NamedTuple):
    """Constrained inverse dynamics along a motion, N samples.

    Attributes:
        tau: forces on the independent coordinates (N, n_c), motors first (N or N m).
        jt_lambda: the closures' generalised force J_cᵀλ (N, nv), unique.
        lam: the closure wrenches of least norm (N, m) (not unique when rows are redundant).
        tau_tree: the tree's inverse dynamics M v̇ + b (N, nv).
    """

    tau: np.ndarray
    jt_lambda: np.ndarray
    lam: np.ndarray
    tau_tree: np.ndarray


def inverse_dynamics(tree: TreeModel, structure: Structure, motion: ClosedMotion) -> Inverse:
    r"""τ_c = Nᵀ τ_tree, J_cᵀλ = J_rᵀ λ_r with J_dᵀ λ_r = τ_tree,d, λ of least norm (module docstring):
    the tree's inverse dynamics sample by sample (the engine; taken from ``motion.tau_tree`` when
    :func:`close_motion` computed it), the elimination over every sample at once.

    With redundant rows, :math:`J_c = T J_r` (T's independent rows the identity, its redundant ones
    :math:`T_{red} = J_{red,d} J_d^{-1}`), so :math:`J_c^\top\lambda = J_r^\top\lambda_r` is
    :math:`T^\top\lambda = \lambda_r` and its least-norm solution is
    :math:`\lambda = T\,(I + T_{red}^\top T_{red})^{-1}\lambda_r` (a symmetric system whose
    eigenvalues are all at least 1: no loss of accuracy, and no SVD per sample)."""
    s = structure
    n = motion.q.shape[0]
    tt = motion.tau_tree
    if tt is None:
        tt = np.array([tree.inverse_dynamics(motion.q[k], motion.v[k], motion.a[k]) for k in range(n)]
                      ).reshape(n, s.nv)
    lam = np.zeros((n, s.rows))
    if not s.rank:
        return Inverse(tt[:, s.coordinates].copy(), np.zeros((n, s.nv)), lam, tt)
    lam_r = np.einsum("nji,nj->ni", motion.dependent_inverse, tt[:, s.dependent])
    Jr = motion.jacobian[:, s.independent_rows, :]
    jt = np.einsum("nji,nj->ni", Jr, lam_r)
    tau = tt[:, s.coordinates] - jt[:, s.coordinates]
    if len(s.redundant_rows):
        T_red = motion.jacobian[:, s.redundant_rows][:, :, s.dependent] @ motion.dependent_inverse
        G = np.eye(s.rank) + np.einsum("nki,nkj->nij", T_red, T_red)
        mu = np.linalg.solve(G, lam_r[:, :, None])[:, :, 0]
        lam[:, s.independent_rows] = mu
        lam[:, s.redundant_rows] = np.einsum("nki,ni->nk", T_red, mu)
    else:
        lam[:, s.independent_rows] = lam_r
    return Inverse(tau, jt, lam, tt)


def project_to_coordinates(structure: Structure, motion: ClosedMotion, Y_tree: np.ndarray,
                           coordinates: int | None = None) -> np.ndarray:
    r"""Nᵀ Y along ``motion``: a tree quantity that is linear in something (the identification
    regressor Y_tree, τ_tree = Y_tree π; or τ_tree itself) carried to the coordinates as
    :func:`inverse_dynamics` carries τ_tree, on every sample at once. With v = N q̇_c,

    .. math:: (N^	op Y)_{c} = Y_{c} - (J_d^{-1} J_{r,c})^	op Y_{d},

    Y_tree of shape (N, nv, p) in the description's joint order; the result (N, n_c, p) for the first
    ``coordinates`` coordinates (all by default; the motors are the first of them)."""
    s = structure
    cols = s.coordinates if coordinates is None else s.coordinates[:coordinates]
    out = Y_tree[:, cols]
    if s.rank:
        J_rc = motion.jacobian[:, s.independent_rows][:, :, cols]
        out = out - np.einsum("nij,nik->njk", motion.dependent_inverse @ J_rc, Y_tree[:, s.dependent])
    return out


def forward_dynamics(tree: TreeModel, structure: Structure, q: np.ndarray, v: np.ndarray,
                     tau_c: np.ndarray, *, jacobian: np.ndarray | None = None,
                     dependent_inverse: np.ndarray | None = None) -> np.ndarray:
    """q̈_c from (NᵀMN) q̈_c = τ_c − Nᵀ(b + M v̇₀) at assembled states (module docstring); q, v (N, nv)
    or (nv,), τ_c (N, n_c) or (n_c,); the shape of τ_c. ``jacobian``: J_c at q if the caller has it
    ((N, m, nv) or (m, nv)), saving a closure evaluation; ``dependent_inverse``: J_d⁻¹ of that
    ``jacobian`` ((N, rank, rank) or (rank, rank), a :class:`ClosedMotion`'s), saving its inversion.

    Raises:
        InputError: ``dependent_inverse`` without ``jacobian``.
        ClosureError: the mechanism's mass matrix NᵀMN is singular (a mobility without inertia).
    """
    if dependent_inverse is not None and jacobian is None:
        raise InputError("forward_dynamics: 'dependent_inverse' needs the 'jacobian' it is the inverse of")
    single = np.ndim(tau_c) == 1
    q, v, tau_c = (np.atleast_2d(np.asarray(x, dtype=float)) for x in (q, v, tau_c))
    n, r = q.shape[0], structure.rank
    J = None if jacobian is None else np.asarray(jacobian, dtype=float).reshape(n, structure.rows, q.shape[1])
    inv = None if dependent_inverse is None else np.asarray(dependent_inverse, dtype=float).reshape(n, r, r)
    out = np.empty_like(tau_c)
    for k in range(n):
        out[k] = _forward_one(tree, structure, q[k], v[k], tau_c[k], k, None if J is None else J[k],
                              None if inv is None else inv[k])
    return out[0] if single else out


def _forward_one(tree: TreeModel, s: Structure, q: np.ndarray, v: np.ndarray, tau_c: np.ndarray,
                 index: int, J: np.ndarray | None = None, Jd_inv: np.ndarray | None = None) -> np.ndarray:
    if J is None:
        _, J = tree.closure(q)
    b = _blocks(J, s, index, Jd_inv=Jd_inv)
    N = _null_basis(b, s)
    a0 = _acceleration(b, tree.drift(q, v), s, np.zeros(s.mobility))
    M = tree.mass_matrix(q)
    Mc = N.T @ M @ N
    rhs = tau_c - N.T @ (tree.bias(q, v) + M @ a0)
    try:
        qdd = np.linalg.solve(Mc, rhs)
    except np.linalg.LinAlgError:
        qdd = np.full_like(rhs, np.nan)
    if np.all(np.isfinite(qdd)):
        return qdd
    raise ClosureError(f"sample {index}: the mechanism's mass matrix NᵀMN is singular (a mobility without "
                       "inertia)")


class ClosedSimulation(NamedTuple):
    """A simulated motion, K samples: t (K,) s; q, v (K, nv); tau (K, n_c) the applied coordinate
    forces; residual (K,) max |r|."""

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    tau: np.ndarray
    residual: np.ndarray


CoordinateForce = Callable[[float, np.ndarray, np.ndarray], np.ndarray]
"""``tau_of_t(t, q_c, qd_c) -> τ_c`` (n_c,)."""


def simulate(tree: TreeModel, structure: Structure, q0: np.ndarray, qd_c0: np.ndarray, tau_of_t: CoordinateForce,
             dt: float, duration: float) -> ClosedSimulation:
    """Integrate the closed chain in its coordinates by classical RK4 (step dt, :func:`icaro._rk4.rk4_step`
    on (q_c, q̇_c)), the dependent joints closed by :func:`close` at every stage (so the loops never
    drift open), from the assembled q0.
    """
    s = structure
    dt, duration = as_time_span(dt, duration, "simulate")
    steps = int(round(duration / dt))
    K = steps + 1
    T, Q, V = np.arange(K) * dt, np.empty((K, s.nv)), np.empty((K, s.nv))
    F, R = np.empty((K, s.mobility)), np.empty(K)
    c = s.coordinates
    state = {"q": np.asarray(q0, dtype=float)}

    def deriv(t: float, x: np.ndarray, xd: np.ndarray, k: int,
              accelerate: bool = True) -> tuple[np.ndarray | None, np.ndarray, np.ndarray, float]:
        """(q̈_c, τ_c, v, max |r|) at (t, x, ẋ), the dependent joints closed first; q̈_c None when
        not ``accelerate`` (the last sample is recorded, not stepped from)."""
        q, J, res = close(tree, s, state["q"], x, index=k)
        state["q"] = q
        b = _blocks(J, s, k)
        v = _velocity(b, s, xd)
        f = np.asarray(tau_of_t(t, x.copy(), xd.copy()), dtype=float)
        if f.shape != (s.mobility,) or not np.all(np.isfinite(f)):
            raise InputError(f"simulate: step {k} (t = {t:.6g} s): tau_of_t returned {f.shape} "
                             f"{'finite' if np.all(np.isfinite(f)) else 'non-finite'} values; expected "
                             f"{s.mobility} finite forces on the coordinates")
        return (_forward_one(tree, s, q, v, f, k, J) if accelerate else None), f, v, res

    x, xd = np.asarray(q0, float)[c].copy(), np.asarray(qd_c0, float).copy()
    for k in range(K):
        t = T[k]
        a1, f, v, res = deriv(t, x, xd, k, accelerate=k < steps)
        Q[k], V[k], F[k], R[k] = state["q"], v, f, res
        if k == steps:
            break
        q_k = state["q"]
        x, xd, _ = rk4_step(lambda ts, xs, xds: deriv(ts, xs, xds, k)[0], t, x, xd, dt, a1)
        state["q"] = q_k  # each stage's Newton started from the stage before; the next sample's starts from q_k
    return ClosedSimulation(T, Q, V, F, R)


def kinetic_energy(tree: TreeModel, q: np.ndarray, v: np.ndarray) -> float:
    """T = ½ vᵀ M(q) v, J."""
    return 0.5 * float(v @ tree.mass_matrix(q) @ v)


def energy_balance(tree: TreeModel, t: np.ndarray, q: np.ndarray, v: np.ndarray, tau_full: np.ndarray) -> float:
    r"""Relative energy residual of a motion: :math:`\max_t |W(t) - \Delta(T + U)(t)| / \int |P|\,dt`,
    with the power :math:`P = \tau^\top v` of the generalised forces on the joints (the closure
    forces do no work: :math:`v^\top J_c^\top \lambda = 0`) integrated by the trapezoid rule, so the
    residual is of order dt² (the rule's) on an exact motion.
    """
    P = np.einsum("ij,ij->i", tau_full, v)
    W = np.concatenate([[0.0], np.cumsum(0.5 * (P[1:] + P[:-1]) * np.diff(t))])
    E = np.array([kinetic_energy(tree, qk, vk) + tree.potential_energy(qk) for qk, vk in zip(q, v)])
    scale = float(np.sum(0.5 * (np.abs(P[1:]) + np.abs(P[:-1])) * np.diff(t)))
    return float(np.max(np.abs(W - (E - E[0]))) / scale) if scale > 0 else 0.0


class StateDynamics(NamedTuple):
    r"""The constrained dynamics at one assembled state (:func:`state_dynamics`).

    Attributes:
        v: the joint velocities (nv,), :math:`v = N \dot q_c`.
        a: the joint accelerations (nv,), :math:`\dot v = N \ddot q_c + \dot v_0`.
        qdd_c: the coordinates' accelerations (n_c,).
        null_basis: N (nv, n_c).
        condition: the 1-norm condition number of J_d there.
    """

    v: np.ndarray
    a: np.ndarray
    qdd_c: np.ndarray
    null_basis: np.ndarray
    condition: float


def state_dynamics(tree: TreeModel, structure: Structure, q: np.ndarray, jacobian: np.ndarray, qd_c: np.ndarray,
                   tau: np.ndarray, *, index: int = 0, where: str = "") -> StateDynamics:
    r"""The accelerations of an assembled state under generalised forces ``tau`` (nv,) on the tree's
    joints (gravity is the tree's): :math:`v = N\dot q_c`, :math:`\tau_c = N^\top \tau`, then
    :math:`(N^\top M N)\,\ddot q_c = \tau_c - N^\top(b + M\dot v_0)` (module docstring, forward
    dynamics) and :math:`\dot v = N\ddot q_c + \dot v_0`, J_d inverted once for all of them.
    ``jacobian``: J_c at q (what :func:`close` returned).

    Raises:
        ClosureError: J_d singular, or the mechanism's mass matrix NᵀMN singular (naming sample
            ``index`` and ``where``).
    """
    s = structure
    b = _blocks(jacobian, s, index, where)
    N = _null_basis(b, s)
    v = N @ np.asarray(qd_c, dtype=float)
    a0 = _acceleration(b, tree.drift(q, v), s, np.zeros(s.mobility))
    M = tree.mass_matrix(q)
    rhs = N.T @ (np.asarray(tau, dtype=float) - tree.bias(q, v) - M @ a0)
    try:
        qdd = np.linalg.solve(N.T @ M @ N, rhs)
    except np.linalg.LinAlgError:
        qdd = np.full_like(rhs, np.nan)
    if not np.all(np.isfinite(qdd)):
        raise ClosureError(f"sample {index}{where}: the mechanism's mass matrix NᵀMN is singular (a mobility "
                           "without inertia)")
    condition = _condition(s.dependent_block(jacobian), b.Jd_inv) if s.rank else 1.0
    return StateDynamics(v, N @ qdd + a0, qdd, N, condition)


__all__ = ["ClosedSimulation", "CoordinateForce", "Inverse", "StateDynamics", "energy_balance", "forward_dynamics",
           "inverse_dynamics", "kinetic_energy", "project_to_coordinates", "simulate", "state_dynamics"]
