"""The documents' tables of ``icaro check`` over the test robots, built from their summaries
(``make robots``: reports/robots/<robot>/summary.json; robots/check_robots.py's robot_facts.json):
``summaries -> (header, rows)``, cells as plain text (``tools/readme.py`` writes them as Markdown).
The numbers by :mod:`icaro._numbers`. (One robot's report, :mod:`.report`, is built from its
:class:`~.run.CheckResult`, not from these.)
"""

from __future__ import annotations

from typing import Any

from .._numbers import sig
from ..multibody.registry import ENGINES, display_name

Table = tuple[list[str], list[list[str]]]

ROBOTS = ("five_bar_3d", "five_bar_6d", "four_bar", "delta", "leg", "icaro")
"""The test robots in the documents' order."""


def robot_order(summaries: dict[str, Any]) -> list[str]:
    """The robots of a per-robot file in the documents' order (its ``written_by`` key is not one)."""
    return [r for r in ROBOTS if r in summaries] + [r for r in summaries if r not in ROBOTS and r != "written_by"]


def robots(summaries: dict[str, dict[str, Any]]) -> Table:
    """Per robot: the engines' worst pair (and the paper model's), the worst round trip, the idle
    joints' force, each engine's native forward deviation over 0.5 s (µm)."""
    header = ["robot", "worst pair, eq. 48", "worst round trip", "idle force (motors)",
              "native forward over 0.5 s, " + " / ".join(display_name(e) for e in ENGINES) + " (µm)"]
    rows = []
    for r in robot_order(summaries):
        x = summaries[r]
        pair = x["engine_agreement"][x["engine_agreement_worst"]] if x.get("engine_agreement_worst") else None
        worst = sig(pair) if pair is not None else "–"
        if x.get("model"):
            worst += f" (paper model: {sig(x['model']['max_error'])})"
        rt = max(v["round_trip"] for v in x["engines"].values())
        idle = f"{sig(x['idle_force_max'])} N m ({sig(x['motor_force_max'], 3)})" if x["robot"]["idle"] else "–"
        dev = {e: 1e6 * x["engines"][e]["native_forward_deviation_m"] for e in ENGINES if e in x["engines"]}
        native = " / ".join(sig(dev[e], 2 if dev[e] < 1e-3 else 3) if e in dev else "–" for e in ENGINES)
        rows.append([r, worst, sig(rt), idle, native])
    return header, rows


def robot_facts(facts: dict[str, dict[str, Any]]) -> Table:
    """robots/check_robots.py's figures per robot (Pinocchio directly): joints, closures, rows and
    rank, mobility, motors, idle joints, the residual at q = 0, the condition at home, LM's
    iterations from the middle + 0.1."""
    header = ["robot", "joints (fixed)", "closures", "rows", "rank", "redundant", "mobility", "motors", "idle",
              "|r| at q = 0", "condition at home", "LM from middle + 0.1"]
    rows = []
    for r in robot_order(facts):
        x = facts[r]
        closures = " + ".join(f"{n} × {k}" for k, n in x["closures"].items() if n)
        idle = f"{len(x['idle'])}" + (f" ({', '.join(f'`{n}`' for n in x['idle'])})" if 0 < len(x["idle"]) <= 2 else "")
        rows.append([r, f"{x['joints']} ({x['fixed_joints']})", closures, str(x["rows"]), str(x["rank"]),
                     str(x["redundant"]), str(x["mobility"]), str(x["motors"]), idle, f"{x['residual_at_zero']:.3g}",
                     f"{x['condition_at_home']:.3g}",
                     f"{x['lm_perturbed_iterations']} it. → {x['lm_perturbed_residual']:.1e}"])
    return header, rows


__all__ = ["ROBOTS", "robot_facts", "robot_order", "robots"]
