"""``icaro check``'s command: the arguments checked in order (bad input: one line, exit 2, before
the engines run), then the run, the outputs and the exit code (0 passed, 1 a gate failed)."""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path
from typing import TYPE_CHECKING, Callable

from ..errors import InputError

if TYPE_CHECKING:
    from ..multibody.description import RobotDescription


@dataclasses.dataclass(frozen=True)
class RobotOptions:
    """The robot of ``icaro check``, ``simulate`` and ``workspace``: its file, its closure sidecar
    (None: the .yaml beside it) and the gravity in its root frame."""

    robot: Path
    closures: Path | None = None
    gravity: tuple[float, float, float] = (0.0, 0.0, -9.81)

    def description(self) -> RobotDescription:
        """The robot read (:func:`icaro.multibody.description.load_description`)."""
        from ..multibody.description import load_description

        return load_description(self.robot, self.closures, gravity=self.gravity)


@dataclasses.dataclass(frozen=True)
class CheckOptions(RobotOptions):
    """``icaro check``'s options, as typed on the command line (``icaro check --help``); None: the
    default the help states."""

    structure: bool = False
    engines: str | None = None
    motion: str = "harmonic"
    amplitude: float | None = None
    frequency: float | None = None
    duration: float | None = None
    samples: int | None = None
    home: dict[str, float] | None = None
    idle: list[str] | None = None
    motors: list[str] | None = None
    model: str | None = None
    gate: float | None = None
    max_condition: float | None = None
    native_duration: float | None = None
    perturb_engine: tuple[str, str, float] | None = None
    out: Path = Path("reports/check")
    no_reports: bool = False


def run(options: CheckOptions, progress: Callable[[str], None] | None = None) -> int:
    """Run ``icaro check`` with ``options`` (see ``icaro check --help``); the exit code."""
    from .._output import check_output_directory, output_directory
    from ..multibody.closed_chain import SINGULAR_CONDITION
    from ..multibody.mechanism import build_mechanism, tree_model
    from ..multibody.registry import parse_engine_list
    from . import motions
    from .outputs import write_csvs, write_summary
    from .report import format_result, format_structure, write_reports
    from .run import DEFAULT_TOLERANCE, NATIVE_DURATION, choose_engines, load_model, perturbed, run_check

    if not options.structure:
        check_output_directory(options.out)
    names = None if options.engines is None else parse_engine_list(options.engines)
    reference, engines_run, notes = choose_engines(names)
    description = options.description()
    if options.motors is not None:
        from ..multibody.formats.convert import with_motors

        description = with_motors(description, options.motors)
    if description.closures and not description.motors:
        raise InputError(f"{description.source}: the file names no motors (no joint actuator); name them with --motors")
    if options.model is not None:
        load_model(options.model)
    if options.perturb_engine is not None:
        engine, link, factor = options.perturb_engine
        if engine not in engines_run:
            raise InputError(f"--perturb-engine: engine {engine!r} is not among the engines run "
                             f"({', '.join(engines_run)})")
        perturbed(description, link, factor)
    motion_kind = options.motion
    if motion_kind not in ("harmonic", "random"):
        if not Path(motion_kind).is_file():
            raise InputError(f"--motion: expected harmonic, random or a CSV file, got {motion_kind!r} (not a file)")
    mechanism = build_mechanism(description, home=options.home, idle=options.idle, engine=reference)
    if options.structure:
        print(format_structure(mechanism))
        for n in notes:
            print(f"note: {n}")
        return 0
    frequency = motions.DEFAULT_FREQUENCY if options.frequency is None else options.frequency
    samples = motions.DEFAULT_SAMPLES if options.samples is None else options.samples
    duration = motions.DEFAULT_DURATION if options.duration is None else options.duration
    csv = motions.read_csv(motion_kind, mechanism) if motion_kind not in ("harmonic", "random") else None
    # an option that would shape no motion is refused rather than ignored
    unused = {"harmonic": (), "random": ("duration",)}.get(motion_kind,
                                                           ("amplitude", "frequency", "duration", "samples"))
    given = next((f"--{o}" for o in unused if getattr(options, o) is not None), None)
    if given is not None:
        raise InputError(f"{given}: shapes the harmonic motion only" if motion_kind == "random" else
                         f"{given}: shapes the harmonic and random motions only; the CSV {motion_kind} is the motion")
    motions.check_memory(mechanism, samples if csv is None else len(csv.t), len(engines_run))

    def make(amplitude: float) -> motions.Motion:
        if motion_kind == "harmonic":
            return motions.harmonic(mechanism, amplitude=amplitude, frequency=frequency, duration=duration,
                                    samples=samples)
        return motions.random_states(mechanism, amplitude=amplitude, frequency=frequency, samples=samples)

    choice = None
    if csv is not None:
        motion = csv
    elif options.amplitude is None:  # the default: probed before the run, never refused if a smaller one runs
        motion, choice = motions.choose_amplitude(mechanism, tree_model(mechanism, reference), make)
        print(choice.line())
    else:  # what the user typed runs as typed, or is refused before any engine runs
        motion = make(options.amplitude)
        bound = SINGULAR_CONDITION if options.max_condition is None else options.max_condition
        why = motions.probe(mechanism, tree_model(mechanism, reference), motion, bound)
        if why is not None:
            raise InputError(f"--amplitude {options.amplitude:g}: {why}{motions.amplitude_hint(motion)}")
    motions.check_limits(mechanism, motion)
    start = time.perf_counter()
    result = run_check(mechanism, motion, engines=names,
                       tolerance=DEFAULT_TOLERANCE if options.gate is None else options.gate,
                       model=options.model, perturb=options.perturb_engine,
                       native_duration=NATIVE_DURATION if options.native_duration is None else options.native_duration,
                       max_condition=SINGULAR_CONDITION if options.max_condition is None else options.max_condition,
                       progress=progress)
    if choice is not None:
        result = result._replace(notes=result.notes + (choice.line(),))
    with output_directory(options.out, command="check") as folder:
        write_summary(result, folder / "summary.json")
        write_csvs(result, folder)
        if not options.no_reports:
            write_reports(result, folder)
    print(format_structure(mechanism))
    print(format_result(result))
    print(f"outputs in {options.out} ({time.perf_counter() - start:.1f} s)")
    return 0 if result.passed else 1


__all__ = ["CheckOptions", "RobotOptions", "run"]
