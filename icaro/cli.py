"""The ``icaro`` command line: ``icaro validate``, ``icaro cases``, ``icaro urdf``, ``icaro bench``.

Each sub-command lives in the module that owns its concept and registers itself here through a
``register(subparsers, name)`` function that adds the command ``name`` and sets ``func`` (returning
the exit code) on its parser. The
modules are imported only when their command runs, so ``icaro urdf`` does not pay for matplotlib.

Exit codes: 0 success; 1 a check failed (the validation gate); 2 bad input, with a one-line message
on stderr and no traceback.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from typing import Sequence

from .errors import IcaroError

# command name -> (module that registers it, one-line help)
_COMMANDS: dict[str, tuple[str, str]] = {
    "validate": ("icaro.validation.cli", "run the validation cases and write the reports"),
    "cases": ("icaro.validation.cli", "list the validation cases, one line each"),
    "urdf": ("icaro.pinocchio_model.urdf", "write the URDF of a parameter set"),
    "bench": ("icaro.bench", "time the paper's model against Pinocchio"),
}


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2, as for any bad input
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The argument parser; only ``command``'s module is imported (all of them when None)."""
    parser = _Parser(prog="icaro", description="Dynamic model of the I.Ca.Ro. parallel robot.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name, (module, help_) in _COMMANDS.items():
        if command is not None and name != command:
            sub.add_parser(name, help=help_, add_help=False)
        else:
            importlib.import_module(module).register(sub, name)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the process exit code."""
    args_list = list(sys.argv[1:] if argv is None else argv)
    command = next((a for a in args_list if a in _COMMANDS), None)
    try:
        parser = build_parser(command)
        args = parser.parse_args(args_list)
        return int(args.func(args) or 0)
    except IcaroError as exc:
        print(f"icaro: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("icaro: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
