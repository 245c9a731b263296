"""``icaro simulate``'s command: the arguments checked in order (bad input: one line, exit 2, before
the engines run), then the run, the outputs and the exit code (0 passed, 1 a gate failed).

A force function's bad input mid-run (it raises, returns the wrong shape or non-finite numbers) is
an :class:`~icaro.errors.InputError` naming the function and the time: exit 2, raised before the
output folder is opened, so the outputs of an earlier run stay as they were and none is half written
(:mod:`icaro._output`)."""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path
from typing import Callable

from ..check.main import RobotOptions
from ..errors import InputError


@dataclasses.dataclass(frozen=True)
class SimulateOptions(RobotOptions):
    """``icaro simulate``'s options, as typed on the command line (``icaro simulate --help``); None:
    the default the help states. ``initial``: a mapping JOINT -> value or the name of a CSV file."""

    forces: str | None = None
    duration: float | None = None
    samples: int | None = None
    rtol: float | None = None
    atol: float | None = None
    stiff: bool = False
    initial: dict[str, float] | str | None = None
    engines: str | None = None
    gate: float | None = None
    max_condition: float | None = None
    max_steps: int | None = None
    no_limits: bool = False
    no_native: bool = False
    perturb_engine: tuple[str, str, float] | None = None
    out: Path = Path("reports/simulate")
    no_reports: bool = False


def run(options: SimulateOptions, progress: Callable[[str], None] | None = None) -> int:
    """Run ``icaro simulate`` with ``options`` (see ``icaro simulate --help``); the exit code."""
    from .._output import check_output_directory, output_directory
    from ..check.run import choose_engines, perturbed
    from ..multibody import closed_chain as cc
    from ..multibody.mechanism import build_mechanism
    from ..multibody.registry import parse_engine_list
    from .forces import checked, load_forces, name_of, no_forces
    from .integrate import DEFAULT_ATOL, DEFAULT_RTOL, check_tolerances
    from .outputs import write_csvs, write_summary
    from .report import format_result, write_reports
    from .run import DEFAULT_DURATION, DEFAULT_GATE, initial_state, read_initial, run_simulation

    check_output_directory(options.out)
    names = None if options.engines is None else parse_engine_list(options.engines)
    reference, engines_run, notes = choose_engines(names)
    rtol = DEFAULT_RTOL if options.rtol is None else options.rtol
    atol = DEFAULT_ATOL if options.atol is None else options.atol
    check_tolerances(rtol, atol)
    description = options.description()
    if options.forces is None:
        func, label = no_forces, "none (passive motion under gravity)"
    else:
        func = load_forces(options.forces)
        label = f"{options.forces} ({name_of(func)})"
    forces = checked(func, description.nv, options.forces or "no_forces")
    descriptions = {}
    if options.perturb_engine is not None:
        engine, link, factor = options.perturb_engine
        if engine not in engines_run:
            raise InputError(f"--perturb-engine: engine {engine!r} is not among the engines run "
                             f"({', '.join(engines_run)})")
        descriptions[engine] = perturbed(description, link, factor)
        notes = notes + (f"test aid: {engine} models link {link!r} with its inertia times {factor:g}",)
    initial = None
    if options.initial is not None:
        spec = options.initial
        if not isinstance(spec, dict) and not Path(spec).is_file():
            raise InputError(f"--initial: expected JOINT=VALUE[,...] or a CSV file, got {spec!r} (not a file)")
        initial = read_initial(spec, description)
    max_condition = cc.SINGULAR_CONDITION if options.max_condition is None else options.max_condition
    from ..errors import ClosureError

    positions = {k[2:]: v for k, v in (initial or {}).items() if k.startswith("q_")}
    try:
        mechanism = build_mechanism(description, home=positions or None, engine=reference)
    except ClosureError as exc:
        raise type(exc)(f"--initial: {exc}" if positions else str(exc)) from None
    mechanism, q0, qd_c0 = initial_state(mechanism, initial or {}, max_condition)
    start = time.perf_counter()
    result = run_simulation(mechanism, forces, forces_name=label, engines=engines_run, reference=reference,
                            duration=DEFAULT_DURATION if options.duration is None else options.duration,
                            samples=options.samples, q0=q0, qd_c0=qd_c0, rtol=rtol, atol=atol, stiff=options.stiff,
                            limits=not options.no_limits, max_condition=max_condition,
                            gate=DEFAULT_GATE if options.gate is None else options.gate, native=not options.no_native,
                            descriptions=descriptions, notes=notes, progress=progress,
                            **({} if options.max_steps is None else {"max_steps": options.max_steps}))
    with output_directory(options.out, command="simulate") as folder:
        write_summary(result, folder / "summary.json")
        write_csvs(result, folder)
        if not options.no_reports:
            write_reports(result, folder)
    print(format_result(result))
    print(f"outputs in {options.out} ({time.perf_counter() - start:.1f} s)")
    return 0 if result.passed else 1


__all__ = ["SimulateOptions", "run"]
