"""The identification study behind ``icaro identify``: every number of its summary, from one function.

Steps (each documented in its module):

1. base parameters of the paper model's regressor (:mod:`.base`) on random states, checked against
   the Pinocchio engine's own joint-torque regressor projected through the loop closure
   (:mod:`icaro.icaro_robot.regressor`): same rank, same combinations, same base values;
2. which base parameters gravity alone, velocity alone and acceleration alone excite;
3. the exciting motion (:mod:`.excitation`) and its condition number beside the harmonic case's;
4. the experiment on the plant (:mod:`.experiment`) and the weighted least squares;
5. the cross-check on the circle cases: eq. 48 of the reference set's model and of the identified
   model against the plant;
6. the paper's simplification: what neglecting the U-joint crosses changes in the base parameters,
   and the cross mass at which the paper's "< 1 %" on its harmonic case stops holding;
7. the estimators side by side, ols, wls and the physically consistent pc_wls (:mod:`.estimators`,
   :mod:`.consistent`), with each estimate's closest-to-prior standard set and per-body realisability;
8. validation on motions never used for fitting (:mod:`.holdout`);
9. the Monte-Carlo study over noise draws and σ against the experiment's length (:mod:`.monte_carlo`);
10. what the consistent estimator repairs: a plant at the edge of physical consistency
    (:func:`repair_demonstration`), where the two solvers are also compared.
"""

from __future__ import annotations

import time
from typing import Any, Callable

import numpy as np

from .._files import to_json
from .._machine import load_average, machine
from .._numbers import share_percent
from ..errors import IcaroError, ParamsError
from ..multibody.registry import REFERENCE_ENGINE, distributions
from ..paper.kinematics import actuated_from_platform, leg_geometry
from ..params import Params
from ..paper.regressor import STANDARD_NAMES, regressor, regressor_total, standard_parameters
from ..paper.dynamics import inverse_dynamics as paper_inverse_dynamics
from ..validation.cases import load_cases
from ..validation.metrics import eq48_error
from .base import RANK_TOL, BaseParameters, base_parameters, excited_by, parameter_unit
from .excitation import PERIOD, FourierMotion, condition_number, fine_grid, optimise_excitations
from .experiment import (SAMPLE_RATE, check_length, Filter, Noise, base_regressor, consistency, record,
                         weighted_least_squares, with_cross_mass)

CROSS_CHECK_CASES = ("circle", "fast_circle")
"""The validation motions of the cross-check (the identification never sees them)."""
HARMONIC_CASE = "harmonic"
GATE = 0.01
"""The paper's "< 1 %" (eq. 48) on its harmonic case."""
PERIODS = 3
"""Periods of the exciting motion recorded by default (18 s at 1 kHz)."""
BASE_STATES = 300
"""Random states of the stacked regressor that fixes the base parameters."""
TRIALS = 4
"""Monte-Carlo trials of ``icaro identify`` by default (``--trials``; the study's figures use 100)."""
ENGINE_STATES = 60
"""Random states of the engine's projected regressor (the independent rank count)."""
_DRAW_ROUNDS = 50
"""Rounds of 2 n draws in the cube :func:`random_states` makes before it gives up on the stroke."""


