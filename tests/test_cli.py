"""The command line's own manners: --version, a bare `icaro`, a description for every command,
terminal lines within 100 columns, ranges worded from the numbers."""

from __future__ import annotations

import pytest

import icaro
from icaro.errors import InputError
from icaro._numbers import span
from icaro._terminal import TERMINAL_WIDTH, fit_terminal
from icaro.cli import build_parser, main


def test_version(capsys):
    with pytest.raises(SystemExit) as exc:
        build_parser().parse_args(["--version"])
    assert exc.value.code == 0
    assert capsys.readouterr().out.strip() == f"icaro {icaro.__version__}"


def test_bare_icaro_prints_usage_and_every_command(capsys):
    assert main([]) == 2
    out = capsys.readouterr().out
    assert out.startswith("usage: icaro")
    for name in ("validate", "cases", "urdf", "bench", "identify", "control"):
        assert f"    {name} " in out, name


def test_every_command_has_a_description_and_a_one_line_help():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    helps = {a.dest: a.help for a in sub._choices_actions}
    for name, p in sub.choices.items():
        assert p.description, f"icaro {name} --help has no description"
        assert helps.get(name) and "\n" not in helps[name], name


def test_bench_help_lists_the_current_option_name_first(capsys):
    with pytest.raises(SystemExit):
        build_parser().parse_args(["bench", "--help"])
    out = capsys.readouterr().out
    assert out.index("--engine-samples") < out.index("--pinocchio-samples")


def _options_of_every_command():
    """(command line, its options' class, those options with only the required ones given)."""
    from pathlib import Path

    from icaro.bench import BenchOptions
    from icaro.check.main import CheckOptions
    from icaro.control.main import ControlOptions
    from icaro.identification.main import IdentifyOptions
    from icaro.multibody.formats.main import ConvertOptions
    from icaro.simulate.main import SimulateOptions
    from icaro.validation.main import ValidateOptions
    from icaro.workspace.main import WorkspaceOptions

    robot = Path("robot.urdf")
    return [(["validate"], ValidateOptions, ValidateOptions()), (["bench"], BenchOptions, BenchOptions()),
            (["identify"], IdentifyOptions, IdentifyOptions()), (["control"], ControlOptions, ControlOptions()),
            (["check", "robot.urdf"], CheckOptions, CheckOptions(robot)),
            (["simulate", "robot.urdf"], SimulateOptions, SimulateOptions(robot)),
            (["workspace", "robot.urdf"], WorkspaceOptions, WorkspaceOptions(robot)),
            (["convert", "robot.urdf", "--to", "mjcf", "out.xml"], ConvertOptions,
             ConvertOptions(robot, "mjcf", Path("out.xml")))]


def test_every_command_takes_typed_options_with_the_parsers_defaults():
    """Each handler turns the parsed arguments into its command's frozen options (issue 27): every
    option has a field of its name, and the fields' defaults are the parser's."""
    import dataclasses

    from icaro.cli import _options

    parser = build_parser()
    for argv, kind, expected in _options_of_every_command():
        args = parser.parse_args(argv)
        given = set(vars(args)) - {"command", "func"}
        assert given == {f.name for f in dataclasses.fields(kind)}, argv[0]
        assert _options(kind, args) == expected, argv[0]


def test_codegen_takes_typed_options_with_the_parsers_defaults():
    import dataclasses
    from pathlib import Path

    pytest.importorskip("casadi")  # icaro.codegen needs it
    from icaro.cli import _options
    from icaro.codegen.main import CodegenOptions

    args = build_parser().parse_args(["codegen", "--out", "c"])
    assert set(vars(args)) - {"command", "func"} == {f.name for f in dataclasses.fields(CodegenOptions)}
    assert _options(CodegenOptions, args) == CodegenOptions(Path("c"))


def test_fit_terminal_wraps_long_lines_only():
    long = "word " * 60
    text = fit_terminal(["short", long.strip()])
    lines = text.splitlines()
    assert lines[0] == "short" and len(lines) > 2
    assert max(map(len, lines)) <= TERMINAL_WIDTH and all(x.startswith("    ") for x in lines[2:])


def test_span_says_one_number_when_the_ends_print_alike():
    assert span(54.21, 54.24, unit="x") == "54.2x"
    assert span(1.34, 2.16) == "1.34 to 2.16"


