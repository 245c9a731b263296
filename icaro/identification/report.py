"""Figures and reports of the identification study, report.html and report.pdf, from one list of
blocks (:mod:`icaro._document`), in the validation reports' style: the verdicts and the base
parameters (with their units) first, then the contents, the cross-check, the paper's
simplification, the robot along the exciting motion in 3D (the Pinocchio engine's frames), the
figures (interactive in the HTML), and the experiment's set-up last.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from .._document import write_document, Document, Heading, Para, Plot, Table, Verdicts, esc, typeset, verdict
from .._numbers import fmt, signed
from .._report import Figure  # matplotlib's, the Agg backend selected there
from ..validation.metrics import eq48_error
from .base import parameter_unit

CAPTIONS = {
    "forces": "One period of the exciting motion: measured motor forces (dots, every 20th sample), the plant's "
              "noise-free forces and the identified model's prediction from the estimated states.",
    "parameters": "Base parameters. Left: the identified value's error in units of its σ (the band: ±3σ). Right: "
                  "the identified values' and the reference set's errors relative to the true (plant) values, %, "
                  "on a log scale (a parameter whose true value is 0 is relative to its σ instead).",
    "cross_check": "Circle case (not used by the identification): the plant's forces, the reference set's model "
                   "and the identified model, with their eq. 48 errors in % (dotted: 1 %).",
    "excitation": "The exciting motion: slider positions and speeds over one period, with the workspace and "
                  "speed limits.",
}


def forces_figure(tr: dict[str, Any]) -> Figure:
    fig = Figure(figsize=(8.0, 5.6), layout="constrained")
    axes = fig.subplots(3, 1, sharex=True)
    t = tr["t"] - tr["t"][0]
    for i, ax in enumerate(axes):
        ax.plot(t[::20], tr["measured"][::20, i], ".", ms=2, color="0.6", label="measured")
        ax.plot(t, tr["plant"][:, i], color="k", lw=1.0, label="plant (noise-free)")
        ax.plot(t, tr["fit"][:, i], "--", color="tab:red", lw=1.0, label="identified model")
        ax.set_ylabel(f"τ{i + 1} (N)")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8, ncol=3)
    axes[-1].set_xlabel("time t (s)")
    fig.suptitle("Measured and predicted motor forces on the exciting motion")
    return fig


def parameters_figure(summary: dict[str, Any]) -> Figure:
    """Left: (identified − true)/σ per base parameter, the ±3σ band. Right: |error| relative to the
    true value, %, identified and reference set, log scale."""
    rows = summary["base_parameters"]
    fig = Figure(figsize=(8.0, 4.2), layout="constrained")
    ax, ax2 = fig.subplots(1, 2, width_ratios=(1, 1.2))
    x = np.arange(len(rows))
    z = np.array([r["error_over_sigma"] for r in rows])
    ax.axhspan(-3, 3, color="0.92")
    ax.axhline(0.0, color="k", lw=0.8)
    ax.plot(x, z, "o", color="tab:red", label="identified")
    top = max(3.5, float(np.max(np.abs(z))) * 1.15)
    ax.set_ylim(-top, top)
    ax.set_xticks(x, [r["name"] for r in rows], rotation=35, ha="right", fontsize=8)
    ax.set_ylabel("(identified − true) / σ")
    ax.grid(alpha=0.3, axis="y")
    true = np.array([r["true"] for r in rows])
    sig = np.array([r["sigma"] for r in rows])
    scale = np.where(np.abs(true) > 0, np.abs(true), sig)
    ident = np.abs(np.array([r["identified"] for r in rows]) - true) / scale * 100
    ref = np.abs(np.array([r["reference"] for r in rows]) - true) / scale * 100
    w = 0.38
    ax2.bar(x - w / 2, np.maximum(ident, 1e-6), w, color="tab:red", label="identified")
    ax2.bar(x + w / 2, np.maximum(ref, 1e-6), w, color="tab:blue", label="reference set (before)")
    ax2.set_yscale("log")
    ax2.set_xticks(x, [r["name"] for r in rows], rotation=35, ha="right", fontsize=8)
    ax2.set_ylabel("|error| (% of the true value)")
    ax2.grid(alpha=0.3, axis="y", which="major")
    ax2.legend(fontsize=8)
    fig.suptitle("Base parameters: identified and reference against the plant's", fontsize=11)
    return fig


def _cross_check_errors(tr: dict[str, Any]) -> dict[str, np.ndarray]:
    """eq. 48 in % of the reference set's model ("before") and of the identified one ("after")
    against the plant's forces on the circle case, per sample and axis, shape (N, 3)."""
    return {key: 100 * eq48_error(tr["plant"], tr[key]) for key in ("before", "after")}


