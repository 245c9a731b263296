"""The validation study's tables, each built once from summary.json: ``summary -> (header, rows)``,
cells as plain text (the HTML/PDF reports mark them up, the terminal pads them, ``tools/readme.py``
writes them as Markdown). From summary entries only (no model calls); the numbers by
:mod:`icaro._numbers`.

The reports' and the terminal's: :func:`cases`, :func:`agreement`, :func:`forward`, :func:`timing`,
:func:`findings`. The documents' (README.md, docs/validation.md, docs/engines.md, docs/model.md):
:func:`cases_compact`, :func:`forward_compact`, :func:`native_compact`.
"""

from __future__ import annotations

from typing import Any

from .._numbers import fmt, percents, sig, value_range
from ..multibody.registry import REFERENCE_ENGINE, REGISTRY, display_name

Table = tuple[list[str], list[list[str]]]

PAPER = "paper model"
"""The paper's model's label beside the engines'."""


def engines(summary: dict[str, Any]) -> list[str]:
    """The engines of a run, in the order the cases name them."""
    names: list[str] = []
    for c in summary["cases"].values():
        for n in c.get("engines", {}):
            if n not in names:
                names.append(n)
    return names


def same_parameters(summary: dict[str, Any], c: dict[str, Any]) -> bool:
    """Whether the paper model and the engines carry the same parameter set on case ``c``."""
    return (summary.get("params") == summary.get("multibody_params")
            and sorted(c["paper_model_neglects"]) == sorted(c["multibody_neglects"]))


def agreement_matrix(summary: dict[str, Any]) -> tuple[list[str], list[list[float | None]]]:
    """(labels, matrix): worst eq. 48 over the cases of the row's model against the column's.

    Engines against engines from ``summary["engine_agreement"]``; an engine against the paper model
    from its ``max_error`` over the cases where both carry the same parameters (None if no case does).
    Symmetric by construction (the diagonal is None).
    """
    names = engines(summary)
    labels = names + [PAPER]
    m: list[list[float | None]] = [[None] * len(labels) for _ in labels]
    agreement = summary.get("engine_agreement", {})
    for i, a in enumerate(names):
        for j, b in enumerate(names):
            key = f"{a}/{b}" if f"{a}/{b}" in agreement else f"{b}/{a}"
            if i != j and key in agreement:
                m[i][j] = agreement[key]
        same = [max(c["engines"][a]["max_error"]) for c in summary["cases"].values()
                if a in c.get("engines", {}) and same_parameters(summary, c)]
        if same:
            m[i][-1] = m[-1][i] = max(same)
    return labels, m


TABLE_HEADER = ("case", "gated", "samples", "max eq.48 (%) 1/2/3", "mean eq.48 (%)", "result",
                "max eq.51 (%)", "share M/V/G (%)", "peak |tau| (N)", "limits")
"""The columns of the case table (terminal spelling; :data:`REPORT_HEADER` is the reports')."""

REPORT_HEADER = ("case", "gated", "samples", "max<sub>t</sub> ε<sub>i</sub> (%), i = 1 / 2 / 3",
                 "mean<sub>t</sub> ε<sub>i</sub> (%)", "result (gate on max ε)", "max ε'<sub>i</sub> (%) (eq. 51)",
                 "share<sub>M</sub> / share<sub>V</sub> / share<sub>G</sub> (%), max over i",
                 "peak |τ<sub>i</sub>| (N)", "motor limits")

TERMINAL_COLUMNS = (0, 1, 3, 5, 8, 9)
"""The columns of :data:`TABLE_HEADER` the terminal shows (within 100 columns; the reports have all)."""


def cases(summary: dict[str, Any]) -> Table:
    """The table of the cases, one row per case, columns :data:`TABLE_HEADER` (the reports head
    them :data:`REPORT_HEADER`, the terminal shows :data:`TERMINAL_COLUMNS`)."""
    rows = []
    for name, c in summary["cases"].items():
        sh, lim = c["shares"], c["motor_limits"]
        flags = [f for f, on in (("force", lim["force_exceeded"]), ("speed", lim["speed_exceeded"])) if on]
        rows.append([
            name,
            "yes" if c["gated"] else "no",
            str(c["samples"]),
            percents(c["max_error"], 2, style="fixed"),
            percents(c["mean_error"], 2, style="fixed"),
            ("pass" if c["passed"] else "FAIL") if c["gated"] else
            ("under gate (ungated)" if c["passed"] else "over gate (ungated)"),
            sig(100 * max(c["eq51_max_error"]), 3, style="fixed"),
            " / ".join(sig(100 * max(sh[k]), 3, style="fixed") for k in ("inertia", "coriolis", "gravity")),
            f"{max(lim['max_force']):.4g}",
            ("exceeded: " + ", ".join(flags)) if flags else "within",
        ])
    return list(TABLE_HEADER), rows


FORWARD_HEADER = ("case", "engine", "gated", "paper->engine max deviation [um]", "closure residual (m, rad)",
                  "energy balance (relative)", "engine->paper max deviation [um]", "energy balance (relative)",
                  "result")


