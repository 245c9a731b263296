"""Print the per-robot tables of docs/cad-exports.md from the summaries ``icaro check`` wrote
(``icaro.check.cad_table``; ``make readme`` renders the same into the page).

``.venv/bin/python robots/cad/table.py [FOLDER]``: FOLDER holds one ``<robot>/summary.json`` per robot
(default ``reports/robots/cad``, where ``make robots`` writes them); one Markdown row per robot found:
structure, massless moving bodies, amplitude run, worst engine pair, native forward deviations, energy residuals and
the native paths' regularisation bound, per engine (Pinocchio / MuJoCo / Drake); then the µs per sample.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from icaro.check.cad_table import speed, table


def _machine(m: dict | None) -> str:
    if not m:
        return "on a machine the summaries do not describe"
    load = [x for x in m.get("load_average", []) if x is not None]
    return (f"on a {m.get('cpus')}-core {m.get('cpu_model') or m.get('processor')}"
            + (f" at a load average of {min(load):.2g} to {max(load):.2g}" if load else ""))


def main(argv: list[str]) -> int:
    folder = Path(argv[0] if argv else "reports/robots/cad")
    summaries = {p.parent.name: json.loads(p.read_text(encoding="utf-8")) for p in sorted(folder.glob("*/summary.json"))}
    print(table(summaries))
    print(speed(summaries, _machine))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
