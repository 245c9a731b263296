"""Figures and reports of the identification study: report.html (self-contained, base64 PNGs) and
report.pdf (a summary page, the tables as text, then the figures), in the validation reports' style.
"""

from __future__ import annotations

import html
from pathlib import Path
from typing import Any

import numpy as np

from .._report import html_page, html_table, img_figure, png_bytes, text_page, text_table

from matplotlib.backends.backend_pdf import PdfPages  # noqa: E402  (after _report selected Agg)
from matplotlib.figure import Figure  # noqa: E402

CAPTIONS = {
    "forces": "One period of the exciting motion: measured motor forces (dots, every 20th sample), the plant's "
              "noise-free forces and the identified model's prediction from the estimated states.",
    "parameters": "Base parameters: error of the identified values and of the reference set's, relative to the "
                  "true (plant) values; error bars are 3 sigma.",
    "cross_check": "Circle case (not used by the identification): the plant's forces, the reference set's model "
                   "and the identified model, with their eq. 48 errors.",
    "excitation": "The exciting motion: slider positions and speeds over one period, with the workspace and "
                  "speed limits.",
}


def forces_figure(tr: dict[str, Any]) -> Figure:
    fig = Figure(figsize=(11, 6.5), layout="constrained")
    axes = fig.subplots(3, 1, sharex=True)
    t = tr["t"] - tr["t"][0]
    for i, ax in enumerate(axes):
        ax.plot(t[::20], tr["measured"][::20, i], ".", ms=2, color="0.6", label="measured")
        ax.plot(t, tr["plant"][:, i], color="k", lw=1.0, label="plant (noise-free)")
        ax.plot(t, tr["fit"][:, i], "--", color="tab:red", lw=1.0, label="identified model")
        ax.set_ylabel(f"τ{i + 1} (N)")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8, ncol=3)
    axes[-1].set_xlabel("t (s)")
    fig.suptitle("Measured and predicted motor forces on the exciting motion")
    return fig


