"""What the control study measures: one run's metrics (:func:`run_metrics`), the paper's claims
beside our answers (:func:`claims`), the model's terms along a reference, and where the plant's
parameter set and the controllers' differ (:func:`parameter_differences`, :func:`gravity_gap`)."""

from __future__ import annotations

from typing import Any, Callable, NamedTuple, Sequence

import numpy as np

from .._numbers import span
from ..params import Params
from ..paper.dynamics import inverse_dynamics, mass_matrix
from .controllers import Gains
from .plant import LoopResult
from .references import CaseReference

CLAIM_CASE = "fast_circle"
"""The case the paper's claims are measured on first (the paper's own stress test: 420 N)."""



class RunOutput(NamedTuple):
    """What a worker sends back for one (case, controller)."""

    case: str
    controller: str
    result: LoopResult
    metrics: dict[str, Any]
    wall_s: float


def run_metrics(r: LoopResult) -> dict[str, Any]:
    """The metrics of one run (SI units; per slider lists are in the order of q_a)."""
    e = r.error
    if e.shape[0] == 0:
        return {"completed": False, "failure": r.failure}
    rms = np.sqrt(np.mean(e**2, axis=0))
    p_err = np.linalg.norm(r.p - r.p_ref, axis=1)
    us = r.compute_us  # every kept sample was timed (closed_loop cuts the arrays at the last one)
    return {
        "rms_error_m": rms.tolist(),
        "max_error_m": np.max(np.abs(e), axis=0).tolist(),
        "rms_error_norm_m": float(np.sqrt(np.mean(np.sum(e**2, axis=1)))),
        "platform_error_max_m": float(np.max(p_err)),
        "peak_force_n": np.max(np.abs(r.tau), axis=0).tolist(),
        "peak_command_n": np.max(np.abs(r.tau_cmd), axis=0).tolist(),
        "saturation_fraction": np.mean(r.saturated, axis=0).tolist(),
        "saturated_samples": int(np.sum(np.any(r.saturated, axis=1))),
        "applied_within_limit": bool(np.all(np.abs(r.tau) <= r.max_force)),
        "closure_residual_max": float(np.max(r.residual)),
        "compute_us": {"median": float(np.median(us)), "mean": float(np.mean(us)),
                       "p99": float(np.percentile(us, 99)), "max": float(np.max(us))},
        "samples": int(r.t.size),
        "duration_s": float(r.t[-1] - r.t[0]),
        "plant_step_s": r.plant_step_s,
        "completed": r.failure is None,
        "failure": r.failure,
    }


def relative_change(a: Sequence[float], b: Sequence[float]) -> float:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.max(np.abs(b - a) / np.maximum(np.abs(a), 1e-300)))


def claims(summary_cases: dict[str, dict[str, Any]],
           case_info: dict[str, dict[str, Any]] | None = None) -> list[dict[str, Any]]:
    """The paper's three claims about control (its conclusions and section 6, in its
    words) beside our measured answers.

    Each ratio is the RMS tracking error norm of one controller over another's, on
    :data:`CLAIM_CASE` when it was run (else the first case), with the range over every case.
    Verdict rules, fixed here: claim 1 holds when computed torque's error is below PD's on every
    case; claim 2 holds when dropping V raises the error by at most 10 % on every case; claim 3
    holds when |M' q̈_ref| exceeds |M q̈_ref| somewhere along the case's reference (the paper's
    model on the model set; the overestimate, in N, from ``case_info``'s ``model_terms_n``),
    reported with what M' does to the error in the loop.
    """
    names = list(summary_cases)
    if not names:
        return []
    case = CLAIM_CASE if CLAIM_CASE in summary_cases else names[0]

    def ratio(c: str, num: str, den: str) -> float | None:
        runs = summary_cases[c]
        if num not in runs or den not in runs or not (runs[num].get("completed") and runs[den].get("completed")):
            return None
        return runs[num]["rms_error_norm_m"] / runs[den]["rms_error_norm_m"]

    def rms(c: str, ctrl: str) -> float | None:
        r = summary_cases[c].get(ctrl)
        return r["rms_error_norm_m"] if r and r.get("completed") else None

    def row(claim: str, paper: str, num: str, den: str, verdict: Callable[[float, list[float]], str]) -> dict:
        r = ratio(case, num, den)
        every = {c: ratio(c, num, den) for c in names}
        known = [v for v in every.values() if v is not None]
        out = {"claim": claim, "paper": paper, "case": case, "numerator": num, "denominator": den,
               "ratio": r, "rms_numerator_m": rms(case, num), "rms_denominator_m": rms(case, den),
               "ratio_by_case": every,
               "ratio_range": [min(known), max(known)] if known else None}
        out["verdict"] = verdict(r, known) if r is not None and known else "not measured (controllers not run)"
        return out

    def v1(r: float, known: list[float]) -> str:
        if max(known) < 1:
            text = (f"holds: computed torque's RMS error is {1 / r:.3g}x smaller than PD's on {case}, "
                    f"{span(1 / max(known), 1 / min(known), unit='x')} over the cases")
        else:
            text = f"does not hold on every case: ratio up to {max(known):.3g}"
        g = ratio(case, "computed_torque_full", "pd_gravity")
        return text + ("" if g is None else f"; {1 / g:.3g}x smaller than PD + gravity's on {case}")

    terms = (case_info or {}).get(case, {}).get("model_terms_n", {})

    def term(key: str) -> float | None:
        return max(terms[key]) if key in terms else None

    def v2(r: float, known: list[float]) -> str:
        v = term("coriolis_max_n")
        size = "" if v is None else f"; the omitted tau_V is up to {v:.3g} N along the reference"
        if max(known) <= 1.10:
            return (f"holds: dropping V changes the RMS error by {100 * (min(known) - 1):+.3g} % to "
                    f"{100 * (max(known) - 1):+.3g} % over the cases" + size)
        pd = ratio(case, "computed_torque_no_coriolis", "pd")
        vs_pd = ("" if pd is None else f", {1 / pd:.3g}x below PD's there" if pd < 1 else
                 f", {pd:.3g}x PD's there")
        return (f"not for tracking: dropping V multiplies the RMS error by {r:.3g} on {case} "
                f"({span(min(known), max(known))} over the cases){vs_pd}" + size)

    def v3(r: float, known: list[float]) -> str:
        excess, change = term("diagonal_mass_excess_max_n"), term("diagonal_mass_change_max_n")
        if excess is None:
            head = "the inertia terms were not evaluated"
        elif excess > 0:
            head = (f"holds: along the reference |M' qdd| exceeds |M qdd| by up to {excess:.3g} N "
                    f"(they differ by up to {change:.3g} N)")
        else:
            head = "does not hold: |M' qdd| never exceeds |M qdd| along the reference"
        return (head + f"; in the loop M' multiplies the RMS error by {r:.3g} on {case} "
                f"({span(min(known), max(known))} over the cases)")

    out = [
        row("A control based on the dynamic model improves the performance",
            "\"a control based on the dynamic model can actually improve the performances\" (conclusions)",
            "computed_torque_full", "pd", v1),
        row("The Coriolis terms may be omitted",
            "the Coriolis terms \"may be omitted\" (tau_V negligible in Figs 8-12; tau ~ M qdd + G, after eq. 47)",
            "computed_torque_no_coriolis", "computed_torque_full", v2),
        row("The diagonal mass matrix M' overestimates the inertia term",
            "M' = diag M \"overestimates the inertia term\": by up to 30 N, eps' <= 18 % (eqs 50, 51, Fig 13)",
            "computed_torque_diagonal_mass", "computed_torque_full", v3),
    ]
    return out


