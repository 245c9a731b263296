"""``icaro control``: every input checked before any simulation (bad input: one line, exit 2), then
the study (:mod:`.study`), its outputs, the RMS table and the paper's claims."""

from __future__ import annotations

import dataclasses
import math
import time
from pathlib import Path
from typing import Callable

from ..multibody.registry import REFERENCE_ENGINE


@dataclasses.dataclass(frozen=True)
class ControlOptions:
    """``icaro control``'s options, as typed on the command line (``icaro control --help``).
    ``step_check``: None (the default pair), ``"all"``, ``"none"`` or controller names."""

    cases: list[str] = dataclasses.field(default_factory=list)
    controllers: list[str] | None = None
    plant_params: Path | None = None
    model_params: Path | None = None
    rate: float = 1000.0
    out: Path = Path("reports/control")
    jobs: int = 2
    cases_dir: Path | None = None
    natural_frequency: float = 10.0
    damping: float = 1.0
    encoder_resolution: float = 0.0
    position_noise: float = 0.0
    velocity_noise: float = 0.0
    seed: int = 0
    duration_cap: float | None = None
    step_check: str | list[str] | None = None
    plant_engine: str = REFERENCE_ENGINE
    no_reports: bool = False
    controller_backend: str = "numpy"


def run(options: ControlOptions, progress: Callable[[str], None] | None = None) -> int:
    """Run ``icaro control`` with ``options``; the exit code."""
    from .._output import check_output_directory, output_directory
    from ..params import load_params
    from ..validation.cases import load_cases
    from .controllers import CONTROLLERS, Gains, check_names
    from .plant import Sensor
    from .study import DEFAULT_STEP_CHECK, StudyConfig

    # Every input is checked before any simulation, so bad input fails fast with exit 2.
    start = time.perf_counter()
    check_output_directory(options.out)
    plant_params = load_params(options.plant_params)
    if options.model_params is not None:
        model_params = load_params(options.model_params)
    else:  # the paper's model as the paper has it: the U-joint crosses neglected
        reference_set = load_params()
        model_params = dataclasses.replace(reference_set.without("cross"),
                                           source=f"{reference_set.source} without the U-joint crosses")
    cases = load_cases(options.cases, cases_dir=options.cases_dir)
    controllers = check_names(options.controllers or list(CONTROLLERS))
    if options.step_check is None:
        step_check: str | tuple[str, ...] = DEFAULT_STEP_CHECK
    elif options.step_check in ("all", "none"):
        step_check = "all" if options.step_check == "all" else ()
    else:
        step_check = check_names(options.step_check)
    config = StudyConfig(rate_hz=options.rate,
                         gains=Gains(omega_n=2 * math.pi * options.natural_frequency, zeta=options.damping),
                         sensor=Sensor(position_resolution_m=options.encoder_resolution,
                                       position_noise_m=options.position_noise,
                                       velocity_noise_m_s=options.velocity_noise, seed=options.seed),
                         duration_cap_s=options.duration_cap, step_check=step_check,
                         plant_engine=options.plant_engine, controller_backend=options.controller_backend)

    from .report import format_table
    from .study import run_study, write_outputs

    with output_directory(options.out, command="control") as tmp:
        summary, outputs, _ = run_study(cases, controllers, plant_params, model_params, config, jobs=options.jobs,
                                        csv_folder=tmp, progress=progress)
        write_outputs(tmp, summary, outputs, reports=not options.no_reports, progress=progress, started=start)
    print(format_table(summary))
    t = summary["timing_s"]
    print(f"outputs in {options.out} (simulations {t['simulations']:.1f} s on {options.jobs} process(es), "
          f"total {t['total']:.1f} s)")
    return 0


__all__ = ["ControlOptions", "run"]
