"""The validation reports, report.html and report.pdf, from one list of blocks (:mod:`icaro._document`):

1. results first: the verdicts (the eq. 48 gate, the forward-dynamics gate, the engines' agreement)
   and the table of the cases, then the contents;
2. the paper's findings beside ours, case by case;
3. the multibody engines (:mod:`.engines_report`);
4. one section per case: the robot moving in 3D (from the Pinocchio engine's frames), the sliders'
   motion, the forces and eq. 48, the contributions of eq. 47, M against M' (eqs 49-51), each
   engine over time;
5. the method and the notation.

The HTML is self-contained (plotly.js inline once, no network at view time) with interactive
plots (:mod:`.interactive`); the PDF is A4, typeset, with the matplotlib figures of :mod:`.figures`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Sequence

from .._terminal import fit_terminal
from .._report import text_table  # first: selects the Agg backend
from .._document import write_document, Document, Heading, Para, Plot, Table, Verdicts, esc, typeset, verdict

from .figures import case_figures, native_figure, robot_frames
from .._numbers import sig
from . import tables
from .tables import REPORT_HEADER, TABLE_HEADER, TERMINAL_COLUMNS
from .engines_report import engines_blocks
from . import interactive

FIGURE_CAPTIONS = {
    "error": "Actuator forces of the multibody model (reference) and of the paper's model, and their "
             "eq. 48 error per axis (on a log scale when the errors span decades or sit far below the gate; "
             "the dotted line is the gate).",
    "contributions": "The three contributions of eq. 47 to each motor's force: inertia, Coriolis/centripetal, "
                     "gravity (paper's model).",
    "diagonal_mass": "Inertia term with the full mass matrix M and with its diagonal M' (eqs 49, 50), and the "
                     "eq. 51 error.",
    "robot": "The robot at four instants (light to dark) and the platform's path, in frame {0}, from the "
             "Pinocchio engine's joint and link frames at its closed configurations.",
    "motion": "The sliders' motion, the input both models share: positions about the first sample, "
              "velocities, accelerations.",
    "engines": "Each engine's closed-chain inverse dynamics against the paper model over time (eq. 48 with the "
               "engine's forces as the reference), per motor; round-off sits near 1e-14 %.",
}


NATIVE_CAPTION = ("The engines' own closed-chain inverse dynamics (native: MuJoCo's mj_inverse at the sliders, "
                  "Drake's CalcInverseDynamics) against the paper model, along the first case with a native answer. "
                  "Each engine's answer projected through its welds is not drawn apart: it lies on the paper "
                  "model's curve (the agreement matrix gives how closely).")


def forward_gate_line(summary: dict[str, Any], micro: str = "um") -> str | None:
    """The forward-dynamics gate in one sentence without its verdict, or None when it did not run."""
    fg = summary.get("forward_gate", {})
    if not fg.get("ran"):
        return None
    return (f"forward dynamics of the exact pair ({', '.join(fg['engines'])} and the paper model) within "
            f"{1e6 * fg['tolerance_m']:g} {micro} over {fg['window_s']:g} s at {1e3 * fg['step_s']:g} ms")


def _result_class(row: Sequence[str]) -> str:
    """"pass", "fail" or "ungated": the colour of a :func:`.tables.cases` row's result cell."""
    return "pass" if row[5] == "pass" else "ungated" if row[1] == "no" else "fail"


def format_table(summary: dict[str, Any]) -> str:
    """The summary table as plain text for the terminal, within 100 columns (the columns of
    :data:`TERMINAL_COLUMNS`; report.html, report.pdf and summary.json have every column)."""
    rows = [[r[k] for k in TERMINAL_COLUMNS] for r in tables.cases(summary)[1]]
    lines = text_table([TABLE_HEADER[k] for k in TERMINAL_COLUMNS], rows)
    eq48 = summary.get("gate_eq48_passed", summary["passed"])
    lines.append(f"gate {100 * summary['gate']:g} % on every gated case: {'PASSED' if eq48 else 'FAILED'}")
    agreement = summary.get("engine_agreement", {})
    if agreement:
        lines.append("engines agree (worst eq. 48 over the cases): "
                     + ", ".join(f"{pair} {e:.2g}" for pair, e in agreement.items()))
    fwd = forward_gate_line(summary)
    if fwd is not None:
        lines.append(f"{fwd}: {'PASSED' if summary['forward_gate']['passed'] else 'FAILED'}")
    return fit_terminal(lines)




