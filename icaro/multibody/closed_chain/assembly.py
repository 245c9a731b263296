r"""Closing the loops: assembly from a start, and Newton at one sample.

:func:`assemble`: damped Gauss–Newton (Levenberg–Marquardt) on every free joint, projected onto the
joint limits, with deterministic restarts; :func:`close`: Newton on the dependent joints with the
coordinates held, :math:`\delta q_d = -J_d^{-1} r_r`, to :data:`ASSEMBLY_TOLERANCE`;
:func:`close_or_none`: the same, giving up (None) once the residual grows. J_c is the residual's
Jacobian (exact for the position rows, first-order exact for the orientation rows), so Newton
converges quadratically onto r = 0.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg.lapack import dgesv as _dgesv

from ...errors import ClosureError
from ..tree import TreeModel
from .structure import Structure, _block_index, _non_finite, _text

ASSEMBLY_TOLERANCE = 1e-12
"""Largest admissible |r| component of an assembled configuration (m, rad)."""


ROUND_OFF_FLOOR = 1e-9
"""|r| (m, rad) below which Newton may also stop once its steps stall at round-off (large robots
whose coordinates are of order 1 carry residuals of some 1e-14 that no step removes)."""


MAX_NEWTON = 30


MAX_LM = 400


RESTARTS = 12


def assemble(tree: TreeModel, q0: np.ndarray, *, held: np.ndarray | None = None, lower: np.ndarray | None = None,
             upper: np.ndarray | None = None, tolerance: float = ASSEMBLY_TOLERANCE,
             restarts: int = RESTARTS) -> tuple[np.ndarray, float]:
    r"""A configuration with r(q) = 0 near ``q0``: Levenberg–Marquardt on the joints not ``held``.

    Each step solves :math:`(J_f^\top J_f + \mu I)\,\delta = -J_f^\top r` on the free joints f,
    projects q + δ onto [lower, upper] (NaN or None: no limit) and is kept if it lowers |r|²
    (then ``μ /= 3``, else ``μ *= 4``). A run that stalls restarts from the start perturbed by a seeded,
    growing random offset (``restarts`` times); the best configuration found is returned with its
    max |r|, converged or not (the caller decides; :func:`icaro.multibody.mechanism.load_mechanism`
    refuses one above ``tolerance``).
    """
    nv = len(q0)
    lo = np.full(nv, -np.inf) if lower is None else np.where(np.isnan(lower), -np.inf, lower)
    hi = np.full(nv, np.inf) if upper is None else np.where(np.isnan(upper), np.inf, upper)
    free = np.ones(nv, bool)
    if held is not None:
        free[np.asarray(held, dtype=int)] = False
    rng = np.random.default_rng(0)
    span = np.where(np.isfinite(hi - lo), hi - lo, 2 * math.pi)
    best_q, best_err = np.clip(np.asarray(q0, float), lo, hi), math.inf
    for attempt in range(restarts + 1):
        start = np.asarray(q0, float).copy()
        if attempt:
            start[free] += rng.uniform(-0.5, 0.5, free.sum()) * span[free] * min(1.0, attempt / 4)
        q, err = _levenberg_marquardt(tree, np.clip(start, lo, hi), free, lo, hi, tolerance)
        if err < best_err:
            best_q, best_err = q, err
        if best_err < tolerance:
            break
    return best_q, best_err


def _levenberg_marquardt(tree: TreeModel, q: np.ndarray, free: np.ndarray, lo: np.ndarray, hi: np.ndarray,
                         tolerance: float) -> tuple[np.ndarray, float]:
    r, J = tree.closure(q)
    cost = float(r @ r)
    mu = 1e-3
    for _ in range(MAX_LM):
        err = _max_abs(r)
        if err < tolerance:
            return q, err
        Jf = J[:, free]
        H = Jf.T @ Jf
        g = Jf.T @ r
        try:
            step = np.linalg.solve(H + mu * np.eye(H.shape[0]) * max(1.0, float(np.max(np.diag(H)))), -g)
        except np.linalg.LinAlgError:
            mu *= 4
            continue
        trial = q.copy()
        trial[free] += step
        np.clip(trial, lo, hi, out=trial)
        r_t, J_t = tree.closure(trial)
        cost_t = float(r_t @ r_t) if np.all(np.isfinite(r_t)) else math.inf
        if cost_t < cost:
            q, r, J, cost = trial, r_t, J_t, cost_t
            mu = max(mu / 3, 1e-15)
        else:
            mu *= 4
            if mu > 1e10:
                break
    return q, _max_abs(r)


def close(tree: TreeModel, structure: Structure, q_guess: np.ndarray, q_coordinates: np.ndarray, *,
          index: int = 0, where: str = "") -> tuple[np.ndarray, np.ndarray, float]:
    r"""(q, J_c, max |r|): the dependent joints closed by Newton with the coordinates held at
    ``q_coordinates``, from ``q_guess`` (the previous sample along a motion):
    :math:`\delta q_d = -J_d^{-1} r_r`, until max |r| over every row is below
    :data:`ASSEMBLY_TOLERANCE` (or below :data:`ROUND_OFF_FLOOR` once steps stall at round-off).

    Raises:
        ClosureError: naming sample ``index`` (and ``where``, e.g. its time): no convergence in
            :data:`MAX_NEWTON` steps, or a singular J_d.
    """
    q = np.array(q_guess, dtype=float)
    q[structure.coordinates] = q_coordinates
    rows, dep = structure.independent_rows, structure.dependent
    return _newton(tree, q, rows, dep, _block_index(rows, dep, q.shape[0]), index, where)


def _max_abs(x: np.ndarray) -> float:
    """max |x_i| (0 for an empty x; NaN if any x_i is NaN), on Python floats (a 1-D x of a few dozen
    entries: cheaper than two numpy reductions)."""
    v = x.tolist()
    if not v:
        return 0.0
    total = sum(v)  # NaN if any entry is (max over floats skips a NaN depending on where it stands)
    return max(map(abs, v)) if total == total else math.nan


def _newton_steps(tree: TreeModel, q: np.ndarray, rows: np.ndarray, dep: np.ndarray, block: np.ndarray,
                  give_up_growths: int | None = None) -> tuple[np.ndarray | None, np.ndarray, float, str]:
    r"""The Newton iteration :func:`close` and :func:`close_or_none` both run, on q (modified in place;
    coordinates already set): :math:`\delta q_d = -J_d^{-1} r_r`, J_d = J_c.take(block), until max |r|
    is below :data:`ASSEMBLY_TOLERANCE` (or below :data:`ROUND_OFF_FLOOR` once steps stall at
    round-off). Returns (q, J_c, max |r|, "") closed, or (None, r, max |r|, why) with why one of
    "non-finite", "no dependent joint", "singular", "grown" (max |r| grew ``give_up_growths`` times;
    never when None) and "steps" (:data:`MAX_NEWTON` steps)."""
    step, last, grown = None, math.inf, 0
    for _ in range(MAX_NEWTON):
        r, J = tree.closure(q)
        err = _max_abs(r)
        if err < ASSEMBLY_TOLERANCE or (err < ROUND_OFF_FLOOR and step is not None
                                        and _max_abs(step) < 1e-13 * (1 + _max_abs(q))):
            return q, J, err, ""
        if not math.isfinite(err):  # also a NaN in J_c, through the NaN step it gave
            return None, r, err, "non-finite"
        if not dep.size:
            return None, r, err, "no dependent joint"
        if give_up_growths is not None:
            grown += err > last
            if grown >= give_up_growths:
                return None, r, err, "grown"
            last = err
        # J_d δ = r_r by LAPACK's dgesv directly (numpy's solve wrapper costs more than the 12 x 12 solve)
        step, info = _dgesv(J.take(block), r.take(rows))[2:]
        if info:
            return None, r, err, "singular"
        q[dep] -= step
    return None, r, err, "steps"


def _newton(tree: TreeModel, q: np.ndarray, rows: np.ndarray, dep: np.ndarray, block: np.ndarray, index: int,
            at: str | tuple[np.ndarray | None, int]) -> tuple[np.ndarray, np.ndarray, float]:
    """:func:`close`'s Newton (:func:`_newton_steps`), a failure raised with its reason; ``at``: what
    follows the sample's number in a message, or (times, k) to format it from (only then)."""
    closed, r, err, why = _newton_steps(tree, q, rows, dep, block)
    if closed is not None:
        return closed, r, err
    if why == "non-finite":
        raise _non_finite(tree, index, _text(at))
    if why == "no dependent joint":
        raise ClosureError(f"sample {index}{_text(at)}: residual {err:.3g} and no dependent joint to close it "
                           "(the closure rows do not depend on the joints here)")
    if why == "singular":
        raise ClosureError(f"sample {index}{_text(at)}: the closure is singular (residual {err:.3g})")
    kept = float(np.abs(r[rows]).max())
    if kept < ASSEMBLY_TOLERANCE:  # Newton closed the rows it solves; the others are not their consequence here
        raise ClosureError(f"sample {index}{_text(at)}: the independent rows are closed (residual {kept:.3g}) but "
                           f"the redundant ones are not (residual {err:.3g}): the closures' rank here is not home's "
                           "(is home on a singularity?)")
    raise ClosureError(f"sample {index}{_text(at)}: Newton did not close the loops in {MAX_NEWTON} steps "
                       f"(residual {err:.3g}, tolerance {ASSEMBLY_TOLERANCE:g})")


GIVE_UP_GROWTHS = 2
"""The times max |r| may grow before :func:`close_or_none` gives up on a configuration."""


def close_or_none(tree: TreeModel, structure: Structure, q_guess: np.ndarray,
                  q_coordinates: np.ndarray) -> tuple[np.ndarray, np.ndarray, float] | None:
    r""":func:`close`'s Newton (:math:`\delta q_d = -J_d^{-1} r_r`, the same stopping rule), for callers
    that expect many configurations not to close (a workspace's samples beyond its boundary): None
    instead of an exception, and given up as soon as max |r| has grown :data:`GIVE_UP_GROWTHS` times
    (Newton from a predicted start contracts at once where a solution is near; a growing residual
    means none is), or after :data:`MAX_NEWTON` steps, or on a singular J_d or a non-finite residual."""
    q = np.array(q_guess, dtype=float)
    q[structure.coordinates] = q_coordinates
    rows, dep = structure.independent_rows, structure.dependent
    closed, J, err, _ = _newton_steps(tree, q, rows, dep, _block_index(rows, dep, q.shape[0]), GIVE_UP_GROWTHS)
    return None if closed is None else (closed, J, err)


__all__ = ["ASSEMBLY_TOLERANCE", "assemble", "close", "close_or_none"]
