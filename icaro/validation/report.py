"""The validation reports: report.html (self-contained: figures embedded as base64 PNG, no network)
and report.pdf (a summary page with the table, the findings beside the paper's, the engines' pages
of :mod:`.engines_report`, then the figures).
"""

from __future__ import annotations

import html
from pathlib import Path
from typing import Any, Sequence

from .._terminal import fit_terminal
from .._report import CELL_COLORS, html_page, html_table, img_figure, png_bytes, text_page, text_table  # first: selects the Agg backend

from matplotlib.backends.backend_pdf import PdfPages
from matplotlib.figure import Figure

from .figures import case_figures, native_figure
from .findings import fmt_num, fmt_pct
from .engines_report import engines_html, engines_pages

FIGURE_CAPTIONS = {
    "error": "Actuator forces of the multibody model (reference) and of the paper's model, and their "
             "eq. 48 error per axis (on a log scale when the errors span decades or sit far below the gate; "
             "the dotted line is the gate).",
    "contributions": "The three contributions of eq. 47 to each motor's force: inertia, Coriolis/centripetal, "
                     "gravity (paper's model).",
    "diagonal_mass": "Inertia term with the full mass matrix M and with its diagonal M' (eqs 49, 50), and the "
                     "eq. 51 error.",
    "sketch": "The robot at a few instants, the platform's path and the workspace cube (frame {0}).",
}


NATIVE_CAPTION = ("The engines' own closed-chain inverse dynamics (native: MuJoCo's mj_inverse at the sliders, "
                  "Drake's CalcInverseDynamics), each engine's answer projected through its welds, and the paper "
                  "model, along the first case with a native answer; how far each lies from the paper model: the "
                  "engines section.")


TABLE_HEADER = ("case", "gated", "samples", "max eq.48 [%] (1/2/3)", "mean eq.48 [%]", "result",
                "max eq.51 [%]", "share M/V/G [%] (max over motors)", "peak |tau| [N]", "limits")


def forward_gate_line(summary: dict[str, Any], micro: str = "um") -> str | None:
    """The forward-dynamics gate in one sentence without its verdict, or None when it did not run."""
    fg = summary.get("forward_gate", {})
    if not fg.get("ran"):
        return None
    return (f"forward dynamics of the exact pair ({', '.join(fg['engines'])} and the paper model) within "
            f"{1e6 * fg['tolerance_m']:g} {micro} over {fg['window_s']:g} s at {1e3 * fg['step_s']:g} ms")


def table_rows(summary: dict[str, Any]) -> list[tuple[str, ...]]:
    """The summary table, one row per case (strings), columns :data:`TABLE_HEADER`."""
    rows = []
    for name, c in summary["cases"].items():
        sh, lim = c["shares"], c["motor_limits"]
        flags = [f for f, on in (("force", lim["force_exceeded"]), ("speed", lim["speed_exceeded"])) if on]
        rows.append((
            name,
            "yes" if c["gated"] else "no",
            str(c["samples"]),
            fmt_pct(c["max_error"], 2),
            fmt_pct(c["mean_error"], 2),
            ("pass" if c["passed"] else "FAIL") if c["gated"] else
            ("under gate (ungated)" if c["passed"] else "over gate (ungated)"),
            fmt_num(100 * max(c["eq51_max_error"])),
            " / ".join(fmt_num(100 * max(sh[k])) for k in ("inertia", "coriolis", "gravity")),
            f"{max(lim['max_force']):.4g}",
            ("exceeded: " + ", ".join(flags)) if flags else "within",
        ))
    return rows


def _result_class(row: Sequence[str]) -> str:
    """"pass", "fail" or "ungated": the colour of a :func:`table_rows` row's result cell."""
    return "pass" if row[5] == "pass" else "ungated" if row[1] == "no" else "fail"


TERMINAL_COLUMNS = (0, 1, 2, 3, 5, 8, 9)
"""The columns of :data:`TABLE_HEADER` the terminal shows (within 100 columns; the reports have all)."""


