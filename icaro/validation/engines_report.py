"""The engines section of the validation reports, from summary.json's entries only (no model calls):

- the matrix of pairwise eq. 48 agreement (every engine with every other, and with the paper model);
- each engine's native closed-chain API against the paper model, beside its projected answer: a
  finding, phrased from the numbers (:func:`native_findings`);
- the forward-dynamics cross-validation table (:mod:`.forward`);
- each engine's time per sample of inverse dynamics along every case.

:func:`engines_blocks` gives the section as :mod:`icaro._document` blocks (the same in the HTML
and the PDF).
"""

from __future__ import annotations

import math
from typing import Any

from .. import multibody
from ..multibody.registry import info
from .engines import AGREEMENT_TOLERANCE
from .._numbers import sig
from .tables import FORWARD_HEADER, agreement_matrix, engines, same_parameters
from . import tables

def native_findings(summary: dict[str, Any]) -> list[str]:
    """One sentence per engine with a native closed-chain API: how far it is from the paper model,
    and what the projection through the welds gives instead (both worst over the cases)."""
    out = []
    for name in engines(summary):
        native, projected = [], []
        for case, c in summary["cases"].items():
            e = c.get("engines", {}).get(name)
            if e is None or e["native_max_error"] is None or not same_parameters(summary, c):
                continue
            k = max(range(3), key=lambda i: e["native_max_error"][i])
            native.append((e["native_max_error"][k], case, k + 1))
            projected.append(max(e["max_error"]))
        if not native:
            continue
        worst, case, axis = max(native)
        best = min(native)
        out.append(f"{name}: its native closed-chain answer misses the paper model by {sig(100 * best[0], 3, style='fixed')} % "
                   f"to {sig(100 * worst, 3, style='fixed')} % (eq. 48 with its answer as tau_r; worst on {case}, motor {axis}); the "
                   f"same engine with the welds projected out ([S^T J_c^T][tau_a; lambda] = tau_tree) agrees to "
                   f"{max(projected):.2g}.")
    return out


def _brief(engine: str) -> str:
    """Why an engine's forward dynamics is not held to the exact pair's tolerance, in a few words
    (the registry's facts; :mod:`.forward`)."""
    return info(engine).native_forward_brief if multibody.is_available(engine) else "not installed here"


def forward_note(summary: dict[str, Any]) -> str:
    """The forward-dynamics paragraph: the method, the gate and its verdict, and the engines that
    ran forward but are not gated (from the summary)."""
    g = summary.get("forward_gate", {})
    gated = set(g.get("engines", []))
    ungated = [n for n in engines(summary) if n not in gated
               and any(n in c.get("forward", {}) for c in summary["cases"].values())]
    return (f"Forward dynamics: over the first {g.get('window_s', 0):g} s of each case at a step of "
            f"{1e3 * g.get('step_s', 0):g} ms, the paper model's forces drive each engine's simulation open loop "
            "(paper->engine) and each engine's inverse-dynamics forces drive the paper model's RK4 simulation "
            "(engine->paper); deviations are the sliders' largest distance from the prescribed motion. Gate on "
            f"the exact pair ({', '.join(g.get('engines', []))} and the paper model, both directions, gated cases): "
            f"{1e6 * g.get('tolerance_m', 0):g} um, from RK4's order and step (icaro/validation/forward.py): "
            f"{'PASSED' if g.get('passed') else 'FAILED'}. Energy balance: max |E - E0 - W| over the energy the "
            "motors exchange." + (" " + ", ".join(f"{n} ({_brief(n)})" for n in ungated)
                                  + ": reported, not gated." if ungated else ""))


def engines_blocks(summary: dict[str, Any], native: Any = None) -> list[Any]:
    """The engines section of both reports, as :mod:`icaro._document` blocks: the agreement
    matrix, the native APIs' findings (and ``native``, a :class:`~icaro._document.Plot` of them),
    the forward-dynamics table, the time per sample."""
    from .._document import Heading, Para, Table, esc, typeset

    labels, m = agreement_matrix(summary)
    head, matrix = tables.agreement(summary)
    worst = max((x if math.isfinite(x) else math.inf for row in m for x in row if x is not None), default=None)
    held = "" if worst is None else (
        f" Worst entry {worst:.2g}: {'within' if worst < AGREEMENT_TOLERANCE else '<b>beyond</b>'} the "
        f"{AGREEMENT_TOLERANCE:g} the tests hold every pair to.")
    out: list[Any] = [
        Heading("Multibody engines", 1, anchor="engines"),
        Para(f"Engines run: {esc(', '.join(engines(summary)))}; the reference of the 1 % gate and of the "
             f"τ<sub>r</sub> columns: {esc(str(summary.get('reference_engine', '')))}. Each solves the closed chain "
             "with its own kinematics and dynamics from the same URDF and closure sidecar."),
        Heading("Pairwise agreement", 2),
        Table([esc(x) for x in head], [[f"<b>{esc(row[0])}</b>", *row[1:]] for row in matrix],
              caption="Worst eq. 48 over the cases (dimensionless) of the column's model against the row's; the "
                      f"paper model column: the cases on which both models carry the same parameters.{held}"),
        Heading("The engines' native closed-chain APIs (a finding, not gated)", 2),
    ]
    found = native_findings(summary)
    out += [Para(typeset(x)) for x in found] or [Para("No engine with a native closed-chain API ran.")]
    if native is not None:
        out.append(native)
    out += [Heading("Forward dynamics, cross-validated", 2), Para(typeset(forward_note(summary)))]
    _, rows = tables.forward(summary)
    if rows:
        out.append(Table.of_text(FORWARD_HEADER, rows, header_markup=typeset,
                                 cell_class=lambda r, k: None if k != len(rows[r]) - 1 else
                                 "pass" if rows[r][-1] == "pass" else "fail" if rows[r][-1] == "FAIL" else "ungated"))
    else:
        out.append(Para("Not run (--no-forward)."))
    head, trows = tables.timing(summary)
    out += [Heading("Inverse dynamics, time per sample", 2),
            Table.of_text(head, trows, header_markup=typeset)]
    return out
