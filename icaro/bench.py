"""``icaro bench``, composed: the paper's model against every engine (:mod:`icaro.validation.bench`),
the control loop's cost (:mod:`icaro.control.bench`), the closed-chain figures of any robot
(:mod:`icaro.check.bench`), the simulation's (:mod:`icaro.simulate.bench`) and the generated C's
(:mod:`icaro.codegen.bench`, skipped and said so without the extra codegen or a C compiler), in one
run: one table on stdout, within 100 columns, and with ``json`` every figure in one JSON file; and
what the documents quote from that file (``make readme``: the table of :func:`table_lines`, the
sentences of :func:`agreement`, :func:`machine`, :func:`codegen`, computed from its numbers so that
their wording follows them; Markdown, the numbers by :mod:`icaro._numbers`)."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any, Callable

from ._numbers import sig
from ._prose import measured_on
from ._terminal import tagged
from .multibody.registry import REFERENCE_ENGINE, display_name

_Progress = Callable[[str], None]


@dataclasses.dataclass(frozen=True)
class BenchOptions:
    """``icaro bench``'s options, as typed on the command line (``icaro bench --help``)."""

    samples: int = 100_000
    engine_samples: int = 500
    engines: str | None = None
    repeats: int = 7
    big_samples: int = 1_000_000
    params: Path | None = None
    json: Path | None = None
    no_validate: bool = False