# -- Ctrl-C and SIGTERM during start-up -------------------------------------------------------------


def test_the_command_line_starts_without_numpy_or_an_engine():
    """Until main() runs, a Ctrl-C is Python's traceback: importing the command line stays light
    (icaro's package and icaro.multibody import neither numpy nor an engine until they are used)."""
    import subprocess
    import sys

    code = ("import sys, icaro.cli\n"
            "heavy = {'numpy', 'scipy', 'pinocchio', 'mujoco', 'pydrake'} & set(sys.modules)\n"
            "assert not heavy, heavy\n")
    subprocess.run([sys.executable, "-c", code], check=True)


def _library_import_that_a_signal_breaks(signum: int, exc: type[BaseException]):
    """A command whose import of a library is hit by ``signum``; the library turns the exception
    into its own ImportError (numpy's C extensions, pydrake's modules do)."""
    import signal

    def command(args):
        try:
            signal.raise_signal(signum)  # to main()'s handler, as a Ctrl-C or a kill would
        except exc:
            raise ImportError('PyCapsule_Import could not import module "datetime"') from None
        raise AssertionError("the signal raised nothing")
    return command


@pytest.mark.parametrize("signame, code, word", [("SIGINT", 130, "interrupted"), ("SIGTERM", 143, "terminated")])
def test_a_signal_that_a_library_turns_into_an_import_error_is_the_interruption(monkeypatch, capsys, signame, code,
                                                                                 word):
    import signal

    from icaro import cli

    exc = KeyboardInterrupt if signame == "SIGINT" else cli.Terminated
    monkeypatch.setattr(cli, "cmd_cases", _library_import_that_a_signal_breaks(getattr(signal, signame), exc))
    before = signal.getsignal(signal.SIGINT)
    assert main(["cases"]) == code
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"icaro: {word}; ") and "\n" not in err and "Traceback" not in err, err
    assert signal.getsignal(signal.SIGINT) is before  # main() put the handlers back


def test_an_import_error_without_a_signal_is_not_taken_for_an_interruption(monkeypatch):
    from icaro import cli

    def broken(args):
        raise ImportError("a real bug")

    monkeypatch.setattr(cli, "cmd_cases", broken)
    with pytest.raises(ImportError, match="a real bug"):
        main(["cases"])


def _raising(exc: BaseException):
    def command(args):
        raise exc
    return command


@pytest.mark.parametrize("exc, code, line", [
    (KeyboardInterrupt(), 130, "icaro: interrupted; previous outputs are kept"),
    (None, 143, "icaro: terminated; previous outputs are kept"),  # icaro.cli.Terminated, SIGTERM's
    (InputError("--x: expected y"), 2, "icaro: error: --x: expected y"),
    (FileNotFoundError(2, "No such file or directory", "a/b"), 2, "icaro: error: a/b: No such file or directory"),
    (ModuleNotFoundError("no casadi", name="casadi"), 2,
     "icaro: error: this command needs the package 'casadi', which is not installed: pip install 'icaro[codegen]'"),
    (BrokenPipeError(), 0, ""),
])
def test_what_a_command_raises_is_one_line_and_an_exit_code(monkeypatch, capsys, exc, code, line):
    """The exit codes and lines of icaro.cli.main's module docstring, whatever the command."""
    from icaro import cli

    monkeypatch.setattr(cli, "cmd_cases", _raising(cli.Terminated() if exc is None else exc))
    assert main(["cases"]) == code
    assert capsys.readouterr().err.strip() == line


def test_a_signal_before_an_input_error_is_the_interruption(monkeypatch, capsys):
    """An IcaroError raised after a signal (a --model module whose import it hit) is the signal's."""
    import signal

    from icaro import cli

    def command(args):
        cli._SIGNALLED.append(signal.SIGTERM)
        raise InputError("--model: import failed")

    monkeypatch.setattr(cli, "cmd_cases", command)
    assert main(["cases"]) == 143
    assert capsys.readouterr().err.strip() == "icaro: terminated; previous outputs are kept"


def test_an_unknown_missing_package_is_a_bug_not_bad_input(monkeypatch):
    from icaro import cli

    monkeypatch.setattr(cli, "cmd_cases", _raising(ModuleNotFoundError("no thing", name="not_an_extra")))
    with pytest.raises(ModuleNotFoundError):
        main(["cases"])
