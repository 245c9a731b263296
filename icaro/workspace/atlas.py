"""The atlas of ``make workspace`` as the documents quote it (``docs/workspace.md``, rendered by
``tools/readme.py`` from ``reports/workspace/<robot>/summary.json``): the table of the test robots,
the workers' rates, and what I.Ca.Ro.'s run says of the paper's statements. Every figure is read
from the summaries (:func:`icaro.workspace.outputs.summary`); the wording follows the numbers.
"""

from __future__ import annotations

import math
from typing import Any, Callable, Mapping

from .._numbers import minus, sig

TIE = 1e-9
"""Relative difference within which two motors' worst static forces are the same figure (a
symmetric robot's motors differ by round-off: the first of them is named)."""

LABELS = {"icaro": "I.Ca.Ro."}
"""A robot's name in the documents, where it is not its file's."""


def _g(x: float, d: int = 2) -> str:
    """``d`` significant digits, an exponent only below 1e-3, a leading minus typeset (−)."""
    return minus(sig(x, d))


def _span(xs: list[float]) -> str:
    """``a to b`` of the smallest and the largest, or one figure when they print alike."""
    a, b = _g(min(xs)), _g(max(xs))
    return a if a == b else f"{a} to {b}"


def _prismatic(s: Mapping[str, Any]) -> bool:
    """The motors are sliders (their force columns in N, not N m)."""
    return all(w["column"].endswith("_N") for w in s["worst_motor_force"])


def worst_static(s: Mapping[str, Any]) -> tuple[str, float, bool]:
    """(motor, force, every motor the same) of the largest |static force| over the motors: the
    first motor within :data:`TIE` of the largest."""
    forces = [(w["motor"], w["static"]) for w in s["worst_motor_force"] if w.get("static") is not None]
    top = max(abs(f) for _, f in forces)
    motor, force = next((m, f) for m, f in forces if abs(f) >= top * (1 - TIE))
    return motor, force, all(abs(f) >= top * (1 - TIE) for _, f in forces)


def _label(name: str, s: Mapping[str, Any]) -> str:
    sm = s["sampling"]
    rates = []
    if sm.get("velocity"):
        rates.append(f"{_g(sm['velocity'], 3)} {'m/s' if _prismatic(s) else 'rad/s'}")
    if sm.get("acceleration"):
        rates.append(f"{_g(sm['acceleration'], 3)} {'m/s²' if _prismatic(s) else 'rad/s²'}")
    return LABELS.get(name, name) + (f" ({', '.join(rates)})" if rates else "")


def atlas_table(summaries: Mapping[str, Mapping[str, Any]]) -> str:
    """One row per robot: its structure, the sampling, the samples' statuses and flags, the worst
    static force, the engines' largest disagreement."""
    rows = ["| robot | joints | motors | end frame | samples | on home's branch | other branch / not reached / not "
            "assembled | parallel / serial flags | worst static force (N or N m) | cross-check (max rel.) |",
            "|---" * 10 + "|"]
    for name, s in summaries.items():
        c, r = s["counts"], s["robot"]
        motor, force, _ = worst_static(s)
        errors = [a["max_error"] for a in s["agreement"]["engines"].values() if a.get("max_error") is not None]
        rows.append(f"| {_label(name, s)} | {len(r['home'])} | {len(r['motors'])} | `{r['end']}` | {c['samples']} | "
                    f"{_g(100 * s['fractions']['assembled'], 3)} % | {c['other']} / {c['unreached']} / {c['none']} | "
                    f"{c['parallel']} / {c['serial']} | {motor}: {_g(force, 4)} | "
                    f"{_g(max(errors)) if errors else '–'} |")
    return "\n".join(rows) + "\n"


def atlas_speed(summaries: Mapping[str, Mapping[str, Any]], machine_text: Callable[[dict | None], str]) -> str:
    """The workers' rates of the atlas' runs, and the machine and load they were measured on
    (``machine_text``: the documents' wording of a summary's ``machine``)."""
    rates = [(n, s["speed"]["samples_per_cpu_second"]) for n, s in summaries.items()
             if s["speed"].get("samples_per_cpu_second")]
    walls = [s["speed"]["wall_seconds"] for s in summaries.values() if s["speed"].get("wall_seconds")]
    machines = [s["machine"] for s in summaries.values() if s.get("machine")]
    machine = None
    if machines:
        loads = [x for m in machines for x in m.get("load_average", [])]
        machine = {**machines[0], "load_average": loads}
    return ("Samples per CPU second of a worker process, its Dask threads included: "
            + ", ".join(f"{LABELS.get(n, n)} {r:.0f}" for n, r in rates)
            + f"; a robot's samples and their cross-check took {_span(walls)} s of wall time on "
            f"{_span([s['speed']['workers'] for s in summaries.values()])} worker processes {machine_text(machine)}.\n")


def icaro_findings(summaries: Mapping[str, Mapping[str, Any]], robot: str = "icaro") -> str:
    """What I.Ca.Ro.'s run finds of the paper's statements (``docs/model.md``): where it assembles,
    its condition number over the cube, its peak static force and the bound over every motion,
    against the motors' force."""
    from ..params import load_params

    s = summaries[robot]
    c, cond = s["counts"], s["condition"]
    limit = load_params().max_force
    everywhere = c["home"] == c["samples"] and not c["outside_limits"]
    where = ("every sample assembles on home's branch inside every joint limit" if everywhere else
             f"{c['home']} of {c['samples']} samples assemble on home's branch ({c['outside_limits']} outside a joint "
             "limit)")
    flags = "none is flagged singular" if not c["singular"] else f"{c['singular']} are flagged singular"
    _, static, _ = worst_static(s)
    bound = max(w["bound"] for w in s["worst_motor_force"] if w.get("bound") is not None)
    at = next(w for w in s["worst_motor_force"] if w.get("bound") == bound)["bound_at"]
    point = f"({', '.join(_g(v, 3) for v in at.values())})"
    ends = [r for r in s["sampling"]["ranges"].values()]
    if len(ends) == len(at) and all(min(abs(v - lo), abs(v - hi)) <= TIE * (hi - lo) for v, (lo, hi) in zip(at.values(), ends)):
        point = "the cube's corner " + point
    sm = s["sampling"]
    return (f"- {where}, {flags}, and the condition number stays between {_g(cond['min'], 3)} and "
            f"{_g(cond['max'], 3)} over the cube{' (no singularity near)' if not c['singular'] else ''};\n"
            f"- the static force of a slider against gravity (−9.81 (1, 1, 1)/√3 m/s²) peaks at {_g(static, 3)} N, "
            f"{'under' if abs(static) < limit else 'above'} the motors' {limit:g} N; on the cube's diagonal the "
            "three sliders carry the same load (the test, to 1e-9);\n"
            f"- the bounds over every motion with |q̇_j| ≤ {_g(sm['velocity'], 3)} m/s and |q̈_j| ≤ "
            f"{_g(sm['acceleration'], 3)} m/s² on each slider at once reach {_g(bound, 4)} N at {point}: "
            + (f"above {limit:g} N, which the paper states for its trajectories, not as a bound over every motion "
               f"(all three sliders at {_g(sm['velocity'], 3)} m/s move the platform at "
               f"{_g(math.sqrt(3) * sm['velocity'], 3)} m/s, and the velocity term is an enclosure).\n"
               if bound > limit else f"within the motors' {limit:g} N.\n"))


__all__ = ["LABELS", "TIE", "atlas_speed", "atlas_table", "icaro_findings", "worst_static"]