def forward(summary: dict[str, Any]) -> Table:
    """The forward-dynamics table, one row per (case, engine), columns :data:`FORWARD_HEADER`."""
    rows = []
    for case, c in summary["cases"].items():
        for name, f in c.get("forward", {}).items():
            if "error" in f:
                rows.append([case, name, "yes" if f["gated"] else "no", "failed: " + f["error"], "", "", "", "",
                             "FAIL" if f["gated"] else "-"])
                continue
            back = f["paper_from_engine"]
            verdict = ("pass" if f["within_tolerance"] else "FAIL") if f["gated"] else (
                "within" if f["within_tolerance"] else "beyond") + " tol."
            rows.append([case, name, "yes" if f["gated"] else "no",
                         sig(1e6 * max(f["max_deviation_m"]), 3, style='fixed'), f"{f['closure_residual_max']:.2g}",
                         f"{f['energy_balance_rel']:.2g}", sig(1e6 * max(back["max_deviation_m"]), 3, style='fixed'),
                         f"{back['energy_balance_rel']:.2g}", verdict])
    return list(FORWARD_HEADER), rows


def timing(summary: dict[str, Any]) -> Table:
    """µs per sample of each engine's inverse dynamics along each case."""
    names = engines(summary)
    rows = []
    for case, c in summary["cases"].items():
        rows.append([case, str(c["samples"])] + [
            sig(c["engines"][n]["us_per_sample"], 3, style="fixed") if n in c.get("engines", {}) else "-" for n in names])
    return ["case", "samples"] + [f"{n} (µs/sample)" for n in names], rows


def findings(summary: dict[str, Any]) -> Table:
    """The paper's finding and ours per case, the sentences ``icaro validate`` writes
    (``paper_finding``, ``our_finding``: :mod:`.findings`), in the code's ASCII notation."""
    rows = [[name, c["paper_finding"], c["our_finding"]] for name, c in summary["cases"].items()]
    return ["case", "the paper's finding", "ours"], rows


def agreement(summary: dict[str, Any]) -> Table:
    """The matrix of :func:`agreement_matrix` as a table, 2 significant digits ("-": no figure)."""
    labels, m = agreement_matrix(summary)
    return [""] + labels, [[lab] + [fmt(x, ".2g") for x in row] for lab, row in zip(labels, m)]


# -- the documents' -------------------------------------------------------------------------------


def cases_compact(summary: dict[str, Any]) -> Table:
    """Per case: gated, eq. 48 per axis, the three terms' shares (ranges over the motors), eq. 51,
    the peak force."""
    rows = []
    for name, c in summary["cases"].items():
        sh = c["shares"]
        rows.append([name, "yes" if c["gated"] else "no", percents(c["max_error"]),
                     " / ".join(value_range(sh[k]) for k in ("inertia", "coriolis", "gravity")),
                     sig(100 * max(c["eq51_max_error"]), 3), f"{max(c['motor_limits']['max_force']):.0f}"])
    return ["case", "gated", "max eq. 48 (%), axes 1/2/3",
            "τ_M / τ_V / τ_G share of max|τ| (%), range over the motors", "max eq. 51 (%)", "peak |τ| (N)"], rows


def forward_compact(summary: dict[str, Any], *, ungated: bool = False) -> Table:
    """Per gated case (every case with ``ungated``): each engine's deviation from the motion when the
    paper model's forces drive it, µm, and the paper model's when the reference engine's drive it."""
    engines_ = [n for n in summary.get("engines", []) if any(n in c.get("forward", {})
                                                            for c in summary["cases"].values())]
    ref = summary.get("reference_engine", REFERENCE_ENGINE)
    rows = []
    for name, c in summary["cases"].items():
        f = c.get("forward", {})
        if not (c["gated"] or ungated) or not f:
            continue
        cells = [sig(1e6 * max(f[n]["max_deviation_m"])) if n in f and "max_deviation_m" in f[n] else "–"
                 for n in engines_]
        back = f.get(ref, {}).get("paper_from_engine", {}).get("max_deviation_m")
        rows.append([name, *cells, sig(1e6 * max(back)) if back else "–"])
    return (["case"] + [f"{display_name(n)} (µm)" for n in engines_] + [f"{display_name(ref)} τ → paper model (µm)"],
            rows)


def native_compact(summary: dict[str, Any]) -> Table:
    """Per gated case, each engine's own closed-chain inverse dynamics against the paper model
    (eq. 48, worst motor) beside the projected answers' worst."""
    native = [e for e in summary["engines"] if any(c["engines"].get(e, {}).get("native_max_error")
                                                   for c in summary["cases"].values())]
    api = {e.name: f"{e.display} `{e.native_inverse_api}`" for e in REGISTRY}
    rows = []
    for case, c in summary["cases"].items():
        if not c["gated"]:
            continue
        proj = max(max(v["max_error"]) for v in c["engines"].values())
        rows.append([case] + [f"{100 * max(c['engines'][e]['native_max_error']):.0f} %" for e in native]
                    + [f"≤ {sig(proj)}"])
    return ["case"] + [api.get(e, display_name(e)) for e in native] + ["projected answers, any engine"], rows


__all__ = ["FORWARD_HEADER", "PAPER", "REPORT_HEADER", "TABLE_HEADER", "TERMINAL_COLUMNS", "agreement",
           "agreement_matrix", "cases", "cases_compact", "engines", "findings", "forward", "forward_compact",
           "native_compact", "same_parameters", "timing"]
