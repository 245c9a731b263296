"""The per-robot tables of ``docs/cad-exports.md`` from the summaries ``icaro check`` wrote
(``make robots``: ``reports/robots/cad/<robot>/summary.json``), rendered there by
``tools/readme.py`` and printed by ``robots/cad/table.py``: the figures of the run (structure,
massless moving bodies, the amplitude run, the worst engine pair, the native forward deviations,
the energy residuals, the native paths' regularisation bound, the gate), and apart from them the µs
per sample, a measurement of the machine (and its load) the summaries name.
"""

from __future__ import annotations

from typing import Any, Callable, Mapping

from .._numbers import fmt as number
from ..multibody.registry import ENGINES  # the engines' columns, in order (P / M / D)

HEADER = ("| robot | joints / rows (rank) / loops | mobility (idle) | massless bodies | amplitude | worst pair (eq. 48) | "
          "native fwd, µm (P / M / D) | energy residual | regularisation ρ (P / M / D) | gate |\n"
          "|---|---|---|---|---|---|---|---|---|---|")


def _per_engine(engines: Mapping[str, Any], key: str, fmt: str, scale: float = 1.0) -> str:
    return " / ".join(number(None if (v := engines.get(e, {}).get(key)) is None else v * scale, fmt)
                      for e in ENGINES)


def row(stem: str, s: Mapping[str, Any]) -> str:
    """One robot's row of :data:`HEADER`."""
    r, eng = s["robot"], s["engines"]
    amplitude = next((n.split(" ")[1] for n in s["notes"] if n.startswith("amplitude ")), "given")
    worst = s["engine_agreement_worst"]
    energy = max(v["energy_residual"] for v in eng.values() if v.get("energy_residual") is not None)
    return (f"| {stem} | {len(r['joints'])} / {r['constraint_rows']} ({r['constraint_rank']}) / {len(r['closures'])} | "
            f"{r['mobility']} ({len(r['idle'])}) | {len(r.get('massless_bodies', []))} | {amplitude} | {worst} {s['engine_agreement'][worst]:.1e} | "
            f"{_per_engine(eng, 'native_forward_deviation_m', '.3g', 1e6)} | {energy:.1e} | "
            f"{_per_engine(eng, 'native_regularisation', '.0e')} | {'passed' if s['gate']['passed'] else 'FAILED'} |")


def table(summaries: Mapping[str, Mapping[str, Any]]) -> str:
    """The figures' table, one row per robot (``{robot: summary}``)."""
    return "\n".join([HEADER, *(row(stem, s) for stem, s in summaries.items())]) + "\n"


def speed(summaries: Mapping[str, Mapping[str, Any]], machine_text: Callable[[dict | None], str]) -> str:
    """The µs per sample (closing plus inverse dynamics) of each robot and engine, and the machine
    they were measured on (``machine_text``: the wording of a summary's ``machine``, its load the
    range over the summaries)."""
    machines = [s["machine"] for s in summaries.values() if s.get("machine")]
    machine = None
    if machines:
        machine = {**machines[0], "load_average": [x for m in machines for x in m.get("load_average", [])]}
    rows = ["| robot | µs per sample, closing plus inverse dynamics (P / M / D) |", "|---|---|"]
    rows += [f"| {stem} | {_per_engine(s['engines'], 'us_per_sample', '.0f')} |" for stem, s in summaries.items()]
    return "\n".join(rows) + f"\n\nMeasured {machine_text(machine)} (the load average as each summary was written).\n"


__all__ = ["ENGINES", "HEADER", "row", "speed", "table"]
