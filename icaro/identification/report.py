"""Figures and reports of the identification study: report.html (self-contained, base64 PNGs) and
report.pdf (a summary page, the tables as text, then the figures), in the validation reports' style.
"""

from __future__ import annotations

import html
from pathlib import Path
from typing import Any

import numpy as np

from .._report import html_page, html_table, img_figure, png_bytes, text_page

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
    for key, data in pngs.items():
        body.append(img_figure(data, CAPTIONS[key], alt=key))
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
    pngs = {}
    with PdfPages(folder / "report.pdf") as pdf:
        blocks = text_blocks(summary)
        pdf.savefig(text_page("I.Ca.Ro. identification: base parameters", blocks[:1]))
        pdf.savefig(text_page("I.Ca.Ro. identification: experiment, cross-check, the paper's simplification", blocks[1:]))
        for key, fig in figures.items():
            data = png_bytes(fig)
            (folder / "figures" / f"{key}.png").write_bytes(data)
            pngs[key] = data
            pdf.savefig(fig)
        pdf.infodict()["Title"] = "I.Ca.Ro. identification report"
    (folder / "report.html").write_text(_html(summary, pngs), encoding="utf-8")


__all__ = ["cross_check_lines", "parameter_lines", "sections", "text_blocks", "write_reports"]
