"""What the commands print: lines fitted to the terminal's width (their numbers: :mod:`icaro._numbers`).

No matplotlib or numpy here: the commands import it before any heavy work.
"""

from __future__ import annotations

import textwrap
from typing import Callable, Sequence

TERMINAL_WIDTH = 100
"""Columns the terminal output of every command fits in (the full tables are in the files)."""


def fit_terminal(lines: Sequence[str], width: int = TERMINAL_WIDTH) -> str:
    """``lines`` joined for the terminal, each longer than ``width`` wrapped with a hanging indent."""
    out: list[str] = []
    for line in lines:
        if len(line) <= width:
            out.append(line)
        else:
            out += textwrap.wrap(line, width, subsequent_indent="    ", break_on_hyphens=False)
    return "\n".join(out)


def tagged(tag: str, progress: Callable[[str], None] | None) -> Callable[[str], None]:
    """``progress`` with every line headed ``[tag]`` (a command's progress lines); a no-op without one."""
    return (lambda _line: None) if progress is None else (lambda line: progress(f"[{tag}] {line}"))
