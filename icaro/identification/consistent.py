r"""Physical consistency of inertial parameters: pseudo-inertia matrices and semidefinite programmes.

A rigid body's ten standard parameters π_b = (m, h, I_O) (h = m c, I_O the inertia about the
body frame's origin, Pinocchio's order m, h_x, h_y, h_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz; kg,
kg m, kg m²) are those of some mass distribution exactly when its pseudo-inertia matrix

.. math:: J(\pi_b) = \begin{bmatrix} \Sigma & h \\ h^\top & m \end{bmatrix} \succeq 0,
          \qquad \Sigma = \tfrac12 \operatorname{tr}(I_O)\,\mathbb 1 - I_O
          \ (= \textstyle\int r r^\top \mathrm d m),

is positive semi-definite (Wensing, Kim and Slotine 2017, the linear-matrix-inequality form). The
map π_b ↦ J is linear and invertible (m = J_44, h = J_{1:3,4}, I_O = tr(Σ) 1 - Σ), so the
programmes below take the J_b as the variables (4×4 symmetric, ⪰ 0) and π as a linear function of them.

Programmes (cvxpy, solved by :data:`SOLVER`):

- :func:`consistent_estimate`, the physically consistent weighted least squares: minimise the
  weighted residual ‖Σ^{-1/2}(τ - W_b K π)‖² over π subject to every J_b(π) ⪰ 0 (imposed as
  J_b ⪰ tol 1, tol the realisability tolerance, :func:`realisable_tolerance`; optionally
  ‖J_b - J_b^prior‖_F ≤ ρ ‖J_b^prior‖_F). The weighted residual equals
  ‖R (K π - β̂_wls)‖² + its minimum, R the Cholesky factor of W_bᵀ Σ^{-1} W_b, so the programme
  needs only the 6×6 (r×r) information matrix, not the samples. When β̂_wls is realisable the
  constraint is inactive and the estimate is β̂_wls (to solver tolerance).
- :func:`standard_from_base`: the standard parameters that reproduce a base vector exactly,
  K π = β, with every J_b ⪰ 0, closest to the prior (min Σ_b ‖J_b - J_b^prior‖_F², SI units: the
  distance in second moments Σ = ∫ r rᵀ dm, first moments and masses). Without the cones this
  is a least-norm problem solved in closed form; the programme runs only when that answer has a
  J_b that is not ⪰ 0. When
  β is not realisable, the least total eigenvalue shift Σ_b t_b with J_b + t_b 1 ⪰ 0 is found first
  (:func:`realisability`), and the closest set under those shifts is returned. The cone may be loosened
  by the realisability tolerance (J_b + (t_b + tol) 1 ⪰ 0), so that a β on the boundary of the
  realisable set leaves the programme more than one point: the set's λ_min may then be -tol (only
  when the strict programme's answer does not check: K π = β to 1e-8 relative, every λ_min(J_b)
  ≥ -(t_b + 2 tol)).

The solver: Clarabel (interior point, open source), not SCS (first-order, also installed):
Clarabel's tolerances are 1e-8, SCS's 1e-4 by default, and on an active-constraint programme
SCS needed about ten times Clarabel's time to agree with it (``icaro identify`` measures both on
its repair demonstration: ``summary.json``'s ``solver.comparison``). Objectives are norms, not
their squares: a solver's tolerance on the objective is then one on the parameters.
"""

from __future__ import annotations

import time
import warnings
from typing import NamedTuple, Sequence

import numpy as np

from ..errors import IcaroError, InputError

SOLVER = "CLARABEL"
"""cvxpy's name of the conic solver used (module docstring)."""

REALISABLE_TOL = 1e-7
"""A body is realisable when the smallest eigenvalue of its J is ≥ -REALISABLE_TOL times the
largest |entry| of the prior's J's (the solvers' tolerance is 1e-8 relative; SI units)."""

_PI_FROM_J: np.ndarray
"""(10, 16): π_b = _PI_FROM_J @ vec(J_b) (row-major vec)."""
_J_FROM_PI: np.ndarray
"""(16, 10): vec(J_b) = _J_FROM_PI @ π_b."""


