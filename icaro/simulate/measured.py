"""The table of ``docs/simulate.md``'s "Measured" from the summaries ``icaro simulate`` wrote
(``make simulate``: ``reports/simulate/no-limits/<robot>/summary.json``, the robots run with
``--no-limits`` at the defaults), rendered there by ``tools/readme.py``: per robot and engine the
largest deviation from the reference, the energy balance, the integrator's steps and the native
path's deviation.
"""

from __future__ import annotations

from typing import Any, Mapping

from .._numbers import fmt


def _e(x: float | None) -> str:
    return fmt(x, ".2e")


def _whole(s: Mapping[str, Any]) -> bool:
    """The run went its whole duration in every engine (no event stopped it)."""
    return not any(e.get("stopped") for e in s["engines"].values())


def table(summaries: Mapping[str, Mapping[str, Any]]) -> str:
    """One row per robot and engine (``{robot: summary}``) of the runs that went their whole
    duration, the reference first."""
    rows = ["| robot | engine | deviation from the reference (m) | energy balance | steps | native deviation (m) |",
            "|---|---|---|---|---|---|"]
    for robot, s in summaries.items():
        if not _whole(s):
            continue
        ref = s["reference"]
        for name in sorted(s["engines"], key=lambda n: n != ref):
            e = s["engines"][name]
            native = (e.get("native") or {}).get("max_deviation_m")
            rows.append(f"| {robot} | {name} | {'reference' if name == ref else _e(e['max_deviation_m'])} | "
                        f"{_e(e['energy_balance'])} | {e['steps']} | {_e(native)} |")
    return "\n".join(rows) + "\n"


def closure(summaries: Mapping[str, Mapping[str, Any]]) -> str:
    """The largest closure drift over the table's robots and engines, in words."""
    whole = [s for s in summaries.values() if _whole(s)]
    drift = max(e["closure_drift"] for s in whole for e in s["engines"].values())
    durations = sorted({s["integrator"]["duration"] for s in whole})
    return (f"The closure drifts by at most {drift:.1e} over every sample of every engine ("
            + ", ".join(f"{d:g} s" for d in durations) + " of motion).\n")


def stopped(summaries: Mapping[str, Mapping[str, Any]]) -> str:
    """The runs an event stopped (a singular passage, a limit): where, each engine's steps, the
    other engines' deviations from the reference, the energy balances."""
    out = []
    for robot, s in summaries.items():
        if _whole(s):
            continue
        ref, eng = s["reference"], s["engines"]
        names = sorted(eng, key=lambda n: n != ref)
        times = {e["t_end"] for e in eng.values()}
        what = eng[ref].get("stopped") or "an event"
        why = "its singular passage" if "singular" in what or "condition number" in what else "an event"
        at = what.split(" at t = ", 1)[1].split(" ", 1)[0] if " at t = " in what else f"{min(times):g}"
        same = all((e.get("stopped") or "").find(f"t = {at} s") >= 0 for e in eng.values())
        energies = sorted({f"{abs(e['energy_balance']):.1e}" for e in eng.values()})
        out.append(f"`robots/{robot}.urdf` stops at {why} at t = {at} s "
                   + ("in all three engines" if same and len(eng) == 3 else "in the reference")
                   + f" ({', '.join(str(eng[n]['steps']) for n in names[:-1])} and {eng[names[-1]]['steps']} steps), "
                   + "deviations " + " and ".join(f"{eng[n]['max_deviation_m']:.1e} m ({_display(n)})" for n in names[1:])
                   + ", energy balances " + (energies[0] if len(energies) == 1 else f"{energies[0]} to {energies[-1]}")
                   + ".")
    return " ".join(out) + "\n" if out else "No run stopped before its end.\n"


def _display(name: str) -> str:
    from ..multibody.registry import display_name

    return display_name(name)


__all__ = ["closure", "stopped", "table"]
