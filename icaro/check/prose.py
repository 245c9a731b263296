"""The sentences the documents quote from ``icaro check`` over the test robots (their summaries),
computed from their numbers so that their wording follows them (``tools/readme.py`` renders them
into robots/README.md and ``docs/*.md``; the tables: :mod:`.tables`). Markdown; the numbers by
:mod:`icaro._numbers`.
"""

from __future__ import annotations

from typing import Any

from .._numbers import sig
from .._prose import and_list
from .tables import robot_order


def leg_structure(s: dict[str, Any]) -> str:
    r = s["leg"]["robot"]
    idle = f" + {len(r['idle'])} idle ({', '.join(f'`{n}`' for n in r['idle'])})" if r["idle"] else ""
    return (f"For the leg of `robots/` (`icaro check robots/leg.urdf --structure`; `make robots` writes its "
            f"`summary.json`): {len(r['joints'])} joints, {r['constraint_rows']} rows of rank {r['constraint_rank']} "
            f"({r['redundant_rows']} redundant), mobility {r['mobility']} = {len(r['motors'])} motors{idle}, "
            f"condition {sig(r['condition_at_home'])}, residual {sig(r['home_residual'], 1)}.\n")


def facts_note(s: dict[str, Any]) -> str:
    """Under robots/check_robots.py's table: the condition number, the sweep, the residual at the middle."""
    order = robot_order(s)
    inside = all(s[r]["sweep_worst_limit_excess"] <= 0 for r in order)
    sweep = {r: s[r]["sweep_worst_condition"] for r in order}
    centred = [r for r in order if s[r]["lm_iterations"] == 0]
    off = [r for r in order if s[r]["lm_iterations"] > 0]
    text = (f"The condition number is that of the dependent columns of J_c over all its rows (σ_max / σ_min; the "
            f"library's is the 1-norm one of the square block of the rows kept). Along the ±25 % sweep of "
            f"the motors {'every joint stays inside its limits' if inside else 'a joint leaves its limits'} and the "
            f"worst condition is {and_list([f'{sweep[r]:.3g}' for r in order])}.")
    if centred:
        res = [s[r]["residual_at_middle"] for r in centred]
        text += (f" At the middle of the limits the residual of {and_list(centred)} is {sig(min(res), 1)} to "
                 f"{sig(max(res), 1)} (the design pose, written in full precision)")
    for r in off:
        x = s[r]
        text += (f"; {r}'s limits are not centred on its home (residual {sig(x['residual_at_middle'], 1)} at their "
                 f"middle, assembled by LM in {x['lm_iterations']} iterations, {sig(x['max_from_middle'])} rad or m "
                 "from the middle)")
    return text + ".\n"


def delta(s: dict[str, Any]) -> str:
    """The Delta robot's round trip against the others'."""
    rt = {r: max(v["round_trip"] for v in x["engines"].values()) for r, x in s.items()}
    others = [v for r, v in rt.items() if r != "delta"]
    if "delta" not in rt or not others:
        return "The Delta robot has not run.\n"
    gate = s["delta"]["gate"]["tolerance"]
    within = "still within" if rt["delta"] <= gate else "beyond"
    return (f"The Delta's round trip ({sig(rt['delta'])}, against {sig(max(others))} at most on the other robots) is the "
            "rods' spin: an axial inertia of 3.6e-8 kg m² beside 1e-2 on the motors makes the mechanism's mass matrix "
            f"NᵀMN ill-conditioned (round-off in the idle coordinates' accelerations), {within} the {gate:.0e} gate. "
            "The native forward paths are findings, not gated: MuJoCo's and Drake's closures are compliant (soft "
            "equality constraints; SAP's regularised welds and balls), Pinocchio's is its constraint solver.\n")


__all__ = ["delta", "facts_note", "leg_structure"]