def cross_check_figure(tr: dict[str, Any]) -> Figure:
    fig = Figure(figsize=(8.0, 5.8), layout="constrained")
    axes = fig.subplots(3, 2, sharex=True)
    t = tr["t"]
    eps = _cross_check_errors(tr)
    for i in range(3):
        ax = axes[i, 0]
        ax.plot(t, tr["plant"][:, i], "k", lw=1.2, label="plant")
        ax.plot(t, tr["before"][:, i], "--", color="tab:blue", lw=1, label="reference set")
        ax.plot(t, tr["after"][:, i], ":", color="tab:red", lw=1.2, label="identified")
        ax.set_ylabel(f"τ{i + 1} (N)")
        ax.grid(alpha=0.3)
        ax = axes[i, 1]
        for key, style, color in (("before", "--", "tab:blue"), ("after", ":", "tab:red")):
            ax.semilogy(t, eps[key][:, i] + 1e-10, style, color=color)
        ax.axhline(1.0, color="k", ls=":", lw=0.8)
        ax.set_ylabel(f"ε{i + 1} (eq. 48, %)")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    axes[-1, 0].set_xlabel("time t (s)")
    axes[-1, 1].set_xlabel("time t (s)")
    fig.suptitle("Cross-check on the circle case")
    return fig