def format_table(summary: dict[str, Any]) -> str:
    """The summary table as plain text for the terminal, within 100 columns (the columns of
    :data:`TERMINAL_COLUMNS`; report.html, report.pdf and summary.json have every column)."""
    rows = [[r[k] for k in TERMINAL_COLUMNS] for r in table_rows(summary)]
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


# ----------------------------------------------------------------------------------------------


def _summary_page(summary: dict[str, Any]) -> Figure:
    fig = Figure(figsize=(11.69, 8.27))
    verdict = "PASSED" if summary.get("gate_eq48_passed", summary["passed"]) else "FAILED"
    fig.text(0.04, 0.95, "I.Ca.Ro. validation: the paper's model against the multibody model (eq. 48)",
             fontsize=14, weight="bold", va="top")
    info = [
        f"gate: max eq. 48 error < {100 * summary['gate']:g} % on every axis of every gated case: {verdict}",
        f"paper's model parameters: {summary.get('params')}",
        f"multibody parameters: {summary.get('multibody_params')}",
        f"shares: {summary['share_definition']}",
        f"created {summary.get('created', '')}; models computed in {summary['timing_s']['models']:.2f} s",
    ]
    fwd = forward_gate_line(summary)
    if fwd is not None:
        info.insert(1, f"{fwd}: {'PASSED' if summary['forward_gate']['passed'] else 'FAILED'}")
    if summary.get("engines"):
        info.insert(2, f"engines: {', '.join(summary['engines'])} (reference: {summary.get('reference_engine')})")
    for k, line in enumerate(info):
        fig.text(0.04, 0.89 - 0.03 * k, line, fontsize=8.5, va="top")
    ax = fig.add_axes((0.02, 0.05, 0.96, 0.65))
    ax.axis("off")
    rows = table_rows(summary)
    labels = [h.replace(" (", "\n(") for h in TABLE_HEADER]
    chars = [max([len(r[k]) for r in rows] + [max(len(x) for x in labels[k].split("\n"))]) + 2
             for k in range(len(labels))]
    tab = ax.table(cellText=rows, colLabels=labels, loc="upper center", cellLoc="center",
                   colWidths=[w / sum(chars) for w in chars])
    tab.auto_set_font_size(False)
    tab.set_fontsize(7.5)
    tab.scale(1.0, 2.2)
    for (r, col), cell in tab.get_celld().items():
        if r == 0:
            cell.set_facecolor(CELL_COLORS["head"])
            cell.set_height(cell.get_height() * 1.4)
        elif col == 5:
            cell.set_facecolor(CELL_COLORS[_result_class(rows[r - 1])])
    return fig


