"""The control study's reports: report.html (self-contained: figures embedded as base64 PNG, no
network) and report.pdf (the tables and the claims, then the figures), and the terminal table."""

from __future__ import annotations

import html
import textwrap
from pathlib import Path
from typing import Any, Sequence

from .._terminal import fit_terminal
from .._report import CELL_COLORS, html_page, html_table, img_figure, png_bytes, text_page, text_table  # first: selects the Agg backend

from matplotlib.backends.backend_pdf import PdfPages  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from .figures import CONTROLLER_STYLE, error_figure, force_figure, rms_bar_figure  # noqa: E402

SHORT = {
    "pd": "PD",
    "pd_gravity": "PD+G",
    "feedforward": "PD+FF",
    "computed_torque_full": "CT full",
    "computed_torque_no_coriolis": "CT no V",
    "computed_torque_diagonal_mass": "CT M'",
}
"""Column headings of the tables (the full names are in the legend of :data:`LEGEND`)."""


def _short(name: str) -> str:
    return SHORT.get(name, name)


def um(x: float | None) -> str:
    """A length in m written in µm, 3 significant digits."""
    if x is None:
        return "n/a"
    v = 1e6 * float(x)
    return f"{v:.3g}" if abs(v) < 1000 else f"{v:.0f}"


def _fmt(x: float | None, digits: int = 3) -> str:
    return "n/a" if x is None else f"{x:.{digits}g}"


