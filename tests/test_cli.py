"""The command line's own manners: --version, a bare `icaro`, a description for every command,
terminal lines within 100 columns, ranges worded from the numbers."""

from __future__ import annotations

import pytest

import icaro
from icaro._terminal import TERMINAL_WIDTH, fit_terminal, span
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
