"""The table of ``docs/simulate.md``'s "Measured" from the summaries ``icaro simulate`` wrote
(``make simulate``: ``reports/simulate/no-limits/<robot>/summary.json``, the robots run with
``--no-limits`` at the defaults), rendered there by ``tools/readme.py``: per robot and engine the
largest deviation from the reference, the energy balance, the integrator's steps and the native
path's deviation.
"""

from __future__ import annotations

from typing import Any, Mapping


def _e(x: float | None) -> str:
    return "-" if x is None else f"{x:.2e}"


def table(summaries: Mapping[str, Mapping[str, Any]]) -> str:
    """One row per robot and engine (``{robot: summary}``), the reference first."""
    rows = ["| robot | engine | deviation from the reference (m) | energy balance | steps | native deviation (m) |",
            "|---|---|---|---|---|---|"]
    for robot, s in summaries.items():
        ref = s["reference"]
        for name in sorted(s["engines"], key=lambda n: n != ref):
            e = s["engines"][name]
            native = (e.get("native") or {}).get("max_deviation_m")
            rows.append(f"| {robot} | {name} | {'reference' if name == ref else _e(e['max_deviation_m'])} | "
                        f"{_e(e['energy_balance'])} | {e['steps']} | {_e(native)} |")
    return "\n".join(rows) + "\n"


def closure(summaries: Mapping[str, Mapping[str, Any]]) -> str:
    """The largest closure drift over the robots and engines, in words."""
    drift = max(e["closure_drift"] for s in summaries.values() for e in s["engines"].values())
    durations = sorted({s["integrator"]["duration"] for s in summaries.values()})
    return (f"The closure drifts by at most {drift:.1e} over every sample of every engine ("
            + ", ".join(f"{d:g} s" for d in durations) + " of motion).\n")


__all__ = ["closure", "table"]
