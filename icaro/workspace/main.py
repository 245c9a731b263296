"""``icaro workspace``'s command: the arguments checked in order (bad input, an unreachable
scheduler: one line, exit 2, before any work), the run (resumed where a killed one stopped), the
outputs and the exit code (0 the engines agree, 1 the cross-check failed)."""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path

from ..check.main import RobotOptions
from ..errors import InputError

DEFAULT_GRID = 21
"""Grid points per motor without --points or --grid."""

MAX_SAMPLES = 10**9


@dataclasses.dataclass(frozen=True)
class WorkspaceOptions(RobotOptions):
    """``icaro workspace``'s options, as typed on the command line (``icaro workspace --help``); None:
    the default the help states."""

    points: int | None = None
    grid: int | None = None
    ranges: str | None = None
    velocity: float = 0.0
    acceleration: float = 0.0
    payload: tuple[str, float] | None = None
    end: str | None = None
    map: str | None = None
    engines: str | None = None
    scheduler: str | None = None
    workers: int | None = None
    chunk: int | None = None
    home: dict[str, float] | None = None
    idle: list[str] | None = None
    out: Path = Path("reports/workspace")
    no_reports: bool = False
    quiet: bool = False


def run(options: WorkspaceOptions) -> int:
    """Run ``icaro workspace`` with ``options`` (see ``icaro workspace --help``); the exit code."""
    from .._output import check_output_directory, output_directory
    from ..check.run import DEFAULT_TOLERANCE, choose_engines
    from ..multibody.mechanism import build_mechanism, tree_model
    from ..multibody.registry import parse_engine_list
    from .cluster import runner
    from .dataset import WorkFolder
    from .outputs import format_result, write_summary
    from .problem import default_end, make_problem, with_payload
    from .report import write_report
    from .run import DEFAULT_CHUNK, run_workspace
    from .sampling import Sampling, motor_ranges, parse_ranges

    out = check_output_directory(options.out)
    if options.points is not None and options.grid is not None:
        raise InputError("--points and --grid: give one (a Sobol sequence of N points, or K grid points per motor)")
    if options.scheduler is not None and options.workers is not None:
        raise InputError("--workers: sizes the local cluster; the cluster of --scheduler has its own workers")
    names = None if options.engines is None else parse_engine_list(options.engines)
    reference, engines, notes = choose_engines(names)
    others = [e for e in engines if e != reference]
    with runner(scheduler=options.scheduler, workers=options.workers) as run_on:
        description = options.description()
        if options.payload is not None:
            description = with_payload(description, *options.payload)
        mechanism = build_mechanism(description, home=options.home, idle=options.idle, engine=reference)
        n_m = len(mechanism.motor_names)
        end = options.end if options.end is not None else default_end(description)
        if end not in description.links:
            raise InputError(f"--end: {end!r} is not a link of {description.source}")
        given = parse_ranges(options.ranges, mechanism)
        if options.grid is not None or options.points is None:
            per = DEFAULT_GRID if options.grid is None else options.grid
            if per ** n_m > MAX_SAMPLES:
                raise InputError(f"--grid {per}: {per}^{n_m} samples is more than {MAX_SAMPLES:.0e}; use --points")
            kind, count = "grid", per ** n_m
        else:
            kind, count, per = "sobol", options.points, 0
        map_motors = _map_motors(options.map, mechanism.motor_names)
        lower, upper, sources = motor_ranges(mechanism, tree_model(description, reference), given)
        sampling = Sampling(kind, count, per, lower, upper, sources)
        problem = make_problem(mechanism, engine=reference, end=end, velocity=options.velocity,
                               acceleration=options.acceleration, lower=lower, upper=upper)
        chunk = DEFAULT_CHUNK if options.chunk is None else options.chunk
        parameters = {"urdf": description.tree_urdf, "closures": repr(description.closures),
                      "motors": list(description.motors), "gravity": [float(g) for g in description.gravity],
                      "home": [float(x) for x in mechanism.home], "engines": [reference] + others, "end": end,
                      "sampling": [kind, count, per, lower.tolist(), upper.tolist()], "velocity": options.velocity,
                      "acceleration": options.acceleration, "chunk": chunk, "map": list(map_motors)}
        start = time.perf_counter()
        with WorkFolder(out, parameters) as work:
            if work.resumed:
                print(f"resuming: {work.resumed} partitions already computed in {work.path}")
            result = run_workspace(problem, sampling, others, run_on, work, chunk=chunk, map_motors=map_motors,
                                   tolerance=DEFAULT_TOLERANCE, progress=not options.quiet)
            with output_directory(options.out, command="workspace") as folder:
                work.export("part", folder / "dataset")
                if len(result.map_data):
                    work.export("map", folder / "map")
                for e in others:
                    work.export(f"check-{e}", folder / "crosscheck" / e)
                write_summary(result, folder / "summary.json", notes)
                if not options.no_reports:
                    write_report(result, folder, notes)
            work.remove()
    print(format_result(result, notes))
    print(f"outputs in {options.out} ({time.perf_counter() - start:.1f} s)")
    return 0 if result.passed else 1


def _map_motors(text: str | None, motors: tuple[str, ...]) -> tuple[int, int]:
    if len(motors) < 2:
        if text:
            raise InputError("--map: the robot has one motor; there is no map of two")
        return (0, 0)
    if not text:
        return (0, 1)
    names = [x.strip() for x in text.split(",")]
    if len(names) != 2 or names[0] == names[1] or not all(n in motors for n in names):
        raise InputError(f"--map: expected two different motors MOTOR,MOTOR among {', '.join(motors)}, got {text!r}")
    return motors.index(names[0]), motors.index(names[1])


__all__ = ["DEFAULT_GRID", "WorkspaceOptions", "run"]
