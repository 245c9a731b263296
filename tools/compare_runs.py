"""Compare the figures of two runs: every number of two summaries (JSON), or of every summary in two
folders, matched by key path; a refactor that claims "every figure unchanged" is shown by this.

    python tools/compare_runs.py BEFORE AFTER [--rtol 1e-9] [--floor 1e-11]

Two numbers agree when they are within ``rtol`` relative of the larger, or both are round-off: of at
most ``floor`` in magnitude (the relative errors and residuals the summaries report, 1e-16 to 1e-12
on exact maths, change in their last digits with any change of operation order; a real change of
the maths moves them past 1e-9). Timings, load averages, machine facts and paths are skipped (their
keys, :data:`SKIPPED`): they are the run's, not the code's. Exit 0 when every figure agrees, 1 with
one line per disagreement, 2 on bad input.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
from pathlib import Path
from typing import Any, Iterator

SKIPPED = re.compile(r"(^|_)(us|ms|s|seconds|time|times|wall|load|machine|python|numpy|version|versions|date|"
                     r"host|cpu|clock|path|paths|out|outputs|urdf|file|files|generated|started|elapsed|range)(_|$)"
                     r"|per_sample|per_second|timing|duration_s|_us_|speed|cost_fraction", re.IGNORECASE)
"""Keys whose values are the run's (timings, machine, paths), not the code's figures."""


def _numbers(x: Any, path: str = "") -> Iterator[tuple[str, Any]]:
    if isinstance(x, dict):
        for k, v in x.items():
            if SKIPPED.search(str(k)):
                continue
            yield from _numbers(v, f"{path}.{k}" if path else str(k))
    elif isinstance(x, list):
        for k, v in enumerate(x):
            yield from _numbers(v, f"{path}[{k}]")
    else:
        yield path, x


def agree(a: Any, b: Any, rtol: float, floor: float) -> bool:
    """Whether two leaves agree (numbers by the module's rule; anything else by equality)."""
    if isinstance(a, bool) or isinstance(b, bool) or not isinstance(a, (int, float)) or not isinstance(b, (int, float)):
        return a == b
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    if a == b:
        return True
    return abs(a - b) <= rtol * max(abs(a), abs(b)) or max(abs(a), abs(b)) <= floor


def figures(summary: Any) -> dict[str, Any]:
    """Key path -> leaf of a parsed summary, the run's own keys (:data:`SKIPPED`) left out."""
    return dict(_numbers(summary))


def compare(before: Any, after: Any, rtol: float = 1e-9, floor: float = 1e-11) -> list[str]:
    """The disagreements of two parsed summaries, one line each."""
    x, y = figures(before), figures(after)
    out = [f"{k}: only before" for k in x if k not in y] + [f"{k}: only after" for k in y if k not in x]
    out += [f"{k}: {x[k]!r} before, {y[k]!r} after" for k in x if k in y and not agree(x[k], y[k], rtol, floor)]
    return out


def _load(path: Path) -> Any:
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise SystemExit(f"compare_runs: {path}: cannot read it as JSON ({exc})")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("before", type=Path)
    p.add_argument("after", type=Path)
    p.add_argument("--rtol", type=float, default=1e-9)
    p.add_argument("--floor", type=float, default=1e-11)
    a = p.parse_args(argv)
    if a.before.is_dir() != a.after.is_dir():
        print("compare_runs: give two files or two folders", file=sys.stderr)
        return 2
    pairs = ([(a.before, a.after)] if a.before.is_file() else
             [(f, a.after / f.relative_to(a.before)) for f in sorted(a.before.rglob("*.json"))])
    if not pairs:
        print(f"compare_runs: no JSON file in {a.before}", file=sys.stderr)
        return 2
    bad = compared = 0
    for f, g in pairs:
        if not g.is_file():
            print(f"{g}: missing (beside {f})")
            bad += 1
            continue
        before = _load(f)
        compared += len(figures(before))
        lines = compare(before, _load(g), a.rtol, a.floor)
        bad += len(lines)
        for line in lines:
            print(f"{g}: {line}")
    n = len(pairs)
    print(f"compare_runs: {n} summar{'y' if n == 1 else 'ies'}, {compared} figures, "
          f"{bad} disagreement{'s' * (bad != 1)}")
    return 1 if bad else 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except BrokenPipeError:  # its output piped into head: what was read is what was wanted
        sys.exit(0)
