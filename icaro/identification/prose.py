"""The sentences the documents quote from an identification run (summary.json), computed from its
numbers so that their wording follows them (``tools/readme.py`` renders them into README.md and
docs/identification.md; the tables: :mod:`.tables`). Markdown; the numbers by :mod:`icaro._numbers`.
"""

from __future__ import annotations

import math
from typing import Any

from .._numbers import minus, sig, slashed
from .._prose import and_list, measured_on
from .tables import ESTIMATORS, unit

_ORDINAL = {1: "first", 2: "second", 3: "third", 4: "fourth", 5: "fifth"}
"""The noise draws' ordinals, in words."""


def conditioning(s: dict[str, Any]) -> str:
    """The exciting motion's condition number against the harmonic case's, and the worst error/σ."""
    cn = s["condition_number"]
    worst = max(abs(p["error_over_sigma"]) for p in s["base_parameters"])
    return (f"Condition number of the exciting motion {cn['excitation']:.3g}, of the paper's harmonic case "
            f"{cn['harmonic']:.3g}; every identified value within {worst:.2g} σ of the true one.\n")


def rank(s: dict[str, Any]) -> str:
    kept, dropped = s["rank_gap"]
    return (f"The last kept |R_kk|/|R_11| is {sig(kept)} and the first dropped one {sig(dropped, 1)}: rank "
            f"**{s['rank']}** of {s['standard_parameters']}.\n")


def engine_check(s: dict[str, Any]) -> str:
    e = s["engine_check"]
    same = "the same combinations" if e["same_combinations"] else "other combinations"
    values = ("the same base values" if e["max_base_value_difference"] == 0
              else f"base values within {sig(e['max_base_value_difference'])}")
    return (f"The projected tree regressor gives rank {e['rank']}, {same}, {values}, and columns equal to the paper "
            "model's to "
            f"{sig(e['max_column_difference_relative'])} (relative, on {e['states']} other random states).\n")


def timing(s: dict[str, Any]) -> str:
    t = s["timing_s"]
    return (f"In the run of the tables below `icaro identify` took {sig(t['total'])} s inside the command "
            f"({sig(t['excitation'])} s of it optimising the excitation) {measured_on(s.get('machine'))}.\n")


def crosses_bound(s: dict[str, Any]) -> str:
    c, b = s["crosses"], s["crosses"]["mass_bound"]
    changed = c["changed"]
    if len(changed) == 1:
        (name, d), = changed.items()
        what = (f"changes one base parameter only, {name}, by {sig(d / b['reference_mass_kg'])} m_cross "
                f"({sig(d, 3)} kg for the reference set's {sig(b['reference_mass_kg'], 3)} kg crosses, "
                f"{sig(100 * c['relative'][name])} %)")
    else:
        what = "changes " + and_list([f"{n} by {sig(d, 3)}" for n, d in changed.items()])
    rest = (f"; the other {len(c['unchanged'])} do not depend on the crosses at all" if c["unchanged"] else "")
    return (f"**The paper's simplification.** Neglecting the U-joint crosses {what}{rest}. On the paper's "
            f"{b['case']} case, the paper's model (crosses neglected) stays within {sig(100 * b['gate'])} % (eq. 48) of "
            f"the robot with crosses up to **{sig(b['mass_kg'], 3)} kg per cross** (bisection on the cross mass through "
            f"the regressor; the engine gives {100 * b['eq48_at_bound_engine']:.4f} % at that mass). The reference "
            f"set's {sig(b['reference_mass_kg'], 3)} kg crosses give {sig(100 * b['eq48_at_reference_mass'])} %.\n")


def estimators_note(s: dict[str, Any]) -> str:
    """Under the estimators' table: realisability, pc_wls against wls, the worst error/σ."""
    est = s["estimators"]
    real = [n for n in ESTIMATORS if est[n]["all_bodies_realisable"]]
    shift = max(max(est[n]["eigenvalue_shift"].values()) for n in ESTIMATORS)
    tol = est["pc_wls"]["realisable_tolerance"]
    worst = [max(abs(z) for z in est[n]["error_over_sigma"]) for n in ESTIMATORS]
    if len(real) == len(ESTIMATORS):
        head = (f"Every body is realisable for all three (the least eigenvalue shift a body's J needs is at most "
                f"{sig(shift)} against the tolerance {sig(tol)}, SI), so the consistent estimate's constraints are "
                "inactive")
    else:
        head = f"Realisable: {and_list(real) if real else 'none'}; the consistent estimate's constraints are active"
    sigmas = [b["sigma"] for b in est["wls"]["base_parameters"]]
    gap = max(abs(a["value"] - b["value"]) / sg for a, b, sg in
              zip(est["pc_wls"]["base_parameters"], est["wls"]["base_parameters"], sigmas))
    head += ("; it equals `wls` to the solver's accuracy (within 1e-6 σ)" if gap < 1e-6 else
             f"; it differs from `wls` by up to {sig(gap)} σ")
    same = len({f"{w:.3g}" for w in worst}) == 1
    tail = (f"the largest |value − true|/σ is {worst[0]:.3g} for each" if same else
            "the largest |value − true|/σ is " + ", ".join(f"{w:.3g} ({n})" for w, n in zip(worst, ESTIMATORS)))
    return head + "; " + tail + ".\n"


