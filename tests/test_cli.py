"""The command line's own manners: --version, a bare `icaro`, a description for every command,
terminal lines within 100 columns, ranges worded from the numbers."""

from __future__ import annotations

import pytest

import icaro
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