def parameters_figure(summary: dict[str, Any]) -> Figure:
    rows = summary["base_parameters"]
    fig = Figure(figsize=(11, 4.8), layout="constrained")
    ax = fig.subplots()
    x = np.arange(len(rows))
    true = np.array([r["true"] for r in rows])
    scale = np.where(np.abs(true) > 0, np.abs(true), 1.0)
    err = (np.array([r["identified"] for r in rows]) - true) / scale * 100
    bars = 3 * np.array([r["sigma"] for r in rows]) / scale * 100
    ref = (np.array([r["reference"] for r in rows]) - true) / scale * 100
    ax.errorbar(x - 0.1, err, yerr=bars, fmt="o", color="tab:red", capsize=4, label="identified ± 3σ")
    ax.plot(x + 0.1, ref, "s", color="tab:blue", label="reference set (before)")
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xticks(x, [r["name"] for r in rows], rotation=15)
    ax.set_ylabel("error, % of the true value")
    ax.set_yscale("symlog", linthresh=1.0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Base parameters: identified and reference against the plant's")
    return fig


def cross_check_figure(tr: dict[str, Any]) -> Figure:
    fig = Figure(figsize=(11, 7), layout="constrained")
    axes = fig.subplots(3, 2, sharex=True)
    t = tr["t"]
    scale = np.max(np.abs(tr["plant"]), axis=0)
    for i in range(3):
        ax = axes[i, 0]
        ax.plot(t, tr["plant"][:, i], "k", lw=1.2, label="plant")
        ax.plot(t, tr["before"][:, i], "--", color="tab:blue", lw=1, label="reference set")
        ax.plot(t, tr["after"][:, i], ":", color="tab:red", lw=1.2, label="identified")
        ax.set_ylabel(f"τ{i + 1} (N)")
        ax.grid(alpha=0.3)
        ax = axes[i, 1]
        for key, style, color in (("before", "--", "tab:blue"), ("after", ":", "tab:red")):
            ax.semilogy(t, np.abs(tr[key][:, i] - tr["plant"][:, i]) / scale[i] + 1e-12, style, color=color)
        ax.axhline(0.01, color="k", ls=":", lw=0.8)
        ax.set_ylabel(f"ε{i + 1} (eq. 48)")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    axes[-1, 0].set_xlabel("t (s)")
    axes[-1, 1].set_xlabel("t (s)")
    fig.suptitle("Cross-check on the circle case")
    return fig


def excitation_figure(tr: dict[str, Any], summary: dict[str, Any], params) -> Figure:
    fig = Figure(figsize=(11, 5), layout="constrained")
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
        ax.set_xlabel("t (s)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    e = summary["excitation"]
    fig.suptitle(f"Exciting motion: Fourier series, period {e['period_s']:g} s, {e['harmonics']} harmonics; "
                 f"cond = {summary['condition_number']['excitation']:.3g}")
    return fig


def _fmt(x: float) -> str:
    return f"{x:.6g}"


def parameter_lines(summary: dict[str, Any]) -> list[str]:
    out = [f"{'name':<13} {'true':>11} {'identified':>11} {'sigma':>9} {'err/sigma':>9} {'reference':>11}  combination"]
    for r in summary["base_parameters"]:
        out.append(f"{r['name']:<13} {r['true']:>11.6g} {r['identified']:>11.6g} {r['sigma']:>9.2g} "
                   f"{r['error_over_sigma']:>9.2f} {r['reference']:>11.6g}  {r['combination']}")
    return out


def cross_check_lines(summary: dict[str, Any]) -> list[str]:
    out = [f"{'case':<12} {'eq. 48 before (reference set), %':<34} {'after (identified), %':<26} "
           "paper's model (no crosses), %"]
    for name, c in summary["cross_check"].items():
        def pct(v):
            return " ".join(f"{100 * x:.3g}" for x in v)

        out.append(f"{name:<12} {pct(c['eq48_before']):<34} {pct(c['eq48_after']):<26} {pct(c['eq48_paper_no_crosses'])}")
    return out


def sections(summary: dict[str, Any]) -> list[tuple[str, list[str], list[str]]]:
    """(heading, prose lines, fixed-width table lines) of each section of the report."""
    s = summary
    cr = s["crosses"]
    mb = cr["mass_bound"]
    ch = ", ".join(f"{k} by {v:+.4g} ({100 * cr['relative'][k]:+.3g} %)" for k, v in cr["changed"].items()) or "nothing"
    eng = s["engine_check"]
    ex = s["excited_by"]
    return [
        ("Base parameters", [
            f"rank {s['rank']} of {s['standard_parameters']} standard parameters (pivoted QR on the column-normalised "
            f"stacked regressor; tolerance {s['rank_tolerance']:g}; last kept / first dropped |R_kk|/|R_11| = "
            f"{s['rank_gap'][0]:.3g} / {s['rank_gap'][1]:.3g}).",
            f"Pinocchio's joint-torque regressor projected through the closure: rank {eng['rank']}, same "
            f"combinations: {eng['same_combinations']}, max base-value difference {eng['max_base_value_difference']:.3g}, "
            f"max column difference {eng['max_column_difference_relative']:.3g} (relative).",
            f"gravity alone excites {', '.join(ex['gravity'])}; velocity alone {', '.join(ex['velocity'])}; "
            f"acceleration alone {', '.join(ex['acceleration'])}.",
        ], parameter_lines(s)),
        ("Experiment", [
            f"plant: {s['plant_params']}",
            f"excitation: Fourier series, period {s['excitation']['period_s']:g} s, {s['excitation']['harmonics']} "
            f"harmonics, {s['excitation']['periods_recorded']} periods at {s['excitation']['sample_rate_hz']:g} Hz; "
            f"condition number {s['condition_number']['excitation']:.4g} (harmonic case: {s['condition_number']['harmonic']:.4g}).",
            f"noise: {s['noise']['force_N']:g} N on forces, {1e6 * s['noise']['position_m']:g} um on positions; "
            f"derivatives: {s['filter']['kind']} window {s['filter']['window_samples']} samples, order "
            f"{s['filter']['order']}; residual rms {', '.join(f'{x:.3g}' for x in s['estimate']['residual_rms_N'])} N.",
            f"physical consistency: {s['estimate']['enforced']}: {s['estimate']['consistency']}.",
        ], []),
        ("Cross-check on the circle cases (max over time per axis)", [
            "eq. 48 against the plant of the reference set's model (before), of the identified model (after) and of "
            "the paper's model, which neglects the crosses, on motions the identification did not use."],
         cross_check_lines(s)),
        ("The paper's simplification (U-joint crosses neglected)", [
            f"neglecting the crosses changes {ch}; unchanged: {', '.join(cr['unchanged'])}.",
            f"the paper's '< 1 %' on its harmonic case holds up to crosses of {mb['mass_kg']:.4g} kg each "
            f"(bisection on the cross mass; the engine gives eq. 48 = {100 * mb['eq48_at_bound_engine']:.4f} % there); "
            f"the reference set's {mb['reference_mass_kg']:g} kg crosses give {100 * mb['eq48_at_reference_mass']:.3g} %.",
        ], []),
    ]


def text_blocks(summary: dict[str, Any]) -> list[tuple[str, list[str]]]:
    """The sections as (heading, lines) blocks for a PDF text page."""
    return [(head, prose + table) for head, prose, table in sections(summary)]


def _html(summary: dict[str, Any], pngs: dict[str, bytes]) -> str:
    e = html.escape
    body = ["<h1>I.Ca.Ro. identification: the paper's model as regressor, the Pinocchio engine as the robot</h1>",
            f"<p>Model parameters: <code>{e(str(summary['model_params']))}</code><br>"
            f"Plant: <code>{e(str(summary['plant_params']))}</code><br>"
            f"Run time {summary['timing_s']['total']:.1f} s.</p>"]
    for head, prose, _table in sections(summary):
        body.append(f"<h2>{e(head)}</h2>")
        body.extend(f"<p>{e(x)}</p>" for x in prose)
        if head == "Base parameters":
            body.append(html_table(
                ["name", "combination", "true", "identified", "σ", "(id. − true)/σ", "reference"],
                [[r["name"], r["combination"], _fmt(r["true"]), _fmt(r["identified"]), f"{r['sigma']:.2g}",
                  f"{r['error_over_sigma']:.2f}", _fmt(r["reference"])] for r in summary["base_parameters"]]))
        if head.startswith("Cross-check"):
            body.append(html_table(
                ["case", "eq. 48 before (reference set), %", "after (identified), %", "paper's model (no crosses), %"],
                [[name] + [" ".join(f"{100 * x:.3g}" for x in c[k]) for k in ("eq48_before", "eq48_after",
                                                                             "eq48_paper_no_crosses")]
                 for name, c in summary["cross_check"].items()]))
    body.append(new_sections_html(summary))
    for key, data in pngs.items():
        body.append(img_figure(data, {**CAPTIONS, **NEW_CAPTIONS}[key], alt=key))
    return html_page("I.Ca.Ro. identification report", "\n".join(body))


def write_reports(folder: str | Path, summary: dict[str, Any], arrays: dict[str, Any], params) -> None:
    """Write ``figures/*.png``, ``report.pdf`` and ``report.html`` into ``folder``."""
    folder = Path(folder)
    (folder / "figures").mkdir(exist_ok=True)
    tr = arrays["traces"]
    figures = {
        "forces": forces_figure(tr["excitation"]),
        "parameters": parameters_figure(summary),
        "cross_check": cross_check_figure(tr["circle"]),
        "excitation": excitation_figure(tr["excitation"], summary, params),
    }
    if "validation_traces" in arrays:
        figures["validation"] = validation_figure(arrays["validation_traces"]["excitation_2"])
        figures["monte_carlo"] = monte_carlo_figure(summary, arrays["monte_carlo_runs"], arrays["beta_true"])
    pngs = {}
    with PdfPages(folder / "report.pdf") as pdf:
        blocks = text_blocks(summary)
        pdf.savefig(text_page("I.Ca.Ro. identification: base parameters", blocks[:1]))
        pdf.savefig(text_page("I.Ca.Ro. identification: experiment, cross-check, the paper's simplification", blocks[1:]))
        extra = new_text_blocks(summary)
        for k in range(0, len(extra), 2):
            pdf.savefig(text_page("I.Ca.Ro. identification: estimators, consistency, validation, Monte-Carlo",
                                  extra[k:k + 2]))
        for key, fig in figures.items():
            data = png_bytes(fig)
            (folder / "figures" / f"{key}.png").write_bytes(data)
            pngs[key] = data
            pdf.savefig(fig)
        pdf.infodict()["Title"] = "I.Ca.Ro. identification report"
    (folder / "report.html").write_text(_html(summary, pngs), encoding="utf-8")


__all__ = ["cross_check_lines", "parameter_lines", "sections", "text_blocks", "write_reports"]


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


def _pct(x: float) -> str:
    return f"{100 * x:.3g}"


def _units(summary: dict[str, Any]) -> dict[str, str]:
    return summary["units"]["base_parameters"]


def estimator_table(summary: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    """Base parameters ± σ and %σ per estimator, with the true value."""
    est = summary["estimators"]
    header = ["base parameter", "unit", "true"]
    for name in est:
        header += [f"{name} value", f"{name} σ", f"{name} %σ"]
    rows = []
    for k, r in enumerate(summary["base_parameters"]):
        row = [r["name"], _units(summary)[r["name"]], _fmt(r["true"])]
        for e in est.values():
            b = e["base_parameters"][k]
            row += [_fmt(b["value"]), f"{b['sigma']:.2g}", f"{100 * b['rel_sigma']:.3g}"]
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
            unit = {"m": "kg", "mx": "kg m", "my": "kg m", "mz": "kg m"}.get(n.split("_")[0], "kg m^2")
            rows.append([n, unit, label, _fmt(prior[n]), _fmt(true[n]), _fmt(vals[n])])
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
                        + [_pct(max(m["eq48_max"]))])
        rows.append([motion, "noise drawn"] + [f"{x:.4g}" for x in v["noise_rms_n"]] + ["", "", "", ""])
    return header, rows


def monte_carlo_table(summary: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    """Per base parameter (wls): bias, spread, mean reported σ, mean z², share within 3σ."""
    header = ["base parameter", "unit", "bias", "std", "mean σ", "std / mean σ", "bias / mean σ", "mean z²",
              "within 3σ (%)"]
    rows = [[r["name"], _units(summary)[r["name"]], f"{r['bias']:.2g}", f"{r['std']:.3g}", f"{r['mean_sigma']:.3g}",
             f"{r['std'] / r['mean_sigma']:.3g}", f"{r['bias_over_sigma']:.2f}", f"{r['mean_z2']:.3f}",
             f"{100 * r['within_3sigma']:.0f}"] for r in summary["monte_carlo"]["parameters"]]
    return header, rows


def length_table(summary: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    """σ (wls) per base parameter for each experiment length."""
    names = [r["name"] for r in summary["base_parameters"]]
    header = ["periods", "duration (s)"] + [f"σ {n} ({_units(summary)[n]})" for n in names]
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
            f"shared: load average {mc['load_average_1min_at_start']:.2f} at the start). A calibrated σ gives mean z² "
            f"≈ 1 ± {mc['mean_z2_spread_if_calibrated']:.2f} and std ≈ mean σ.",
        ], *monte_carlo_table(s)),
        ("σ against the experiment's length (wls, one experiment each)", [
            "White noise: σ ∝ 1/√length, so σ·√periods stays constant (last row: its ratio to the first length)."],
         *length_table(s)),
    ]


def new_text_blocks(summary: dict[str, Any]) -> list[tuple[str, list[str]]]:
    """:func:`new_sections` as PDF text blocks."""
    return [(head, prose + text_table(header, rows)) for head, prose, header, rows in new_sections(summary)]


def new_sections_html(summary: dict[str, Any]) -> str:
    e = html.escape
    body = []
    for head, prose, header, rows in new_sections(summary):
        body.append(f"<h2>{e(head)}</h2>")
        body.extend(f"<p>{e(x)}</p>" for x in prose)
        body.append(html_table(header, rows))
    return "\n".join(body)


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
            "new_sections", "new_text_blocks", "standard_table", "validation_figure", "validation_table"]