# -- the report -----------------------------------------------------------------------------------


def _verdicts(summary: dict[str, Any]) -> Verdicts:
    ok = summary.get("gate_eq48_passed", summary["passed"])
    gated = [n for n, c in summary["cases"].items() if c["gated"]]
    worst = max((max(c["max_error"]) for n, c in summary["cases"].items() if c["gated"]), default=float("nan"))
    which = "the gated case" if len(gated) == 1 else f"the {len(gated)} gated cases"
    lines = [f"Gate, eq. 48: max<sub>t</sub> ε<sub>i</sub> &lt; {100 * summary['gate']:g} % on every axis of "
             f"{which} (worst {sig(100 * worst, 3, style='fixed')} %): {verdict(ok)}"]
    fwd = forward_gate_line(summary, micro="µm")
    if fwd is not None:
        lines.append(f"Gate, {esc(fwd)}: {verdict(summary['forward_gate']['passed'])}")
    agreement = summary.get("engine_agreement", {})
    if agreement:
        from .engines import AGREEMENT_TOLERANCE

        w = max(agreement.values())
        lines.append("Engines against each other (worst eq. 48 over the cases): "
                     + ", ".join(f"{esc(pair)} {e:.2g}" for pair, e in agreement.items())
                     + f": {verdict(bool(w < AGREEMENT_TOLERANCE), f'within {AGREEMENT_TOLERANCE:g}' if w < AGREEMENT_TOLERANCE else f'beyond {AGREEMENT_TOLERANCE:g}')}"
                     " (not gated)")
    return Verdicts(lines)


def _case_table(summary: dict[str, Any]) -> Table:
    _, rows = tables.cases(summary)
    classes = [_result_class(r) for r in rows]
    names = list(summary["cases"])
    cells = [[f"<a href='#case-{esc(r[0])}'>{esc(r[0])}</a>"] + [esc(v) for v in r[1:]] for r in rows]
    return Table(REPORT_HEADER, cells, cell_class=lambda r, k: classes[r] if k == 5 else None,
                 caption=f"One row per case ({', '.join(esc(n) for n in names)}); the link opens the case's "
                         "section. ε<sub>i</sub>: eq. 48, the paper's model against the reference engine; "
                         "ungated cases are reported against the gate, not held to it.",
                 col_widths=(13.5, 6.5, 8, 16, 15, 10, 7, 12, 6, 7.5))


def _method(summary: dict[str, Any]) -> list[Any]:
    fwd = forward_gate_line(summary, micro="µm")
    return [
        Heading("Method and notation", 1, anchor="method"),
        Para("Both models are driven by the same actuated-joint motion q<sub>a</sub>(t) of each case (its TOML "
             "file); the paper's model (screw theory and virtual work, eq. 47) and the multibody engines (a tree "
             "URDF closed by loop constraints, each engine with its own kinematics and dynamics) compute the "
             "motor forces τ<sub>i</sub>, the force motor i exerts on slider i along a<sub>i</sub>, in N."),
        Para("ε<sub>i</sub>(t) = |τ<sub>r,i</sub> − τ<sub>m,i</sub>| / max<sub>t</sub>|τ<sub>r,i</sub>| (eq. 48), "
             "τ<sub>r</sub> the reference engine's forces, τ<sub>m</sub> the paper model's; "
             "ε'<sub>i</sub>(t) = |τ<sub>M,i</sub> − τ<sub>M',i</sub>| / max<sub>t</sub>|τ<sub>M,i</sub>| (eq. 51), "
             "τ<sub>M</sub> = M q̈<sub>a</sub> and τ<sub>M'</sub> = M' q̈<sub>a</sub> with M' = diag M (eqs 49, 50); "
             "share<sub>X,i</sub> = max<sub>t</sub>|τ<sub>X,i</sub>| / max<sub>t</sub>|τ<sub>i</sub>| for X = M "
             "(inertia), V (Coriolis/centripetal), G (gravity) (the paper's |τ<sub>M,i</sub>|<sub>max</sub> / "
             "|τ<sub>i</sub>|<sub>max</sub>, Fig. 11)."),
        Para(f"The gate: max<sub>t</sub> ε<sub>i</sub> &lt; {100 * summary['gate']:g} % on every axis of every gated "
             "case" + (f"; and {esc(fwd)}." if fwd else ".")),
        Para(f"Parameters of the paper's model: <code>{esc(summary.get('params'))}</code>; of the multibody "
             f"model: <code>{esc(summary.get('multibody_params'))}</code>. Engines: "
             f"{esc(', '.join(summary.get('engines', [])))} (reference: {esc(summary.get('reference_engine', ''))})."),
        Para(f"Created {esc(summary.get('created', ''))}; the models computed in "
             f"{summary['timing_s']['models']:.1f} s, the run took {summary['timing_s'].get('total', float('nan')):.1f} s "
             "before the reports.", small=True),
    ]


