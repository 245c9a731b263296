"""``icaro identify``: I.Ca.Ro.'s study (:mod:`.study`) or, with ``robot``, any closed chain's
(:mod:`.mechanism_study`); the output folder checked first (bad input: one line, exit 2), its lock
held for the whole study, then the table and the outputs' place."""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path
from typing import Callable

from .._terminal import fit_terminal, tagged
from ..errors import IcaroError
from ..multibody.registry import REFERENCE_ENGINE


@dataclasses.dataclass(frozen=True)
class IdentifyOptions:
    """``icaro identify``'s options, as typed on the command line (``icaro identify --help``)."""

    plant_params: Path | None = None
    model_params: Path | None = None
    out: Path = Path("reports/identify")
    periods: int = 3
    seed: int = 0
    trials: int = 4
    jobs: int = 2
    robot: Path | None = None
    closures: Path | None = None
    plant_engine: str = REFERENCE_ENGINE
    no_reports: bool = False


def run(options: IdentifyOptions, progress: Callable[[str], None] | None = None) -> int:
    """Run ``icaro identify`` with ``options``; the exit code."""
    from .._output import check_output_directory, output_directory
    from ..params import load_params

    check_output_directory(options.out)
    if options.robot is not None:
        return _robot(options, progress)
    model_params = load_params(options.model_params)

    from .experiment import plant_params
    from .study import format_table, run_study, write_study

    plant = load_params(options.plant_params) if options.plant_params is not None else plant_params(model_params)
    start = time.perf_counter()
    # The lock is held for the whole study: a second run into the same --out is refused at once.
    with output_directory(options.out, command="identify") as tmp:
        summary, arrays = run_study(model_params, plant, periods=options.periods, seed=options.seed,
                                    trials=options.trials, jobs=options.jobs, progress=tagged("identify", progress),
                                    plant_engine=options.plant_engine)
        write_study(tmp, summary, arrays, model_params, reports=not options.no_reports)
    print(fit_terminal(format_table(summary).splitlines()))
    print(f"outputs in {options.out} ({time.perf_counter() - start:.1f} s)")
    return 0


def _robot(options: IdentifyOptions, progress: Callable[[str], None] | None) -> int:
    """``icaro identify --robot``: any closed chain (:mod:`.mechanism_study`)."""
    from .._output import output_directory
    from .mechanism_study import format_robot_table, run_mechanism_study, write_robot_study

    for flag, value in (("--plant-params", options.plant_params), ("--model-params", options.model_params)):
        if value is not None:
            raise IcaroError(f"{flag}: applies to I.Ca.Ro. only, not with --robot")
    start = time.perf_counter()
    with output_directory(options.out, command="identify") as tmp:  # the lock held for the whole study
        summary = run_mechanism_study(options.robot, options.closures, seed=options.seed, periods=options.periods,
                                      trials=options.trials, progress=tagged("identify", progress))
        write_robot_study(tmp, summary)
    print(format_robot_table(summary))
    print(f"outputs in {options.out} ({time.perf_counter() - start:.1f} s)")
    return 0


__all__ = ["IdentifyOptions", "run"]
