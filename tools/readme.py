"""The README's result tables, rendered from the files the commands write (``make readme``).

Every block of README.md between ``<!-- icaro:NAME from FILE -->`` and ``<!-- /icaro:NAME -->``
is the rendering of :data:`BLOCKS` [NAME] on FILE (a summary the commands write: ``make validate``
-> reports/latest/summary.json, ``make identify``, ``make control``, ``make bench``), so a figure the
README quotes is the latest run's, never typed by hand::

    python tools/readme.py            # rewrite the blocks whose file exists; say which are missing
    python tools/readme.py --check    # exit 1 when a block differs from its file beyond the noise

:func:`compare` is the noise rule ``tests/test_readme_figures.py`` applies too: the same numbers in
the same order, each within the room of its noise class (:data:`NOISE`: round-off figures within
a factor 3, timings within a factor 2, the rest to their printed digits).
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
from pathlib import Path
from typing import Any, Callable

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
BLOCK = re.compile(r"(<!-- icaro:(?P<name>[\w-]+) from (?P<file>\S+) -->\n)(?P<body>.*?)(<!-- /icaro:(?P=name) -->)", re.S)


def _g(x: float, d: int = 2) -> str:
    """``d`` significant digits; an exponent only below 1e-3 (8.0e-14), none for large figures (1070)."""
    a = abs(x)
    if a == 0 or not math.isfinite(x):
        return f"{x:g}"
    if a < 1e-3:
        return f"{x:.{d - 1}e}"
    if a >= 10 ** d:
        return f"{x:.0f}"
    return f"{x:.{d}g}"


def _pct(xs: list[float], d: int = 2) -> str:
    return " / ".join(_g(100 * x, d) for x in xs)


def _range(xs: list[float], d: int = 2, scale: float = 100.0) -> str:
    lo, hi = min(xs) * scale, max(xs) * scale
    a, b = _g(lo, d), _g(hi, d)
    return a if a == b else f"{a}–{b}"


# -- the blocks ----------------------------------------------------------------------------------


def validation_table(s: dict[str, Any]) -> str:
    rows = ["| case | gated | max eq. 48 (%), axes 1/2/3 | τ_M / τ_V / τ_G share of max\\|τ\\| (%), range over the motors "
            "| max eq. 51 (%) | peak \\|τ\\| (N) |", "|---|---|---|---|---|---|"]
    for name, c in s["cases"].items():
        sh = c["shares"]
        rows.append(f"| {name} | {'yes' if c['gated'] else 'no'} | {_pct(c['max_error'])} | "
                    + " / ".join(_range(sh[k]) for k in ("inertia", "coriolis", "gravity"))
                    + f" | {_g(100 * max(c['eq51_max_error']), 3)} | {max(c['motor_limits']['max_force']):.0f} |")
    eq48 = s.get("gate_eq48_passed", s["passed"])
    rows.append("")
    rows.append(f"Gate {100 * s['gate']:g} % on every gated case: {'passed' if eq48 else 'FAILED'}.")
    return "\n".join(rows) + "\n"


_ENGINE = {"pinocchio": "Pinocchio", "mujoco": "MuJoCo", "drake": "Drake"}


def engine_agreement(s: dict[str, Any]) -> str:
    pairs = s.get("engine_agreement", {})
    text = ", ".join(f"{'/'.join(_ENGINE.get(n, n) for n in p.split('/'))} {_g(e)}" for p, e in pairs.items())
    return f"Worst eq. 48 between engines over the cases: {text}.\n"


def forward_table(s: dict[str, Any]) -> str:
    engines = [n for n in s.get("engines", []) if any(n in c.get("forward", {}) for c in s["cases"].values())]
    ref = s.get("reference_engine", "pinocchio")
    rows = ["| case | " + " | ".join(f"{_ENGINE.get(n, n)} (µm)" for n in engines)
            + f" | {_ENGINE.get(ref, ref)} τ → paper model (µm) |", "|---" * (len(engines) + 2) + "|"]
    for name, c in s["cases"].items():
        f = c.get("forward", {})
        if not c["gated"] or not f:
            continue
        cells = [_g(1e6 * max(f[n]["max_deviation_m"])) if n in f and "max_deviation_m" in f[n] else "–" for n in engines]
        back = f.get(ref, {}).get("paper_from_engine", {}).get("max_deviation_m")
        rows.append(f"| {name} | " + " | ".join(cells) + f" | {_g(1e6 * max(back)) if back else '–'} |")
    return "\n".join(rows) + "\n"


def _minus(text: str) -> str:
    return text.replace("-", "−") if text.startswith("-") else text


def identify_table(s: dict[str, Any]) -> str:
    rows = ["| base parameter | true | identified ± σ | reference set |", "|---|---|---|---|"]
    for p in s["base_parameters"]:
        n = p["name"]
        unit = "kg m²" if n.startswith("I") else "kg m" if n[:1] == "m" and n[1:2] in ("x", "y", "z") else "kg"
        decimals = max(0, 1 - math.floor(math.log10(p["sigma"]))) if p["sigma"] > 0 else 6
        true, ident, ref = (_minus(f"{p['true']:.6g}"), _minus(f"{p['identified']:.{decimals}f}"),
                            _minus(f"{p['reference']:.6g}"))
        rows.append(f"| {n} ({unit}) | {true} | {ident} ± {p['sigma']:.2g} | {ref} |")
    cn = s["condition_number"]
    worst = max(abs(p["error_over_sigma"]) for p in s["base_parameters"])
    rows += ["", f"Condition number of the exciting motion {cn['excitation']:.3g}, of the paper's harmonic case "
                 f"{cn['harmonic']:.3g}; every identified value within {worst:.2g} σ of the true one."]
    return "\n".join(rows) + "\n"


def identify_crosscheck(s: dict[str, Any]) -> str:
    rows = ["| case | reference set (before) | identified (after) | paper's model, no crosses |", "|---|---|---|---|"]
    for case, c in s["cross_check"].items():
        rows.append(f"| {case} | {100 * max(c['eq48_before']):.3g} % | {100 * max(c['eq48_after']):.2g} % | "
                    f"{100 * max(c['eq48_paper_no_crosses']):.3g} % |")
    return "\n".join(rows) + "\n"


_CTRL = {"pd": "PD", "pd_gravity": "PD + gravity", "feedforward": "PD + feedforward",
         "computed_torque_full": "computed torque, full", "computed_torque_no_coriolis": "no Coriolis",
         "computed_torque_diagonal_mass": "diagonal M'"}


def control_table(s: dict[str, Any]) -> str:
    ctrls = s["controllers"]
    rows = ["| case | " + " | ".join(_CTRL.get(c, c) for c in ctrls) + " |", "|---" * (len(ctrls) + 1) + "|"]
    for case, runs in s["cases"].items():
        cells = [_g(1e6 * runs[c]["rms_error_norm_m"], 3) if runs[c].get("completed") else "stopped" for c in ctrls]
        rows.append(f"| {case} | " + " | ".join(cells) + " |")
    return "\n".join(rows) + "\n"


def control_claims(s: dict[str, Any]) -> str:
    """The paper's three claims on control, measured: the ratio of two controllers' RMS errors on
    the claim's case, its range over the cases, and the study's verdict (its own sentence)."""
    rows = ["| the paper's claim | measured | our answer |", "|---|---|---|"]
    for c in s["claims"]:
        lo, hi = c["ratio_range"]
        measured = (f"{_CTRL.get(c['numerator'], c['numerator'])} {_g(1e6 * c['rms_numerator_m'], 3)} µm against "
                    f"{_CTRL.get(c['denominator'], c['denominator'])} {_g(1e6 * c['rms_denominator_m'], 3)} µm on "
                    f"{c['case']}: ratio {_g(c['ratio'], 3)} ({_g(lo, 3)}–{_g(hi, 3)} over the cases)")
        rows.append(f"| {c['paper']} | {measured} | {c['verdict'].replace('|', chr(92) + '|')} |")
    return "\n".join(rows) + "\n"


def bench_table(s: dict[str, Any]) -> str:
    sys.path.insert(0, str(ROOT))
    from icaro.control.bench import format_rows
    from icaro.validation import bench

    return bench.format_table(s) + "\n" + ("\n".join(format_rows(s["control"])) + "\n" if "control" in s else "")


BLOCKS: dict[str, tuple[Callable[[dict[str, Any]], str], str]] = {
    # name: (renderer, noise class of its figures, :data:`NOISE`)
    "validation-table": (validation_table, "roundoff-below-1e-9"),
    "engine-agreement": (engine_agreement, "roundoff"),
    "forward-table": (forward_table, "roundoff-below-1e-3"),
    "identify-table": (identify_table, "printed"),
    "identify-crosscheck": (identify_crosscheck, "printed"),
    "control-table": (control_table, "printed"),
    "control-claims": (control_claims, "printed"),
    "bench-table": (bench_table, "timing"),
}

NOISE = {"printed": 0.0, "roundoff": math.inf, "roundoff-below-1e-9": 1e-9, "roundoff-below-1e-3": 1e-3,
         "timing": math.inf}
"""Threshold per noise class, below which a figure sits at round-off. A figure of a deterministic
run is held to its printed digits: within one unit of the README's last digit (6.75 against a
run's 6.70 disagrees). A figure below the threshold (eq. 48 near 1e-14 %, a deviation of 1e-8 µm)
moves with the platform and the library versions: it is held within a factor
:data:`ROUNDOFF_FACTOR`. Timings ("timing") within a factor :data:`TIMING_FACTOR` (a shared
machine: some tens of per cent from run to run)."""

ROUNDOFF_FACTOR = 3.0
TIMING_FACTOR = 2.0

_NUMBER = re.compile(r"(?<![\w.])[-−+]?(\d+)(?:\.(\d+))?(?:e([-+]?\d+))?")


def numbers(text: str) -> list[float]:
    """The numbers of a text, in order (a leading − or - kept)."""
    return [v for v, _ in _tokens(text)]


def _tokens(text: str) -> list[tuple[float, float]]:
    """(value, unit of its last printed digit) of every number of a text."""
    out = []
    for m in _NUMBER.finditer(text):
        frac, exp = m.group(2) or "", int(m.group(3) or 0)
        out.append((float(m.group(0).replace("−", "-")), 10.0 ** (exp - len(frac))))
    return out


def compare(readme_body: str, rendered: str, noise: str) -> list[str]:
    """The disagreements of a README block with its rendering from the run, beyond the noise."""
    a, b = _tokens(readme_body), _tokens(rendered)
    if len(a) != len(b):
        return [f"{len(a)} numbers in the README, {len(b)} in the run's rendering"]
    threshold = NOISE[noise]
    factor = TIMING_FACTOR if noise == "timing" else ROUNDOFF_FACTOR
    out = []
    for k, ((x, unit), (y, _)) in enumerate(zip(a, b)):
        if min(abs(x), abs(y)) < threshold and x * y > 0:
            bad = abs(math.log(x / y)) > math.log(factor)
        else:
            bad = abs(x - y) > unit * 1.0001
        if bad:
            out.append(f"number {k + 1}: README {x:g}, run {y:g}")
    return out


def blocks(text: str) -> list[re.Match]:
    return list(BLOCK.finditer(text))


def render(text: str, root: Path = ROOT) -> tuple[str, list[str]]:
    """README text with every block whose file exists re-rendered; and the blocks left as they were."""
    missing = []

    def sub(m: re.Match) -> str:
        f = root / m.group("file")
        if not f.is_file():
            missing.append(f"{m.group('name')}: {m.group('file')} not found")
            return m.group(0)
        body = BLOCKS[m.group("name")][0](json.loads(f.read_text(encoding="utf-8")))
        return m.group(1) + body + m.group(5)

    return BLOCK.sub(sub, text), missing


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare, do not write; exit 1 on a disagreement")
    args = ap.parse_args(argv)
    text = README.read_text(encoding="utf-8")
    new, missing = render(text)
    for m in missing:
        print(f"readme: kept as it was ({m}; run the command that writes it)", file=sys.stderr)
    if args.check:
        bad = 0
        for old, cur in zip(blocks(text), blocks(new)):
            for d in compare(old.group("body"), cur.group("body"), BLOCKS[old.group("name")][1]):  # noqa
                print(f"readme: {old.group('name')}: {d}", file=sys.stderr)
                bad += 1
        return 1 if bad else 0
    if new != text:
        README.write_text(new, encoding="utf-8")
    print(f"readme: {len(blocks(text)) - len(missing)} of {len(blocks(text))} blocks rendered from the latest run")
    return 0


if __name__ == "__main__":
    sys.exit(main())