def build_document(summary: dict[str, Any], results: Sequence[Any], *, interactive_plots: bool = True) -> Document:
    """The report's blocks (module docstring); figures are matplotlib Figures, the HTML's
    interactive fragments beside them."""
    doc = Document("I.Ca.Ro. validation: the paper's model against the multibody engines",
                   subtitle=f"icaro validate, {esc(summary.get('created', ''))}; "
                            f"{len(summary['cases'])} cases; engines {esc(', '.join(summary.get('engines', [])))}")
    doc.add(_verdicts(summary), _case_table(summary))

    doc.add(Heading("The paper's findings and ours", 1, anchor="findings"))
    find_rows = []
    for name, paper, ours in tables.findings(summary)[1]:
        figs = summary["cases"][name].get("paper_figures")
        find_rows.append([f"<b>{esc(name)}</b>" + (f" ({esc(figs)})" if figs else ""), typeset(paper), typeset(ours)])
    doc.add(Table(["case", "the paper's finding", "ours (computed from this run)"], find_rows, align_left=(1, 2),
                  col_widths=(14, 38, 48)))

    shown = next((r for r in results if any(e.native is not None for e in r.engines.values())), None)
    native = None
    if shown is not None:
        native = Plot(native_figure(shown), esc(NATIVE_CAPTION),
                      html=interactive.native_plot(shown) if interactive_plots else None,
                      png_name=f"{shown.case.name}_native")
    doc.add(*engines_blocks(summary, native))

    for r in results:
        c = summary["cases"][r.case.name]
        doc.add(Heading(f"Case {esc(r.case.name)}: {typeset(c['title'])}", 1, anchor=f"case-{r.case.name}"))
        if c.get("description"):
            doc.add(Para(typeset(c["description"])))
        if not c["gated"]:
            doc.add(Para(f"<b>Ungated:</b> {typeset(c['gated_note'])}"))
        doc.add(Para(f"{c['samples']} samples over {c['duration_s']:.3g} s; numbers from: {typeset(c.get('source', ''))}; "
                     f"case file <code>{esc(c['file'])}</code>.", small=True))
        stick = robot_frames(r)
        figs = case_figures(r, stick)
        html_of = {}
        if interactive_plots:
            html_of = {"robot": interactive.robot_view(r, stick), "motion": interactive.motion_plot(r),
                       "error": interactive.forces_plot(r) + interactive.error_plot(r),
                       "contributions": interactive.contributions_plot(r),
                       "diagonal_mass": interactive.diagonal_mass_plot(r), "engines": interactive.engines_plot(r)}
        titles = {"robot": "The robot in 3D", "motion": "The sliders' motion", "error": "Forces and eq. 48",
                  "contributions": "Contributions of eq. 47", "diagonal_mass": "M against M' (eqs 49-51)",
                  "engines": "Each engine over time"}
        for key, fig in figs.items():
            doc.add(Heading(titles[key], 3),
                    Plot(fig, esc(FIGURE_CAPTIONS[key]) + (" In the HTML: drag to rotate, play or scrub the time."
                                                            if key == "robot" else ""),
                         html=html_of.get(key), png_name=f"{r.case.name}_{key}"))
    doc.add(*_method(summary))
    return doc


def write_reports(folder: str | Path, summary: dict[str, Any], results: Sequence[Any]) -> None:
    """Write ``figures/<case>_<figure>.png``, ``report.pdf`` and ``report.html`` into ``folder``."""
    write_document(build_document(summary, results), folder)
