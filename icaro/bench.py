"""``icaro bench``, composed: the paper's model against every engine (:mod:`icaro.validation.bench`),
the control loop's cost (:mod:`icaro.control.bench`), the closed-chain figures of any robot
(:mod:`icaro.check.bench`), the simulation's (:mod:`icaro.simulate.bench`) and the generated C's
(:mod:`icaro.codegen.bench`, skipped and said so without the extra codegen or a C compiler), in one
run: one table on stdout, within 100 columns, and with ``json`` every figure in one JSON file (the
README's Markdown table is rendered from it, ``make readme``)."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any, Callable

from ._terminal import tagged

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
    from .control.bench import format_rows as control_rows, loop_costs

    say("control loop: every controller's call, one plant period")
    result["control"] = loop_costs(params.without("cross"), params, repeats=max(2, options.repeats // 2))
    from .check.bench import closed_chain_costs, format_rows as closed_chain_rows

    result["closed_chain"] = closed_chain_costs(engines, samples=max(2, min(options.engine_samples, 201)),
                                                repeats=options.repeats, progress=say)
    from .simulate.bench import format_rows as simulate_rows, simulate_costs

    result["simulate"] = simulate_costs(engines, repeats=min(options.repeats, 3), progress=say)
    codegen_rows = _codegen(params, result, options, say)
    # within 100 columns (rows wrapped); the README's Markdown table is rendered from --json (make readme)
    print(fit_terminal(bench.format_table(result).splitlines() + control_rows(result["control"])
                       + closed_chain_rows(result["closed_chain"]) + simulate_rows(result["simulate"])
                       + codegen_rows))
    if options.json is not None:
        write_output_file(options.json, to_json({"written_by": "icaro bench", **result}),
                          signature=bench.JSON_SIGNATURE, flag="--json")
    return 0


def _codegen(params, result: dict[str, Any], options: BenchOptions, say: _Progress) -> list[str]:
    """The generated C's figures (icaro.codegen.bench) added to ``result``; its table rows. Skipped,
    and said so, without the extra codegen or a C compiler."""
    try:
        from .codegen import bench as codegen_bench
        from .codegen.build import BuildError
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


__all__ = ["BenchOptions", "run"]