class SolverError(IcaroError, RuntimeError):
    """The conic solver did not return an optimal solution."""


def _inertia(x: np.ndarray) -> np.ndarray:
    Ixx, Ixy, Iyy, Ixz, Iyz, Izz = x
    return np.array([[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]])


def pseudo_inertia(pi_b: object) -> np.ndarray:
    """J(π_b) of the module docstring, shape (..., 4, 4), from π_b of shape (..., 10)."""
    x = np.asarray(pi_b, dtype=float)
    return (x[..., None, :] @ _J_FROM_PI.T).reshape(x.shape[:-1] + (4, 4))


def parameters_from_pseudo_inertia(J: object) -> np.ndarray:
    """π_b from J (the inverse of :func:`pseudo_inertia`), shape (..., 10)."""
    A = np.asarray(J, dtype=float)
    return A.reshape(A.shape[:-2] + (16,)) @ _PI_FROM_J.T


def _build_maps() -> tuple[np.ndarray, np.ndarray]:
    J_from_pi = np.zeros((16, 10))
    for k in range(10):
        e = np.zeros(10)
        e[k] = 1.0
        m, h, I = e[0], e[1:4], _inertia(e[4:])
        S = 0.5 * np.trace(I) * np.eye(3) - I
        J = np.zeros((4, 4))
        J[:3, :3], J[:3, 3], J[3, :3], J[3, 3] = S, h, h, m
        J_from_pi[:, k] = J.ravel()
    pi_from_J = np.zeros((10, 16))
    for a in range(4):
        for b in range(4):
            E = np.zeros((4, 4))
            E[a, b] = 1.0
            E = 0.5 * (E + E.T)  # the symmetric part: a symmetric J reads the same
            S, h, m = E[:3, :3], E[:3, 3], E[3, 3]
            I = np.trace(S) * np.eye(3) - S
            pi_from_J[:, 4 * a + b] = [m, *h, I[0, 0], I[0, 1], I[1, 1], I[0, 2], I[1, 2], I[2, 2]]
    return J_from_pi, pi_from_J


_J_FROM_PI, _PI_FROM_J = _build_maps()


def min_eigenvalues(pi: object, bodies: Sequence[tuple[str, slice]]) -> dict[str, float]:
    """λ_min(J_b) of every body (SI units, see :data:`REALISABLE_TOL`), by name."""
    x = np.asarray(pi, dtype=float)
    return {name: float(np.linalg.eigvalsh(pseudo_inertia(x[s]))[0]) for name, s in bodies}


def realisable_tolerance(prior: object, bodies: Sequence[tuple[str, slice]]) -> float:
    """The eigenvalue below which a J counts as not positive semi-definite (:data:`REALISABLE_TOL`)."""
    x = np.asarray(prior, dtype=float)
    scale = max([float(np.max(np.abs(pseudo_inertia(x[s])))) for _, s in bodies] + [1.0])
    return REALISABLE_TOL * scale


def _check(K: np.ndarray, bodies: Sequence[tuple[str, slice]], prior: np.ndarray) -> None:
    n = K.shape[1]
    if prior.shape != (n,) or not np.all(np.isfinite(prior)):
        raise InputError(f"argument 'prior': expected {n} finite numbers, got shape {prior.shape}")
    for name, s in bodies:
        if len(range(*s.indices(n))) != 10:
            raise InputError(f"argument 'bodies': body {name!r} does not span 10 parameters of {n}")


def _problem_parts(K: np.ndarray, bodies: Sequence[tuple[str, slice]]):
    """cvxpy variables J_b (PSD-able symmetric 4×4), and π as an affine expression of them."""
    import cvxpy as cp

    n = K.shape[1]
    Js = [cp.Variable((4, 4), symmetric=True, name=f"J_{name}") for name, _ in bodies]
    covered = np.zeros(n, dtype=bool)
    parts = []
    for (name, s), J in zip(bodies, Js):
        idx = np.arange(n)[s]
        covered[idx] = True
        P = np.zeros((n, 10))
        P[idx, np.arange(10)] = 1.0
        parts.append(P @ (_PI_FROM_J @ cp.vec(J, order="C")))
    free = None
    if not np.all(covered):  # parameters of no body (none in the paper's set): free variables
        free = cp.Variable(int(np.sum(~covered)), name="free")
        P = np.zeros((n, free.size))
        P[np.flatnonzero(~covered), np.arange(free.size)] = 1.0
        parts.append(P @ free)
    return Js, sum(parts[1:], parts[0])


