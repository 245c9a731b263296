"""The identification study's tables, each built once from summary.json: ``summary -> (header,
rows)``, cells as plain text (the HTML/PDF report marks them up, ``tools/readme.py`` writes them as
Markdown). The numbers by :mod:`icaro._numbers`.

The report's tables (:mod:`.report`): :func:`parameters`, :func:`cross_check`, :func:`estimators`,
:func:`consistency`, :func:`standard`, :func:`repair`, :func:`validation`, :func:`monte_carlo`,
:func:`length`. The documents' compact ones (README.md, docs/identification.md):
:func:`parameters_compact`, :func:`cross_check_worst`, :func:`estimators_compact`,
:func:`validation_compact`, :func:`monte_carlo_compact`, and :func:`robots` (``icaro identify
--robot`` on each robot of ``make identify-robots``).
"""

from __future__ import annotations

import math
from typing import Any

from .._numbers import fmt, minus, sig, signed, slashed
from .base import parameter_unit

Table = tuple[list[str], list[list[str]]]

ESTIMATORS = ("ols", "wls", "pc_wls")
"""The estimators of the documents' tables, in their order."""


def unit(name: str) -> str:
    """The SI unit of a base or standard parameter from its name, typeset (kg m² for an inertia):
    :func:`.base.parameter_unit`, the rule summary.json's units come from."""
    return parameter_unit(name).replace("^2", "²")


# -- the report's ---------------------------------------------------------------------------------


def parameters(summary: dict[str, Any]) -> Table:
    """The base parameters: name, unit, combination, true, identified ± σ, error/σ, reference."""
    header = ["base parameter", "unit", "combination", "true", "identified ± σ", "(identified − true) / σ",
              "reference set"]
    rows = [[r["name"], unit(r["name"]), r["combination"], signed(r["true"]),
             f"{signed(r['identified'])} ± {r['sigma']:.2g}", signed(r["error_over_sigma"], "+.2f"),
             signed(r["reference"])] for r in summary["base_parameters"]]
    return header, rows


def cross_check(summary: dict[str, Any]) -> Table:
    """eq. 48 per axis (%) before and after the identification and of the paper's model, per case."""
    header = ["case", "before: reference set (%)", "after: identified (%)", "paper's model, no crosses (%)"]
    rows = [[name] + [" / ".join(f"{100 * x:.3g}" for x in c[k]) for k in
                      ("eq48_before", "eq48_after", "eq48_paper_no_crosses")]
            for name, c in summary["cross_check"].items()]
    return header, rows


def estimators(summary: dict[str, Any]) -> Table:
    """Base parameters ± σ and %σ per estimator, with the true value."""
    est = summary["estimators"]
    header = ["base parameter", "unit", "true"]
    for name in est:
        header += [f"{name} value", f"{name} σ", f"{name} %σ"]
    rows = []
    for k, r in enumerate(summary["base_parameters"]):
        row = [r["name"], unit(r["name"]), fmt(r["true"], ".6g")]
        for e in est.values():
            b = e["base_parameters"][k]
            row += [fmt(b["value"], ".6g"), f"{b['sigma']:.2g}", f"{100 * b['rel_sigma']:.3g}"]
        rows.append(row)
    rows.append(["max |value − true|/σ", "1", ""] + sum(
        ([f"{max(abs(z) for z in e['error_over_sigma']):.2f}", "", ""] for e in est.values()), []))
    rows.append(["solver time", "ms", ""] + sum(([f"{1e3 * e['solve_s']:.3g}", "", ""] for e in est.values()), []))
    return header, rows


def consistency(summary: dict[str, Any]) -> Table:
    """Per body and estimator: λ_min of the pseudo-inertia J of the closest-to-prior standard set
    and whether the body is realisable."""
    est = summary["estimators"]
    header = ["body"] + sum(([f"{n} λmin(J) (SI)", f"{n} shift (SI)", f"{n} realisable"] for n in est), [])
    bodies = list(next(iter(est.values()))["physically_consistent"])
    rows = [[b] + sum(([f"{e['min_eigenvalue'][b]:.3g}", f"{e['eigenvalue_shift'][b]:.2g}",
                        "yes" if e["physically_consistent"][b] else "NO"] for e in est.values()), [])
            for b in bodies]
    return header, rows


