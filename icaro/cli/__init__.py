"""The ``icaro`` command line: every parser is in this package (:mod:`.parsers`, with the argument types of
:mod:`.arguments`; no other module of icaro parses arguments), and how a run ends on a signal or an
error (:mod:`.process`). Each handler here turns the parsed arguments into its command's typed options and calls the command's module,
imported when it runs (``icaro check``: :func:`icaro.check.main.run`; ``icaro bench``:
:func:`icaro.bench.run`; ...).

    icaro validate [CASE ...]   run the validation cases and write the reports
    icaro cases                 list the validation cases, one line each
    icaro urdf                  write the URDF (and its closure sidecar) of a parameter set
    icaro bench                 time the paper's model against the multibody engines
    icaro identify              identify the inertial parameters from (simulated) measurements
    icaro control [CASE ...]    the control study: the paper's model in the controllers, the engine as the robot
    icaro check ROBOT.urdf      any closed-chain robot (URDF + closure sidecar) in every engine, agreement gated
    icaro codegen --out DIR     write the paper's model of a parameter set as a C99 library
    icaro convert ROBOT --to mjcf|urdf OUT   the same robot, closures included, in another format
    icaro simulate ROBOT.urdf   how a closed-chain robot moves under given forces, in every engine
    icaro workspace ROBOT.urdf  where a closed-chain robot assembles, its singular loci and motor forces, on Dask

``icaro --help`` and ``icaro urdf`` stay fast: matplotlib, pandas and the engines are imported by
the handlers that need them. Exit codes: 0 success; 1 a check failed (the validation gate); 2 bad
input, with a one-line message on stderr and no traceback; 130 interrupted (Ctrl-C), 143
terminated (SIGTERM). An interrupted or terminated run leaves its previous outputs intact.
"""

from __future__ import annotations

import sys

try:  # a Ctrl-C while the command line loads, before main() can catch it: one line, no traceback
    import argparse
    import dataclasses
    import signal
    from typing import Sequence, TypeVar

    from .parsers import build_parser
    from .process import _SIGNALLED, Terminated, _failed, _kept, _on_sigint, _on_sigterm, _stopped
except KeyboardInterrupt:  # nothing has run yet, so nothing has been written
    print("icaro: interrupted; previous outputs are kept", file=sys.stderr)
    raise SystemExit(130) from None

_T = TypeVar("_T")


def _options(kind: type[_T], args: argparse.Namespace) -> _T:
    """``kind``, a command's frozen dataclass of options, from the parsed ``args`` (its fields' names)."""
    return kind(**{f.name: getattr(args, f.name) for f in dataclasses.fields(kind)})  # type: ignore[arg-type]


def _progress(message: str) -> None:
    """A progress line on stderr, wrapped to the terminal's width (:func:`icaro._terminal.fit_terminal`)."""
    from .._terminal import fit_terminal

    print(fit_terminal([message]), file=sys.stderr, flush=True)


def cmd_validate(args: argparse.Namespace) -> int:
    from ..validation.main import ValidateOptions, validate

    return validate(_options(ValidateOptions, args), progress=_progress)


def cmd_cases(args: argparse.Namespace) -> int:
    from ..validation.main import list_cases

    return list_cases(args.cases_dir)


def cmd_urdf(args: argparse.Namespace) -> int:
    from ..icaro_robot.urdf_writer import write_urdf
    from ..params import load_params

    files = write_urdf(load_params(args.params), args.out)
    print(f"wrote {files.urdf} and {files.yaml}")
    return 0


def cmd_bench(args: argparse.Namespace) -> int:
    from ..bench import BenchOptions, run

    return run(_options(BenchOptions, args), progress=_progress)


def cmd_identify(args: argparse.Namespace) -> int:
    from ..identification.main import IdentifyOptions, run

    return run(_options(IdentifyOptions, args), progress=_progress)


def cmd_control(args: argparse.Namespace) -> int:
    from ..control.main import ControlOptions, run

    return run(_options(ControlOptions, args), progress=_progress)


def cmd_check(args: argparse.Namespace) -> int:
    from ..check.main import CheckOptions, run

    return run(_options(CheckOptions, args), progress=_progress)


def cmd_simulate(args: argparse.Namespace) -> int:
    from ..simulate.main import SimulateOptions, run

    return run(_options(SimulateOptions, args), progress=_progress)


def cmd_workspace(args: argparse.Namespace) -> int:
    from ..workspace.main import WorkspaceOptions, run

    return run(_options(WorkspaceOptions, args))


def cmd_codegen(args: argparse.Namespace) -> int:
    from ..codegen.main import CodegenOptions, run

    return run(_options(CodegenOptions, args))


def cmd_convert(args: argparse.Namespace) -> int:
    from ..multibody.formats.main import ConvertOptions, run

    return run(_options(ConvertOptions, args))


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the process exit code."""
    _SIGNALLED.clear()
    folder = sys.modules.get("icaro._output.folder")
    if folder is not None:  # a run earlier in this process (a test, a notebook) swapped its outputs: not this one
        folder.swapped = False
    previous = signal.signal(signal.SIGTERM, _on_sigterm)
    previous_hup = signal.signal(signal.SIGHUP, _on_sigterm)  # a closed terminal: as SIGTERM
    previous_int = signal.getsignal(signal.SIGINT)
    if previous_int is signal.default_int_handler:  # Python's own (not an ignored SIGINT): recorded too
        signal.signal(signal.SIGINT, _on_sigint)
    try:
        try:
            parser = build_parser()
            args = parser.parse_args(list(sys.argv[1:] if argv is None else argv))
        except SystemExit as exc:  # --help (0) or a usage error (2, already printed on one line)
            return exc.code if isinstance(exc.code, int) else 2
        if args.command is None:  # no command: the usage and the list of commands
            parser.print_help()
            return 2
        handler = globals()[f"cmd_{args.command}"]  # looked up now: a test may have replaced it
        return int(handler(args) or 0)
    except BrokenPipeError:
        return 0
    except (KeyboardInterrupt, Terminated) as exc:
        return _stopped(terminated=isinstance(exc, Terminated))
    except Exception as exc:
        code = _failed(exc)
        if code is None:
            raise
        return code
    finally:
        signal.signal(signal.SIGTERM, previous)
        signal.signal(signal.SIGHUP, previous_hup)
        if previous_int is signal.default_int_handler:
            signal.signal(signal.SIGINT, previous_int)


__all__ = ["Terminated", "build_parser", "main",
           "_SIGNALLED", "_kept", "_on_sigterm"]  # the last three for the tests that drive how a run ends