def excitation_figure(tr: dict[str, Any], summary: dict[str, Any], params) -> Figure:
    fig = Figure(figsize=(8.0, 4.2), layout="constrained")
    ax1, ax2 = fig.subplots(1, 2)
    t = tr["t"] - tr["t"][0]
    q, v = tr["qa"], tr["qda"]
    lo, hi = params.workspace_bounds
    for i in range(3):
        ax1.plot(t, q[:, i] - params.c, label=f"p{i + 1} = q{i + 1} - c")
        ax2.plot(t, v[:, i], label=f"q̇{i + 1}")
    for y in np.unique(np.concatenate([lo, hi])):  # the cube's faces on every axis
        ax1.axhline(y, color="k", ls=":", lw=0.8)
    for y in (-params.max_speed, params.max_speed):
        ax2.axhline(y, color="k", ls=":", lw=0.8)
    ax1.set_ylabel("platform position (m)")
    ax2.set_ylabel("slider speed (m/s)")
    for ax in (ax1, ax2):
        ax.set_xlabel("time t (s)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    e = summary["excitation"]
    fig.suptitle(f"Exciting motion: Fourier series, period {e['period_s']:g} s, {e['harmonics']} harmonics; "
                 f"cond = {summary['condition_number']['excitation']:.3g}")
    return fig


def unit(name: str) -> str:
    """The SI unit of a base or standard parameter from its name, typeset (kg m² for an inertia):
    :func:`.base.parameter_unit`, the rule summary.json's units come from."""
    return parameter_unit(name).replace("^2", "²")


def _load(average: float | None) -> str:
    """The load average a run started at, for a sentence (where the platform has none: so said)."""
    return "load average not known" if average is None or average != average else f"load average {average:.2f}"


def parameter_rows(summary: dict[str, Any]) -> list[list[str]]:
    """The base-parameter table (markup): name, unit, combination, true, identified ± σ, error/σ, reference."""
    rows = []
    for r in summary["base_parameters"]:
        rows.append([f"<b>{esc(r['name'])}</b>", unit(r["name"]), esc(r["combination"]), signed(r["true"]),
                     f"{signed(r['identified'])} ± {r['sigma']:.2g}", f"{r['error_over_sigma']:+.2f}".replace("-", "−"),
                     signed(r["reference"])])
    return rows


def _verdicts(s: dict[str, Any]) -> Verdicts:
    worst = max(abs(r["error_over_sigma"]) for r in s["base_parameters"])
    eng = s["engine_check"]
    after = {n: max(c["eq48_after"]) for n, c in s["cross_check"].items()}
    lines = [f"Every identified base parameter within {worst:.2g} σ of the true one: "
             f"{verdict(worst < 3, 'within 3 σ' if worst < 3 else 'beyond 3 σ')}",
             f"Rank {s['rank']} of {s['standard_parameters']}; Pinocchio's own regressor through the closure gives rank "
             f"{eng['rank']} and {'the same' if eng['same_combinations'] else '<b>other</b>'} combinations: "
             f"{verdict(bool(eng['rank'] == s['rank'] and eng['same_combinations']), 'agree' if eng['same_combinations'] and eng['rank'] == s['rank'] else 'disagree')}",
             "Cross-check on motions the identification never saw, eq. 48 after identification: "
             + ", ".join(f"{esc(n)} {100 * v:.2g} %" for n, v in after.items())
             + f": {verdict(all(v < 0.01 for v in after.values()), 'under 1 %' if all(v < 0.01 for v in after.values()) else 'over 1 %')}"]
    return Verdicts(lines)


def build_document(summary: dict[str, Any], arrays: dict[str, Any] | None, params: Any,
                   *, interactive_plots: bool = True) -> Document:
    """The report's blocks (module docstring); ``arrays`` None: the tables and sentences only."""
    s = summary
    doc = Document("I.Ca.Ro. identification: the paper's model as regressor, the Pinocchio engine as the robot",
                   subtitle=f"icaro identify; the run took {s['timing_s']['total']:.1f} s")
    doc.add(_verdicts(s),
            Table(["base parameter", "unit", "combination", "true", "identified ± σ", "(identified − true) / σ",
                   "reference set"], parameter_rows(s), align_left=(2,), col_widths=(13, 6, 30, 10, 17, 10, 10),
                  caption="The base parameters, in SI units; true: the plant's (the robot stand-in's) values; "
                          "reference set: the values of the parameter set before identification."))
    cr, mb, eng, ex = s["crosses"], s["crosses"]["mass_bound"], s["engine_check"], s["excited_by"]
    doc.add(Heading("Cross-check on the circle cases", 1, anchor="cross-check"),
            Para("eq. 48 against the plant, max over time per axis, of the reference set's model (before), of the "
                 "identified model (after) and of the paper's model, which neglects the crosses, on motions the "
                 "identification did not use."),
            Table(["case", "before: reference set (%)", "after: identified (%)", "paper's model, no crosses (%)"],
                  [[esc(name)] + [" / ".join(f"{100 * x:.3g}" for x in c[k]) for k in
                                  ("eq48_before", "eq48_after", "eq48_paper_no_crosses")]
                   for name, c in s["cross_check"].items()],
                  cell_class=lambda r, k: ("pass" if max(list(s["cross_check"].values())[r]["eq48_after"]) < 0.01
                                           else "fail") if k == 2 else None))
    changed = "; ".join(f"{esc(k)} by {v:+.4g} {unit(k)} ({100 * cr['relative'][k]:+.3g} %)".replace("-", "−")
                        for k, v in cr["changed"].items()) or "nothing"
    doc.add(Heading("The paper's simplification (the U-joint crosses neglected)", 1, anchor="crosses"),
            Para(f"Neglecting the crosses changes {changed}; it leaves {esc(', '.join(cr['unchanged']))} as they are."),
            Para(f"The paper's ε &lt; 1 % on its harmonic case holds up to crosses of {mb['mass_kg']:.4g} kg each "
                 f"(bisection on the cross mass; the engine gives eq. 48 = {100 * mb['eq48_at_bound_engine']:.4f} % "
                 f"there); the reference set's {mb['reference_mass_kg']:g} kg crosses give "
                 f"{100 * mb['eq48_at_reference_mass']:.3g} %."))
    doc.add(Heading("Base parameters: how they were found", 1, anchor="base"),
            Para(f"Rank {s['rank']} of {s['standard_parameters']} standard parameters: pivoted QR on the column-normalised "
                 f"stacked regressor, tolerance {s['rank_tolerance']:g}; the last kept |R<sub>kk</sub>|/|R<sub>11</sub>| "
                 f"is {s['rank_gap'][0]:.3g}, the first dropped {s['rank_gap'][1]:.2g}."),
            Para(f"The independent count: Pinocchio's joint-torque regressor projected through the closure gives rank "
                 f"{eng['rank']}, {'the same' if eng['same_combinations'] else 'other'} combinations, base values that "
                 f"differ by at most {eng['max_base_value_difference']:.3g}, and columns equal to the paper model's "
                 f"to {eng['max_column_difference_relative']:.2g} (relative)."),
            Para(f"Gravity excites {esc(', '.join(ex['gravity']))}; velocity {esc(', '.join(ex['velocity']))}; "
                 f"acceleration {esc(', '.join(ex['acceleration']))}."))
    if arrays is not None:
        tr = arrays["traces"]
        doc.add(Heading("Figures", 1, anchor="figures"))
        ex_tr = tr["excitation"]
        stick = _robot(params, ex_tr) if interactive_plots else None
        if stick is not None:
            from .._viewer import robot_view_figure, robot_view_html

            t, pts, segs = stick
            doc.add(Heading("The robot along the exciting motion", 2),
                    Plot(robot_view_figure(t, pts, segs, path=pts.get("platform"), title="The robot (Pinocchio's "
                                           "frames) along one period of the exciting motion", size=(6.4, 5.4)),
                         "The robot at four instants (light to dark) and the platform's path over one period of the "
                         "exciting motion, in frame {0}, from the Pinocchio engine's frames. In the HTML: drag to "
                         "rotate, play or scrub the time.",
                         html=robot_view_html(t, pts, segs, path=pts.get("platform"),
                                              title="the robot along the exciting motion (drag to rotate)"),
                         png_name="robot"))
        html = _interactive(tr) if interactive_plots else {}
        for key, title, fig in (("parameters", "Base parameters", parameters_figure(s)),
                                ("forces", "Measured and predicted forces", forces_figure(ex_tr)),
                                ("cross_check", "Cross-check on the circle case", cross_check_figure(tr["circle"])),
                                ("excitation", "The exciting motion", excitation_figure(ex_tr, s, params))):
            doc.add(Heading(title, 2), Plot(fig, esc(CAPTIONS[key]), html=html.get(key), png_name=key))
    for head, prose, header, rows in new_sections(s):  # issue 18: estimators, consistency, validation, Monte-Carlo
        doc.add(Heading(esc(head), 1), *[Para(esc(x)) for x in prose],
                Table.of_text(header, rows))
    if arrays is not None and "validation_traces" in arrays:
        doc.add(Heading("Validation and Monte-Carlo figures", 2),
                Plot(validation_figure(arrays["validation_traces"]["excitation_2"]), esc(NEW_CAPTIONS["validation"]),
                     png_name="validation"),
                Plot(monte_carlo_figure(s, arrays["monte_carlo_runs"], arrays["beta_true"]),
                     esc(NEW_CAPTIONS["monte_carlo"]), png_name="monte_carlo"))
    cons = "; ".join(f"{esc(k)}: {'holds' if v else '<b>fails</b>'}" for k, v in s["estimate"]["consistency"].items())
    e = s["excitation"]
    doc.add(Heading("The experiment", 1, anchor="experiment"),
            Para(f"Plant: {typeset(s['plant_params'])}. Model: <code>{esc(s['model_params'])}</code>."),
            Para(f"Excitation: a Fourier series per slider, period {e['period_s']:g} s, {e['harmonics']} harmonics, "
                 f"{e['periods_recorded']} periods recorded at {e['sample_rate_hz']:g} Hz; condition number of the base "
                 f"regressor {s['condition_number']['excitation']:.3g} (the paper's harmonic case: "
                 f"{s['condition_number']['harmonic']:.3g})."),
            Para(f"Noise: {s['noise']['force_N']:g} N on the forces, {1e6 * s['noise']['position_m']:g} µm on the "
                 f"positions; velocities and accelerations by a {esc(s['filter']['kind'])} filter, "
                 f"{s['filter']['window_samples']} samples, order {s['filter']['order']}; residual RMS "
                 + " / ".join(f"{x:.3g}" for x in s["estimate"]["residual_rms_N"]) + " N per motor."),
            Para(f"Physical consistency: {esc(s['estimate']['enforced'])}; {cons}."))
    return doc


def _robot(params: Any, ex_tr: dict[str, Any]):
    """(t, points, segments) along one period of the exciting motion, from Pinocchio's frames
    (:func:`icaro.validation.figures.stick_figure_along`), or None where the robot cannot be assembled."""
    from ..errors import IcaroError
    from ..validation.figures import stick_figure_along

    try:
        return stick_figure_along(params, ex_tr["t"] - ex_tr["t"][0], ex_tr["qa"])
    except IcaroError:
        return None


def _interactive(tr: dict[str, Any]) -> dict[str, str]:
    from .._plotly import stacked_html

    ex = tr["excitation"]
    t = ex["t"] - ex["t"][0]
    out = {"forces": stacked_html(t, [{"measured": ex["measured"][:, i], "plant (noise-free)": ex["plant"][:, i],
                                       "identified model": ex["fit"][:, i]} for i in range(3)],
                                  title="Measured and predicted motor forces, one period", xlabel="time t (s)",
                                  ylabels=[f"τ<sub>{i + 1}</sub> (N)" for i in range(3)],
                                  color={"measured": "#aaaaaa", "plant (noise-free)": "#000000",
                                         "identified model": "#d62728"}, dash={"identified model": "dash"})}
    c = tr["circle"]
    eps = _cross_check_errors(c)
    rows = []
    for i in range(3):
        rows.append({"plant": c["plant"][:, i], "reference set": c["before"][:, i], "identified": c["after"][:, i]})
        rows.append({"reference set": eps["before"][:, i], "identified": eps["after"][:, i]})
    labels = []
    for i in range(3):
        labels += [f"τ<sub>{i + 1}</sub> (N)", f"ε<sub>{i + 1}</sub> (%)"]
    out["cross_check"] = stacked_html(c["t"], rows, title="Cross-check on the circle case", xlabel="time t (s)",
                                      ylabels=labels, columns=2, log_y=[False, True] * 3, hlines=[],
                                      color={"plant": "#000000", "reference set": "#1f77b4", "identified": "#d62728"})
    return out


def write_reports(folder: str | Path, summary: dict[str, Any], arrays: dict[str, Any], params) -> None:
    """Write ``figures/*.png``, ``report.pdf`` and ``report.html`` into ``folder``."""
    write_document(build_document(summary, arrays, params), folder)


__all__ = ["build_document", "parameter_rows", "unit", "write_reports"]


# --- The estimators, physical consistency, validation and Monte-Carlo (issue 18) ------------------

NEW_CAPTIONS = {
    "validation": "Second exciting motion (not used by the identification): measured motor forces (dots, every "
                  "20th sample) and the forces predicted from the estimated states by the prior model and the "
                  "identified ones (top three); prediction error of each (bottom three).",
    "monte_carlo": "Monte-Carlo: z = (identified - true) / reported sigma of the weighted least squares over the "
                   "trials, every base parameter (left: per parameter; right: pooled, against the standard normal "
                   "density); right: sigma of every base parameter against the experiment's length, relative to the shortest, "
                   "with the 1/sqrt(length) of white noise.",
}


def estimator_table(summary: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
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


def consistency_table(summary: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    """Per body and estimator: λ_min of the pseudo-inertia J of the closest-to-prior standard set
    and whether the body is realisable."""
    est = summary["estimators"]
    header = ["body"] + sum(([f"{n} λmin(J) (SI)", f"{n} shift (SI)", f"{n} realisable"] for n in est), [])
    bodies = list(next(iter(est.values()))["physically_consistent"])
    rows = [[b] + sum(([f"{e['min_eigenvalue'][b]:.3g}", f"{e['eigenvalue_shift'][b]:.2g}",
                        "yes" if e["physically_consistent"][b] else "NO"] for e in est.values()), [])
            for b in bodies]
    return header, rows


def standard_table(summary: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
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


def repair_table(summary: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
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


def validation_table(summary: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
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


def monte_carlo_table(summary: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    """Per base parameter (wls): bias, spread, mean reported σ, mean z², share within 3σ."""
    header = ["base parameter", "unit", "bias", "std", "mean σ", "std / mean σ", "bias / mean σ", "mean z²",
              "within 3σ (%)"]
    rows = [[r["name"], unit(r["name"]), f"{r['bias']:.2g}", f"{r['std']:.3g}", f"{r['mean_sigma']:.3g}",
             f"{r['std'] / r['mean_sigma']:.3g}", f"{r['bias_over_sigma']:.2f}", f"{r['mean_z2']:.3f}",
             f"{100 * r['within_3sigma']:.0f}"] for r in summary["monte_carlo"]["parameters"]]
    return header, rows


def length_table(summary: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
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


def new_sections(summary: dict[str, Any]) -> list[tuple[str, list[str], list[str], list[list[str]]]]:
    """(heading, prose, table header, table rows) of the estimator, consistency, validation and
    Monte-Carlo sections."""
    s = summary
    if "estimators" not in s:
        return []
    det = s["standard_parameters_determined"]
    sc = s["solver"]["comparison"]
    mc = s["monte_carlo"]
    ck = s["checks"]
    rp = s["repair"]
    solver = ("; ".join(f"{k} {v['options'] or '(defaults)'}: {1e3 * v['pc_wls_solve_s']:.3g} ms, status {v['status']}, smallest λmin(J) "
                        f"{v['min_eigenvalue_of_estimate']:.2g}, χ² increase {v['chi2_increase']:.4g}"
                        for k, v in sc.items()))
    if "clarabel_minus_scs_max_over_sigma" in rp:
        solver += f"; the two estimates differ by up to {rp['clarabel_minus_scs_max_over_sigma']:.2g} σ"
    return [
        ("Estimators side by side (same experiment)", [
            "ols: ordinary least squares (pooled σ); wls: weighted least squares (σ̂ per motor); pc_wls: the weighted "
            "residual minimised over the standard parameters with every body's pseudo-inertia ≥ 0 (semi-definite) (cvxpy, "
            f"{s['solver']['name']}); its σ is the weighted fit's. %σ = 100 σ/|value|.",
            f"solvers compared on the repair demonstration's consistent estimate (a constraint active): {solver}.",
        ], *estimator_table(s)),
        ("Physical consistency per body", [
            "For each estimate, the standard parameters closest to the prior (min Σ‖J_b − J_b,prior‖_F) that reproduce "
            "its base parameters exactly, with J_b ≥ 0 (semi-definite) where the base parameters allow it; shift = the least "
            "eigenvalue shift t_b (J_b + t_b·1 ≥ 0 (semi-definite)) a non-realisable estimate needs; realisable when the shift is "
            f"≤ {s['estimators']['wls']['realisable_tolerance']:.2g} (SI: kg, kg m, kg m²).",
        ], *consistency_table(s)),
        ("Standard parameters from the base ones", [
            f"determined by the data alone: {', '.join(det['determined']) or 'none'}; in a combination (the data fix "
            f"the sum, the prior and the constraints the split): {', '.join(det['in_combination']) or 'none'}; the "
            f"other {len(det['prior_only'])} come from the prior alone (they never move the motors).",
            f"pc_wls standard set: base residual {s['estimators']['pc_wls']['standard_parameters']['base_residual']:.2g}.",
        ], *standard_table(s)),
        ("What the consistent estimator repairs: a plant at the edge of physical consistency", [
            f"plant: point-mass links placed so that the true base parameters lie just inside the realisable set "
            f"(experiment.boundary_plant); one period, {rp['noise_force_N']:g} N force noise; noise draws tried "
            f"{rp['draws_tried']}, least squares not realisable on the last: {rp['found']}. Distance to the truth "
            "in the weighted norm (β̂ − β)ᵀF(β̂ − β), F the information matrix.",
        ], *repair_table(s)),
        ("Validation on motions never used for fitting", [
            "Each motion run on the plant and measured like the experiment (same noise and filter); every model predicts "
            "the measured forces from the estimated states. RMS and max of measured − predicted per motor; eq. 48 on the "
            "exact states against the plant's noise-free forces (max over time and axes). prior = the model's "
            "parameter set (before).",
            "pc_wls no worse than wls (RMS, 1e-6 relative): " +
            ", ".join(f"{m} {v}" for m, v in ck["pc_wls_validation_rms_no_worse_than_wls"].items()) + ".",
        ], *validation_table(s)),
        (f"Monte-Carlo ({mc['trials']} noise draws of the same experiment, wls)", [
            f"{mc['trials']} trials in {mc['wall_s']:.1f} s wall on {mc['jobs']} processes ({mc['cpu_count']} cores, "
            f"shared: {_load(mc['load_average_1min_at_start'])} at the start). A calibrated σ gives mean z² "
            f"≈ 1 ± {mc['mean_z2_spread_if_calibrated']:.2f} and std ≈ mean σ.",
        ], *monte_carlo_table(s)),
        ("σ against the experiment's length (wls, one experiment each)", [
            "White noise: σ ∝ 1/√length, so σ·√periods stays constant (last row: its ratio to the first length)."],
         *length_table(s)),
    ]


def validation_figure(tr: dict[str, Any]) -> Figure:
    fig = Figure(figsize=(11, 8), layout="constrained")
    axes = fig.subplots(6, 1, sharex=True)
    t = tr["t"] - tr["t"][0]
    styles = {"prior": ("--", "tab:blue"), "wls": ("-", "tab:red"), "pc_wls": (":", "k"), "ols": ("-.", "tab:green")}
    for i in range(3):
        ax = axes[i]
        ax.plot(t[::20], tr["measured"][::20, i], ".", ms=2, color="0.6", label="measured")
        for key in ("prior", "ols", "wls", "pc_wls"):
            ls, c = styles[key]
            ax.plot(t, tr[key][:, i], ls, color=c, lw=0.9, label=key)
        ax.set_ylabel(f"τ{i + 1} (N)")
        ax.grid(alpha=0.3)
        ax = axes[3 + i]
        for key in ("prior", "wls", "pc_wls"):
            ls, c = styles[key]
            ax.plot(t, tr["measured"][:, i] - tr[key][:, i], ls, color=c, lw=0.5, label=key)
        ax.set_ylabel(f"error τ{i + 1} (N)")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=7, ncol=5)
    axes[3].legend(loc="upper right", fontsize=7, ncol=3)
    axes[-1].set_xlabel("t (s)")
    fig.suptitle("Validation: predicted against measured motor forces on a motion never used for fitting")
    return fig


def monte_carlo_figure(summary: dict[str, Any], runs: dict[str, Any], beta_true: np.ndarray) -> Figure:
    fig = Figure(figsize=(11, 4.5), layout="constrained")
    ax1, ax2, ax3 = fig.subplots(1, 3)
    names = [r["name"] for r in summary["base_parameters"]]
    k = list(summary["monte_carlo"]["estimators"]).index("wls")
    z = (runs["beta"][:, k] - beta_true) / runs["sigma"][:, k]
    for j in range(z.shape[1]):
        ax1.plot(np.full(z.shape[0], j) + np.linspace(-0.25, 0.25, z.shape[0]), z[:, j], ".", ms=3)
    ax1.axhline(3, color="k", ls=":", lw=0.8)
    ax1.axhline(-3, color="k", ls=":", lw=0.8)
    ax1.set_xticks(range(len(names)), names, rotation=30, fontsize=7)
    ax1.set_ylabel("z = (identified − true) / σ")
    ax1.grid(alpha=0.3)
    ax2.hist(z.ravel(), bins=min(30, max(5, z.size // 10)), density=True, color="0.7")
    x = np.linspace(-4, 4, 200)
    ax2.plot(x, np.exp(-x**2 / 2) / np.sqrt(2 * np.pi), "k", lw=1, label="N(0, 1)")
    ax2.set_xlabel("z (all base parameters)")
    ax2.set_ylabel("density (1/unit z)")
    ax2.legend(fontsize=8)
    ax2.grid(alpha=0.3)
    ls = summary["length_study"]
    d = np.array([r["duration_s"] for r in ls])
    for n in names:
        s = np.array([r["sigma"][n] for r in ls])
        ax3.loglog(d, s / s[0], "o-", ms=3, lw=0.8, label=n)
    ax3.loglog(d, np.sqrt(d[0] / d), "k--", lw=1.2, label="1/√length")
    ax3.set_xticks(d, [f"{x:g}" for x in d])
    ax3.minorticks_off()
    ax3.set_xlabel("experiment length (s)")
    ax3.set_ylabel("σ / σ at the shortest length")
    ax3.legend(fontsize=6)
    ax3.grid(alpha=0.3, which="both")
    fig.suptitle(f"Monte-Carlo over {summary['monte_carlo']['trials']} noise draws (wls), and σ against the length")
    return fig


__all__ += ["consistency_table", "estimator_table", "repair_table", "length_table", "monte_carlo_figure", "monte_carlo_table",
            "new_sections", "standard_table", "validation_figure", "validation_table"]