def _solve(problem, solver: str, options: dict | None = None) -> float:
    import cvxpy as cp

    t0 = time.perf_counter()
    try:
        with warnings.catch_warnings():  # "optimal_inaccurate" is in the status, and checked by the callers
            warnings.simplefilter("ignore", UserWarning)
            problem.solve(solver=solver, **(options or {}))
    except cp.error.SolverError as exc:
        raise SolverError(f"solver {solver}: {exc}") from None
    if problem.status not in ("optimal", "optimal_inaccurate"):
        raise SolverError(f"solver {solver}: status {problem.status}")
    return time.perf_counter() - t0


class ConsistentEstimate(NamedTuple):
    """The physically consistent estimate.

    Attributes:
        beta: base parameters K π̂, (r,).
        pi: a standard set that gives them (not unique: see :func:`standard_from_base` for the one
            closest to the prior), (n,).
        min_eigenvalues: λ_min(J_b) per body of ``pi`` (SI).
        chi2_increase: ‖R(β - β̂_wls)‖², the weighted residual's increase over the unconstrained
            minimum (0 when no constraint is active).
        solve_s: wall time of the solver, s.
        status: the solver's status.
    """

    beta: np.ndarray
    pi: np.ndarray
    min_eigenvalues: dict[str, float]
    chi2_increase: float
    solve_s: float
    status: str


def consistent_estimate(K: object, information: object, beta_wls: object, bodies: Sequence[tuple[str, slice]],
                        prior: object, *, prior_bound: float | None = None,
                        solver: str = SOLVER, solver_options: dict | None = None) -> ConsistentEstimate:
    r"""The physically consistent weighted least squares of the module docstring.

    Args:
        K: β = K π, (r, n).
        information: W_bᵀ Σ^{-1} W_b of the weighted fit, (r, r) (the inverse of its covariance).
        beta_wls: the unconstrained weighted estimate, (r,).
        bodies: (name, slice of π) of every body.
        prior: the prior's (the model's CAD) standard parameters, (n,); used by ``prior_bound`` only.
        prior_bound: ρ, when given: every ‖J_b - J_b^prior‖_F ≤ ρ ‖J_b^prior‖_F.
        solver_options: passed to the solver (e.g. SCS's ``max_iters``).

    Raises:
        InputError: shapes that do not match; SolverError: no optimal solution (e.g. a prior bound
            that excludes every realisable set).
    """
    import cvxpy as cp

    K = np.asarray(K, dtype=float)
    F = np.asarray(information, dtype=float)
    b = np.asarray(beta_wls, dtype=float)
    prior = np.asarray(prior, dtype=float)
    r = K.shape[0]
    if F.shape != (r, r) or b.shape != (r,):
        raise InputError(f"arguments 'information', 'beta_wls': expected ({r}, {r}) and ({r},), got {F.shape}, {b.shape}")
    _check(K, bodies, prior)
    R = np.linalg.cholesky(0.5 * (F + F.T)).T  # F = Rᵀ R
    Js, pi = _problem_parts(K, bodies)
    # J_b ⪰ tol 1, tol the realisability tolerance: an active constraint then leaves the estimate
    # realisable by a margin the solvers resolve (it moves β by about tol, far below any σ).
    margin = realisable_tolerance(prior, bodies)
    cons = [J >> margin * np.eye(4) for J in Js]
    if prior_bound is not None:
        for (name, s), J in zip(bodies, Js):
            J0 = pseudo_inertia(prior[s])
            cons.append(cp.norm(J - J0, "fro") <= prior_bound * np.linalg.norm(J0))
    resid = R @ (K @ pi - b)
    # The norm, not its square: the same minimiser, and a solver's tolerance on the objective is
    # then one on the parameters (on the square it would be on their square: √1e-8 = 1e-4).
    prob = cp.Problem(cp.Minimize(cp.norm(resid, 2)), cons)
    dt = _solve(prob, solver, solver_options)
    pi_hat = np.asarray(pi.value, dtype=float).reshape(-1)
    beta = K @ pi_hat
    d = R @ (beta - b)
    return ConsistentEstimate(beta, pi_hat, min_eigenvalues(pi_hat, bodies), float(d @ d), dt, prob.status)


