r"""Three estimators of the base parameters side by side, on the same experiment.

- ``ols``: ordinary least squares (:func:`.experiment.ordinary_least_squares`), σ from the pooled
  residual variance;
- ``wls``: weighted least squares, weights 1/σ̂_i per motor (:func:`.experiment.weighted_least_squares`);
- ``pc_wls``: the physically consistent weighted least squares (:func:`.consistent.consistent_estimate`):
  the same weighted residual, minimised over the standard parameters subject to every body's
  pseudo-inertia ⪰ 0. Its σ is the weighted fit's (the covariance of the unconstrained problem):
  it is the estimate's σ when no constraint is active (β̂_pc = β̂_wls), and an upper bound of the
  spread otherwise, the projection onto the convex realisable set being a contraction in the
  weighted norm.

For each: the base parameters ± σ and σ/|β|, the standard set closest to the prior that reproduces
them (:func:`.consistent.standard_from_base`), whether each body of it is realisable, and the wall
time of the estimator itself (the least-squares solve, or the conic programme).
"""

from __future__ import annotations

import time
from typing import Any, NamedTuple, Sequence

import numpy as np

from .base import BaseParameters
from .consistent import SOLVER, StandardSet, consistent_estimate, standard_from_base
from .experiment import ordinary_least_squares, weighted_least_squares

ESTIMATORS = ("ols", "wls", "pc_wls")
"""The estimators' keys, in the report's order."""


class EstimatorResult(NamedTuple):
    """One estimator's result.

    Attributes:
        beta, sigma: base parameters and their σ, (r,) (units of each base parameter).
        covariance: (r, r).
        residual_rms: N per motor, RMS of τ - W_b β̂ on the samples used.
        solve_s: s, wall time of the estimator.
        standard: the closest-to-prior standard set and its per-body realisability (None when not asked).
        chi2_increase: the weighted residual's increase over the weighted least squares' (pc_wls; 0 otherwise).
    """

    beta: np.ndarray
    sigma: np.ndarray
    covariance: np.ndarray
    residual_rms: np.ndarray
    solve_s: float
    standard: StandardSet | None
    chi2_increase: float


def estimate_all(W_b: np.ndarray, tau: np.ndarray, base: BaseParameters, bodies: Sequence[tuple[str, slice]],
                 prior: object, *, solver: str = SOLVER, prior_bound: float | None = None,
                 standard: bool = True) -> dict[str, EstimatorResult]:
    """The three estimators on the base regressor W_b (N, 3, r) and forces tau (N, 3).

    Args:
        bodies: (name, slice of π) of every body; prior: the prior's standard parameters (n,).
        prior_bound: passed to :func:`.consistent.consistent_estimate`.
        standard: also find each estimate's closest-to-prior standard set and its realisability.
    """
    out: dict[str, EstimatorResult] = {}
    A = W_b.reshape(-1, base.rank)
    y = tau.reshape(-1)
    for name, fn in (("ols", ordinary_least_squares), ("wls", weighted_least_squares)):
        t0 = time.perf_counter()
        est = fn(W_b, tau)
        dt = time.perf_counter() - t0
        out[name] = EstimatorResult(est.beta, est.sigma, est.covariance, est.residual_rms, dt, None, 0.0)
    wls = out["wls"]
    pc = consistent_estimate(base.K, np.linalg.inv(wls.covariance), wls.beta, bodies, prior,
                             prior_bound=prior_bound, solver=solver)
    res = (y - A @ pc.beta).reshape(tau.shape)
    out["pc_wls"] = EstimatorResult(pc.beta, wls.sigma, wls.covariance, np.sqrt(np.mean(res**2, axis=0)),
                                    pc.solve_s, None, pc.chi2_increase)
    if standard:
        for name, r in out.items():
            out[name] = r._replace(standard=standard_from_base(base.K, r.beta, bodies, prior, solver=solver))
    return out


def summary_rows(base: BaseParameters, results: dict[str, EstimatorResult], standard_names: Sequence[str],
                 prior: object, true: object | None = None) -> dict[str, Any]:
    """``summary.json``'s ``estimators``: per estimator the base parameters {name, value, sigma,
    rel_sigma} (rel_sigma = σ/|value|, a fraction), per body ``physically_consistent`` (bool),
    ``min_eigenvalue`` of J (SI), ``eigenvalue_shift`` (the least that makes the body realisable),
    the closest-to-prior standard parameters, the solver time (s) and the residual RMS (N); with
    ``true`` (the plant's base parameters, (r,)), ``error_over_sigma`` z = (β̂ - β_true)/σ and
    ``within_3sigma_of_true`` (every |z| ≤ 3)."""
    prior = np.asarray(prior, dtype=float)
    out: dict[str, Any] = {}
    for name, r in results.items():
        d: dict[str, Any] = {
            "base_parameters": [{"name": n, "value": float(b), "sigma": float(s),
                                 "rel_sigma": float(s / abs(b)) if b != 0 else float("inf")}
                                for n, b, s in zip(base.names, r.beta, r.sigma)],
            "solve_s": r.solve_s,
            "residual_rms_N": r.residual_rms.tolist(),
            "chi2_increase": r.chi2_increase,
        }
        if r.standard is not None:
            st = r.standard
            d["physically_consistent"] = dict(st.realisability.realisable)
            d["all_bodies_realisable"] = st.realisability.all
            d["eigenvalue_shift"] = dict(st.realisability.shift)
            d["min_eigenvalue"] = dict(st.min_eigenvalues)
            d["realisable_tolerance"] = st.realisability.tolerance
            d["standard_parameters"] = {"values": dict(zip(standard_names, map(float, st.pi))),
                                        "base_residual": st.base_residual, "solve_s": st.solve_s}
        if true is not None:
            z = (r.beta - np.asarray(true, dtype=float)) / r.sigma
            d["error_over_sigma"] = z.tolist()
            d["within_3sigma_of_true"] = bool(np.all(np.abs(z) <= 3.0))
        out[name] = d
    return out


__all__ = ["ESTIMATORS", "EstimatorResult", "estimate_all", "summary_rows"]