def solvers(s: dict[str, Any]) -> str:
    sv = s["repair"].get("solvers", {})
    est = s["estimators"]
    text = ""
    if sv:
        cl, scs = sv["clarabel"], sv["scs"]
        text = (f"The solver is **{s['solver']['name'].capitalize()}** (interior point; SCS, first-order, is installed "
                f"too): on the active-constraint programme of the repair below it took "
                f"{sig(1e3 * cl['pc_wls_solve_s'])} ms against SCS's {sig(1e3 * scs['pc_wls_solve_s'])} ms (capped at "
                f"{scs['options'].get('max_iters')} iterations, `study.SCS_MAX_ITERS`), and the two estimates agree to "
                f"{sig(s['repair']['clarabel_minus_scs_max_over_sigma'])} σ. ")
    text += ("Wall times of the three estimators " + measured_on(s.get("machine")) + ": "
             + ", ".join(f"{sig(1e3 * est[n]['solve_s'])} ms ({n})" for n in ESTIMATORS)
             + "; on a shared machine they measure its load as much as the estimators.\n")
    return text


def repair(s: dict[str, Any]) -> str:
    r = s["repair"]
    n = len(r["draws_tried"])
    which = _ORDINAL.get(n, f"{n}th")
    head = (f"The true set lies {sig(r['true_margin_kg_m2'])} kg m² inside it; one period with "
            f"{sig(r['noise_force_N'])} N force noise: ")
    if not r.get("found"):
        return head + f"every one of the {n} noise draws tried gives a realisable least-squares estimate.\n"
    e = r["estimators"]
    bad = [m for m in ("ols", "wls") if not e[m]["all_bodies_realisable"]]
    bodies = sorted({b for m in bad for b, ok in e[m]["physically_consistent"].items() if not ok})
    lam = min(min(e[m]["min_eigenvalue"][b] for b in bodies) for m in bad)
    pc = e["pc_wls"]
    state = "is" if pc["all_bodies_realisable"] else "is not"
    bodies = [b.replace("link", "link ") if b[-1:].isdigit() else b for b in bodies]
    pc_lam = minus(sig(min(pc["min_eigenvalue"].values())))
    return (head + f"on the {which} noise draw tried, {and_list(bad)} {'is' if len(bad) == 1 else 'are'} not realisable "
            f"({and_list(bodies)}, its J's λ_min {minus(sig(lam))}), pc_wls {state} (λ_min {pc_lam}), "
            f"within {max(abs(z) for z in pc['error_over_sigma']):.3g} σ of the truth, and "
            + ("closer to it" if pc["weighted_distance_to_true"] <= e["wls"]["weighted_distance_to_true"] else
               "farther from it")
            + f" in the weighted norm, (β̂ − β)ᵀ F (β̂ − β) = {pc['weighted_distance_to_true']:.3g} against "
            f"{e['wls']['weighted_distance_to_true']:.4g} for wls (the projection onto a convex set that holds the "
            "truth never moves away from it; the tests hold this on every draw).\n")


def standard(s: dict[str, Any]) -> str:
    d = s["standard_parameters_determined"]
    res = s["estimators"]["pc_wls"]["standard_parameters"]["base_residual"]
    fit = "exactly" if res == 0 else f"to {sig(res)}"
    return ("**Standard parameters from the base ones** (`consistent.standard_from_base`): the standard set "
            "closest to the prior (min Σ_b ‖J_b − J_b,prior‖_F, SI) with K π = β exactly and every J_b ⪰ 0 "
            f"(closed-form least norm when its cones hold, else the programme); for the estimate above, K π = β {fit}. "
            f"The data determine {and_list(d['determined'])} alone; they fix only combinations (the table of base "
            f"parameters) of {and_list(d['in_combination'])} (the split comes from the prior and the constraints); "
            f"the other {len(d['prior_only'])} come from the prior alone.\n")