class Realisability(NamedTuple):
    """Whether a base vector is realisable, per body.

    Attributes:
        shift: t_b ≥ 0 per body, the least total eigenvalue shift with J_b + t_b 1 ⪰ 0 and K π = β
            (SI units; 0 for a realisable body, to solver tolerance).
        realisable: per body, t_b ≤ the tolerance (:func:`realisable_tolerance`).
        tolerance: that tolerance.
    """

    shift: dict[str, float]
    realisable: dict[str, bool]
    tolerance: float

    @property
    def all(self) -> bool:
        return all(self.realisable.values())


def realisability(K: object, beta: object, bodies: Sequence[tuple[str, slice]], prior: object, *,
                  solver: str = SOLVER) -> Realisability:
    """min Σ_b t_b subject to K π = β, J_b(π) + t_b 1 ⪰ 0, t_b ≥ 0 (module docstring)."""
    import cvxpy as cp

    K = np.asarray(K, dtype=float)
    beta = np.asarray(beta, dtype=float)
    prior = np.asarray(prior, dtype=float)
    _check(K, bodies, prior)
    Js, pi = _problem_parts(K, bodies)
    t = cp.Variable(len(bodies), nonneg=True)
    cons = [Js[k] + t[k] * np.eye(4) >> 0 for k in range(len(bodies))] + [K @ pi == beta]
    prob = cp.Problem(cp.Minimize(cp.sum(t)), cons)
    _solve(prob, solver)
    tol = realisable_tolerance(prior, bodies)
    shift = {name: max(float(t.value[k]), 0.0) for k, (name, _) in enumerate(bodies)}
    return Realisability(shift, {name: v <= tol for name, v in shift.items()}, tol)


class StandardSet(NamedTuple):
    """The standard parameters closest to the prior that reproduce a base vector.

    Attributes:
        pi: (n,), kg, kg m, kg m².
        base_residual: max |K π - β| (the equality to solver tolerance).
        min_eigenvalues: λ_min(J_b) per body (SI).
        realisability: the per-body result of :func:`realisability` the set was built under.
        solve_s: wall time of both programmes, s.
    """

    pi: np.ndarray
    base_residual: float
    min_eigenvalues: dict[str, float]
    realisability: Realisability
    solve_s: float


def _least_norm_standard(K: np.ndarray, beta: np.ndarray, bodies: Sequence[tuple[str, slice]],
                         prior: np.ndarray) -> np.ndarray:
    r"""π = π_0 + Δπ minimising Σ_b ‖J_b(Δπ_b)‖_F² subject to K π = β, no cone:
    ‖J_b(Δπ_b)‖_F² = Δπ_bᵀ G Δπ_b with G = AᵀA (vec J_b = A π_b), so Δπ = G⁻¹Kᵀ (K G⁻¹Kᵀ)⁻¹ (β - K π_0)
    (G = 1 on parameters of no body)."""
    n = K.shape[1]
    G_inv = np.eye(n)
    G_b_inv = np.linalg.inv(_J_FROM_PI.T @ _J_FROM_PI)
    for _, s in bodies:
        idx = np.arange(n)[s]
        G_inv[np.ix_(idx, idx)] = G_b_inv
    KG = K @ G_inv
    return prior + KG.T @ np.linalg.solve(KG @ K.T, beta - K @ prior)


