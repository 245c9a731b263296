"""The documents' measured figures, rendered from the files the commands write (``make readme``).

Every block of README.md, docs/*.md and robots/README.md (:data:`DOCUMENTS`) between
``<!-- icaro:NAME from FILE -->`` and ``<!-- /icaro:NAME -->`` is the rendering of :data:`BLOCKS`
[NAME] on FILE, a summary the commands write (``make validate`` -> reports/latest/summary.json,
``make identify``, ``make identify-mc``, ``make identify-robots``, ``make control``, ``make bench``,
``make robots``; a folder stands for the ``summary.json`` of each of its sub-folders), so a figure
the documents quote, in a table or in a sentence, is the latest run's, never typed by hand; the
sentences are computed from the numbers (their wording follows them), a paragraph is wrapped to
:data:`WIDTH`, and a block opened inside a list item keeps its indentation::

    python tools/readme.py            # rewrite the blocks whose file exists; say which are missing
    python tools/readme.py --check    # exit 1 when a block differs from its file beyond the noise

A block is rendered from its command's latest run when that is newer than the committed copy of the
summary in docs/figures/ (:func:`snapshot`), and the copy is then updated with it; otherwise from the
copy. The copies are committed with the documents, so the tests check every block wherever they run.

:func:`compare` is the noise rule ``tests/test_readme_figures.py`` applies too: the same numbers in
the same order, each within the room of its block's noise class (:data:`NOISE`: round-off figures
within a factor 3, timings within a factor 2, the rest to their printed digits). A time is always
rendered with the machine and the load it was measured on (the summaries' ``machine``,
:mod:`icaro._machine`).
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
if str(ROOT) not in sys.path:  # the renderers import icaro from this checkout
    sys.path.insert(0, str(ROOT))
from icaro.multibody.registry import ENGINES, REFERENCE_ENGINE, REGISTRY, display_name  # noqa: E402
from icaro.workspace.atlas import atlas_speed, atlas_table, icaro_findings  # noqa: E402
from icaro.check import cad_table  # noqa: E402
from icaro.simulate import measured as simulate_measured  # noqa: E402

DOCUMENTS = ("README.md", *sorted(f"docs/{p.name}" for p in (ROOT / "docs").glob("*.md")), "robots/README.md")
"""The documents whose blocks are rendered (paths from the repository's root): the README, every page
of the documentation site's folder (a page added there is covered without an edit here) and the test
robots' README."""
BLOCK = re.compile(r"(<!-- icaro:(?P<name>[\w-]+) from (?P<file>\S+) -->\n)(?P<body>.*?)(<!-- /icaro:(?P=name) -->)", re.S)


def _g(x: float, d: int = 2) -> str:
    """``d`` significant digits; an exponent only below 1e-3 (8.0e-14), none for large figures (1070),
    nor for one that rounds up to ``10**d`` (99.96 -> 100, where ``g`` would print 1e+02)."""
    a = abs(x)
    if a == 0 or not math.isfinite(x):
        return f"{x:g}"
    if a < 1e-3:
        return f"{x:.{d - 1}e}"
    text = f"{x:.{d}g}"
    return f"{x:.0f}" if "e" in text else text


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


"""Engine name -> the name documents print (the registry's)."""


def engine_agreement(s: dict[str, Any]) -> str:
    pairs = s.get("engine_agreement", {})
    text = ", ".join(f"{'/'.join(display_name(n) for n in p.split('/'))} {_g(e)}" for p, e in pairs.items())
    return f"Worst eq. 48 between engines over the cases: {text}.\n"


def forward_table(s: dict[str, Any]) -> str:
    engines = [n for n in s.get("engines", []) if any(n in c.get("forward", {}) for c in s["cases"].values())]
    ref = s.get("reference_engine", REFERENCE_ENGINE)
    rows = ["| case | " + " | ".join(f"{display_name(n)} (µm)" for n in engines)
            + f" | {display_name(ref)} τ → paper model (µm) |", "|---" * (len(engines) + 2) + "|"]
    for name, c in s["cases"].items():
        f = c.get("forward", {})
        if not c["gated"] or not f:
            continue
        cells = [_g(1e6 * max(f[n]["max_deviation_m"])) if n in f and "max_deviation_m" in f[n] else "–" for n in engines]
        back = f.get(ref, {}).get("paper_from_engine", {}).get("max_deviation_m")
        rows.append(f"| {name} | " + " | ".join(cells) + f" | {_g(1e6 * max(back)) if back else '–'} |")
    return "\n".join(rows) + "\n"


def _minus(text: str) -> str:
    """A leading minus typeset (−), an exponent's left as it is."""
    return "−" + text[1:] if text.startswith("-") else text


def identify_table(s: dict[str, Any]) -> str:
    rows = ["| base parameter | true | identified ± σ | reference set |", "|---|---|---|---|"]
    for p in s["base_parameters"]:
        n = p["name"]
        decimals = max(0, 1 - math.floor(math.log10(p["sigma"]))) if p["sigma"] > 0 else 6
        true, ident, ref = (_minus(f"{p['true']:.6g}"), _minus(f"{p['identified']:.{decimals}f}"),
                            _minus(f"{p['reference']:.6g}"))
        rows.append(f"| {n} ({_unit(n)}) | {true} | {ident} ± {p['sigma']:.2g} | {ref} |")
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


def _md(text: str) -> str:
    """A sentence of a summary (the code's ASCII notation: tau_V, eps, qdd) in the documents' one
    notation (the reports' :func:`icaro._document.typeset`: τ<sub>V</sub>, ε, q̈), for a Markdown
    table cell (pipes escaped)."""
    from icaro._document import typeset

    return typeset(text).replace("|", "\\|")


def control_claims(s: dict[str, Any]) -> str:
    """The paper's three claims on control, measured: the ratio of two controllers' RMS errors on
    the claim's case, its range over the cases, and the study's verdict (its own sentence)."""
    rows = ["| the paper's claim | measured | our answer |", "|---|---|---|"]
    for c in s["claims"]:
        lo, hi = c["ratio_range"]
        measured = (f"{_CTRL.get(c['numerator'], c['numerator'])} {_g(1e6 * c['rms_numerator_m'], 3)} µm against "
                    f"{_CTRL.get(c['denominator'], c['denominator'])} {_g(1e6 * c['rms_denominator_m'], 3)} µm on "
                    f"{c['case']}: ratio {_g(c['ratio'], 3)} ({_g(lo, 3)}–{_g(hi, 3)} over the cases)")
        rows.append(f"| {_md(c['paper'])} | {measured} | {_md(c['verdict'])} |")
    return "\n".join(rows) + "\n"


def bench_table(s: dict[str, Any]) -> str:
    from icaro.check.bench import format_rows as closed_chain_rows
    from icaro.control.bench import format_rows
    from icaro.validation import bench

    rows = format_rows(s["control"]) if "control" in s else []
    rows += closed_chain_rows(s["closed_chain"]) if "closed_chain" in s else []
    return bench.format_table(s) + "\n" + ("\n".join(rows) + "\n" if rows else "")


# -- the prose figures: sentences computed from the summaries -------------------------------------


def _names(xs: list[str]) -> str:
    """a, b and c."""
    xs = list(xs)
    return xs[0] if len(xs) == 1 else ", ".join(xs[:-1]) + " and " + xs[-1]


def _load(m: dict[str, Any] | None) -> str:
    """The machine a run's times were measured on (``machine`` of its summary, icaro._machine)."""
    if not m:
        return "on a machine the summary does not describe"
    cpu = m.get("cpu_model") or m.get("processor") or "processor"
    load = [x for x in m.get("load_average", []) if x is not None]
    text = f"on a {m.get('cpus', '?')}-core {cpu}"
    if load:
        a, b = _g(min(load)), _g(max(load))
        text += f" at a load average of {a}" + ("" if a == b else f" to {b}")
    return text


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
            parts.insert(0, f"{who}'s closure residual stays under {_g(res)} m and its energy balance within {_g(en)} "
                            "of the energy the motors exchange")
        else:
            energy = "" if worst and e == worst[0] else f" (energy balance within {_g(en)})"
            parts.append(f"{who}'s {kind.get(e, 'welds')} give up to {_g(res)} m{energy}")
    text = "; ".join(parts) + "."
    if worst:
        e, case, f = worst
        others = [abs(g["energy_balance_rel"]) for c, g in runs[e] if c != case]
        text += (f" {display_name(e)}'s is first order in the step: its energy balance misses by up to "
                 f"{_g(100 * max(others))} % on the other cases and {_g(100 * abs(f['energy_balance_rel']))} % on "
                 f"{case}, where its sliders leave the motion by {_g(1e3 * max(f['max_deviation_m']))} mm in "
                 f"{_g(f['window_s'])} s.")
    return text + "\n"


def engines_native(s: dict[str, Any]) -> str:
    """The engines' own closed-chain inverse dynamics (``native_max_error``) against the projected one."""
    worst = [max(v["native_max_error"]) for c in s["cases"].values() for v in c["engines"].values()
             if v.get("native_max_error")]
    if not worst:
        return "No engine's own closed-chain inverse dynamics ran in this run.\n"
    return ("The engines' own closed-chain answers are a finding: MuJoCo's `mj_inverse` at the sliders and Drake's "
            "`CalcInverseDynamics` both return the tree's forces without the welds' share, "
            f"{_range(worst, 2)} % off (eq. 48 with their answer as τ_r, worst axis, over the cases); the projection "
            "through the welds fixes both.\n")


def bench_agreement(s: dict[str, Any]) -> str:
    """The engines against the paper model on random states, from ``icaro bench``."""
    engines = s.get("engines", [REFERENCE_ENGINE])
    worst = max(engines, key=lambda e: max(s[f"{e}_agreement_max_rel"]))
    rt = max(engines, key=lambda e: s[f"{e}_round_trip_max_abs"])
    return (f"With identical parameters the independent models agree to round-off: on {s['agreement_samples']} random "
            "states over the workspace cube, the largest per-axis disagreement of an engine with the paper model is "
            f"{_g(max(s[f'{worst}_agreement_max_rel']))} of max |τ| ({display_name(worst)}), and the paper model's "
            "τ fed to each engine's constrained forward dynamics gives back q̈_a to "
            f"{_g(s[f'{rt}_round_trip_max_abs'])} m/s² ({display_name(rt)}; `make bench`, the "
            "[Performance](performance.md) table).\n")


def bench_machine(s: dict[str, Any]) -> str:
    """What the Performance table was measured on."""
    m = s.get("machine", {})
    v = m.get("versions", {})
    libs = ", ".join([f"Python {m.get('python')}", f"numpy {m.get('numpy')}"]
                     + [f"{display_name(k)} {x}" for k, x in v.items() if x])
    return (f"`make bench` (`icaro bench --engines {','.join(s.get('engines', []))} --json reports/bench.json`), "
            f"one run {_load(m)} ({m.get('processor')}, {libs}; the load average at the start and at the end "
            f"of its engine measurements), medians of {s['repeats']} runs with min and max; each engine's figure is "
            f"on {s['pinocchio_samples']} samples spread over the harmonic trajectory; the control loop's rows time "
            "each controller's call (the paper's model inside a 1 kHz loop) and one RK4 period of the Pinocchio "
            "plant; the closed-chain rows, any robot's (`icaro.check.bench`):\n")


def codegen_table(s: dict[str, Any]) -> str:
    """The generated C's figures of ``icaro bench`` beside the numpy model's of the same run, and
    the ratios within it."""
    if "codegen_single_us" not in s:
        return f"The generated C was not timed in this run ({s.get('codegen_skipped', 'no figures')}).\n"
    from icaro.codegen.bench import format_rows

    def rng(key: str) -> str:
        lo, hi = s[key + "_range"]
        return f"{lo:.3g} – {hi:.3g}"

    rows = ["| measurement | median | min – max |", "|---|---|---|",
            f"| paper model (numpy), full, batch of {s['samples']} (µs/sample) | {s['paper_full_batch_us']:.3g} | "
            f"{rng('paper_full_batch_us')} |",
            f"| paper model (numpy), full, one sample per call (µs/call) | {s['paper_full_single_us']:.3g} | "
            f"{rng('paper_full_single_us')} |", *format_rows(s)]
    single, batch = s["codegen_single_us"], s["codegen_batch_us"]
    text = (f"One call of the generated inverse dynamics takes {_g(single)} µs")
    if s.get("codegen_compute_limit_us"):
        text += (f", {_g(s['codegen_ratio_to_limit'])} times the time of its {s['codegen_flops']} operations at two "
                 "per cycle (the compute limit is a reference rate, not a bound; the core has more floating-point "
                 "pipes)")
    text += (f". That is {_g(s['paper_full_single_us'] / single)} times faster than the numpy single call of the same "
             f"run, and {_g(s['paper_full_batch_us'] / single)} times faster than its batch per sample; the batch entry "
             f"point, vectorised across samples, takes {_g(batch)} µs per sample. Through the binding one call costs "
             f"{_g(s['codegen_binding_single_us'])} µs, {_g(s['codegen_binding_speedup'])} times less than the numpy "
             f"single call timed the same way ({_g(s['codegen_numpy_single_us'])} µs); the rest is Python's ("
             + ("the call through the extension's own entry point and the result's array"
                if s.get("codegen_binding") == "api" else
                "cffi's ABI mode: the arguments' copies, the call, the result's copy") + ").")
    return "\n".join(rows) + "\n\n" + text + "\n"


def _unit(name: str) -> str:
    """The SI unit of a base parameter from its name (the reports' rule,
    :func:`icaro.identification.report.unit`)."""
    from icaro.identification.report import unit

    return unit(name)


def identify_rank(s: dict[str, Any]) -> str:
    kept, dropped = s["rank_gap"]
    return (f"The last kept |R_kk|/|R_11| is {_g(kept)} and the first dropped one {_g(dropped, 1)}: rank "
            f"**{s['rank']}** of {s['standard_parameters']}.\n")


def identify_engine_check(s: dict[str, Any]) -> str:
    e = s["engine_check"]
    same = "the same combinations" if e["same_combinations"] else "other combinations"
    values = ("the same base values" if e["max_base_value_difference"] == 0
              else f"base values within {_g(e['max_base_value_difference'])}")
    return (f"The projected tree regressor gives rank {e['rank']}, {same}, {values}, and columns equal to the paper "
            "model's to "
            f"{_g(e['max_column_difference_relative'])} (relative, on {e['states']} other random states).\n")


def identify_timing(s: dict[str, Any]) -> str:
    t = s["timing_s"]
    return (f"In the run of the tables below `icaro identify` took {_g(t['total'])} s inside the command "
            f"({_g(t['excitation'])} s of it optimising the excitation) {_load(s.get('machine'))}.\n")


def identify_bound(s: dict[str, Any]) -> str:
    c, b = s["crosses"], s["crosses"]["mass_bound"]
    changed = c["changed"]
    if len(changed) == 1:
        (name, d), = changed.items()
        what = (f"changes one base parameter only, {name}, by {_g(d / b['reference_mass_kg'])} m_cross "
                f"({_g(d, 3)} kg for the reference set's {_g(b['reference_mass_kg'], 3)} kg crosses, "
                f"{_g(100 * c['relative'][name])} %)")
    else:
        what = "changes " + _names([f"{n} by {_g(d, 3)}" for n, d in changed.items()])
    rest = (f"; the other {len(c['unchanged'])} do not depend on the crosses at all" if c["unchanged"] else "")
    return (f"**The paper's simplification.** Neglecting the U-joint crosses {what}{rest}. On the paper's "
            f"{b['case']} case, the paper's model (crosses neglected) stays within {_g(100 * b['gate'])} % (eq. 48) of "
            f"the robot with crosses up to **{_g(b['mass_kg'], 3)} kg per cross** (bisection on the cross mass through "
            f"the regressor; the engine gives {100 * b['eq48_at_bound_engine']:.4f} % at that mass). The reference "
            f"set's {_g(b['reference_mass_kg'], 3)} kg crosses give {_g(100 * b['eq48_at_reference_mass'])} %.\n")


_EST = ("ols", "wls", "pc_wls")


def identify_estimators(s: dict[str, Any]) -> str:
    est = s["estimators"]
    rows = ["| base parameter | true | " + " | ".join(f"{n} ± σ (%σ)" for n in _EST) + " |", "|---" * 5 + "|"]
    for k, p in enumerate(s["base_parameters"]):
        cells = []
        for n in _EST:
            b = est[n]["base_parameters"][k]
            value = _minus(f"{b['value']:.6g}")
            cells.append(f"{value} ± {b['sigma']:.2g} ({_g(100 * b['rel_sigma'])} %)")
        true = _minus(f"{p['true']:.6g}")
        rows.append(f"| {p['name']} ({_unit(p['name'])}) | {true} | " + " | ".join(cells) + " |")
    real = [n for n in _EST if est[n]["all_bodies_realisable"]]
    shift = max(max(est[n]["eigenvalue_shift"].values()) for n in _EST)
    tol = est["pc_wls"]["realisable_tolerance"]
    worst = [max(abs(z) for z in est[n]["error_over_sigma"]) for n in _EST]
    if len(real) == len(_EST):
        head = (f"Every body is realisable for all three (the least eigenvalue shift a body's J needs is at most "
                f"{_g(shift)} against the tolerance {_g(tol)}, SI), so the consistent estimate's constraints are "
                "inactive")
    else:
        head = f"Realisable: {_names(real) if real else 'none'}; the consistent estimate's constraints are active"
    sig = {n: [b["sigma"] for b in est[n]["base_parameters"]] for n in _EST}
    gap = max(abs(a["value"] - b["value"]) / sg for a, b, sg in
              zip(est["pc_wls"]["base_parameters"], est["wls"]["base_parameters"], sig["wls"]))
    head += ("; it equals `wls` to the solver's accuracy (within 1e-6 σ)" if gap < 1e-6 else
             f"; it differs from `wls` by up to {_g(gap)} σ")
    same = len({f"{w:.3g}" for w in worst}) == 1
    tail = (f"the largest |value − true|/σ is {worst[0]:.3g} for each" if same else
            "the largest |value − true|/σ is " + ", ".join(f"{w:.3g} ({n})" for w, n in zip(worst, _EST)))
    return "\n".join(rows) + "\n\n" + head + "; " + tail + ".\n"


def identify_solvers(s: dict[str, Any]) -> str:
    sv = s["repair"].get("solvers", {})
    est = s["estimators"]
    text = ""
    if sv:
        cl, scs = sv["clarabel"], sv["scs"]
        text = (f"The solver is **{s['solver']['name'].capitalize()}** (interior point; SCS, first-order, is installed "
                f"too): on the active-constraint programme of the repair below it took "
                f"{_g(1e3 * cl['pc_wls_solve_s'])} ms against SCS's {_g(1e3 * scs['pc_wls_solve_s'])} ms (capped at "
                f"{scs['options'].get('max_iters')} iterations, `study.SCS_MAX_ITERS`), and the two estimates agree to "
                f"{_g(s['repair']['clarabel_minus_scs_max_over_sigma'])} σ. ")
    text += ("Wall times of the three estimators " + _load(s.get("machine")) + ": "
             + ", ".join(f"{_g(1e3 * est[n]['solve_s'])} ms ({n})" for n in _EST)
             + "; on a shared machine they measure its load as much as the estimators.\n")
    return text


_ORDINAL = {1: "first", 2: "second", 3: "third", 4: "fourth", 5: "fifth"}


def identify_repair(s: dict[str, Any]) -> str:
    r = s["repair"]
    n = len(r["draws_tried"])
    which = _ORDINAL.get(n, f"{n}th")
    head = (f"The true set lies {_g(r['true_margin_kg_m2'])} kg m² inside it; one period with "
            f"{_g(r['noise_force_N'])} N force noise: ")
    if not r.get("found"):
        return head + f"every one of the {n} noise draws tried gives a realisable least-squares estimate.\n"
    e = r["estimators"]
    bad = [m for m in ("ols", "wls") if not e[m]["all_bodies_realisable"]]
    bodies = sorted({b for m in bad for b, ok in e[m]["physically_consistent"].items() if not ok})
    lam = min(min(e[m]["min_eigenvalue"][b] for b in bodies) for m in bad)
    pc = e["pc_wls"]
    state = "is" if pc["all_bodies_realisable"] else "is not"
    bodies = [b.replace("link", "link ") if b[-1:].isdigit() else b for b in bodies]
    pc_lam = _minus(_g(min(pc["min_eigenvalue"].values())))
    return (head + f"on the {which} noise draw tried, {_names(bad)} {'is' if len(bad) == 1 else 'are'} not realisable "
            f"({_names(bodies)}, its J's λ_min {_minus(_g(lam))}), pc_wls {state} (λ_min {pc_lam}), "
            f"within {max(abs(z) for z in pc['error_over_sigma']):.3g} σ of the truth, and "
            + ("closer to it" if pc["weighted_distance_to_true"] <= e["wls"]["weighted_distance_to_true"] else
               "farther from it")
            + f" in the weighted norm, (β̂ − β)ᵀ F (β̂ − β) = {pc['weighted_distance_to_true']:.3g} against "
            f"{e['wls']['weighted_distance_to_true']:.4g} for wls (the projection onto a convex set that holds the "
            "truth never moves away from it; the tests hold this on every draw).\n")


def identify_standard(s: dict[str, Any]) -> str:
    d = s["standard_parameters_determined"]
    res = s["estimators"]["pc_wls"]["standard_parameters"]["base_residual"]
    fit = "exactly" if res == 0 else f"to {_g(res)}"
    return ("**Standard parameters from the base ones** (`consistent.standard_from_base`): the standard set "
            "closest to the prior (min Σ_b ‖J_b − J_b,prior‖_F, SI) with K π = β exactly and every J_b ⪰ 0 "
            f"(closed-form least norm when its cones hold, else the programme); for the estimate above, K π = β {fit}. "
            f"The data determine {_names(d['determined'])} alone; they fix only combinations (the table of base "
            f"parameters) of {_names(d['in_combination'])} (the split comes from the prior and the constraints); "
            f"the other {len(d['prior_only'])} come from the prior alone.\n")


def _three(xs: list[float], d: int) -> str:
    return " / ".join(f"{x:#.{d}g}".rstrip(".") for x in xs)


def identify_holdout(s: dict[str, Any]) -> str:
    rows = ["| motion | model | RMS τ1 / τ2 / τ3 (N) | max τ1 / τ2 / τ3 (N) | eq. 48 max (%) |", "|---|---|---|---|---|"]
    worst_gap, spread = 0.0, 0.0
    for motion, v in s["validation"].items():
        rows.append(f"| {motion} | prior (reference set) | {_three(v['prior']['rms_n'], 4)} | "
                    f"{_three(v['prior']['max_n'], 3)} | {100 * max(v['prior']['eq48_max']):.3g} |")
        cells: dict[str, list[str]] = {}
        for n in _EST:
            key = f"| {_three(v[n]['rms_n'], 4)} | {_three(v[n]['max_n'], 3)} | {100 * max(v[n]['eq48_max']):.2g} |"
            cells.setdefault(key, []).append(n)
            worst_gap = max(worst_gap, max(abs(a - b) for a, b in zip(v[n]["rms_n"], v["noise_rms_n"])))
            spread = max(spread, max(abs(a - b) / b for a, b in zip(v[n]["rms_n"], v["wls"]["rms_n"])))
        rows += [f"| {motion} | {', '.join(ns)} {key}" for key, ns in cells.items()]
        rows.append(f"| {motion} | the noise drawn | {_three(v['noise_rms_n'], 4)} | | |")
    no_worse = s["checks"]["pc_wls_validation_rms_no_worse_than_wls"]
    digits = int(math.floor(-math.log10(spread))) if spread > 0 else 15
    verdict = ("is no worse than wls on every motion (to 1e-6 relative)" if all(no_worse.values()) else
               "is worse than wls on " + _names([m for m, ok in no_worse.items() if not ok]))
    return ("\n".join(rows) + f"\n\nThe identified models predict to the noise (within {_g(worst_gap)} N RMS); pc_wls "
            f"{verdict}. The three estimators' RMS agree to {digits} digits here.\n")


def identify_mc_timing(s: dict[str, Any]) -> str:
    mc = s["monte_carlo"]
    return (f"**Monte-Carlo** (`icaro.identification.monte_carlo`, `make identify-mc`: `icaro identify --trials "
            f"{mc['trials']}`): the same experiment, {mc['trials']} noise draws, weighted least squares; "
            f"{mc['trials']} trials in {_g(mc['wall_s'])} s wall on {mc['jobs']} processes {_load(s.get('machine'))} "
            "(`make identify` runs 4):\n")


def identify_mc(s: dict[str, Any]) -> str:
    mc = s["monte_carlo"]
    rows = ["| base parameter | bias | std | mean σ | mean z² | within 3σ |", "|---|---|---|---|---|---|"]
    for p in mc["parameters"]:
        bias = _minus(f"{p['bias']:.2g}")
        rows.append(f"| {p['name']} ({_unit(p['name'])}) | {bias} | "
                    f"{p['std']:.3g} | {p['mean_sigma']:.3g} | {p['mean_z2']:.3f} | {100 * p['within_3sigma']:.0f} % |")
    z2 = [p["mean_z2"] for p in mc["parameters"]]
    bias = max(abs(p["bias_over_sigma"]) for p in mc["parameters"])
    spread = max(abs(p["std"] / p["mean_sigma"] - 1) for p in mc["parameters"])
    text = (f"Mean z² lies in [{min(z2):.2f}, {max(z2):.2f}] (a calibrated σ gives 1 ± {math.sqrt(2 / mc['trials']):.2f} "
            f"at {mc['trials']} trials), every bias is below {_g(math.ceil(100 * bias) / 100)} σ, and the spread "
            f"matches the reported σ to {math.ceil(100 * spread):.0f} %.")
    ls = s.get("length_study", [])
    if len(ls) > 1:
        per = [r["periods"] for r in ls]
        a = [r["sigma"]["m_slider_R"] for r in ls]
        b = [r["sigma"][s["base_parameters"][-1]["name"]] for r in ls]
        last = s["base_parameters"][-1]["name"]
        text += (f" σ against the length (one experiment each, {_names([str(p) for p in per])} periods): "
                 f"σ(m_slider_R) {', '.join(f'{x:#.3g}' for x in a)} {_unit('m_slider_R')}, σ({last}) "
                 f"{', '.join(f'{x:#.3g}' for x in b)} {_unit(last)}: ratios to one period "
                 f"{', '.join(f'{x / a[0]:.3f}' for x in a[1:])} against 1/√length "
                 f"{', '.join(f'{1 / math.sqrt(p / per[0]):.3f}' for p in per[1:])}.")
    return "\n".join(rows) + "\n\n" + text + "\n"


def control_plant(s: dict[str, Any]) -> str:
    runs = [m for c in s["cases"].values() for m in c.values() if m.get("completed")]
    res = max(m["closure_residual_max"] for m in runs)
    h = s["plant_step_s"]
    ctrl = [f"`{c}`" for c in s.get("step_halving_controllers", [])]
    text = (f"- Plant: Pinocchio's constrained forward dynamics (`pin.constraintDynamics` on the tree with its two 6D "
            f"welds, Baumgarte-stabilised), integrated by RK4 with a {_g(1e3 * h)} ms step. ")
    if ctrl:
        text += (f"The runs of {_names(ctrl)} are repeated on every case with a {_g(1e3 * h / 2)} ms step "
                 f"(`--step-check all`: every run): their RMS and max tracking errors change by at most "
                 f"{_g(s['step_halving_max_relative_change'])} (relative); ")
    text += (f"the weld residual stays below {_g(res)} m over every run. `--plant-engine mujoco` or `drake` puts the "
             "same robot in that engine instead, through the engine interface only "
             "(`icaro.control.plant.EnginePlant`: the engine's tree and the shared closed-chain algebra, RK4 on the "
             "sliders with the passive joints closed at every stage); the default, `pinocchio`, is the plant above.\n")
    return text


def control_gains(s: dict[str, Any]) -> str:
    g = s["gains"]
    m = g["decentralised_kp_n_m"][0] / g["omega_n_rad_s"] ** 2
    return (f"- One gain rule for all: closed-loop natural frequency {_g(g['natural_frequency_hz'])} Hz "
            f"(ω_n = {g['omega_n_rad_s']:.1f} rad/s), ζ = {_g(g['zeta'])}; computed torque k_p = ω_n², k_d = 2ζω_n; "
            "the decentralised controllers K_p,i = M_ii ω_n², K_d,i = 2ζω_n M_ii with M the paper model's mass matrix "
            f"at home ({m:.3g} kg).\n")


def control_findings(s: dict[str, Any]) -> str:
    same = {c: i["same_runs_as"] for c, i in s["case_info"].items() if i.get("same_runs_as")}
    text = ""
    for dup, orig in same.items():
        text += (f"`{dup}` is the {orig} motion with the study's sets already that case's (the crosses in the robot, "
                 f"not in the model), so its runs are the {orig}'s, computed once. ")
    sat = [(case, ctrl, m) for case, runs in s["cases"].items() if case not in same for ctrl, m in runs.items()
           if m.get("saturated_samples")]
    if sat:
        text += _names([f"{_CTRL.get(ctrl, ctrl)} saturates on {case} ({m['saturated_samples']} samples on motor"
                        f"{'s' if sum(f > 0 for f in m['saturation_fraction']) > 1 else ''} "
                        f"{_names([str(k + 1) for k, f in enumerate(m['saturation_fraction']) if f > 0])})"
                        for case, ctrl, m in sat]) + "; no other run saturates. "
    else:
        text += "No run saturates. "
    ct = [m for case, runs in s["cases"].items() if case not in same for c, m in runs.items()
          if c == "computed_torque_full" and m.get("completed")]
    gap = s["gravity_gap_at_home"]
    if ct:
        text += (f"Full computed torque's errors, {_range([m['rms_error_norm_m'] for m in ct], 2, 1e6)} µm over the "
                 f"cases ({_range([x for m in ct for x in m['rms_error_m']], 2, 1e6)} µm per slider), are the crosses "
                 f"the paper's model neglects: their weight, {_range(gap['force_n'], 2, 1)} N per motor, which computed "
                 f"torque turns into a static error M⁻¹ ΔG / ω_n² of {_range(gap['static_error_m'], 2, 1e6)} µm per "
                 "slider (M at home; `summary.json`, `gravity_gap_at_home`). With the plant's own parameters in the "
                 "model, computed torque's error falls to the zero-order hold's share (`tests/test_control.py` derives "
                 "the bound and holds the error under it).")
    return text.strip() + "\n"


def control_cost(s: dict[str, Any]) -> str:
    t, runs = s["timing_s"], s.get("runs", {})
    cost = s["controller_cost_us"].get("computed_torque_full")
    period = 1.0 / s["rate_hz"]
    text = ""
    if cost is not None:
        text += (f"Cost and time: in this run the paper's model in the loop (computed torque, full, one state per call, "
                 f"{s['controller_backend']}) took {_g(cost)} µs per call (median), "
                 f"{_g(100 * cost * 1e-6 / period)} % of the {_g(1e3 * period)} ms period, with the study's other runs "
                 "beside it (`make bench` times the same call alone: the Performance page's table). ")
    if runs:
        text += (f"The whole study ({runs['reported']} case × controller runs, {runs['simulated']} simulated, "
                 f"{runs['step_halving']} of them again at half the step, CSVs, figures, report.html and report.pdf) "
                 f"took {_g(t['total'])} s ({_g(t['simulations'])} s of simulations on {t['jobs']} processes) "
                 f"{_load(s.get('machine'))}.")
    return text.strip() + "\n"


def robot_structure(s: dict[str, Any]) -> str:
    r = s["leg"]["robot"]
    idle = f" + {len(r['idle'])} idle ({', '.join(f'`{n}`' for n in r['idle'])})" if r["idle"] else ""
    return (f"For the leg of `robots/` (`icaro check robots/leg.urdf --structure`; `make robots` writes its "
            f"`summary.json`): {len(r['joints'])} joints, {r['constraint_rows']} rows of rank {r['constraint_rank']} "
            f"({r['redundant_rows']} redundant), mobility {r['mobility']} = {len(r['motors'])} motors{idle}, "
            f"condition {_g(r['condition_at_home'])}, residual {_g(r['home_residual'], 1)}.\n")


def robots_check(s: dict[str, Any]) -> str:
    order = _robot_order(s)
    engines = ENGINES
    rows = ["| robot | worst pair, eq. 48 | worst round trip | idle force (motors) | native forward over 0.5 s, "
            + " / ".join(display_name(e) for e in engines) + " (µm) |", "|---|---|---|---|---|"]
    for r in order:
        x = s[r]
        pair = x["engine_agreement"][x["engine_agreement_worst"]] if x.get("engine_agreement_worst") else None
        worst = _g(pair) if pair is not None else "–"
        if x.get("model"):
            worst += f" (paper model: {_g(x['model']['max_error'])})"
        rt = max(v["round_trip"] for v in x["engines"].values())
        idle = (f"{_g(x['idle_force_max'])} N m ({_g(x['motor_force_max'], 3)})" if x["robot"]["idle"] else "–")
        dev = {e: 1e6 * x["engines"][e]["native_forward_deviation_m"] for e in engines if e in x["engines"]}
        native = " / ".join(_g(dev[e], 2 if dev[e] < 1e-3 else 3) if e in dev else "–" for e in engines)
        rows.append(f"| {r} | {worst} | {_g(rt)} | {idle} | {native} |")
    return "\n".join(rows) + "\n"


def engines_native_table(s: dict[str, Any]) -> str:
    """Per case, each engine's own closed-chain inverse dynamics against the paper model (eq. 48,
    worst motor) beside the projected answers', and the pairs' worst agreement."""
    native = [e for e in s["engines"] if any(c["engines"].get(e, {}).get("native_max_error")
                                             for c in s["cases"].values())]
    api = {e.name: f"{e.display} `{e.native_inverse_api}`" for e in REGISTRY}
    rows = ["| case | " + " | ".join(api.get(e, display_name(e)) for e in native)
            + " | projected answers, any engine |", "|---" * (len(native) + 2) + "|"]
    for case, c in s["cases"].items():
        if not c["gated"]:
            continue
        cells = [f"{100 * max(c['engines'][e]['native_max_error']):.0f} %" for e in native]
        proj = max(max(v["max_error"]) for v in c["engines"].values())
        rows.append(f"| {case} | " + " | ".join(cells) + f" | ≤ {_g(proj)} |")
    return "\n".join(rows) + "\n\n" + engine_agreement(s)


def forward_table_all(s: dict[str, Any]) -> str:
    """The forward table with the ungated cases too (docs/model.md section 10)."""
    return forward_table({**s, "cases": {n: {**c, "gated": True} for n, c in s["cases"].items()}})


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
    text = (f"The exact pair stays within {_g(1e6 * worst)} µm, {math.floor(math.log10(gate / worst))} orders of "
            "magnitude inside the gate.")
    if ungated:
        text += (f" On the ungated case every simulation deviates by {_g(1e3 * min(ungated))} mm or more: the paper "
                 "model's forces lack the crosses' weight and inertia that the engines' robot carries, and the other "
                 "way round.")
    return text + "\n"


def control_step(s: dict[str, Any]) -> str:
    runs = [m for c in s["cases"].values() for m in c.values() if m.get("completed")]
    ctrl = _names([f"`{c}`" for c in s.get("step_halving_controllers", [])]) if s.get("step_halving_controllers") else ""
    return (f"Halving the plant step changes the RMS and max errors of {ctrl or 'no run'} by at most "
            f"{_g(s['step_halving_max_relative_change'])} (relative); the weld residual stays below "
            f"{_g(max(m['closure_residual_max'] for m in runs))} m.\n")


def identify_residual(s: dict[str, Any]) -> str:
    e = s["estimate"]
    held = [k for k, ok in e["consistency"].items() if ok]
    failed = [k for k, ok in e["consistency"].items() if not ok]
    text = (f"Measured (`make identify`): residual RMS {_three(e['residual_rms_N'], 3)} N on the motors against the "
            f"force noise of {_g(s['noise']['force_N'])} N; ")
    text += ("both consistency conditions hold" if not failed else
             f"{_names(held) or 'none'} hold{'s' if len(held) == 1 else ''}, {_names(failed)} fail{'s' if len(failed) == 1 else ''}")
    return text + ":\n"


def validation_findings(s: dict[str, Any]) -> str:
    """The paper's finding and ours per case, the sentences ``icaro validate`` writes
    (``paper_finding``, ``our_finding``: icaro.validation.findings)."""
    rows = ["| case | the paper's finding | ours |", "|---|---|---|"]
    for name, c in s["cases"].items():
        paper, ours = (_md(c[k]) for k in ("paper_finding", "our_finding"))
        rows.append(f"| {name} | {paper} | {ours} |")
    return "\n".join(rows) + "\n"


def validation_reading(s: dict[str, Any]) -> str:
    """What the findings table says, in figures of the run."""
    cases = s["cases"]
    gated = [x for c in cases.values() if c["gated"] for x in c["max_error"]]
    out = [f"- The gated cases agree to {_g(max(gated))} of the peak force at most ({_g(100 * max(gated))} %), i.e. "
           "to round-off: the two models are the same mechanics computed two independent ways (section 9)."]
    facts = []
    if "circle" in cases:
        facts.append(f"τ_M reaches {_g(100 * max(cases['circle']['shares']['inertia']))} % of the force on the circle "
                     "(paper ≈ 20 %)")
    if "fast_circle" in cases:
        fc = cases["fast_circle"]
        facts.append(f"M' errs by {_g(max(fc['eq51_max_overestimate_N']))} N and {_g(100 * max(fc['eq51_max_error']))} % "
                     "on the fast circle (paper 30 N and 18 %)")
    if "harmonic" in cases:
        facts.append(f"τ_V is {_range(cases['harmonic']['shares']['coriolis'], 1)} % on the harmonic motion, where the "
                     "paper calls it negligible")
    if facts:
        out.append("- The paper's qualitative findings hold: gravity is the largest term in every motion, the inertia "
                   "term grows to about half the force on the fast circle, and the diagonal mass matrix overestimates "
                   "the inertia term. Our magnitudes differ where the paper's unprinted quantities enter (c, e, the "
                   "gravity direction, the motion laws, sections 6 and 8): " + ", ".join(facts) + ".")
    for name, c in cases.items():
        if c["gated"] or not c.get("multibody_neglects") == [] or not c.get("paper_model_neglects"):
            continue
        left = _names([{"cross": "the U-joint crosses"}.get(b, b) for b in c["paper_model_neglects"]])
        out.append(f"- {name}: the paper's model leaves out {left} (the three crosses translate with the platform, "
                   "so each motor carries their weight divided by √3 plus their inertia), "
                   f"against peak forces of {_range(c['motor_limits']['max_force'], 3, 1)} N; leaving them out of one "
                   f"model costs {_range(c['max_error'], 2)} %. The paper's 1 % implies lighter joint members than our "
                   "estimate (or a different CAD); the project reports the figure rather than tune the mass.")
    return "\n".join(out) + "\n"


_ROBOTS = ("five_bar_3d", "five_bar_6d", "four_bar", "delta", "leg", "icaro")


def _robot_order(s: dict[str, Any]) -> list[str]:
    """The robots of a per-robot file in the documents' order (its ``written_by`` key is not one)."""
    return [r for r in _ROBOTS if r in s] + [r for r in s if r not in _ROBOTS and r != "written_by"]


def robots_facts(s: dict[str, Any]) -> str:
    """robots/check_robots.py's figures (Pinocchio directly), per robot, and the sweep's conditions."""
    rows = ["| robot | joints (fixed) | closures | rows | rank | redundant | mobility | motors | idle | \\|r\\| at q = 0 "
            "| condition at home | LM from middle + 0.1 |", "|---" * 12 + "|"]
    order = _robot_order(s)
    for r in order:
        x = s[r]
        closures = " + ".join(f"{n} × {k}" for k, n in x["closures"].items() if n)
        idle = f"{len(x['idle'])}" + (f" ({', '.join(f'`{n}`' for n in x['idle'])})" if 0 < len(x["idle"]) <= 2 else "")
        rows.append(f"| {r} | {x['joints']} ({x['fixed_joints']}) | {closures} | {x['rows']} | {x['rank']} | "
                    f"{x['redundant']} | {x['mobility']} | {x['motors']} | {idle} | {x['residual_at_zero']:.3g} | "
                    f"{x['condition_at_home']:.3g} | {x['lm_perturbed_iterations']} it. → {x['lm_perturbed_residual']:.1e} |")
    inside = all(s[r]["sweep_worst_limit_excess"] <= 0 for r in order)
    sweep = {r: s[r]["sweep_worst_condition"] for r in order}
    centred = [r for r in order if s[r]["lm_iterations"] == 0]
    off = [r for r in order if s[r]["lm_iterations"] > 0]
    text = (f"The condition number is that of the dependent columns of J_c over all its rows (σ_max / σ_min; the "
            f"library's is the 1-norm one of the square block of the rows kept). Along the ±25 % sweep of "
            f"the motors {'every joint stays inside its limits' if inside else 'a joint leaves its limits'} and the "
            f"worst condition is {_names([f'{sweep[r]:.3g}' for r in order])}.")
    if centred:
        res = [s[r]["residual_at_middle"] for r in centred]
        text += (f" At the middle of the limits the residual of {_names(centred)} is {_g(min(res), 1)} to "
                 f"{_g(max(res), 1)} (the design pose, written in full precision)")
    for r in off:
        x = s[r]
        text += (f"; {r}'s limits are not centred on its home (residual {_g(x['residual_at_middle'], 1)} at their "
                 f"middle, assembled by LM in {x['lm_iterations']} iterations, {_g(x['max_from_middle'])} rad or m "
                 "from the middle)")
    return "\n".join(rows) + "\n\n" + text + ".\n"


def robots_delta(s: dict[str, Any]) -> str:
    """The Delta robot's round trip against the others'."""
    rt = {r: max(v["round_trip"] for v in x["engines"].values()) for r, x in s.items()}
    others = [v for r, v in rt.items() if r != "delta"]
    if "delta" not in rt or not others:
        return "The Delta robot has not run.\n"
    gate = s["delta"]["gate"]["tolerance"]
    within = "still within" if rt["delta"] <= gate else "beyond"
    return (f"The Delta's round trip ({_g(rt['delta'])}, against {_g(max(others))} at most on the other robots) is the "
            "rods' spin: an axial inertia of 3.6e-8 kg m² beside 1e-2 on the motors makes the mechanism's mass matrix "
            f"NᵀMN ill-conditioned (round-off in the idle coordinates' accelerations), {within} the {gate:.0e} gate. "
            "The native forward paths are findings, not gated: MuJoCo's and Drake's closures are compliant (soft "
            "equality constraints; SAP's regularised welds and balls), Pinocchio's is its constraint solver.\n")


def identify_robots(s: dict[str, Any]) -> str:
    """``icaro identify --robot`` on each robot of ``make identify-robots`` (reports/identify-robots/<robot>)."""
    rows = ["| robot | closure rows (rank) | motors | rank of Y_c (of 10 nv) | Y_c π vs closed inverse dynamics | "
            "max \\|wls − true\\|/σ | realisable (ols, wls, pc_wls) | validation RMS, prior → pc_wls |",
            "|---" * 8 + "|"]
    trees = []
    for r in sorted(s, key=lambda r: (s[r]["closure_rows"] == 0, r)):
        x = s[r]
        est = x["estimators"]
        tree = x["closure_rows"] == 0
        closure = "0" if tree else f"{x['closure_rows']} ({x['closure_rank']})"
        real = ", ".join("yes" if est[n]["all_bodies_realisable"] else "no" for n in _EST)
        val = next(iter(x["validation"].values()))
        # the worst motor's RMS (N for a prismatic motor, N m for a revolute one: the robots here have revolute motors)
        rms = f"{_g(max(val['prior']['rms']), 3)} → {_g(max(val['pc_wls']['rms']), 3)} N m (noise {_g(x['noise']['force'], 3)})"
        rows.append(f"| {r}{' (tree)' if tree else ''} | {closure} | {len(x['motors'])} | {x['rank']} of "
                    f"{x['standard_parameters']} | {_g(x['regressor_check_relative'])} | "
                    f"{max(abs(z) for z in est['wls']['error_over_sigma']):.3g} | {real} | {rms} |")
        if x.get("tree_check"):
            trees.append((r, x["tree_check"]))
    text = ""
    for r, t in trees:
        same = "equals" if t["same_rank"] else "differs from"
        text += (f"On {r}, a tree, the rank {same} that of Pinocchio's plain `computeJointTorqueRegressor` stacked over "
                 f"{t['states']} random states of the URDF's model ({t['rank']}; `summary.json`'s `tree_check`). ")
    return "\n".join(rows) + "\n" + ("\n" + text.strip() + "\n" if text else "")


def control_gains_default(s: dict[str, Any]) -> str:
    g = s["gains"]
    m = [kp / g["omega_n_rad_s"] ** 2 for kp in g["decentralised_kp_n_m"]]
    same = len({f"{x:.3g}" for x in m}) == 1
    return (f"With the default sets M̂_ii = {_g(m[0], 3) if same else ' / '.join(_g(x, 3) for x in m)} kg"
            f"{' on each axis' if same else ''}, so K_p,i = {_three(g['decentralised_kp_n_m'][:1 if same else 3], 4)} N/m "
            f"and K_d,i = {_three(g['decentralised_kd_n_s_m'][:1 if same else 3], 4)} N s/m (`summary.json`, `gains`).\n")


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
    "engines-forward": (engines_forward, "roundoff-below-1e-9"),
    "engines-native": (engines_native, "printed"),
    "bench-agreement": (bench_agreement, "roundoff"),
    "bench-machine": (bench_machine, "timing"),
    "codegen-table": (codegen_table, "timing"),
    "identify-rank": (identify_rank, "roundoff-below-1e-9"),
    "identify-engine-check": (identify_engine_check, "roundoff-below-1e-9"),
    "identify-timing": (identify_timing, "timing"),
    "identify-bound": (identify_bound, "printed"),
    "identify-estimators": (identify_estimators, "roundoff-below-1e-6"),
    "identify-solvers": (identify_solvers, "timing"),
    "identify-repair": (identify_repair, "roundoff-below-1e-6"),
    "identify-standard": (identify_standard, "printed"),
    "identify-holdout": (identify_holdout, "printed"),
    "identify-mc-timing": (identify_mc_timing, "timing"),
    "identify-mc": (identify_mc, "printed"),
    "control-plant": (control_plant, "roundoff-below-1e-9"),
    "control-gains": (control_gains, "printed"),
    "control-findings": (control_findings, "printed"),
    "control-cost": (control_cost, "timing"),
    "robot-structure": (robot_structure, "roundoff-below-1e-9"),
    "robots-check": (robots_check, "roundoff-below-1e-9"),
    "engines-native-table": (engines_native_table, "roundoff-below-1e-9"),
    "forward-table-all": (forward_table_all, "roundoff-below-1e-3"),
    "forward-exact": (forward_exact, "roundoff-below-1e-3"),
    "control-step": (control_step, "roundoff-below-1e-9"),
    "identify-residual": (identify_residual, "printed"),
    "validation-findings": (validation_findings, "roundoff-below-1e-9"),
    "validation-reading": (validation_reading, "roundoff-below-1e-9"),
    "robots-facts": (robots_facts, "roundoff-below-1e-9"),
    "robots-delta": (robots_delta, "roundoff-below-1e-9"),
    "identify-robots": (identify_robots, "roundoff-below-1e-9"),
    "control-gains-default": (control_gains_default, "printed"),
    "workspace-atlas": (atlas_table, "roundoff-below-1e-9"),
    "workspace-atlas-speed": (lambda s: atlas_speed(s, _load), "timing"),
    "workspace-icaro": (icaro_findings, "printed"),
    "cad-robots": (cad_table.table, "roundoff-below-1e-3"),
    "cad-robots-speed": (lambda s: cad_table.speed(s, _load), "timing"),
    "simulate-table": (simulate_measured.table, "roundoff-below-1e-9"),
    "simulate-closure": (simulate_measured.closure, "roundoff-below-1e-9"),
    "simulate-stopped": (simulate_measured.stopped, "roundoff-below-1e-9"),
}

