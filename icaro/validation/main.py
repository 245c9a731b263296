"""``icaro validate`` and ``icaro cases``: the inputs checked in order (bad input: one line, exit 2,
before any computation), then the run, the summary table and the exit code (0 every gated case under
the gate, 1 one is not)."""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path
from typing import Callable

from .results import DEFAULT_GATE


@dataclasses.dataclass(frozen=True)
class ValidateOptions:
    """``icaro validate``'s options, as typed on the command line (``icaro validate --help``)."""

    cases: list[str] = dataclasses.field(default_factory=list)
    params: Path | None = None
    multibody_params: Path | None = None
    out: Path = Path("reports/latest")
    gate: float = DEFAULT_GATE
    cases_dir: Path | None = None
    samples: int | None = None
    no_reports: bool = False
    engines: str | None = None
    no_forward: bool = False


def validate(options: ValidateOptions, progress: Callable[[str], None] | None = None) -> int:
    """Run ``icaro validate`` with ``options``; the exit code."""
    from .._output import check_output_directory
    from ..multibody.registry import choose_engines, parse_engine_list
    from ..params import load_params
    from .cases import load_cases

    # Every input is checked before any computation, so bad input fails fast with exit 2.
    check_output_directory(options.out)
    engines = choose_engines(None if options.engines is None else parse_engine_list(options.engines)).engines
    params = load_params(options.params)
    multibody_params = load_params(options.multibody_params) if options.multibody_params is not None else None
    cases = load_cases(options.cases, cases_dir=options.cases_dir)

    from .report import format_table
    from .run import run_validation

    start = time.perf_counter()
    summary = run_validation(cases, params, multibody_params, out=options.out, gate=options.gate,
                             samples=options.samples, figures=not options.no_reports, progress=progress,
                             engines=engines, forward=not options.no_forward)
    print(format_table(summary))
    print(f"outputs in {options.out} ({time.perf_counter() - start:.1f} s)")
    return 0 if summary["passed"] else 1


def list_cases(cases_dir: Path | None = None) -> int:
    """``icaro cases``: one line per case of ``cases_dir`` (name, motion kind, gated or not, title)."""
    from .cases import load_cases

    cases = load_cases(None, cases_dir=cases_dir)
    width = max(len(c.name) for c in cases)
    kw = max(len(c.kind) for c in cases)
    for c in cases:
        print(f"{c.name:<{width}}  {c.kind:<{kw}}  {'gated  ' if c.gated else 'ungated'}  {c.title}")
    return 0


__all__ = ["ValidateOptions", "list_cases", "validate"]