def standard(summary: dict[str, Any]) -> Table:
    """The standard parameters the data reach (alone or in a combination): prior, true, and the
    consistent estimate's closest-to-prior standard set."""
    det = summary["standard_parameters_determined"]
    vals = summary["estimators"]["pc_wls"]["standard_parameters"]["values"]
    prior = summary["standard_parameters_prior"]
    true = summary["standard_parameters_true"]
    header = ["standard parameter", "unit", "determined by", "prior", "true (plant)", "pc_wls standard set"]
    rows = []
    for kind, label in (("determined", "data alone"), ("in_combination", "data (a sum) + prior (the split)")):
        for n in det[kind]:
            rows.append([n, unit(n), label, fmt(prior[n], ".6g"), fmt(true[n], ".6g"), fmt(vals[n], ".6g")])
    return header, rows


def repair(summary: dict[str, Any]) -> Table:
    """The repair demonstration per estimator: realisable bodies, λ_min, distance to the truth."""
    rp = summary["repair"]
    header = ["estimator", "realisable", "not realisable", "smallest λmin(J) (SI)", "max |value − true|/σ",
              "(β̂−β)ᵀF(β̂−β) (1)", "χ² increase (1)"]
    if not rp.get("found"):
        return header, []
    rows = [[name, "all" if e["all_bodies_realisable"] else "no",
             ", ".join(b for b, ok in e["physically_consistent"].items() if not ok) or "-",
             f"{min(e['min_eigenvalue'].values()):.2g}", f"{max(abs(z) for z in e['error_over_sigma']):.2f}",
             f"{e['weighted_distance_to_true']:.4g}", f"{e['chi2_increase']:.4g}"]
            for name, e in rp["estimators"].items()]
    return header, rows


def validation(summary: dict[str, Any]) -> Table:
    """Per validation motion and model: RMS and max of the prediction error per motor (N), eq. 48 (%)."""
    header = ["motion", "model", "RMS τ1 (N)", "RMS τ2 (N)", "RMS τ3 (N)", "max τ1 (N)", "max τ2 (N)", "max τ3 (N)",
              "eq. 48 max (%)"]
    rows = []
    for motion, v in summary["validation"].items():
        for model in ["prior"] + list(summary["estimators"]):
            m = v[model]
            rows.append([motion, model] + [f"{x:.4g}" for x in m["rms_n"]] + [f"{x:.4g}" for x in m["max_n"]]
                        + [fmt(100 * max(m["eq48_max"]))])
        rows.append([motion, "noise drawn"] + [f"{x:.4g}" for x in v["noise_rms_n"]] + ["", "", "", ""])
    return header, rows


def monte_carlo(summary: dict[str, Any]) -> Table:
    """Per base parameter (wls): bias, spread, mean reported σ, mean z², share within 3σ."""
    header = ["base parameter", "unit", "bias", "std", "mean σ", "std / mean σ", "bias / mean σ", "mean z²",
              "within 3σ (%)"]
    rows = [[r["name"], unit(r["name"]), f"{r['bias']:.2g}", f"{r['std']:.3g}", f"{r['mean_sigma']:.3g}",
             f"{r['std'] / r['mean_sigma']:.3g}", f"{r['bias_over_sigma']:.2f}", f"{r['mean_z2']:.3f}",
             f"{100 * r['within_3sigma']:.0f}"] for r in summary["monte_carlo"]["parameters"]]
    return header, rows


def length(summary: dict[str, Any]) -> Table:
    """σ (wls) per base parameter for each experiment length."""
    names = [r["name"] for r in summary["base_parameters"]]
    header = ["periods", "duration (s)"] + [f"σ {n} ({unit(n)})" for n in names]
    rows = [[str(r["periods"]), f"{r['duration_s']:g}"] + [f"{r['sigma'][n]:.3g}" for n in names]
            for r in summary["length_study"]]
    first = summary["length_study"][0]
    rows.append(["σ·√periods / first", ""] + [
        " ".join(f"{r['sigma_times_sqrt_periods'][n] / first['sigma_times_sqrt_periods'][n]:.2f}"
                 for r in summary["length_study"]) for n in names])
    return header, rows


# -- the documents' -------------------------------------------------------------------------------


def parameters_compact(summary: dict[str, Any]) -> Table:
    """The base parameters: true, identified ± σ (to the digits σ leaves), the reference set's."""
    rows = []
    for p in summary["base_parameters"]:
        n = p["name"]
        decimals = max(0, 1 - math.floor(math.log10(p["sigma"]))) if p["sigma"] > 0 else 6
        identified = minus(f"{p['identified']:.{decimals}f}")
        rows.append([f"{n} ({unit(n)})", minus(f"{p['true']:.6g}"), f"{identified} ± {p['sigma']:.2g}",
                     minus(f"{p['reference']:.6g}")])
    return ["base parameter", "true", "identified ± σ", "reference set"], rows


