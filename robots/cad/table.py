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

from icaro._prose import measured_on
from icaro.check.cad_table import speed, table


def main(argv: list[str]) -> int:
    folder = Path(argv[0] if argv else "reports/robots/cad")
    summaries = {p.parent.name: json.loads(p.read_text(encoding="utf-8")) for p in sorted(folder.glob("*/summary.json"))}
    print(table(summaries))
    print(speed(summaries, measured_on))  # the words the page has (tools/readme.py)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
