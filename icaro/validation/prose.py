"""The sentences the documents quote from a validation run (summary.json), computed from its
numbers so that their wording follows them (``tools/readme.py`` renders them into README.md and
``docs/*.md``; the tables: :mod:`.tables`). Markdown; the numbers by :mod:`icaro._numbers`.
"""

from __future__ import annotations

import math
from typing import Any

from .._numbers import sig, value_range
from .._prose import and_list
from ..multibody.registry import REFERENCE_ENGINE, REGISTRY, display_name


def gate(s: dict[str, Any]) -> str:
    """The eq. 48 gate's verdict on the gated cases."""
    eq48 = s.get("gate_eq48_passed", s["passed"])
    return f"Gate {100 * s['gate']:g} % on every gated case: {'passed' if eq48 else 'FAILED'}.\n"


def engine_agreement(s: dict[str, Any]) -> str:
    """The engines' worst pairwise agreement over the cases."""
    pairs = s.get("engine_agreement", {})
    text = ", ".join(f"{'/'.join(display_name(n) for n in p.split('/'))} {sig(e)}" for p, e in pairs.items())
    return f"Worst eq. 48 between engines over the cases: {text}.\n"


def engines_forward(s: dict[str, Any]) -> str:
    """Each engine's closure residual and energy balance along its own closed-loop simulation
    (``cases.<c>.forward.<engine>``, every case), worst over the cases."""
    ref = s.get("reference_engine", REFERENCE_ENGINE)
    runs: dict[str, list[tuple[str, dict]]] = {}
    for case, c in s["cases"].items():
        for e, f in c.get("forward", {}).items():
            runs.setdefault(e, []).append((case, f))
    kind = {e.name: e.native_closures for e in REGISTRY}
    worst = max(((e, case, f) for e, fs in runs.items() if e != ref for case, f in fs),
                key=lambda x: abs(x[2]["energy_balance_rel"]), default=None)
    parts = []
    for e, fs in runs.items():
        res = max(f["closure_residual_max"] for _, f in fs)
        en = max(abs(f["energy_balance_rel"]) for _, f in fs)
        who = display_name(e)
        if e == ref:
            parts.insert(0, f"{who}'s closure residual stays under {sig(res)} m and its energy balance within {sig(en)} "
                            "of the energy the motors exchange")
        else:
            energy = "" if worst and e == worst[0] else f" (energy balance within {sig(en)})"
            parts.append(f"{who}'s {kind.get(e, 'welds')} give up to {sig(res)} m{energy}")
    text = "; ".join(parts) + "."
    if worst:
        e, case, f = worst
        others = [abs(g["energy_balance_rel"]) for c, g in runs[e] if c != case]
        text += (f" {display_name(e)}'s is first order in the step: its energy balance misses by up to "
                 f"{sig(100 * max(others))} % on the other cases and {sig(100 * abs(f['energy_balance_rel']))} % on "
                 f"{case}, where its sliders leave the motion by {sig(1e3 * max(f['max_deviation_m']))} mm in "
                 f"{sig(f['window_s'])} s.")
    return text + "\n"


def engines_native(s: dict[str, Any]) -> str:
    """The engines' own closed-chain inverse dynamics (``native_max_error``) against the projected one."""
    worst = [max(v["native_max_error"]) for c in s["cases"].values() for v in c["engines"].values()
             if v.get("native_max_error")]
    if not worst:
        return "No engine's own closed-chain inverse dynamics ran in this run.\n"
    return ("The engines' own closed-chain answers are a finding: MuJoCo's `mj_inverse` at the sliders and Drake's "
            "`CalcInverseDynamics` both return the tree's forces without the welds' share, "
            f"{value_range(worst, 2)} % off (eq. 48 with their answer as τ_r, worst axis, over the cases); the projection "
            "through the welds fixes both.\n")


def forward_exact(s: dict[str, Any]) -> str:
    """How far the exact pair stays inside its gate, and the ungated case's deviation."""
    ref = s.get("reference_engine", REFERENCE_ENGINE)
    gate = s["forward_gate"]["tolerance_m"]
    dev, ungated = [], []
    for c in s["cases"].values():
        f = c.get("forward", {}).get(ref)
        if not f:
            continue
        both = max(max(f["max_deviation_m"]), max(f.get("paper_from_engine", {}).get("max_deviation_m", [0.0])))
        (dev if c["gated"] else ungated).append(both)
    worst = max(dev)
    text = (f"The exact pair stays within {sig(1e6 * worst)} µm, {math.floor(math.log10(gate / worst))} orders of "
            "magnitude inside the gate.")
    if ungated:
        text += (f" On the ungated case every simulation deviates by {sig(1e3 * min(ungated))} mm or more: the paper "
                 "model's forces lack the crosses' weight and inertia that the engines' robot carries, and the other "
                 "way round.")
    return text + "\n"


def reading(s: dict[str, Any]) -> str:
    """What the findings table says, in figures of the run."""
    cases = s["cases"]
    gated = [x for c in cases.values() if c["gated"] for x in c["max_error"]]
    out = [f"- The gated cases agree to {sig(max(gated))} of the peak force at most ({sig(100 * max(gated))} %), i.e. "
           "to round-off: the two models are the same mechanics computed two independent ways (section 9)."]
    facts = []
    if "circle" in cases:
        facts.append(f"τ_M reaches {sig(100 * max(cases['circle']['shares']['inertia']))} % of the force on the circle "
                     "(paper ≈ 20 %)")
    if "fast_circle" in cases:
        fc = cases["fast_circle"]
        facts.append(f"M' errs by {sig(max(fc['eq51_max_overestimate_N']))} N and {sig(100 * max(fc['eq51_max_error']))} % "
                     "on the fast circle (paper 30 N and 18 %)")
    if "harmonic" in cases:
        facts.append(f"τ_V is {value_range(cases['harmonic']['shares']['coriolis'], 1)} % on the harmonic motion, where the "
                     "paper calls it negligible")
    if facts:
        out.append("- The paper's qualitative findings hold: gravity is the largest term in every motion, the inertia "
                   "term grows to about half the force on the fast circle, and the diagonal mass matrix overestimates "
                   "the inertia term. Our magnitudes differ where the paper's unprinted quantities enter (c, e, the "
                   "gravity direction, the motion laws, sections 6 and 8): " + ", ".join(facts) + ".")
    for name, c in cases.items():
        if c["gated"] or not c.get("multibody_neglects") == [] or not c.get("paper_model_neglects"):
            continue
        left = and_list([{"cross": "the U-joint crosses"}.get(b, b) for b in c["paper_model_neglects"]])
        out.append(f"- {name}: the paper's model leaves out {left} (the three crosses translate with the platform, "
                   "so each motor carries their weight divided by √3 plus their inertia), "
                   f"against peak forces of {value_range(c['motor_limits']['max_force'], 3, 1)} N; leaving them out of one "
                   f"model costs {value_range(c['max_error'], 2)} %. The paper's 1 % implies lighter joint members than our "
                   "estimate (or a different CAD); the project reports the figure rather than tune the mass.")
    return "\n".join(out) + "\n"


__all__ = ["engine_agreement", "engines_forward", "engines_native", "forward_exact", "gate", "reading"]