def cross_check_worst(summary: dict[str, Any]) -> Table:
    """eq. 48 on the worst axis (%) before and after the identification and of the paper's model."""
    rows = [[case, f"{100 * max(c['eq48_before']):.3g} %", f"{100 * max(c['eq48_after']):.2g} %",
             f"{100 * max(c['eq48_paper_no_crosses']):.3g} %"] for case, c in summary["cross_check"].items()]
    return ["case", "reference set (before)", "identified (after)", "paper's model, no crosses"], rows


def estimators_compact(summary: dict[str, Any]) -> Table:
    """Per base parameter, the true value and each estimator's value ± σ (%σ)."""
    est = summary["estimators"]
    rows = []
    for k, p in enumerate(summary["base_parameters"]):
        cells = []
        for n in ESTIMATORS:
            b = est[n]["base_parameters"][k]
            value = minus(f"{b['value']:.6g}")
            cells.append(f"{value} ± {b['sigma']:.2g} ({sig(100 * b['rel_sigma'])} %)")
        rows.append([f"{p['name']} ({unit(p['name'])})", minus(f"{p['true']:.6g}")] + cells)
    return ["base parameter", "true"] + [f"{n} ± σ (%σ)" for n in ESTIMATORS], rows


def validation_compact(summary: dict[str, Any]) -> Table:
    """Per validation motion: the prior's prediction errors, the estimators' (those that print alike
    in one row), the noise drawn."""
    rows = []
    for motion, v in summary["validation"].items():
        p = v["prior"]
        rows.append([motion, "prior (reference set)", slashed(p["rms_n"], 4), slashed(p["max_n"], 3),
                     f"{100 * max(p['eq48_max']):.3g}"])
        cells: dict[tuple[str, ...], list[str]] = {}
        for n in ESTIMATORS:
            key = (slashed(v[n]["rms_n"], 4), slashed(v[n]["max_n"], 3), f"{100 * max(v[n]['eq48_max']):.2g}")
            cells.setdefault(key, []).append(n)
        rows += [[motion, ", ".join(ns), *key] for key, ns in cells.items()]
        rows.append([motion, "the noise drawn", slashed(v["noise_rms_n"], 4), "", ""])
    return ["motion", "model", "RMS τ1 / τ2 / τ3 (N)", "max τ1 / τ2 / τ3 (N)", "eq. 48 max (%)"], rows


def monte_carlo_compact(summary: dict[str, Any]) -> Table:
    """Per base parameter (wls): bias, std, mean σ, mean z², share within 3σ."""
    rows = [[f"{p['name']} ({unit(p['name'])})", minus(f"{p['bias']:.2g}"), f"{p['std']:.3g}",
             f"{p['mean_sigma']:.3g}", f"{p['mean_z2']:.3f}", f"{100 * p['within_3sigma']:.0f} %"]
            for p in summary["monte_carlo"]["parameters"]]
    return ["base parameter", "bias", "std", "mean σ", "mean z²", "within 3σ"], rows


def robots(summaries: dict[str, dict[str, Any]]) -> Table:
    """``icaro identify --robot`` per robot (closed chains first): closure, motors, rank, the
    regressor's check, the estimators' worst error and realisability, the validation RMS."""
    header = ["robot", "closure rows (rank)", "motors", "rank of Y_c (of 10 nv)", "Y_c π vs closed inverse dynamics",
              "max |wls − true|/σ", "realisable (ols, wls, pc_wls)", "validation RMS, prior → pc_wls"]
    rows = []
    for r in sorted(summaries, key=lambda r: (summaries[r]["closure_rows"] == 0, r)):
        x = summaries[r]
        est = x["estimators"]
        tree = x["closure_rows"] == 0
        val = next(iter(x["validation"].values()))
        # the worst motor's RMS (N for a prismatic motor, N m for a revolute one: the robots here have revolute motors)
        rms = (f"{sig(max(val['prior']['rms']), 3)} → {sig(max(val['pc_wls']['rms']), 3)} N m "
               f"(noise {sig(x['noise']['force'], 3)})")
        rows.append([f"{r}{' (tree)' if tree else ''}", "0" if tree else f"{x['closure_rows']} ({x['closure_rank']})",
                     str(len(x["motors"])), f"{x['rank']} of {x['standard_parameters']}",
                     sig(x["regressor_check_relative"]), f"{max(abs(z) for z in est['wls']['error_over_sigma']):.3g}",
                     ", ".join("yes" if est[n]["all_bodies_realisable"] else "no" for n in ESTIMATORS), rms])
    return header, rows


__all__ = ["ESTIMATORS", "consistency", "cross_check", "cross_check_worst", "estimators", "estimators_compact",
           "length", "monte_carlo", "monte_carlo_compact", "parameters", "parameters_compact", "repair", "robots",
           "standard", "unit", "validation", "validation_compact"]