def run(options: BenchOptions, progress: _Progress | None = None) -> int:
    """Run ``icaro bench`` with ``options``: the figures printed (and written to ``options.json``)."""
    from ._files import to_json
    from ._output import check_output_file, write_output_file
    from ._terminal import fit_terminal
    from .multibody.registry import choose_engines, parse_engine_list
    from .params import load_params
    from .validation import bench

    say = tagged("bench", progress)
    if options.json is not None:
        check_output_file(options.json, signature=bench.JSON_SIGNATURE, flag="--json")
    engines = choose_engines(None if options.engines is None else parse_engine_list(options.engines)).engines
    params = load_params(options.params)
    result = bench.run(params, samples=options.samples, repeats=options.repeats,
                       pinocchio_samples=options.engine_samples, big_samples=options.big_samples,
                       validate=not options.no_validate, engines=engines, progress=say)
    from .control.bench import loop_costs

    say("control loop: every controller's call, one plant period")
    result["control"] = loop_costs(params.without("cross"), params, repeats=max(2, options.repeats // 2))
    from .check.bench import closed_chain_costs

    result["closed_chain"] = closed_chain_costs(engines, samples=max(2, min(options.engine_samples, 201)),
                                                repeats=options.repeats, progress=say)
    from .simulate.bench import format_rows as simulate_rows, simulate_costs

    result["simulate"] = simulate_costs(engines, repeats=min(options.repeats, 3), progress=say)
    codegen_rows = _codegen(params, result, options, say)
    # within 100 columns (rows wrapped); the README's Markdown table is rendered from --json (make readme)
    print(fit_terminal(table_lines(result) + simulate_rows(result["simulate"]) + codegen_rows))
    if options.json is not None:
        write_output_file(options.json, to_json({"written_by": "icaro bench", **result}),
                          signature=bench.JSON_SIGNATURE, flag="--json")
    return 0


def table_lines(result: dict[str, Any]) -> list[str]:
    """The benchmark's Markdown table, built once for the terminal (which adds the simulation's and
    the generated C's rows) and the documents' Performance table (``make readme``): the paper model
    against the engines (:func:`icaro.validation.bench.format_table`), then the control loop's and
    the closed-chain rows where the run has them."""
    from .check.bench import format_rows as closed_chain_rows
    from .control.bench import format_rows as control_rows
    from .validation import bench

    lines = bench.format_table(result).splitlines()
    lines += control_rows(result["control"]) if "control" in result else []
    lines += closed_chain_rows(result["closed_chain"]) if "closed_chain" in result else []
    return lines


def _codegen(params, result: dict[str, Any], options: BenchOptions, say: _Progress) -> list[str]:
    """The generated C's figures (icaro.codegen.bench) added to ``result``; its table rows. Skipped,
    and said so, without the extra codegen or a C compiler."""
    try:
        from .codegen import bench as codegen_bench
        from .codegen.compiler import BuildError
    except ModuleNotFoundError as exc:
        result["codegen_skipped"] = f"needs the package {exc.name!r}: pip install 'icaro[codegen]'"
        return [f"| generated C | skipped: {result['codegen_skipped']} | |"]
    from .validation.bench import harmonic_trajectory

    say("generated C: the C timing harness, then the Python binding")
    traj = harmonic_trajectory(params, options.samples)
    try:
        result.update(codegen_bench.run(params, traj.qa, traj.qda, traj.qdda, repeats=options.repeats))
    except BuildError as exc:
        result["codegen_skipped"] = str(exc)
    return codegen_bench.format_rows(result)


# -- what the documents quote from the JSON (make readme) ----------------------------------------


def table(s: dict[str, Any]) -> str:
    """The Performance table (:func:`table_lines`)."""
    return "\n".join(table_lines(s)) + "\n"


def agreement(s: dict[str, Any]) -> str:
    """The engines against the paper model on random states, from ``icaro bench``."""
    engines = s.get("engines", [REFERENCE_ENGINE])
    worst = max(engines, key=lambda e: max(s[f"{e}_agreement_max_rel"]))
    rt = max(engines, key=lambda e: s[f"{e}_round_trip_max_abs"])
    return (f"With identical parameters the independent models agree to round-off: on {s['agreement_samples']} random "
            "states over the workspace cube, the largest per-axis disagreement of an engine with the paper model is "
            f"{sig(max(s[f'{worst}_agreement_max_rel']))} of max |τ| ({display_name(worst)}), and the paper model's "
            "τ fed to each engine's constrained forward dynamics gives back q̈_a to "
            f"{sig(s[f'{rt}_round_trip_max_abs'])} m/s² ({display_name(rt)}; `make bench`, the "
            "[Performance](performance.md) table).\n")


def machine(s: dict[str, Any]) -> str:
    """What the Performance table was measured on."""
    m = s.get("machine", {})
    v = m.get("versions", {})
    libs = ", ".join([f"Python {m.get('python')}", f"numpy {m.get('numpy')}"]
                     + [f"{display_name(k)} {x}" for k, x in v.items() if x])
    return (f"`make bench` (`icaro bench --engines {','.join(s.get('engines', []))} --json reports/bench.json`), "
            f"one run {measured_on(m)} ({m.get('processor')}, {libs}; the load average at the start and at the end "
            f"of its engine measurements), medians of {s['repeats']} runs with min and max; each engine's figure is "
            f"on {s['pinocchio_samples']} samples spread over the harmonic trajectory; the control loop's rows time "
            "each controller's call (the paper's model inside a 1 kHz loop) and one RK4 period of the Pinocchio "
            "plant; the closed-chain rows, any robot's (`icaro.check.bench`):\n")


def codegen(s: dict[str, Any]) -> str:
    """The generated C's figures of ``icaro bench`` beside the numpy model's of the same run, and
    the ratios within it."""
    if "codegen_single_us" not in s:
        return f"The generated C was not timed in this run ({s.get('codegen_skipped', 'no figures')}).\n"
    from .codegen.bench import format_rows

    def rng(key: str) -> str:
        lo, hi = s[key + "_range"]
        return f"{lo:.3g} – {hi:.3g}"

    rows = ["| measurement | median | min – max |", "|---|---|---|",
            f"| paper model (numpy), full, batch of {s['samples']} (µs/sample) | {s['paper_full_batch_us']:.3g} | "
            f"{rng('paper_full_batch_us')} |",
            f"| paper model (numpy), full, one sample per call (µs/call) | {s['paper_full_single_us']:.3g} | "
            f"{rng('paper_full_single_us')} |", *format_rows(s)]
    single, batch = s["codegen_single_us"], s["codegen_batch_us"]
    text = (f"One call of the generated inverse dynamics takes {sig(single)} µs")
    if s.get("codegen_compute_limit_us"):
        text += (f", {sig(s['codegen_ratio_to_limit'])} times the time of its {s['codegen_flops']} operations at two "
                 "per cycle (the compute limit is a reference rate, not a bound; the core has more floating-point "
                 "pipes)")
    text += (f". That is {sig(s['paper_full_single_us'] / single)} times faster than the numpy single call of the same "
             f"run, and {sig(s['paper_full_batch_us'] / single)} times faster than its batch per sample; the batch entry "
             f"point, vectorised across samples, takes {sig(batch)} µs per sample. Through the binding one call costs "
             f"{sig(s['codegen_binding_single_us'])} µs, {sig(s['codegen_binding_speedup'])} times less than the numpy "
             f"single call timed the same way ({sig(s['codegen_numpy_single_us'])} µs); the rest is Python's ("
             + ("the call through the extension's own entry point and the result's array"
                if s.get("codegen_binding") == "api" else
                "cffi's ABI mode: the arguments' copies, the call, the result's copy") + ").")
    return "\n".join(rows) + "\n\n" + text + "\n"


__all__ = ["BenchOptions", "agreement", "codegen", "machine", "run", "table", "table_lines"]