def _html(summary: dict[str, Any], pngs: dict[str, dict[str, bytes]], native_png: bytes | None = None) -> str:
    e = html.escape
    ok = summary.get("gate_eq48_passed", summary["passed"])
    fwd = forward_gate_line(summary, micro="\u00b5m")
    fwd_line = ""
    if fwd is not None:
        fok = summary["forward_gate"]["passed"]
        fwd_line = (f"<p>{e(fwd[0].upper() + fwd[1:])}: "
                    f"<span class='verdict-{'pass' if fok else 'fail'}'>{'PASSED' if fok else 'FAILED'}</span> "
                    "(<a href='#engines'>engines section</a>)</p>")
    out = ["<h1>I.Ca.Ro. validation: the paper's model against the multibody model</h1>",
           f"<p>Gate: max<sub>t</sub> &epsilon;<sub>i</sub> (eq. 48) &lt; {100 * summary['gate']:g} % on every axis "
           f"of every gated case: <span class='verdict-{'pass' if ok else 'fail'}'>{'PASSED' if ok else 'FAILED'}"
           "</span></p>", fwd_line,
           f"<p>Paper's model parameters: <code>{e(str(summary.get('params')))}</code><br>"
           f"Multibody parameters: <code>{e(str(summary.get('multibody_params')))}</code><br>"
           f"Created {e(summary.get('created', ''))}; models computed in {summary['timing_s']['models']:.2f} s.</p>",
           "<p>&epsilon;<sub>i</sub>(t) = |&tau;<sub>r,i</sub> &minus; &tau;<sub>m,i</sub>| / max<sub>t</sub>"
           "|&tau;<sub>r,i</sub>| (eq. 48), &tau;<sub>r</sub> the multibody reference, &tau;<sub>m</sub> the paper's "
           "model; &epsilon;'<sub>i</sub> = |&tau;<sub>M,i</sub> &minus; &tau;<sub>M',i</sub>| / max<sub>t</sub>"
           f"|&tau;<sub>M,i</sub>| (eq. 51). Shares: {e(summary['share_definition'])}.</p>",
           html_table(TABLE_HEADER, table_rows(summary), cell_class=lambda r, k: _result_class(r) if k == 5 else None)]
    out.append(engines_html(summary))
    if native_png is not None:
        out.append(img_figure(native_png, NATIVE_CAPTION, alt="native closed-chain inverse dynamics"))
    for name, c in summary["cases"].items():
        out.append(f"<h2 id='{e(name)}'>{e(name)}: {e(c['title'])}</h2>")
        if c.get("description"):
            out.append(f"<p>{e(c['description'])}</p>")
        if not c["gated"]:
            out.append(f"<p><b>Ungated:</b> {e(c['gated_note'])}</p>")
        out.append(f"<p><small>Numbers from: {e(c.get('source', ''))} &mdash; case file <code>{e(c['file'])}</code>; "
                   f"{c['samples']} samples over {c['duration_s']:.3g} s.</small></p>")
        figs = f" ({e(c['paper_figures'])})" if c.get("paper_figures") else ""
        out.append("<table class='find'><tr><th>the paper's finding" + figs + "</th><th>ours</th></tr>"
                   f"<tr><td>{e(c['paper_finding'])}</td><td>{e(c['our_finding'])}</td></tr></table>")
        for key, data in pngs.get(name, {}).items():
            out.append(img_figure(data, FIGURE_CAPTIONS[key], alt=f"{name} {key}"))
    return html_page("I.Ca.Ro. validation report", "\n".join(out))


def write_reports(folder: str | Path, summary: dict[str, Any], results: Sequence[Any]) -> None:
    """Write ``figures/<case>_<figure>.png``, ``report.pdf`` and ``report.html`` into ``folder``."""
    folder = Path(folder)
    (folder / "figures").mkdir(exist_ok=True)
    pngs: dict[str, dict[str, bytes]] = {}
    with PdfPages(folder / "report.pdf") as pdf:
        pdf.savefig(_summary_page(summary))
        blocks = []
        for name, c in summary["cases"].items():
            blocks.append((f"{name}: {c['title']}", [
                f"PAPER ({c.get('paper_figures', '')}): {c['paper_finding']}",
                f"OURS: {c['our_finding']}"] + ([] if c["gated"] else [f"UNGATED: {c['gated_note']}"])))
        pdf.savefig(text_page("The paper's findings (docs/model.md section 6) and ours", blocks))
        for page in engines_pages(summary):
            pdf.savefig(page)
        native_png = None
        shown = next((r for r in results if any(e.native is not None for e in r.engines.values())), None)
        if shown is not None:
            fig = native_figure(shown)
            native_png = png_bytes(fig)
            (folder / "figures" / f"{shown.case.name}_native.png").write_bytes(native_png)
            pdf.savefig(fig)
        for r in results:
            pngs[r.case.name] = {}
            for key, fig in case_figures(r).items():
                data = png_bytes(fig)
                (folder / "figures" / f"{r.case.name}_{key}.png").write_bytes(data)
                pngs[r.case.name][key] = data
                pdf.savefig(fig)
        info = pdf.infodict()
        info["Title"] = "I.Ca.Ro. validation report"
    (folder / "report.html").write_text(_html(summary, pngs, native_png), encoding="utf-8")
