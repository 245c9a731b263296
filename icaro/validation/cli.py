"""The ``icaro validate`` and ``icaro cases`` commands (registered by :mod:`icaro.cli`).

``icaro validate [CASE ...] [--params FILE] [--multibody-params FILE] [--out DIR] [--gate 0.01]
[--cases-dir DIR] [--samples N] [--no-reports]``: run the cases (all of ``validation/`` by default),
one progress line per case on stderr, the summary table on stdout. Exit 0 when every gated case is
under the gate, 1 when one is not, 2 on bad input (raised as IcaroError, turned into a one-line
message by :mod:`icaro.cli`).

``icaro cases [--cases-dir DIR]``: one line per case: name, kind, gated, title.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

from ..errors import InputError


def _gate(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (math.isfinite(value) and 0 < value < 1):
        raise argparse.ArgumentTypeError(f"expected a fraction in (0, 1) such as 0.01 for 1 %, got {text!r}")
    return value


def _samples(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    if value < 2:
        raise argparse.ArgumentTypeError(f"expected an integer >= 2, got {value}")
    return value


def register(subparsers: argparse._SubParsersAction, name: str) -> None:
    """Add the command ``name`` ("validate" or "cases") to ``subparsers``."""
    if name == "validate":
        p = subparsers.add_parser(name, help="run the validation cases and write the reports",
                                  description="Run the validation cases (every case of validation/ by default): both models on "
                                              "the same motions, compared by eq. 48. One progress line per case on stderr, "
                                              "the summary table on stdout. Exit 0 when every gated case is under the gate, "
                                              "1 when one is not, 2 on bad input.")
        p.add_argument("cases", nargs="*", metavar="CASE", help="case names (default: every case)")
        p.add_argument("--params", type=Path, default=None,
                       help="parameter file of both models (default: the bundled reference set)")
        p.add_argument("--multibody-params", type=Path, default=None,
                       help="parameter file of the multibody model only (default: --params)")
        p.add_argument("--out", type=Path, default=Path("reports/latest"), help="output folder (default reports/latest)")
        p.add_argument("--gate", type=_gate, default=0.01, help="bound on max eq. 48 error (default 0.01 = 1 %%)")
        p.add_argument("--cases-dir", type=Path, default=None, help="folder of case files (default: validation/)")
        p.add_argument("--samples", type=_samples, default=None,
                       help="resample every case at N instants (faster; default: each case's dt)")
        p.add_argument("--no-reports", action="store_true", help="write CSV and summary.json only")
        p.set_defaults(func=validate_command)
    elif name == "cases":
        p = subparsers.add_parser(name, help="list the validation cases, one line each")
        p.add_argument("--cases-dir", type=Path, default=None, help="folder of case files (default: validation/)")
        p.set_defaults(func=cases_command)
    else:  # pragma: no cover - icaro.cli only asks for the two above
        raise InputError(f"icaro.validation.cli cannot register {name!r}")


def cases_command(args: argparse.Namespace) -> int:
    from .cases import load_cases

    cases = load_cases(None, cases_dir=args.cases_dir)
    width = max(len(c.name) for c in cases)
    kw = max(len(c.kind) for c in cases)
    for c in cases:
        print(f"{c.name:<{width}}  {c.kind:<{kw}}  {'gated  ' if c.gated else 'ungated'}  {c.title}")
    return 0


def validate_command(args: argparse.Namespace) -> int:
    from ..params import load_params
    from .cases import load_cases

    # Every input is checked before any computation, so bad input fails fast with exit 2.
    params = load_params(args.params)
    mb = load_params(args.multibody_params) if args.multibody_params is not None else None
    cases = load_cases(args.cases, cases_dir=args.cases_dir)

    from .report import format_table
    from .run import run_validation

    start = time.perf_counter()
    summary = run_validation(cases, params, mb, out=args.out, gate=args.gate, samples=args.samples,
                             figures=not args.no_reports, progress=lambda m: print(m, file=sys.stderr, flush=True))
    print(format_table(summary))
    print(f"outputs in {args.out} ({time.perf_counter() - start:.1f} s)")
    return 0 if summary["passed"] else 1
