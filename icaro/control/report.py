"""The control study's reports, report.html and report.pdf, from one list of blocks
(:mod:`icaro._document`; the tables of :mod:`.tables`), and the terminal table.

Results first: the paper's three claims with our verdicts and the RMS table open both reports,
then the contents, the claims in full, one section per case (the robot moving in 3D from the
Pinocchio engine's frames along the plant's motion; the tracking error and the applied forces,
interactive in the HTML; the per-controller table), and the set-up and method last. The HTML is
self-contained (plotly.js inline once); the PDF is A4, typeset.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Sequence

from .._numbers import micrometres
from .._terminal import fit_terminal
from .._report import text_table  # first: selects the Agg backend
from .._document import write_document, Document, Heading, Para, Plot, Table, Verdicts, esc, typeset

from matplotlib.figure import Figure  # noqa: E402

from . import tables  # noqa: E402
from .figures import CONTROLLER_STYLE, error_figure, force_figure, rms_bar_figure  # noqa: E402
from .tables import SHORT, short  # noqa: E402

def format_table(summary: dict[str, Any]) -> str:
    """The RMS table as plain text (the terminal), then the claims, one line each."""
    lines = ["RMS tracking error |e| (µm) (e = q_ref - q_a of the plant)"]
    lines += text_table(*tables.rms(summary), right_from=1)
    for k, c in enumerate(summary.get("claims", []), 1):
        lines.append(f"claim {k}: {c['claim']}: {c['verdict']}")
    sat = [(case, ctrl, m["saturated_samples"]) for case, runs in summary["cases"].items()
           for ctrl, m in runs.items() if m.get("saturated_samples")]
    if sat:
        lines.append("saturated: " + ", ".join(f"{case}/{short(ctrl)} {n} samples" for case, ctrl, n in sat))
    stopped = [f"{case}/{ctrl}: {m['failure']}" for case, runs in summary["cases"].items()
               for ctrl, m in runs.items() if not m.get("completed")]
    lines += [f"STOPPED {s}" for s in stopped]
    return fit_terminal(lines)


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
                     f"error of {micrometres(max(gap['static_error_m']))} µm per slider (M^-1 dG / omega_n^2): the size of "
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
        + (f"the runs of {', '.join(short(c) for c in summary['step_halving_controllers'])} repeated on every "
           f"case with h/2 change the RMS and max tracking errors by at most {100 * halving:.2g} % (per slider, "
           "relative)." if halving is not None else "no run was repeated with h/2 (--step-check none)."),
        "Durations: " + ("every case's whole motion." if not caps else
                         f"capped at {cap:g} s: " + ", ".join(caps) + "."),
        f"Cost of a controller step, the model through {_BACKEND_NAMES.get(summary.get('controller_backend', 'numpy'))} "
        "(median, µs): " + ", ".join(f"{short(k)} {v:.2g}" for k, v in costs.items())
        + (f"; the paper's model in the loop (computed torque, full) takes {ct:.2g} µs = "
           f"{100 * ct_share:.2g} % of the period." if ct is not None else "."),
        f"Wall time: simulations {summary['timing_s']['simulations']:.1f} s on {summary['timing_s']['jobs']} "
        f"process(es); created {summary.get('created', '')}.",
    ]
    return lines


_BACKEND_NAMES = {"numpy": "numpy (icaro.paper)", "c": "its generated C (icaro.codegen, --controller-backend c)"}

LEGEND = "; ".join(f"{v} = {k}" for k, v in SHORT.items())
CAPTIONS = {
    "rms": "RMS tracking error norm per controller and case (log scale).",
    "error": "Tracking error |e_i(t)| = |q_ref,i - q_a,i| of each slider, per controller (log scale).",
    "forces": "Applied motor forces per controller (the motors' limit dashed when a force comes within 80 % of "
              "it); crosses: samples clipped at the limit.",
}


def _case_runs(outputs: Sequence[Any], case: str) -> dict[str, Any]:
    """controller -> its simulated run on ``case`` (the runs that produced samples)."""
    return {o.controller: o.result for o in outputs if o.case == case and o.result.t.size}


def case_figures(summary: dict[str, Any], outputs: Sequence[Any]) -> dict[str, Figure]:
    """Every figure of the report: "rms", then "<case>_error" and "<case>_forces" per case."""
    figs = {"rms": rms_bar_figure(summary, title="RMS tracking error per controller and case")}
    for case, info in summary["case_info"].items():
        runs = _case_runs(outputs, case)
        if not runs:
            continue
        name = f"{case}: {info['title']}"
        figs[f"{case}_error"] = error_figure(runs, title=f"{name}\ntracking error of each slider")
        figs[f"{case}_forces"] = force_figure(runs, title=f"{name}\napplied motor forces")
    return figs


def _claim_class(verdict: str) -> str:
    return "pass" if verdict.startswith("holds") else "ungated" if verdict.startswith("not measured") else "fail"


def _robot_points(summary: dict[str, Any], runs: dict[str, Any]):
    """(t, points, segments) of the robot along the plant's motion of one case, from the Pinocchio
    engine's frames (:func:`icaro.validation.figures.stick_figure_along`), or None when the plant's
    parameter file is not at hand."""
    from ..errors import IcaroError
    from ..params import load_params
    from ..validation.figures import stick_figure_along

    path = Path(str(summary.get("plant_params", "")))
    if not path.is_file() or not runs:
        return None
    try:
        params = load_params(path)
    except IcaroError:
        return None
    r = runs.get("computed_torque_full") or next(iter(runs.values()))
    try:
        return stick_figure_along(params, r.t, r.qa)
    except IcaroError:
        return None


def _interactive(case: str, runs: dict[str, Any]) -> tuple[str, str]:
    import numpy as np

    from .._plotly import stacked_html

    colours = {CONTROLLER_STYLE[c]["label"]: _hex(CONTROLLER_STYLE[c]["color"]) for c in runs if c in CONTROLLER_STYLE}
    label = {c: CONTROLLER_STYLE.get(c, {"label": c})["label"] for c in runs}
    err_rows = [{label[c]: np.where(np.abs(r.error[:, i]) > 0, 1e6 * np.abs(r.error[:, i]), np.nan)
                 for c, r in runs.items()} for i in range(3)]
    err = stacked_html(next(iter(runs.values())).t, err_rows, title=f"{case}: tracking error |e<sub>i</sub>| of each slider",
                       xlabel="time t (s)", ylabels=[f"|e<sub>{i + 1}</sub>| (µm)" for i in range(3)], log_y=True,
                       color=colours, height_px=520)
    limit = next(iter(runs.values())).max_force
    f_rows = [{label[c]: r.tau[:, i] for c, r in runs.items()} for i in range(3)]
    peak = max(float(np.max(np.abs(r.tau))) for r in runs.values())
    forces = stacked_html(next(iter(runs.values())).t, f_rows, title=f"{case}: applied motor forces",
                          xlabel="time t (s)", ylabels=[f"τ<sub>{i + 1}</sub> (N)" for i in range(3)], color=colours,
                          hlines=[(limit, "limit"), (-limit, "limit")] if peak > 0.8 * limit else (), height_px=520)
    return err, forces


def _hex(colour: str) -> str:
    from matplotlib.colors import to_hex

    return to_hex(colour)


def build_document(summary: dict[str, Any], outputs: Sequence[Any], *, interactive_plots: bool = True) -> Document:
    """The report's blocks (module docstring)."""
    doc = Document("I.Ca.Ro. control study: the paper's model in the controller, the multibody model as the robot",
                   subtitle=f"icaro control, {esc(summary.get('created', ''))}; {len(summary['cases'])} cases × "
                            f"{len(summary['controllers'])} controllers at {summary['rate_hz']:g} Hz")
    claims = summary.get("claims", [])
    doc.add(Verdicts([f"{esc(c['claim'])}: <span class='{_claim_class(c['verdict'])}'><b>"
                      f"{esc(c['verdict'].split(':')[0])}</b></span>" for c in claims]))
    head, rows = tables.rms(summary)
    doc.add(Table([esc(h) if k == 0 else f"{esc(h)} (µm)" for k, h in enumerate(head)],
                  [[f"<a href='#case-{esc(r[0])}'>{esc(r[0])}</a>"] + [esc(v) for v in r[1:]] for r in rows],
                  caption="RMS tracking error |e| of the sliders, µm (e = q<sub>ref</sub> − q<sub>a</sub> of the plant, "
                          "the RMS of its Euclidean norm over the run). " + esc(LEGEND) + "."))
    ch, crows = tables.claims(summary)
    doc.add(Heading("The paper's claims and our measured answers", 1, anchor="claims"),
            Table([esc(h) for h in ch], [[typeset(r[0]), typeset(r[1]), esc(r[2]), esc(r[3]), typeset(r[4])] for r in crows],
                  cell_class=lambda r, k: _claim_class(crows[r][4]) if k == 4 else None, align_left=(0, 1, 4),
                  col_widths=(24, 20, 8, 10, 38)))
    figs = case_figures(summary, outputs)
    doc.add(Plot(figs["rms"], esc(CAPTIONS["rms"]), png_name="rms"))
    for case, info in summary["case_info"].items():
        doc.add(Heading(f"Case {esc(case)}: {typeset(info['title'])}", 1, anchor=f"case-{case}"))
        same = info.get("same_runs_as")
        doc.add(Para(f"Case file <code>{esc(info['file'])}</code>; {info['samples']} controller samples over "
                     f"{info['duration_s']:.4g} s{' (capped)' if info['capped'] else ''}, effective rate "
                     f"{info['effective_rate_hz']:.6g} Hz.", small=True))
        if same:
            doc.add(Para(f"The same motion and the same parameter sets as <a href='#case-{esc(same)}'>{esc(same)}</a>: "
                         f"its runs are {esc(same)}'s, computed once; the figures are in {esc(same)}'s section."))
        dh, drows = tables.case_detail(summary, case)
        doc.add(Table.of_text(dh, drows, header_markup=typeset, caption=(
            "Per controller: RMS e<sub>1</sub>/e<sub>2</sub>/e<sub>3</sub>, the largest |e|, the "
            "platform's largest position error, the peak applied force per motor, the share of samples "
            "saturated per motor, the controller's median cost per step, the change of the errors with "
            "half the plant step, the largest weld residual (m, rad).")))
        stopped = [f"{c}: {m['failure']}" for c, m in summary["cases"][case].items() if not m.get("completed")]
        doc.add(*[Para(f"<span class='fail'>Stopped early</span>: {esc(x)}") for x in stopped])
        if same:
            continue
        runs = _case_runs(outputs, case)
        stick = _robot_points(summary, runs) if interactive_plots else None
        if stick is not None:
            from .._viewer import robot_view_figure, robot_view_html

            t, pts, segs = stick
            doc.add(Heading("The robot in 3D", 3),
                    Plot(robot_view_figure(t, pts, segs, path=pts.get("platform"), title=f"{case}: the robot "
                                           "(Pinocchio's frames) along the plant's motion", size=(6.4, 5.4)),
                         "The robot at four instants (light to dark) and the platform's path, in frame {0}, from the "
                         "Pinocchio engine's frames along the plant's motion under computed torque. In the HTML: drag "
                         "to rotate, play or scrub the time.",
                         html=robot_view_html(t, pts, segs, path=pts.get("platform"),
                                              title=f"{case}: the robot along the plant's motion (drag to rotate)"),
                         png_name=f"{case}_robot"))
        err_html, force_html = _interactive(case, runs) if (interactive_plots and runs) else (None, None)
        for key, title, html_frag in (("error", "Tracking error", err_html), ("forces", "Applied forces", force_html)):
            if f"{case}_{key}" in figs:
                doc.add(Heading(title, 3), Plot(figs[f"{case}_{key}"], esc(CAPTIONS[key]), html=html_frag,
                                                png_name=f"{case}_{key}"))
    doc.add(Heading("Set-up and method", 1, anchor="setup"), *[Para(typeset(x)) for x in setup_lines(summary)],
            Para(esc(LEGEND) + ".", small=True))
    return doc


def write_reports(folder: str | Path, summary: dict[str, Any], outputs: Sequence[Any]) -> None:
    """Write ``figures/*.png``, ``report.pdf`` and ``report.html`` into ``folder``."""
    write_document(build_document(summary, outputs), folder)


__all__ = ["CONTROLLER_STYLE", "SHORT", "build_document", "format_table", "setup_lines", "write_reports"]