def model_terms(ref: CaseReference) -> dict[str, list[float]]:
    """The paper model's terms the simplified controllers change, along the case's reference (the
    controllers' parameter set), N per slider: max_t |τ_V| (what no_coriolis drops),
    max_t |τ_M' − τ_M| and max_t (|τ_M'| − |τ_M|) (what diagonal_mass changes and by how much it
    overestimates, eqs 50, 51)."""
    full = inverse_dynamics(ref.model_params, ref.qa, ref.qda, ref.qdda)
    diag = inverse_dynamics(ref.model_params, ref.qa, ref.qda, ref.qdda, variant="diagonal_mass")
    return {"coriolis_max_n": np.max(np.abs(full.coriolis), axis=0).tolist(),
            "diagonal_mass_change_max_n": np.max(np.abs(diag.inertia - full.inertia), axis=0).tolist(),
            "diagonal_mass_excess_max_n": np.max(np.abs(diag.inertia) - np.abs(full.inertia), axis=0).tolist()}


def parameter_differences(plant_params: Params, model_params: Params) -> dict[str, list[float]]:
    """Where the plant's set and the controllers' differ, "<key>": [plant value, model value]
    (SI units; body masses, centres of mass and inertias, geometry, gravity, limits)."""
    out: dict[str, list[float]] = {}

    def cmp(key: str, a: Any, b: Any) -> None:
        a, b = np.atleast_1d(np.asarray(a, dtype=float)), np.atleast_1d(np.asarray(b, dtype=float))
        if not np.array_equal(a, b):
            out[key] = [a.tolist() if a.size > 1 else float(a[0]), b.tolist() if b.size > 1 else float(b[0])]

    for key in ("c", "e", "q3_range", "gravity", "max_force", "max_speed", "workspace_center", "workspace_edge"):
        cmp(key, getattr(plant_params, key), getattr(model_params, key))
    for name in plant_params.bodies:
        pb, mb = plant_params.body(name), model_params.body(name)
        cmp(f"{name}.mass", pb.mass, mb.mass)
        cmp(f"{name}.com", pb.com, mb.com)
        cmp(f"{name}.inertia", pb.inertia, mb.inertia)
    return out


def gravity_gap(plant_params: Params, model_params: Params, gains: Gains) -> dict[str, list[float]]:
    """What the controllers miss at rest at home, and the error it costs: ΔG, the force holding the
    plant at home (the engine's constrained inverse dynamics at q̇_a = q̈_a = 0) less the paper
    model's G on the model set, N per motor; and e = M̂⁻¹ ΔG / ω_n², m, the static error computed
    torque is left with (ë + k_d ė + k_p e = M̂⁻¹ ΔG), M̂ the model's mass matrix at home. When the
    sets differ by bodies that only weigh, like the crosses, this is the size of the model-based
    controllers' errors."""
    from ..icaro_robot.pinocchio import inverse_dynamics as engine_inverse_dynamics

    home = np.asarray(model_params.workspace_center, dtype=float) + model_params.c
    zero = np.zeros(3)
    gap = np.asarray(engine_inverse_dynamics(plant_params, home, zero, zero)) - \
        inverse_dynamics(model_params, home, zero, zero).total
    e = np.linalg.solve(mass_matrix(model_params, home), gap) / gains.kp
    return {"force_n": gap.tolist(), "static_error_m": np.abs(e).tolist()}


__all__ = ["CLAIM_CASE", "RunOutput", "claims", "gravity_gap", "model_terms", "parameter_differences", "relative_change",
           "run_metrics"]