def random_states(params: Params, n: int, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """n states with p uniform in the workspace cube (kept where every q_3 is in its stroke),
    velocities uniform within ±max_speed and accelerations within ±5 m/s².

    Raises:
        ParamsError: fewer than one draw in a hundred of the cube has every q_3 in the stroke (a
            parameter set whose cube and ``geometry.q3_range`` hardly overlap).
    """
    rng = np.random.default_rng(seed)
    lo, hi = params.workspace_bounds
    kept = []
    found = 0
    for _ in range(_DRAW_ROUNDS):
        cand = actuated_from_platform(params, rng.uniform(lo, hi, size=(2 * n, 3)))
        q3 = leg_geometry(params, cand).q3
        ok = np.all((q3 >= params.q3_range[0]) & (q3 <= params.q3_range[1]), axis=1)
        kept.append(cand[ok])
        found += int(ok.sum())
        if found >= n:
            break
    else:
        raise ParamsError(f"{params.source}: key 'geometry.q3_range': {found} of {_DRAW_ROUNDS * 2 * n} points of "
                          f"the workspace cube have every q_3 in {list(params.q3_range)}; expected the cube "
                          "inside the stroke")
    qa = np.vstack(kept)[:n]
    return qa, rng.uniform(-params.max_speed, params.max_speed, (n, 3)), rng.uniform(-5.0, 5.0, (n, 3))


def find_base(model_params: Params, *, seed: int = 0) -> tuple[BaseParameters, Any]:
    """The base parameters of the paper model's regressor on :data:`BASE_STATES` random states."""
    Y = regressor(model_params, *random_states(model_params, BASE_STATES, seed))
    return base_parameters(Y.total, STANDARD_NAMES), Y


def engine_check(model_params: Params, base: BaseParameters, *, seed: int = 1) -> dict[str, Any]:
    """The independent count: the engine's projected regressor's rank, combinations and base values."""
    from ..icaro_robot.regressor import actuator_regressor

    states = random_states(model_params, ENGINE_STATES, seed)
    Y_engine = actuator_regressor(model_params, *states)
    Y_paper = regressor_total(model_params, *states)
    engine_base = base_parameters(Y_engine, STANDARD_NAMES)
    pi = standard_parameters(model_params)
    same_groups = (engine_base.rank == base.rank and np.array_equal(engine_base.independent, base.independent)
                   and np.allclose(engine_base.K, base.K, rtol=1e-9, atol=1e-9))
    return {
        "rank": engine_base.rank,
        "same_combinations": bool(same_groups),
        "base_values": engine_base.values(pi).tolist(),
        "max_base_value_difference": float(np.max(np.abs(engine_base.values(pi) - base.values(pi)))),
        "max_column_difference_relative": float(np.max(np.abs(Y_engine - Y_paper)) / np.max(np.abs(Y_paper))),
        "states": ENGINE_STATES,
    }


def _case_trajectory(name: str, params: Params):
    cases = {c.name: c for c in load_cases()}
    if name not in cases:
        raise IcaroError(f"validation case {name!r} not found (expected in validation/{name}.toml)")
    return cases[name].trajectory(params)


def cross_mass_bound(model_params: Params, *, gate: float = GATE, Y: np.ndarray | None = None) -> dict[str, Any]:
    """The cross mass at which the paper's model (crosses neglected) reaches ``gate`` on the harmonic case.

    The robot with crosses of mass m has τ(m) = τ_0 + m Y_m, exactly: τ is linear in π, and Y_m, the
    column of ``m_cross``, is the crosses' only one that is not zero (a cross only translates, so
    its first moment and inertia do no work; :func:`.experiment.with_cross_mass`). The paper's
    model is τ_0 (no crosses). max_{i,t} ε_i (eq. 48, τ(m) the reference) grows with m; bisection on
    m to 1e-6 kg.

    Args:
        Y: the regressor along the harmonic case, (N, 3, 50), when the caller has it already.
    """
    if Y is None:
        traj = _case_trajectory(HARMONIC_CASE, model_params)
        Y = regressor_total(model_params, traj.qa, traj.qda, traj.qdda)
    k = STANDARD_NAMES.index("m_cross")
    tau0 = Y @ standard_parameters(model_params.without("cross"))
    dtau = Y[..., k]  # per kg of cross
    m_ref = float(model_params.body("cross").mass)

    def err(m: float) -> float:
        return float(np.max(eq48_error(tau0 + m * dtau, tau0)))

    lo, hi = 0.0, 1.0
    while err(hi) < gate:
        hi *= 2.0
    while hi - lo > 1e-6:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if err(mid) < gate else (lo, mid)
    return {"mass_kg": 0.5 * (lo + hi), "reference_mass_kg": m_ref, "eq48_at_reference_mass": err(m_ref),
            "case": HARMONIC_CASE, "gate": gate}


def _eq48_max(ref: np.ndarray, model: np.ndarray) -> list[float]:
    return np.max(eq48_error(ref, model), axis=0).tolist()


def paper_bodies() -> list[tuple[str, slice]]:
    """(name, slice of π) of the parameter set's bodies (:data:`STANDARD_NAMES`' order)."""
    from ..params import BODY_NAMES

    return [(name, slice(10 * k, 10 * k + 10)) for k, name in enumerate(BODY_NAMES)]


REPAIR_NOISE = Noise(force=10.0)
"""The short noisy experiment of the repair demonstration: 10 N on the forces, one period."""
SCS_MAX_ITERS = 20000
"""SCS's iterations in the solver comparison: a cap on its time (on one draw its default, 100000,
ran about 2 s of CPU and stopped "optimal_inaccurate", on a programme Clarabel solves in 0.1 s)."""
REPAIR_DRAWS = 8
"""Noise draws tried, in seed order, for one whose least-squares estimate is not realisable."""


def repair_demonstration(model_params: Params, base: BaseParameters, plant_inverse_dynamics, motion: FourierMotion,
                         *, seed: int, filt: Filter = Filter()) -> dict[str, Any]:
    """What the consistent estimator repairs: :func:`.experiment.boundary_plant` over one period of
    the exciting motion with :data:`REPAIR_NOISE`; the first of :data:`REPAIR_DRAWS` noise draws
    (seeds ``seed``, ``seed + 1``, ...) whose weighted estimate is not realisable, the three
    estimators on it, their distance to the truth in the weighted norm (β̂ - β)ᵀ F (β̂ - β) (F the
    information matrix; the consistent estimate's is never larger, the realisable set being convex
    and holding the truth), and the two solvers on its programme."""
    from .consistent import consistent_estimate, realisability
    from .estimators import estimate_all
    from .experiment import boundary_plant, measure

    plant = boundary_plant(model_params)
    bodies = paper_bodies()
    prior = standard_parameters(model_params)
    true = base.values(standard_parameters(plant))
    exp = record(plant_inverse_dynamics, plant, motion, periods=1, noise=REPAIR_NOISE, seed=seed)
    out: dict[str, Any] = {"plant_params": plant.source, "noise_force_N": REPAIR_NOISE.force, "periods": 1,
                           "true": true.tolist(),
                           "true_realisable": realisability(base.K, true, bodies, prior).all,
                           # how far inside the boundary I_R >= (|h_1| + √3 |h_2|)²/M the truth lies (kg m²)
                           "true_margin_kg_m2": float(true[3] - (np.linalg.norm(true[1:3])
                                                                 + np.sqrt(3.0) * np.linalg.norm(true[4:6])) ** 2
                                                      / true[0])}
    tried = []
    for k in range(REPAIR_DRAWS):
        data = exp.measured if k == 0 else measure(exp.exact, REPAIR_NOISE, seed + k)
        W_b, tau, _ = base_regressor(model_params, base, data, filt=filt)
        wls = weighted_least_squares(W_b, tau)
        real = realisability(base.K, wls.beta, bodies, prior)
        tried.append(seed + k)
        if not real.all:
            break
    out["draws_tried"] = tried
    out["found"] = not real.all
    if not out["found"]:
        return out
    results = estimate_all(W_b, tau, base, bodies, prior)
    F = np.linalg.inv(results["wls"].covariance)
    est = {}
    for name, r in results.items():
        d = r.beta - true
        est[name] = {"beta": r.beta.tolist(), "error_over_sigma": (d / r.sigma).tolist(),
                     "within_3sigma_of_true": bool(np.all(np.abs(d / r.sigma) <= 3.0)),
                     "weighted_distance_to_true": float(d @ F @ d),
                     "physically_consistent": dict(r.standard.realisability.realisable),
                     "all_bodies_realisable": r.standard.realisability.all,
                     "eigenvalue_shift": dict(r.standard.realisability.shift),
                     "min_eigenvalue": dict(r.standard.min_eigenvalues), "solve_s": r.solve_s,
                     "chi2_increase": r.chi2_increase}
    out["estimators"] = est
    solvers = {}
    for solver, options in (("CLARABEL", {}), ("SCS", {"max_iters": SCS_MAX_ITERS})):
        est_s = consistent_estimate(base.K, F, results["wls"].beta, bodies, prior, solver=solver,
                                    solver_options=options)
        solvers[solver.lower()] = {"pc_wls_solve_s": est_s.solve_s, "status": est_s.status,
                                   "min_eigenvalue_of_estimate": min(est_s.min_eigenvalues.values()),
                                   "chi2_increase": est_s.chi2_increase, "pc_wls_beta": est_s.beta.tolist(),
                                   "options": options}
    out["solvers"] = solvers
    out["clarabel_minus_scs_max_over_sigma"] = float(np.max(np.abs(
        np.subtract(solvers["clarabel"]["pc_wls_beta"], solvers["scs"]["pc_wls_beta"])) / results["wls"].sigma))
    return out


def run_study(model_params: Params, plant: Params, *, periods: int = PERIODS, noise: Noise = Noise(),
              filt: Filter = Filter(), seed: int = 0, motion: FourierMotion | None = None,
              trials: int = TRIALS, jobs: int = 2, validation_motion: FourierMotion | None = None,
              progress: Callable[[str], None] | None = None,
              plant_engine: str = REFERENCE_ENGINE) -> tuple[dict[str, Any], dict[str, Any]]:
    """Run the study; returns (summary, arrays for the figures).

    Args:
        model_params: what the identification believes (geometry, gravity, limits; its bodies give
            the "before" model and the excitation's force limit).
        plant: the robot stand-in's true set (Pinocchio engine); only its forces are observed.
        motion: an exciting motion to use instead of optimising one (its condition number is
            still computed and reported).
        trials: Monte-Carlo trials (:mod:`.monte_carlo`); jobs: their worker processes.
        plant_engine: the engine whose constrained inverse dynamics measures the plant's forces,
            through the engine interface (``icaro.icaro_robot.engine(name).inverse_dynamics``).
        validation_motion: the second exciting motion, instead of optimising one (:mod:`.holdout`).
    """
    from ..icaro_robot import engine
    from .consistent import determined_by_data
    from .estimators import estimate_all, summary_rows
    from .holdout import validate, validation_motions
    from .monte_carlo import length_study, monte_carlo_summary, run_trials

    check_length(periods, motion.period if motion is not None else PERIOD)  # before any work
    if isinstance(trials, bool) or not isinstance(trials, int) or trials < 1:
        raise IcaroError(f"argument 'trials': expected an integer >= 1, got {trials!r}")
    plant_inverse_dynamics = engine(plant_engine).inverse_dynamics  # the robot stand-in
    say = progress or (lambda _msg: None)
    t0 = time.perf_counter()
    load_start = load_average()
    timing: dict[str, float] = {}
    base, Y_rand = find_base(model_params, seed=seed)
    excited = {"gravity": excited_by(Y_rand.gravity, base), "velocity": excited_by(Y_rand.coriolis, base),
               "acceleration": excited_by(Y_rand.inertia, base)}
    say(f"base parameters: rank {base.rank} of {len(STANDARD_NAMES)}")
    engine_summary = engine_check(model_params, base, seed=seed + 1)
    say(f"engine's projected regressor: rank {engine_summary['rank']}, "
        f"same combinations: {engine_summary['same_combinations']}")
    timing["base"] = time.perf_counter() - t0

    t1 = time.perf_counter()
    if motion is None:
        found = optimise_excitations(model_params, base, seed=seed)
        motion, cond_exc = found[0]
        if validation_motion is None and len(found) > 1:
            validation_motion = found[1][0]  # the optimiser's other start: another exciting motion
    else:
        cond_exc = condition_number(base, regressor_total(model_params, *motion(fine_grid(motion.period))))
    harm = _case_trajectory(HARMONIC_CASE, model_params)
    Y_harm = regressor_total(model_params, harm.qa, harm.qda, harm.qdda)
    cond_harm = condition_number(base, Y_harm)
    timing["excitation"] = time.perf_counter() - t1
    say(f"excitation: condition number {cond_exc:.3g} (harmonic case {cond_harm:.3g})")

    t2 = time.perf_counter()
    exp = record(plant_inverse_dynamics, plant, motion, periods=periods, noise=noise, seed=seed + 7)
    W_b, tau_used, keep = base_regressor(model_params, base, exp.measured, filt=filt)
    est = weighted_least_squares(W_b, tau_used)._replace(used=keep)  # = identify(...)
    timing["experiment"] = time.perf_counter() - t2
    prior, pi_true = standard_parameters(model_params), standard_parameters(plant)
    beta_true, beta_ref = base.values(pi_true), base.values(prior)
    say(f"identified {base.rank} base parameters from {est.samples} samples")

    # The estimators side by side, their standard sets, and the solvers compared.
    t4 = time.perf_counter()
    bodies = paper_bodies()
    results = estimate_all(W_b, tau_used, base, bodies, prior)
    estimators = summary_rows(base, results, STANDARD_NAMES, prior, beta_true)
    timing["estimators"] = time.perf_counter() - t4
    say("estimators: " + ", ".join(f"{n} realisable {estimators[n]['all_bodies_realisable']}" for n in results))

    # Validation on motions never used for fitting.
    t5 = time.perf_counter()
    motions = validation_motions(model_params, base, seed=seed + 1, motion=validation_motion)
    validation, val_traces = validate(model_params, base, plant_inverse_dynamics, plant, motions,
                                      {n: r.beta for n, r in results.items()}, beta_ref, noise=noise, filt=filt,
                                      seed=seed + 11)
    timing["validation"] = time.perf_counter() - t5
    say("validation: " + ", ".join(f"{m} wls rms {max(v['wls']['rms_n']):.3g} N" for m, v in validation.items()))

    # Monte-Carlo over noise draws, and sigma against the experiment's length.
    t6 = time.perf_counter()
    runs = run_trials(model_params, base, exp, trials=trials, seed=seed + 1000, noise=noise, filt=filt, jobs=jobs)
    monte_carlo = monte_carlo_summary(base, beta_true, runs)
    say(f"monte carlo: {trials} trials in {runs['wall_s']:.1f} s ({runs['jobs']} processes)")
    lengths = length_study(model_params, base, plant_inverse_dynamics, plant, motion, noise=noise, filt=filt,
                           seed=seed + 20, known={periods: est})  # the identification's own length reused
    timing["monte_carlo"] = time.perf_counter() - t6
    t7 = time.perf_counter()
    repair = repair_demonstration(model_params, base, plant_inverse_dynamics, motion, seed=seed + 50, filt=filt)
    timing["repair"] = time.perf_counter() - t7
    say(f"repair demonstration: least squares not realisable on draw {repair['draws_tried'][-1]}: {repair['found']}")

    t3 = time.perf_counter()
    cross_check: dict[str, Any] = {}
    traces: dict[str, Any] = {}
    paper_params = model_params.without("cross")
    for name in CROSS_CHECK_CASES:
        tr = _case_trajectory(name, model_params)
        tau_plant = np.asarray(plant_inverse_dynamics(plant, tr.qa, tr.qda, tr.qdda))
        tau_before = paper_inverse_dynamics(model_params, tr.qa, tr.qda, tr.qdda).total
        tau_paper = paper_inverse_dynamics(paper_params, tr.qa, tr.qda, tr.qdda).total
        tau_after = base.columns(regressor_total(model_params, tr.qa, tr.qda, tr.qdda)) @ est.beta
        cross_check[name] = {"eq48_before": _eq48_max(tau_plant, tau_before),
                             "eq48_after": _eq48_max(tau_plant, tau_after),
                             "eq48_paper_no_crosses": _eq48_max(tau_plant, tau_paper),
                             "samples": int(tr.t.size)}
        traces[name] = {"t": tr.t, "plant": tau_plant, "before": tau_before, "after": tau_after}
    bound = cross_mass_bound(model_params, Y=Y_harm)
    # The bound through the engine (not the regressor): the robot with crosses of the bound's mass.
    heavy = with_cross_mass(model_params, bound["mass_kg"])
    tau_heavy = np.asarray(plant_inverse_dynamics(heavy, harm.qa, harm.qda, harm.qdda))
    bound["eq48_at_bound_engine"] = float(np.max(eq48_error(
        tau_heavy, paper_inverse_dynamics(paper_params, harm.qa, harm.qda, harm.qdda).total)))
    delta = beta_ref - base.values(standard_parameters(paper_params))
    timing["cross_check"] = time.perf_counter() - t3

    # The fit on the exciting motion itself (one period of the samples it used), for the figure.
    n_show = int(round(motion.period * SAMPLE_RATE))
    sl = np.flatnonzero(est.used)[:n_show]
    traces["excitation"] = {"t": exp.measured.t[sl], "measured": exp.measured.tau[sl], "fit": est.fitted[:n_show],
                            "plant": exp.exact.tau[sl], "qa": exp.exact.qa[sl], "qda": exp.qda[sl]}

    params_rows = []
    for k, name in enumerate(base.names):
        params_rows.append({"name": name, "combination": base.combinations[k], "true": float(beta_true[k]),
                            "identified": float(est.beta[k]), "sigma": float(est.sigma[k]),
                            "reference": float(beta_ref[k]),
                            "error_over_sigma": float((est.beta[k] - beta_true[k]) / est.sigma[k])})
    crosses = {"changed": {base.names[k]: float(delta[k]) for k in range(base.rank) if abs(delta[k]) > 1e-12},
               "relative": {base.names[k]: float(delta[k] / beta_ref[k]) for k in range(base.rank)
                            if abs(delta[k]) > 1e-12},
               "unchanged": [base.names[k] for k in range(base.rank) if abs(delta[k]) <= 1e-12],
               "mass_bound": bound}
    summary = {
        "model_params": model_params.source,
        "plant_params": plant.source,
        "plant_engine": plant_engine,
        "rank": base.rank,
        "standard_parameters": len(STANDARD_NAMES),
        "rank_tolerance": RANK_TOL,
        "rank_gap": list(base.gap),
        "base_parameters": params_rows,
        "excited_by": excited,
        "engine_check": engine_summary,
        "condition_number": {"excitation": cond_exc, "harmonic": cond_harm},
        "excitation": {**motion.as_dict(), "periods_recorded": periods, "duration_s": periods * motion.period,
                       "sample_rate_hz": SAMPLE_RATE,
                       "objective": "cond_2 of the stacked base regressor (SI units, unscaled)"},
        "noise": {"force_N": noise.force, "position_m": noise.position},
        "filter": {"kind": "Savitzky-Golay", "window_samples": filt.window, "order": filt.order},
        "estimate": {"samples": est.samples, "residual_rms_N": est.residual_rms.tolist(),
                     "consistency": consistency(base, est.beta),
                     "enforced": "nothing (unconstrained weighted least squares); necessary conditions checked"},
        "cross_check": cross_check,
        "crosses": crosses,
        "estimators": estimators,
        "standard_parameters_determined": determined_by_data(base.K, STANDARD_NAMES),
        "standard_parameters_prior": dict(zip(STANDARD_NAMES, map(float, prior))),
        "standard_parameters_true": dict(zip(STANDARD_NAMES, map(float, pi_true))),
        "solver": {"name": "CLARABEL", "comparison": repair.get("solvers", {}),
                   "comparison_on": "the repair demonstration's consistent estimate (a constraint active)"},
        "validation": validation,
        "monte_carlo": monte_carlo,
        "length_study": lengths,
        "repair": repair,
        "checks": done_checks(estimators, validation, monte_carlo),
        "units": {"base_parameters": dict(zip(base.names, base_units(base))), "rms_n": "N", "max_n": "N",
                  "eq48_max": "fraction (eq. 48)", "rel_sigma": "fraction (sigma / |value|)",
                  "min_eigenvalue": "SI (pseudo-inertia entries kg, kg m, kg m^2)", "solve_s": "s"},
        "timing_s": {**timing, "total": time.perf_counter() - t0},
        "machine": machine(distributions((plant_engine,)), load_start),
    }
    arrays = {"traces": traces, "base": base, "estimate": est, "beta_true": beta_true, "beta_ref": beta_ref,
              "motion": motion, "validation_traces": val_traces, "results": results,
              "monte_carlo_runs": runs}
    return summary, arrays


def base_units(base: BaseParameters) -> list[str]:
    """The unit of each base parameter, from its leading standard parameter's kind (:func:`parameter_unit`)."""
    return [parameter_unit(base.standard_names[j]) for j in base.independent]


def done_checks(estimators: dict[str, Any], validation: dict[str, Any], monte_carlo: dict[str, Any]
                ) -> dict[str, Any]:
    """The issue's "done when" on this run, as measured (not a gate: the Monte-Carlo bounds mean
    something at 100 trials only). The consistent estimate predicts "no worse" than the weighted one
    when its RMS is at most the weighted one's plus 1e-6 relative (the solver's tolerance)."""
    pc = estimators["pc_wls"]
    no_worse = {m: all(a <= b * (1 + 1e-6) for a, b in zip(v["pc_wls"]["rms_n"], v["wls"]["rms_n"]))
                for m, v in validation.items()}
    z2 = [r["mean_z2"] for r in monte_carlo["parameters"]]
    return {"pc_wls_realisable_every_body": pc["all_bodies_realisable"],
            "pc_wls_within_3sigma_of_true": pc["within_3sigma_of_true"],
            "pc_wls_validation_rms_no_worse_than_wls": no_worse,
            "monte_carlo_mean_z2_range": [min(z2), max(z2)], "monte_carlo_trials": monte_carlo["trials"],
            "monte_carlo_mean_z2_within_0.7_1.4": bool(min(z2) >= 0.7 and max(z2) <= 1.4)}


def format_table(summary: dict[str, Any]) -> str:
    """The terminal summary: base parameters, condition numbers, the eq. 48 cross-check (< 100 columns)."""
    lines = [f"{'base parameter':<14} {'true':>11} {'identified':>11} {'sigma':>9} {'err/sigma':>9}  combination"]
    for r in summary["base_parameters"]:
        combo = r["combination"] if len(r["combination"]) <= 42 else r["combination"][:39] + "..."
        lines.append(f"{r['name']:<14} {r['true']:>11.6g} {r['identified']:>11.6g} {r['sigma']:>9.2g} "
                     f"{r['error_over_sigma']:>9.2f}  {combo}")
    c = summary["condition_number"]
    lines.append(f"condition number: excitation {c['excitation']:.4g}, harmonic case {c['harmonic']:.4g}")
    lines.append(f"{'eq. 48 max, %':<14} {'before (reference set)':<26} {'after (identified)':<26}")
    for name, x in summary["cross_check"].items():
        lines.append(f"{name:<14} {' '.join(f'{100 * v:.3g}' for v in x['eq48_before']):<26} "
                     f"{' '.join(f'{100 * v:.3g}' for v in x['eq48_after']):<26}")
    mb = summary["crosses"]["mass_bound"]
    changed = ", ".join(f"{k} {v:+.4g}" for k, v in summary["crosses"]["changed"].items()) or "nothing"
    lines.append(f"crosses: change {changed}; "
                 f"the paper's < 1 % holds up to {mb['mass_kg']:.4g} kg per cross")
    lines.extend(estimator_lines(summary))
    return "\n".join(lines)


def estimator_lines(summary: dict[str, Any]) -> list[str]:
    """The estimators, the validation and the Monte-Carlo study in a few terminal lines."""
    est = summary.get("estimators")
    if not est:
        return []
    lines = [f"{'estimator':<10} {'max |err|/sigma':>15} {'realisable':>10} {'solve (ms)':>10}  "
             "validation RMS, max over motors (N): " + ", ".join(summary["validation"])]
    for name, e in est.items():
        val = " ".join(f"{max(v[name]['rms_n']):.4g}" for v in summary["validation"].values())
        lines.append(f"{name:<10} {max(abs(z) for z in e['error_over_sigma']):>15.2f} "
                     f"{str(e['all_bodies_realisable']):>10} {1e3 * e['solve_s']:>10.3g}  {val}")
    val = " ".join(f"{max(v['prior']['rms_n']):.4g}" for v in summary["validation"].values())
    lines.append(f"{'prior':<10} {'':>15} {'':>10} {'':>10}  {val}")
    mc = summary["monte_carlo"]
    z2 = [r["mean_z2"] for r in mc["parameters"]]
    inside = [r["within_3sigma"] for r in mc["parameters"]]
    lines.append(f"monte carlo (wls, {mc['trials']} trials, {mc['wall_s']:.1f} s on {mc['jobs']} processes): mean z^2 "
                 f"{min(z2):.3g} to {max(z2):.3g}, {within_3sigma_phrase(inside)}")
    return lines


def within_3sigma_phrase(shares: list[float]) -> str:
    """The share of Monte-Carlo trials within 3 σ, over the parameters, in words from the numbers:
    "within 3 sigma on every trial, every parameter" when all are 1, else the range in per cent
    ("within 3 sigma on 98 % to 100 % of the trials over the parameters"), or the one share when
    they print alike ("within 3 sigma on 98 % of the trials, every parameter"); a share below one
    never prints as 100 % (:func:`icaro._numbers.share_percent`: 99.7 % stays 99.7 %)."""
    lo, hi = share_percent(min(shares)), share_percent(max(shares))
    if min(shares) == 1:
        return "within 3 sigma on every trial, every parameter"
    if lo == hi:
        return f"within 3 sigma on {lo} % of the trials, every parameter"
    return f"within 3 sigma on {lo} % to {hi} % of the trials over the parameters"


def write_summary(folder: Any, summary: dict[str, Any]) -> None:
    """summary.json and base_parameters.csv (name, combination, true, identified, sigma, reference of
    every base parameter, ``repr`` floats) of an identification, I.Ca.Ro.'s or any robot's, into
    ``folder`` (the output directory :func:`icaro._output.output_directory` made)."""
    import csv
    from pathlib import Path

    folder = Path(folder)
    (folder / "summary.json").write_text(to_json(summary), encoding="utf-8")
    with open(folder / "base_parameters.csv", "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["name", "combination", "true", "identified", "sigma", "reference"])
        for r in summary["base_parameters"]:
            w.writerow([r["name"], r["combination"], repr(r["true"]), repr(r["identified"]), repr(r["sigma"]),
                        repr(r["reference"])])


def write_study(folder: Any, summary: dict[str, Any], arrays: dict[str, Any], model_params: Params, *,
                reports: bool = True) -> None:
    """summary.json, base_parameters.csv and (unless ``reports`` is false) the figures and reports."""
    write_summary(folder, summary)
    if reports:
        from .report import write_reports

        write_reports(folder, summary, arrays, model_params)


__all__ = ["CROSS_CHECK_CASES", "PERIODS", "TRIALS", "base_units", "cross_mass_bound", "done_checks", "engine_check",
           "estimator_lines", "find_base", "format_table", "paper_bodies", "random_states",
           "repair_demonstration", "run_study", "within_3sigma_phrase", "write_study", "write_summary"]
