"""The ``icaro`` command line: every parser is here; each handler imports what it needs when it runs.

    icaro validate [CASE ...]   run the validation cases and write the reports
    icaro cases                 list the validation cases, one line each
    icaro urdf                  write the URDF (and its closure sidecar) of a parameter set
    icaro bench                 time the paper's model against the multibody engines
    icaro identify              identify the inertial parameters from (simulated) measurements
    icaro control [CASE ...]    the control study: the paper's model in the controllers, the engine as the robot

``icaro --help`` and ``icaro urdf`` stay fast: matplotlib, pandas and the engines are imported by
the handlers that need them. Exit codes: 0 success; 1 a check failed (the validation gate); 2 bad
input, with a one-line message on stderr and no traceback; 130 interrupted (Ctrl-C), 143
terminated (SIGTERM). An interrupted or terminated run leaves its previous outputs intact.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import signal
import sys
import time
from pathlib import Path
from typing import Callable, Sequence

from .errors import IcaroError

DEFAULT_OUT = Path("reports/latest")
DEFAULT_IDENTIFY_OUT = Path("reports/identify")
DEFAULT_CONTROL_OUT = Path("reports/control")


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2, as for any bad input
        self.exit(2, f"{self.prog}: error: {message}\n")


# -- argument types ---------------------------------------------------------------------------


def _fraction(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (math.isfinite(value) and 0 < value < 1):
        raise argparse.ArgumentTypeError(f"expected a fraction in (0, 1) such as 0.01 for 1 %, got {text!r}")
    return value


def _int_at_least(low: int) -> Callable[[str], int]:
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if value < low:
            raise argparse.ArgumentTypeError(f"expected an integer >= {low}, got {value}")
        return value

    parse.__name__ = f"integer >= {low}"
    return parse


_MAX_NUMBER = 1e9
"""The largest number an option takes (SI units; icaro._arrays.MAX_MAGNITUDE, not imported here so
that ``icaro --help`` stays numpy-free)."""


def _number(low: float, *, strict: bool) -> Callable[[str], float]:
    """A finite float > low (``strict``) or >= low."""
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        if not math.isfinite(value) or (value <= low if strict else value < low):
            raise argparse.ArgumentTypeError(f"expected a finite number {'>' if strict else '>='} {low:g}, got {text!r}")
        if value > _MAX_NUMBER:  # every gain, rate and count derived from it then stays finite
            raise argparse.ArgumentTypeError(f"expected a number of at most {_MAX_NUMBER:g}, got {text!r}")
        return value

    parse.__name__ = f"number {'>' if strict else '>='} {low:g}"
    return parse


def _names(text: str) -> list[str]:
    names = [n.strip() for n in text.split(",") if n.strip()]
    if not names:
        raise argparse.ArgumentTypeError(f"expected comma-separated names, got {text!r}")
    return names


def _step_check(text: str) -> str | list[str]:
    return text if text in ("all", "none") else _names(text)


_NAME_MAX, _PATH_MAX = 255, 4096
"""Bytes in one file name and in a whole path (Linux's limits): a longer path is refused here, not
by the first ``stat`` that meets it."""


def _path(text: str) -> Path:
    if text.strip() == "":
        raise argparse.ArgumentTypeError("expected a path, got an empty string")
    if "\0" in text:
        raise argparse.ArgumentTypeError("expected a path, got a string with a NUL character")
    raw = os.fsencode(text)
    longest = max(len(part) for part in raw.split(b"/"))
    if longest > _NAME_MAX or len(raw) >= _PATH_MAX:
        raise argparse.ArgumentTypeError(f"expected a path of names of at most {_NAME_MAX} bytes, "
                                         f"{_PATH_MAX - 1} in all; got {len(raw)} bytes, a name of {longest}")
    return Path(text)


def _cases_dir_help() -> str:
    from .validation.cases import default_cases_dir

    try:
        return f"folder of case files (default: {default_cases_dir()})"
    except IcaroError:
        return "folder of case files (default: the bundled cases)"


# -- parsers ----------------------------------------------------------------------------------


def _add_validate(sub: argparse._SubParsersAction) -> None:
    from .validation.results import DEFAULT_GATE
    from .validation.trajectories import MIN_SAMPLES

    p = sub.add_parser("validate", help="run the validation cases and write the reports",
                       description="Run the validation cases (every bundled case by default): the paper's model "
                                   "and the multibody engines on the same motions, compared by eq. 48, and each "
                                   "model's forces driving the other's forward dynamics. One progress line per case "
                                   "on stderr, the summary table on stdout. Exit 0 when every gated case is under "
                                   "the gate (and Pinocchio's forward dynamics follows the paper model's), 1 when "
                                   "one is not, 2 on bad input.")
    p.add_argument("cases", nargs="*", metavar="CASE", help="case names (default: every case)")
    p.add_argument("--params", type=_path, default=None, metavar="FILE",
                   help="parameter file of both models (default: the bundled reference set)")
    p.add_argument("--multibody-params", type=_path, default=None, metavar="FILE",
                   help="parameter file of the multibody model only (default: --params)")
    p.add_argument("--out", type=_path, default=DEFAULT_OUT, metavar="DIR",
                   help=f"output folder, new, empty or written by icaro before (default: {DEFAULT_OUT})")
    p.add_argument("--gate", type=_fraction, default=DEFAULT_GATE,
                   help=f"bound on max eq. 48 error (default {DEFAULT_GATE:g} = {100 * DEFAULT_GATE:g} %%)")
    p.add_argument("--cases-dir", type=_path, default=None, metavar="DIR", help=_cases_dir_help())
    p.add_argument("--samples", type=_int_at_least(MIN_SAMPLES), default=None, metavar="N",
                   help="resample every case at N instants (faster; default: each case's dt)")
    p.add_argument("--no-reports", action="store_true", help="write CSV and summary.json only")
    p.add_argument("--engines", default=None, metavar="LIST",
                   help="comma-separated multibody engines to compare, of pinocchio, mujoco, drake (default: every "
                        "installed one); pinocchio, the reference of the gate, always runs")
    p.add_argument("--no-forward", action="store_true",
                   help="skip the forward-dynamics cross-validation (and its gate on the exact pair)")
    p.set_defaults(func=cmd_validate)


def _add_cases(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("cases", help="list the validation cases, one line each")
    p.add_argument("--cases-dir", type=_path, default=None, metavar="DIR", help=_cases_dir_help())
    p.set_defaults(func=cmd_cases)


def _add_urdf(sub: argparse._SubParsersAction) -> None:
    from .multibody.urdf import DEFAULT_URDF

    p = sub.add_parser("urdf", help="write the URDF (and its .yaml sidecar of loop closures) of a parameter set",
                       description="Write the URDF of I.Ca.Ro.'s spanning tree and, beside it with the same stem, "
                                   "the .yaml sidecar listing the loop closures and the actuated joints. An existing "
                                   "file is replaced only if icaro wrote it.")
    p.add_argument("--params", type=_path, default=None, metavar="FILE",
                   help="parameter set (TOML); default: the bundled reference set")
    p.add_argument("--out", type=_path, default=DEFAULT_URDF, metavar="FILE.urdf",
                   help=f"URDF to write (default: {DEFAULT_URDF}); the sidecar goes to the same stem .yaml")
    p.set_defaults(func=cmd_urdf)


def _add_bench(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("bench", help="time the paper's model against the multibody engines",
                       description="Time the paper's model (batch and single sample) against each multibody "
                                   "engine's constrained inverse dynamics on the harmonic trajectory, in one run.")
    p.add_argument("--samples", type=_int_at_least(2), default=100_000, metavar="N", help="batch size (default 100000)")
    p.add_argument("--pinocchio-samples", "--engine-samples", type=_int_at_least(2), default=500, metavar="N",
                   dest="pinocchio_samples", help="samples of the harmonic case given to each engine (default 500)")
    p.add_argument("--engines", default=None, metavar="LIST",
                   help="comma-separated engines to time, of pinocchio, mujoco, drake (default: every installed one; "
                        "pinocchio, the reference, always runs)")
    p.add_argument("--repeats", type=_int_at_least(2), default=7, metavar="N",
                   help="repetitions of each measurement (default 7)")
    p.add_argument("--big-samples", type=_int_at_least(2), default=1_000_000, metavar="N",
                   help="size of the large batch timed for seconds_1e6 and peak_mib_1e6 (default 1000000)")
    p.add_argument("--params", type=_path, default=None, metavar="FILE",
                   help="parameter file (default: the reference set)")
    p.add_argument("--json", type=_path, default=None, metavar="FILE",
                   help="write the figures to this JSON file (replaced only if icaro bench wrote it)")
    p.add_argument("--no-validate", action="store_true", help="skip timing `icaro validate`")
    p.set_defaults(func=cmd_bench)


def _add_identify(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("identify", help="identify the inertial parameters from (simulated) measurements",
                       description="Identify the base inertial parameters of the paper's model from the motor forces "
                                   "the Pinocchio engine gives on a 'true' parameter set along an optimised exciting "
                                   "motion (noisy forces and positions, derivatives estimated by filtering), then "
                                   "cross-check on the circle cases. Writes summary.json, base_parameters.csv, "
                                   "figures, report.html and report.pdf.")
    p.add_argument("--plant-params", type=_path, default=None, metavar="FILE",
                   help="the robot stand-in's true parameter set (default: the reference set changed like a "
                        "real robot: heavier crosses, a 2 kg payload, a few per cent on the links)")
    p.add_argument("--model-params", type=_path, default=None, metavar="FILE",
                   help="what the identification believes (geometry, gravity, limits; its bodies give the "
                        "'before' model); default: the bundled reference set")
    p.add_argument("--out", type=_path, default=DEFAULT_IDENTIFY_OUT, metavar="DIR",
                   help=f"output folder, new, empty or written by icaro before (default: {DEFAULT_IDENTIFY_OUT})")
    p.add_argument("--periods", type=_int_at_least(1), default=3, metavar="N",
                   help="periods of the exciting motion recorded (default 3, 18 s at 1 kHz)")
    p.add_argument("--seed", type=_int_at_least(0), default=0, metavar="N", help="random seed (default 0)")
    p.add_argument("--no-reports", action="store_true", help="write summary.json and the CSV only")
    p.set_defaults(func=cmd_identify)


def _add_control(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("control", help="the control study: the paper's model in the controllers, the engine as the robot",
                       description="Closed-loop simulations: controllers built on the paper's model (PD, PD + gravity, "
                                   "PD + feedforward, computed torque in its three variants) drive the Pinocchio "
                                   "model, standing in for the robot, along the validation motions, at a fixed "
                                   "rate with a zero-order hold and the motors' force limit. One progress line per "
                                   "run on stderr; the RMS table and the paper's claims on stdout. Exit 0 when the "
                                   "study ran (a run that leaves the workspace is reported, not an error), 2 on "
                                   "bad input.")
    p.add_argument("cases", nargs="*", metavar="CASE", help="case names (default: every case)")
    p.add_argument("--controllers", type=_names, default=None, metavar="NAME[,NAME...]",
                   help="comma-separated controllers (default: all of pd, pd_gravity, feedforward, "
                        "computed_torque_full, computed_torque_no_coriolis, computed_torque_diagonal_mass)")
    p.add_argument("--plant-params", type=_path, default=None, metavar="FILE",
                   help="parameter file of the robot stand-in (default: the reference set, crosses included)")
    p.add_argument("--model-params", type=_path, default=None, metavar="FILE",
                   help="parameter file the controllers believe (default: the reference set without the U-joint "
                        "crosses, the paper's model as the paper has it)")
    p.add_argument("--rate", type=_number(0, strict=True), default=1000.0, metavar="HZ",
                   help="controller rate (default 1000)")
    p.add_argument("--out", type=_path, default=DEFAULT_CONTROL_OUT, metavar="DIR",
                   help=f"output folder, new, empty or written by icaro before (default: {DEFAULT_CONTROL_OUT})")
    p.add_argument("--jobs", type=_int_at_least(1), default=2, metavar="N",
                   help="worker processes for the independent runs (default 2)")
    p.add_argument("--cases-dir", type=_path, default=None, metavar="DIR", help=_cases_dir_help())
    p.add_argument("--natural-frequency", type=_number(0, strict=True), default=10.0, metavar="HZ",
                   help="closed-loop natural frequency f_n = omega_n / 2 pi of every controller (default 10)")
    p.add_argument("--damping", type=_number(0, strict=True), default=1.0, metavar="ZETA",
                   help="closed-loop damping of every controller (default 1, critical)")
    p.add_argument("--encoder-resolution", type=_number(0, strict=False), default=0.0, metavar="M",
                   help="quantisation of the measured slider positions, m per count (default 0: exact)")
    p.add_argument("--position-noise", type=_number(0, strict=False), default=0.0, metavar="M",
                   help="standard deviation of the position noise, m (default 0)")
    p.add_argument("--velocity-noise", type=_number(0, strict=False), default=0.0, metavar="M_PER_S",
                   help="standard deviation of the velocity noise, m/s (default 0)")
    p.add_argument("--seed", type=_int_at_least(0), default=0, metavar="N", help="seed of the noise (default 0)")
    p.add_argument("--duration-cap", type=_number(0, strict=True), default=None, metavar="S",
                   help="stop every case at this time, s (default: the whole motion)")
    p.add_argument("--step-check", type=_step_check, default=None, metavar="NAME[,NAME...]|all|none",
                   help="controllers whose runs are repeated at half the plant step, on every case, to show "
                        "the step is fine enough (default: pd,computed_torque_full, the largest and the "
                        "smallest errors; all: every run, about 1.5 times the work)")
    p.add_argument("--plant-engine", choices=("pinocchio", "mujoco", "drake"), default="pinocchio",
                   help="engine of the robot stand-in (default pinocchio: its own constrained forward dynamics; "
                        "mujoco, drake: the engine's tree through icaro's closed-chain algebra)")
    p.add_argument("--no-reports", action="store_true", help="write CSV and summary.json only")
    p.set_defaults(func=cmd_control)


def build_parser() -> argparse.ArgumentParser:
    """The parser of every command."""
    parser = _Parser(prog="icaro", description="Dynamic model of the I.Ca.Ro. parallel robot.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for add in (_add_validate, _add_cases, _add_urdf, _add_bench, _add_identify, _add_control):
        add(sub)
    return parser


# -- handlers ---------------------------------------------------------------------------------


def _progress(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def cmd_validate(args: argparse.Namespace) -> int:
    from ._output import check_output_directory
    from .params import load_params
    from .validation.cases import load_cases

    # Every input is checked before any computation, so bad input fails fast with exit 2.
    from .validation.engines import parse_engine_list, resolve_engines

    check_output_directory(args.out)
    engines = resolve_engines(None if args.engines is None else parse_engine_list(args.engines))
    params = load_params(args.params)
    multibody_params = load_params(args.multibody_params) if args.multibody_params is not None else None
    cases = load_cases(args.cases, cases_dir=args.cases_dir)

    from .validation.report import format_table
    from .validation.run import run_validation

    start = time.perf_counter()
    summary = run_validation(cases, params, multibody_params, out=args.out, gate=args.gate, samples=args.samples,
                             figures=not args.no_reports, progress=_progress, engines=engines,
                             forward=not args.no_forward)
    print(format_table(summary))
    print(f"outputs in {args.out} ({time.perf_counter() - start:.1f} s)")
    return 0 if summary["passed"] else 1


def cmd_cases(args: argparse.Namespace) -> int:
    from .validation.cases import load_cases

    cases = load_cases(None, cases_dir=args.cases_dir)
    width = max(len(c.name) for c in cases)
    kw = max(len(c.kind) for c in cases)
    for c in cases:
        print(f"{c.name:<{width}}  {c.kind:<{kw}}  {'gated  ' if c.gated else 'ungated'}  {c.title}")
    return 0


def cmd_urdf(args: argparse.Namespace) -> int:
    from .multibody.urdf import write_urdf
    from .params import load_params

    params = load_params(args.params)
    files = write_urdf(params, args.out)
    print(f"wrote {files.urdf} and {files.yaml}")
    return 0


def cmd_bench(args: argparse.Namespace) -> int:
    from ._files import to_json
    from ._output import check_output_file, write_output_file
    from .params import load_params
    from .validation import bench
    from .validation.engines import parse_engine_list, resolve_engines

    if args.json is not None:
        check_output_file(args.json, signature=bench.JSON_SIGNATURE, flag="--json")
    engines = resolve_engines(None if args.engines is None else parse_engine_list(args.engines))
    params = load_params(args.params)
    result = bench.run(params, samples=args.samples, repeats=args.repeats, pinocchio_samples=args.pinocchio_samples,
                       big_samples=args.big_samples, validate=not args.no_validate, engines=engines,
                       progress=lambda s: _progress(f"[bench] {s}"))
    from .control.bench import format_rows, loop_costs

    _progress("[bench] control loop: every controller's call, one plant period")
    result["control"] = loop_costs(params.without("cross"), params, repeats=max(2, args.repeats // 2))
    print(bench.format_table(result))
    print("\n".join(format_rows(result["control"])))
    if args.json is not None:
        write_output_file(args.json, to_json({"written_by": "icaro bench", **result}),
                          signature=bench.JSON_SIGNATURE, flag="--json")
    return 0


def cmd_identify(args: argparse.Namespace) -> int:
    from ._output import check_output_directory, output_directory
    from .params import load_params

    check_output_directory(args.out)
    model_params = load_params(args.model_params)

    from .identification.experiment import plant_params
    from .identification.study import format_table, run_study, write_study

    plant = load_params(args.plant_params) if args.plant_params is not None else plant_params(model_params)
    start = time.perf_counter()
    # The lock is held for the whole study: a second run into the same --out is refused at once.
    with output_directory(args.out, command="identify") as tmp:
        summary, arrays = run_study(model_params, plant, periods=args.periods, seed=args.seed,
                                    progress=lambda s: _progress(f"[identify] {s}"))
        write_study(tmp, summary, arrays, model_params, reports=not args.no_reports)
    print(format_table(summary))
    print(f"outputs in {args.out} ({time.perf_counter() - start:.1f} s)")
    return 0


def cmd_control(args: argparse.Namespace) -> int:
    from ._output import check_output_directory, output_directory
    from .control.controllers import CONTROLLERS, Gains, check_names
    from .control.plant import Sensor
    from .control.study import DEFAULT_STEP_CHECK, StudyConfig
    from .params import load_params
    from .validation.cases import load_cases

    # Every input is checked before any simulation, so bad input fails fast with exit 2.
    start = time.perf_counter()
    check_output_directory(args.out)
    plant_params = load_params(args.plant_params)
    if args.model_params is not None:
        model_params = load_params(args.model_params)
    else:  # the paper's model as the paper has it: the U-joint crosses neglected
        reference_set = load_params()
        model_params = dataclasses.replace(reference_set.without("cross"),
                                           source=f"{reference_set.source} without the U-joint crosses")
    cases = load_cases(args.cases, cases_dir=args.cases_dir)
    controllers = check_names(args.controllers or list(CONTROLLERS))
    if args.step_check is None:
        step_check: str | tuple[str, ...] = DEFAULT_STEP_CHECK
    elif args.step_check in ("all", "none"):
        step_check = "all" if args.step_check == "all" else ()
    else:
        step_check = check_names(args.step_check)
    config = StudyConfig(rate_hz=args.rate, gains=Gains(omega_n=2 * math.pi * args.natural_frequency, zeta=args.damping),
                         sensor=Sensor(position_resolution_m=args.encoder_resolution,
                                       position_noise_m=args.position_noise,
                                       velocity_noise_m_s=args.velocity_noise, seed=args.seed),
                         duration_cap_s=args.duration_cap, step_check=step_check, plant_engine=args.plant_engine)

    from .control.report import format_table
    from .control.study import run_study, write_outputs

    with output_directory(args.out, command="control") as tmp:
        summary, outputs, _ = run_study(cases, controllers, plant_params, model_params, config, jobs=args.jobs,
                                        csv_folder=tmp, progress=_progress)
        write_outputs(tmp, summary, outputs, reports=not args.no_reports, progress=_progress, started=start)
    print(format_table(summary))
    t = summary["timing_s"]
    print(f"outputs in {args.out} (simulations {t['simulations']:.1f} s on {args.jobs} process(es), "
          f"total {t['total']:.1f} s)")
    return 0


# -- entry point ------------------------------------------------------------------------------


# A package the numpy-only install lacks -> the extra that brings it.
_EXTRAS = {"pinocchio": "validation", "pandas": "validation", "matplotlib": "validation", "yaml": "validation",
           "scipy": "validation", "mujoco": "mujoco", "pydrake": "drake"}


class Terminated(BaseException):
    """Raised in the main thread on SIGTERM, so that every ``finally`` (temporary outputs) runs."""


def _on_sigterm(signum: int, frame: object) -> None:
    raise Terminated()


def _kept() -> str:
    """What an interrupted run left at its output: the signal lands before or after the swap
    (:mod:`icaro._output` holds it back during the swap), never inside it."""
    output = sys.modules.get("icaro._output")
    if output is not None and getattr(output, "swapped", False):
        return "the new outputs were already in place"
    return "previous outputs are kept"


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the process exit code."""
    previous = signal.signal(signal.SIGTERM, _on_sigterm)
    previous_hup = signal.signal(signal.SIGHUP, _on_sigterm)  # a closed terminal: as SIGTERM
    try:
        try:
            args = build_parser().parse_args(list(sys.argv[1:] if argv is None else argv))
        except SystemExit as exc:  # --help (0) or a usage error (2, already printed on one line)
            return exc.code if isinstance(exc.code, int) else 2
        return int(args.func(args) or 0)
    except IcaroError as exc:
        print(f"icaro: error: {exc}", file=sys.stderr)
        return 2
    except ModuleNotFoundError as exc:
        extra = _EXTRAS.get((exc.name or "").split(".")[0])
        if extra is None:
            raise
        print(f"icaro: error: this command needs the package {exc.name!r}, which is not installed: "
              f"pip install 'icaro[{extra}]'", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"icaro: interrupted; {_kept()}", file=sys.stderr)
        return 130
    except Terminated:
        print(f"icaro: terminated; {_kept()}", file=sys.stderr)
        return 143
    except BrokenPipeError:
        return 0
    except OSError as exc:  # the file system refused a path of the user's: bad input, one line
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"icaro: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2
    finally:
        signal.signal(signal.SIGTERM, previous)
        signal.signal(signal.SIGHUP, previous_hup)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