def rms_rows(summary: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    """(header, rows) of the RMS tracking error norm table, µm: one row per case."""
    ctrls = summary["controllers"]
    header = ["case"] + [_short(c) for c in ctrls]
    rows = []
    for case, runs in summary["cases"].items():
        row = [case]
        for c in ctrls:
            m = runs[c]
            row.append(um(m.get("rms_error_norm_m")) + ("" if m.get("completed") else " (stopped)"))
        rows.append(row)
    return header, rows


def format_table(summary: dict[str, Any]) -> str:
    """The RMS table as plain text (the terminal), then the claims, one line each."""
    lines = ["RMS tracking error |e| [µm] (e = q_ref - q_a of the plant)"]
    lines += text_table(*rms_rows(summary), right_from=1)
    for k, c in enumerate(summary.get("claims", []), 1):
        lines.append(f"claim {k}: {c['claim']}: {c['verdict']}")
    sat = [(case, ctrl, m["saturated_samples"]) for case, runs in summary["cases"].items()
           for ctrl, m in runs.items() if m.get("saturated_samples")]
    if sat:
        lines.append("saturated: " + ", ".join(f"{case}/{_short(ctrl)} {n} samples" for case, ctrl, n in sat))
    stopped = [f"{case}/{ctrl}: {m['failure']}" for case, runs in summary["cases"].items()
               for ctrl, m in runs.items() if not m.get("completed")]
    lines += [f"STOPPED {s}" for s in stopped]
    return fit_terminal(lines)


def detail_rows(summary: dict[str, Any], case: str) -> tuple[list[str], list[list[str]]]:
    """(header, rows) of one case's table: one row per controller."""
    header = ["controller", "RMS e1/e2/e3 [µm]", "max |e| [µm]", "max |p - p_ref| [µm]", "peak |τ| [N]",
              "saturated [%]", "cost [µs/step]", "h/2 change [%]", "weld residual"]
    rows = []
    for ctrl, m in summary["cases"][case].items():
        if "rms_error_m" not in m:
            rows.append([ctrl, "stopped: " + str(m.get("failure"))] + [""] * (len(header) - 2))
            continue
        halving = m.get("step_halving", {})
        change = ("n/a" if "rms_relative_change" not in halving else
                  f"{100 * max(halving['rms_relative_change'], halving['max_relative_change']):.2g}")
        rows.append([
            ctrl + ("" if m["completed"] else " (stopped)"),
            " / ".join(um(x) for x in m["rms_error_m"]),
            um(max(m["max_error_m"])),
            um(m["platform_error_max_m"]),
            " / ".join(f"{x:.0f}" for x in m["peak_force_n"]),
            " / ".join(f"{100 * x:.2g}" for x in m["saturation_fraction"]),
            f"{m['compute_us']['median']:.1f}",
            change,
            f"{m['closure_residual_max']:.1e}",
        ])
    return header, rows


def claim_rows(summary: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    """(header, rows) of the paper's three claims beside our measured answers."""
    header = ["the paper's claim", "measured", "ratio (RMS |e|)", "over the cases", "our answer"]
    rows = []
    for c in summary.get("claims", []):
        rng = c.get("ratio_range")
        rows.append([
            c["paper"],
            f"{_short(c['numerator'])} {um(c['rms_numerator_m'])} µm vs {_short(c['denominator'])} "
            f"{um(c['rms_denominator_m'])} µm on {c['case']}",
            _fmt(c["ratio"]),
            "n/a" if rng is None else f"{rng[0]:.3g} – {rng[1]:.3g}",
            c["verdict"],
        ])
    return header, rows


def setup_lines(summary: dict[str, Any]) -> list[str]:
    """The study's set-up in sentences (both reports)."""
    g, s = summary["gains"], summary["sensor"]
    sensor = ("exact (no quantisation, no noise)" if not (s["position_resolution_m"] or s["position_noise_m"]
                                                           or s["velocity_noise_m_s"]) else
              f"resolution {s['position_resolution_m']:g} m, position noise {s['position_noise_m']:g} m, "
              f"velocity noise {s['velocity_noise_m_s']:g} m/s (seed {s['seed']})")
    halving = summary.get("step_halving_max_relative_change")
    cap = summary.get("duration_cap_s")
    caps = [f"{n} ({i['duration_s']:.3g} of {i['full_duration_s']:.3g} s)"
            for n, i in summary["case_info"].items() if i["capped"]]
    costs = summary["controller_cost_us"]
    ct = costs.get("computed_torque_full")
    ct_share = summary["controller_cost_fraction_of_period"].get("computed_torque_full")
    diff = summary.get("plant_vs_model", {})
    masses = [f"{k.split('.')[0]} {v[0]:g} kg in the plant, {v[1]:g} kg in the model" for k, v in diff.items()
              if k.endswith(".mass")]
    others = [k for k in diff if not k.endswith(".mass")]
    mismatch = ("The plant and the model carry the same parameters: only the hold, the integrator and the "
                "sensor stand between the model and the robot." if not diff else
                "The plant differs from what the controllers believe: " + "; ".join(masses + others) + ".")
    gap = summary.get("gravity_gap_at_home")
    if gap and max(abs(x) for x in gap["force_n"]) > 1e-6:
        mismatch += (f" At rest at home the controllers miss {max(abs(x) for x in gap['force_n']):.3g} N per motor "
                     f"(the engine's static forces less the model's G), which computed torque turns into a static "
                     f"error of {um(max(gap['static_error_m']))} µm per slider (M^-1 dG / omega_n^2): the size of "
                     "the model-based controllers' errors here.")
    lines = [
        f"Plant (the robot): {summary['plant']}, parameters {summary['plant_params']}.",
        f"Controllers: the paper's model (screw theory + virtual work, eq. 47; τ_V dropped, or M' = diag M of eq. 50, for the variants) on "
        f"{summary['model_params']}; they never see the plant's parameters. {mismatch}",
        f"Digital loop: controller at {summary['rate_hz']:g} Hz (per case T = D / ceil(D rate) <= 1 / rate, see each case's "
        f"effective rate in summary.json), zero-order hold, computation taken as instantaneous; sensor {sensor}; "
        f"applied force clipped at ±{summary['max_force_n']:g} N (the plant's limits.max_force), every clipped "
        "sample counted.",
        f"Gain rule, the same for all: closed-loop natural frequency {g['natural_frequency_hz']:.3g} Hz "
        f"(omega_n = {g['omega_n_rad_s']:.4g} rad/s), damping zeta = {g['zeta']:g}. Computed torque: "
        f"kp = omega_n^2 = {g['kp_1_s2']:.4g} 1/s^2, kd = 2 zeta omega_n = {g['kd_1_s']:.4g} 1/s. Decentralised "
        f"(PD, PD+G, PD+FF): Kp_i = M_ii(home) omega_n^2 = {g['decentralised_kp_n_m'][0]:.4g} N/m, "
        f"Kd_i = 2 zeta omega_n M_ii(home) = {g['decentralised_kd_n_s_m'][0]:.4g} N s/m, M the paper model's "
        "mass matrix at the workspace centre.",
        f"Plant integration: RK4 on the tree's (q, v), step h = {1e3 * summary['plant_step_s']:.3g} ms; "
        + (f"the runs of {', '.join(_short(c) for c in summary['step_halving_controllers'])} repeated on every "
           f"case with h/2 change the RMS and max tracking errors by at most {100 * halving:.2g} % (per slider, "
           "relative)." if halving is not None else "no run was repeated with h/2 (--step-check none)."),
        "Durations: " + ("every case's whole motion." if not caps else
                         f"capped at {cap:g} s: " + ", ".join(caps) + "."),
        "Cost of a controller step (median, µs): " + ", ".join(f"{_short(k)} {v:.1f}" for k, v in costs.items())
        + (f"; the paper's model in the loop (computed torque, full) takes {ct:.1f} µs = "
           f"{100 * ct_share:.2g} % of the period." if ct is not None else "."),
        f"Wall time: simulations {summary['timing_s']['simulations']:.1f} s on {summary['timing_s']['jobs']} "
        f"process(es); created {summary.get('created', '')}.",
    ]
    return lines


LEGEND = "; ".join(f"{v} = {k}" for k, v in SHORT.items())
CAPTIONS = {
    "rms": "RMS tracking error norm per controller and case (log scale).",
    "error": "Tracking error |e_i(t)| = |q_ref,i - q_a,i| of each slider, per controller (log scale).",
    "forces": "Applied motor forces per controller against the motors' limit (dashed); dots: commands that "
              "were clipped.",
}


def _table_page(title: str, header: list[str], rows: list[list[str]], notes: Sequence[str] = (),
                *, wrap: int = 40) -> Figure:
    fig = Figure(figsize=(11.69, 8.27))
    fig.text(0.04, 0.95, title, fontsize=13, weight="bold", va="top")
    for k, line in enumerate(notes):
        fig.text(0.04, 0.90 - 0.025 * k, line, fontsize=8, va="top")
    ax = fig.add_axes((0.02, 0.03, 0.96, 0.82 - 0.025 * len(notes)))
    ax.axis("off")
    cells = [["\n".join(textwrap.wrap(v, wrap)) or v for v in r] for r in rows]
    tab = ax.table(cellText=cells, colLabels=header, loc="upper center", cellLoc="center")
    tab.auto_set_font_size(False)
    tab.set_fontsize(7)
    lines = [max(v.count("\n") + 1 for v in r) for r in cells]
    for (r, _col), cell in tab.get_celld().items():
        cell.set_height(0.045 * (lines[r - 1] if r else 1.3))
        if r == 0:
            cell.set_facecolor(CELL_COLORS["head"])
    tab.auto_set_column_width(list(range(len(header))))
    return fig


_EXTRA_CSS = "table.claims td{text-align:left;vertical-align:top}.stopped{color:#b00}"


def _html(summary: dict[str, Any], pngs: dict[str, bytes]) -> str:
    e = html.escape
    out = [f"<style>{_EXTRA_CSS}</style>",
           "<h1>I.Ca.Ro. control study: the paper's model in the controller, the multibody model as the robot</h1>"]
    out += [f"<p>{e(line)}</p>" for line in setup_lines(summary)]
    out.append("<h2>The paper's claims and our measured answers</h2>")
    out.append(html_table(*claim_rows(summary), cls="claims"))
    out.append("<h2>RMS tracking error |e| [µm]</h2>")
    out.append(html_table(*rms_rows(summary)))
    out.append(f"<p><small>{e(LEGEND)}. e = q_ref &minus; q_a, the plant's slider positions; the RMS of the "
               "Euclidean norm over the run.</small></p>")
    if "rms" in pngs:
        out.append(img_figure(pngs["rms"], CAPTIONS["rms"], "RMS bars"))
    for case, info in summary["case_info"].items():
        out.append(f"<h2 id='{e(case)}'>{e(case)}: {e(info['title'])}</h2>")
        out.append(f"<p><small>case file <code>{e(info['file'])}</code>; {info['samples']} controller samples over "
                   f"{info['duration_s']:.4g} s{' (capped)' if info['capped'] else ''}, effective rate "
                   f"{info['effective_rate_hz']:.6g} Hz.</small></p>")
        out.append(html_table(*detail_rows(summary, case)))
        stopped = [f"{c}: {m['failure']}" for c, m in summary["cases"][case].items() if not m.get("completed")]
        out += [f"<p class='stopped'>Stopped early: {e(s)}</p>" for s in stopped]
        for key in ("error", "forces"):
            if f"{case}_{key}" in pngs:
                out.append(img_figure(pngs[f"{case}_{key}"], CAPTIONS[key], f"{case} {key}"))
    return html_page("I.Ca.Ro. control study", "\n".join(out))


def case_figures(summary: dict[str, Any], outputs: Sequence[Any]) -> dict[str, Figure]:
    """Every figure of the report: "rms", then "<case>_error" and "<case>_forces" per case."""
    figs = {"rms": rms_bar_figure(summary, title="RMS tracking error per controller and case")}
    for case, info in summary["case_info"].items():
        runs = {o.controller: o.result for o in outputs if o.case == case and o.result.t.size}
        if not runs:
            continue
        name = f"{case}: {info['title']}"
        figs[f"{case}_error"] = error_figure(runs, title=f"{name}\ntracking error of each slider")
        figs[f"{case}_forces"] = force_figure(runs, title=f"{name}\napplied motor forces")
    return figs


def write_reports(folder: str | Path, summary: dict[str, Any], outputs: Sequence[Any]) -> None:
    """Write ``figures/*.png``, ``report.pdf`` and ``report.html`` into ``folder``."""
    folder = Path(folder)
    (folder / "figures").mkdir(exist_ok=True)
    pngs: dict[str, bytes] = {}
    with PdfPages(folder / "report.pdf") as pdf:
        pdf.savefig(text_page("I.Ca.Ro. control study: set-up", [("Set-up", setup_lines(summary)),
                                                                  ("Controllers", [LEGEND])]))
        pdf.savefig(_table_page("The paper's claims and our measured answers", *claim_rows(summary)))
        pdf.savefig(_table_page("RMS tracking error |e| [µm]", *rms_rows(summary), [LEGEND], wrap=30))
        for case in summary["case_info"]:
            pdf.savefig(_table_page(f"{case}: per controller", *detail_rows(summary, case), wrap=30))
        for key, fig in case_figures(summary, outputs).items():
            data = png_bytes(fig)
            (folder / "figures" / f"{key}.png").write_bytes(data)
            pngs[key] = data
            pdf.savefig(fig)
        info = pdf.infodict()
        info["Title"] = "I.Ca.Ro. control study"
    (folder / "report.html").write_text(_html(summary, pngs), encoding="utf-8")


__all__ = ["CONTROLLER_STYLE", "claim_rows", "detail_rows", "format_table", "rms_rows", "setup_lines",
           "write_reports"]
