"""The control study's tables, each built once from summary.json: ``summary -> (header, rows)``,
cells as plain text (the HTML/PDF report marks them up, the terminal pads them, ``tools/readme.py``
writes them as Markdown). The numbers by :mod:`icaro._numbers`.

The report's and the terminal's: :func:`rms`, :func:`case_detail`, :func:`claims`. The documents'
(README.md, docs/control.md): :func:`rms_compact`, :func:`claims_compact`.
"""

from __future__ import annotations

from typing import Any

from .._numbers import fmt, micrometres, sig

Table = tuple[list[str], list[list[str]]]

SHORT = {
    "pd": "PD",
    "pd_gravity": "PD+G",
    "feedforward": "PD+FF",
    "computed_torque_full": "CT full",
    "computed_torque_no_coriolis": "CT no V",
    "computed_torque_diagonal_mass": "CT M'",
}
"""The controllers' names in the report's and the terminal's column headings (the full names are
in the report's legend)."""

NAMES = {"pd": "PD", "pd_gravity": "PD + gravity", "feedforward": "PD + feedforward",
         "computed_torque_full": "computed torque, full", "computed_torque_no_coriolis": "no Coriolis",
         "computed_torque_diagonal_mass": "diagonal M'"}
"""The controllers' names in the documents."""


def short(name: str) -> str:
    return SHORT.get(name, name)


def name(controller: str) -> str:
    """A controller as the documents name it (:data:`NAMES`)."""
    return NAMES.get(controller, controller)


def rms(summary: dict[str, Any]) -> Table:
    """The RMS tracking error norm, µm: one row per case, one column per controller."""
    ctrls = summary["controllers"]
    rows = []
    for case, runs in summary["cases"].items():
        row = [case]
        for c in ctrls:
            m = runs[c]
            row.append(micrometres(m.get("rms_error_norm_m")) + ("" if m.get("completed") else " (stopped)"))
        rows.append(row)
    return ["case"] + [short(c) for c in ctrls], rows


def case_detail(summary: dict[str, Any], case: str) -> Table:
    """One case: one row per controller (errors, forces, saturation, cost, the step's check)."""
    header = ["controller", "RMS e1/e2/e3 (µm)", "max |e| (µm)", "max |p - p_ref| (µm)", "peak |τ| (N)",
              "saturated (%)", "cost (µs/step)", "h/2 change (%)", "weld residual (m, rad)"]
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
            " / ".join(micrometres(x) for x in m["rms_error_m"]),
            micrometres(max(m["max_error_m"])),
            micrometres(m["platform_error_max_m"]),
            " / ".join(f"{x:.0f}" for x in m["peak_force_n"]),
            " / ".join(f"{100 * x:.2g}" for x in m["saturation_fraction"]),
            f"{m['compute_us']['median']:.1f}",
            change,
            f"{m['closure_residual_max']:.1e}",
        ])
    return header, rows


def claims(summary: dict[str, Any]) -> Table:
    """The paper's three claims beside our measured answers (the ratio of two controllers' RMS
    errors, its range over the cases, the verdict)."""
    header = ["the paper's claim", "measured", "ratio (RMS |e|)", "over the cases", "our answer"]
    rows = []
    for c in summary.get("claims", []):
        rng = c.get("ratio_range")
        rows.append([
            c["paper"],
            f"{short(c['numerator'])} {micrometres(c['rms_numerator_m'])} µm vs {short(c['denominator'])} "
            f"{micrometres(c['rms_denominator_m'])} µm on {c['case']}",
            fmt(c["ratio"], missing="n/a"),
            "n/a" if rng is None else f"{rng[0]:.3g} – {rng[1]:.3g}",
            c["verdict"],
        ])
    return header, rows


def rms_compact(summary: dict[str, Any]) -> Table:
    """The RMS tracking error norm, µm, per case and controller (the documents' names), "stopped"
    for a run that did not complete."""
    ctrls = summary["controllers"]
    rows = [[case] + [sig(1e6 * runs[c]["rms_error_norm_m"], 3) if runs[c].get("completed") else "stopped"
                      for c in ctrls] for case, runs in summary["cases"].items()]
    return ["case"] + [name(c) for c in ctrls], rows


def claims_compact(summary: dict[str, Any]) -> Table:
    """The paper's claims on control, measured: the ratio of two controllers' RMS errors on the
    claim's case, its range over the cases, and the study's verdict (its own sentence)."""
    rows = []
    for c in summary["claims"]:
        lo, hi = c["ratio_range"]
        rows.append([c["paper"], f"{name(c['numerator'])} {sig(1e6 * c['rms_numerator_m'], 3)} µm against "
                                 f"{name(c['denominator'])} {sig(1e6 * c['rms_denominator_m'], 3)} µm on "
                                 f"{c['case']}: ratio {sig(c['ratio'], 3)} ({sig(lo, 3)}–{sig(hi, 3)} over the cases)",
                     c["verdict"]])
    return ["the paper's claim", "measured", "our answer"], rows


__all__ = ["NAMES", "SHORT", "case_detail", "claims", "claims_compact", "name", "rms", "rms_compact", "short"]