NOISE = {"printed": 0.0, "roundoff": math.inf, "roundoff-below-1e-9": 1e-9, "roundoff-below-1e-6": 1e-6,
         "roundoff-below-1e-3": 1e-3,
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


def load_source(path: Path) -> dict[str, Any] | None:
    """A block's data: the JSON file, or for a folder ``{sub-folder: its summary.json}`` (``make
    robots``' reports/robots/<robot>/summary.json); None when it does not exist."""
    if path.is_file():
        return json.loads(path.read_text(encoding="utf-8"))
    if path.is_dir():
        found = {d.name: json.loads((d / "summary.json").read_text(encoding="utf-8"))
                 for d in sorted(path.iterdir()) if (d / "summary.json").is_file()}
        return found or None
    return None



FIGURES = "docs/figures"
"""The committed copies of the summaries the blocks are rendered from (paths from the root): a block
is checked against its copy wherever the tests run, with no command run first, and the copy against
a fresh run of its command (``tests/test_readme_figures.py``)."""


def snapshot(file: str) -> str:
    """The committed copy of a block's summary: ``reports/identify/summary.json`` ->
    ``docs/figures/identify.json``, ``reports/robots`` (a folder) -> ``docs/figures/robots.json``."""
    parts = Path(file).parts
    parts = parts[1:] if parts[0] == "reports" else parts
    parts = parts[:-1] if len(parts) > 1 and parts[-1] == "summary.json" else parts
    return f"{FIGURES}/{'-'.join(parts).removesuffix('.json')}.json"


def _mtime(path: Path) -> float:
    """When a summary was written (a folder: its newest summary.json); 0 when absent."""
    if path.is_dir():
        return max((f.stat().st_mtime for f in path.glob("*/summary.json")), default=0.0)
    return path.stat().st_mtime if path.is_file() else 0.0


def source(file: str, root: Path = ROOT) -> tuple[dict[str, Any] | None, str]:
    """A block's data and where it came from: the command's latest run (``file``) when it is there
    and newer than the committed copy, else the copy (:func:`snapshot`); (None, "") when neither is."""
    run, copy = root / file, root / snapshot(file)
    if _mtime(run) and _mtime(run) > _mtime(copy):
        return load_source(run), "run"
    if copy.is_file():
        return json.loads(copy.read_text(encoding="utf-8")), "snapshot"
    return None, ""


def portable(data: Any, root: Path = ROOT) -> Any:
    """A summary with this machine's paths taken out (a committed copy names no folder of the machine
    it ran on): the repository's root dropped (paths relative to it), the interpreter's prefix
    written ``<python>``."""
    if isinstance(data, dict):
        return {k: portable(v, root) for k, v in data.items()}
    if isinstance(data, list):
        return [portable(v, root) for v in data]
    if isinstance(data, str):
        return data.replace(f"{root}/", "").replace(f"{sys.prefix}/", "<python>/")
    return data


def write_snapshot(file: str, data: dict[str, Any], root: Path = ROOT) -> bool:
    """The committed copy of ``file`` set to ``data`` (a run's summary, :func:`portable`); True when
    it changed."""
    path = root / snapshot(file)
    text = json.dumps(portable(data, root), indent=1, ensure_ascii=False) + "\n"
    if path.is_file() and path.read_text(encoding="utf-8") == text:
        return False
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return True


WIDTH = 100
"""The documents' line length: a rendered paragraph is wrapped to it (tables are not)."""


def wrap(body: str, width: int = WIDTH) -> str:
    """A rendered body with its prose lines wrapped (a list item's continuation indented by two);
    table rows and blank lines as they are."""
    import textwrap

    out = []
    for line in body.split("\n"):
        if len(line) <= width or line.lstrip().startswith("|"):
            out.append(line)
            continue
        item = line.startswith("- ")
        out.append(textwrap.fill(line, width, subsequent_indent="  " if item else "", break_long_words=False,
                                 break_on_hyphens=False))
    return "\n".join(out)


def _indent(text: str, start: int) -> str:
    """The white space before a block's opening mark on its line (a block inside a list item)."""
    before = text[text.rfind("\n", 0, start) + 1:start]
    return before if not before.strip() else ""


def render(text: str, root: Path = ROOT, used: dict[str, tuple[Any, str]] | None = None) -> tuple[str, list[str]]:
    """A document's text with every block whose data exist (:func:`source`: the latest run, else its
    committed copy) re-rendered; and the blocks left as they were. A block's opening mark indented
    (inside a list item) indents its body and its closing mark alike. ``used`` collects, per file,
    the data rendered and where they came from."""
    missing = []
    sources: dict[str, Any] = {} if used is None else used  # each file read once, however many blocks render it

    def sub(m: re.Match) -> str:
        if m.group("file") not in sources:
            sources[m.group("file")] = source(m.group("file"), root)
        data = sources[m.group("file")][0]
        if data is None:
            missing.append(f"{m.group('name')}: {m.group('file')} not found")
            return m.group(0)
        pad = _indent(text, m.start())
        body = wrap(BLOCKS[m.group("name")][0](data), WIDTH - len(pad))
        if pad:
            body = "".join(pad + line if line.strip() else line for line in body.splitlines(keepends=True))
        return m.group(1) + body + pad + m.group(5)

    return BLOCK.sub(sub, text), missing


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare, do not write; exit 1 on a disagreement")
    args = ap.parse_args(argv)
    bad = rendered = total = 0
    used: dict[str, tuple[Any, str]] = {}
    for doc in DOCUMENTS:
        path = ROOT / doc
        text = path.read_text(encoding="utf-8")
        new, missing = render(text, used=used)
        total += len(blocks(text))
        rendered += len(blocks(text)) - len(missing)
        for m in missing:
            print(f"readme: {doc}: kept as it was ({m}; run the command that writes it)", file=sys.stderr)
        if args.check:
            for old, cur in zip(blocks(text), blocks(new)):
                for d in compare(old.group("body"), cur.group("body"), BLOCKS[old.group("name")][1]):  # noqa
                    print(f"readme: {doc}: {old.group('name')}: {d}", file=sys.stderr)
                    bad += 1
        elif new != text:
            path.write_text(new, encoding="utf-8")
    if args.check:
        return 1 if bad else 0
    for file, (data, origin) in sorted(used.items()):
        if origin == "run" and write_snapshot(file, data):
            print(f"readme: {snapshot(file)} updated from {file} (commit it with the documents)")
    print(f"readme: {rendered} of {total} blocks of {', '.join(DOCUMENTS)} rendered from the latest runs")
    return 0


if __name__ == "__main__":
    sys.exit(main())