def validation_note(s: dict[str, Any]) -> str:
    """Under the validation table: the prediction against the noise, pc_wls against wls."""
    worst_gap, spread = 0.0, 0.0
    for v in s["validation"].values():
        for n in ESTIMATORS:
            worst_gap = max(worst_gap, max(abs(a - b) for a, b in zip(v[n]["rms_n"], v["noise_rms_n"])))
            spread = max(spread, max(abs(a - b) / b for a, b in zip(v[n]["rms_n"], v["wls"]["rms_n"])))
    no_worse = s["checks"]["pc_wls_validation_rms_no_worse_than_wls"]
    digits = int(math.floor(-math.log10(spread))) if spread > 0 else 15
    verdict = ("is no worse than wls on every motion (to 1e-6 relative)" if all(no_worse.values()) else
               "is worse than wls on " + and_list([m for m, ok in no_worse.items() if not ok]))
    return (f"The identified models predict to the noise (within {sig(worst_gap)} N RMS); pc_wls {verdict}. The three "
            f"estimators' RMS agree to {digits} digits here.\n")


def monte_carlo_timing(s: dict[str, Any]) -> str:
    mc = s["monte_carlo"]
    return (f"**Monte-Carlo** (`icaro.identification.monte_carlo`, `make identify-mc`: `icaro identify --trials "
            f"{mc['trials']}`): the same experiment, {mc['trials']} noise draws, weighted least squares; "
            f"{mc['trials']} trials in {sig(mc['wall_s'])} s wall on {mc['jobs']} processes {measured_on(s.get('machine'))} "
            "(`make identify` runs 4):\n")


def monte_carlo_note(s: dict[str, Any]) -> str:
    """Under the Monte-Carlo table: z², the bias, the spread, σ against the length."""
    mc = s["monte_carlo"]
    z2 = [p["mean_z2"] for p in mc["parameters"]]
    bias = max(abs(p["bias_over_sigma"]) for p in mc["parameters"])
    spread = max(abs(p["std"] / p["mean_sigma"] - 1) for p in mc["parameters"])
    text = (f"Mean z² lies in [{min(z2):.2f}, {max(z2):.2f}] (a calibrated σ gives 1 ± {math.sqrt(2 / mc['trials']):.2f} "
            f"at {mc['trials']} trials), every bias is below {sig(math.ceil(100 * bias) / 100)} σ, and the spread "
            f"matches the reported σ to {math.ceil(100 * spread):.0f} %.")
    ls = s.get("length_study", [])
    if len(ls) > 1:
        per = [r["periods"] for r in ls]
        a = [r["sigma"]["m_slider_R"] for r in ls]
        b = [r["sigma"][s["base_parameters"][-1]["name"]] for r in ls]
        last = s["base_parameters"][-1]["name"]
        text += (f" σ against the length (one experiment each, {and_list([str(p) for p in per])} periods): "
                 f"σ(m_slider_R) {', '.join(f'{x:#.3g}' for x in a)} {unit('m_slider_R')}, σ({last}) "
                 f"{', '.join(f'{x:#.3g}' for x in b)} {unit(last)}: ratios to one period "
                 f"{', '.join(f'{x / a[0]:.3f}' for x in a[1:])} against 1/√length "
                 f"{', '.join(f'{1 / math.sqrt(p / per[0]):.3f}' for p in per[1:])}.")
    return text + "\n"


def residual(s: dict[str, Any]) -> str:
    e = s["estimate"]
    held = [k for k, ok in e["consistency"].items() if ok]
    failed = [k for k, ok in e["consistency"].items() if not ok]
    text = (f"Measured (`make identify`): residual RMS {slashed(e['residual_rms_N'], 3)} N on the motors against the "
            f"force noise of {sig(s['noise']['force_N'])} N; ")
    text += ("both consistency conditions hold" if not failed else
             f"{and_list(held) or 'none'} hold{'s' if len(held) == 1 else ''}, {and_list(failed)} fail{'s' if len(failed) == 1 else ''}")
    return text + ":\n"


def robots_note(s: dict[str, Any]) -> str:
    """Under the robots' table (``make identify-robots``): the tree robots' rank against Pinocchio's plain regressor."""
    text = ""
    for r in sorted(s, key=lambda r: (s[r]["closure_rows"] == 0, r)):
        t = s[r].get("tree_check")
        if t:
            same = "equals" if t["same_rank"] else "differs from"
            text += (f"On {r}, a tree, the rank {same} that of Pinocchio's plain `computeJointTorqueRegressor` stacked "
                     f"over {t['states']} random states of the URDF's model ({t['rank']}; `summary.json`'s "
                     "`tree_check`). ")
    return text.strip()


__all__ = ["conditioning", "crosses_bound", "engine_check", "estimators_note", "monte_carlo_note", "monte_carlo_timing",
           "rank", "repair", "residual", "robots_note", "solvers", "standard", "timing", "validation_note"]