def standard_from_base(K: object, beta: object, bodies: Sequence[tuple[str, slice]], prior: object, *,
                       solver: str = SOLVER) -> StandardSet:
    """The standard set of the module docstring: K π = β, J_b + t_b 1 ⪰ 0 with t_b of
    :func:`realisability` (0 for a realisable β), min Σ_b ‖J_b - J_b^prior‖_F²."""
    import cvxpy as cp

    t0 = time.perf_counter()
    K = np.asarray(K, dtype=float)
    beta = np.asarray(beta, dtype=float)
    prior = np.asarray(prior, dtype=float)
    real = realisability(K, beta, bodies, prior, solver=solver)
    scale = max(float(np.max(np.abs(beta))), 1.0)
    # Without the cones the closest set is a least-norm problem with a closed form; when its every
    # J_b ⪰ 0 it is the answer, exactly (a solver would leave the directions K does not see only to
    # √tol: the objective is flat to second order about its minimiser there).
    pi_ln = _least_norm_standard(K, beta, bodies, prior)
    lam = min_eigenvalues(pi_ln, bodies)
    if all(v >= 0.0 for v in lam.values()):
        return StandardSet(pi_ln, float(np.max(np.abs(K @ pi_ln - beta))), lam, real, time.perf_counter() - t0)
    for loosen in (0.0, real.tolerance):
        # A realisable body's cone is J ⪰ 0 first; loosened by the tolerance when the solver does not
        # reach an accurate optimum: for a β on the boundary of the realisable set (a consistent
        # estimate whose constraint is active) the equality and the cone meet in a single point.
        Js, pi = _problem_parts(K, bodies)
        cons = [K @ pi == beta]
        for (name, s), J in zip(bodies, Js):
            shift = real.shift[name] + real.tolerance if real.shift[name] > real.tolerance else loosen
            cons.append(J + shift * np.eye(4) >> 0)
        # The norm of the stacked differences, not its square (see consistent_estimate).
        cost = cp.norm(cp.hstack([cp.vec(J - pseudo_inertia(prior[s]), order="C")
                                  for (name, s), J in zip(bodies, Js)]), 2)
        prob = cp.Problem(cp.Minimize(cost), cons)
        try:
            _solve(prob, solver)
        except SolverError:
            if loosen:
                raise
            continue
        pi_hat = np.asarray(pi.value, dtype=float).reshape(-1)
        residual = float(np.max(np.abs(K @ pi_hat - beta)))
        # Accepted on what it is, whatever the status says: K π = β and every cone within the tolerance.
        lam = min_eigenvalues(pi_hat, bodies)
        if residual <= 1e-8 * scale and all(lam[n] >= -(real.shift[n] + 2 * real.tolerance) for n in lam):
            break
    return StandardSet(pi_hat, residual, min_eigenvalues(pi_hat, bodies), real, time.perf_counter() - t0)


def determined_by_data(K: object, standard_names: Sequence[str], *, tol: float = 1e-9) -> dict[str, list[str]]:
    """Which standard parameters the data determine (module docstring of :mod:`.base`).

    - ``determined``: e_j lies in the row space of K (the parameter is a combination of base
      parameters by itself);
    - ``in_combination``: K has a nonzero column j, but e_j is not in its row space (the data fix a
      sum; the split comes from the prior and the physical constraints);
    - ``prior_only``: K's column j is zero (the parameter never moves the motors).
    """
    K = np.asarray(K, dtype=float)
    out: dict[str, list[str]] = {"determined": [], "in_combination": [], "prior_only": []}
    scale = max(float(np.max(np.abs(K))), 1.0)
    # Every e_j at once: column j of Kᵀ C - 1 (C the least-squares solutions of Kᵀ C = 1) is e_j's
    # distance from K's row space.
    E = np.eye(K.shape[1])
    C = np.linalg.lstsq(K.T, E, rcond=None)[0]
    off_row_space = np.max(np.abs(K.T @ C - E), axis=0)
    zero_column = np.max(np.abs(K), axis=0) <= tol * scale
    for name, zero, off in zip(standard_names, zero_column, off_row_space):
        out["prior_only" if zero else "determined" if off <= 1e-8 else "in_combination"].append(name)
    return out


__all__ = ["ConsistentEstimate", "REALISABLE_TOL", "Realisability", "SOLVER", "SolverError", "StandardSet",
           "consistent_estimate", "determined_by_data", "min_eigenvalues", "parameters_from_pseudo_inertia",
           "pseudo_inertia", "realisability", "realisable_tolerance", "standard_from_base"]
