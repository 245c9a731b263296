"""What the commands print: lines fitted to the terminal's width, ranges worded from a run's numbers.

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


def span(lo: float, hi: float, fmt: str = "{:.3g}", unit: str = "") -> str:
    """A range in words from a run's numbers: "54.2x" when both ends print the same, "1.3x to 2.2x" if not."""
    a, b = fmt.format(lo) + unit, fmt.format(hi) + unit
    return a if a == b else f"{a} to {b}"


def tagged(tag: str, progress: Callable[[str], None] | None) -> Callable[[str], None]:
    """``progress`` with every line headed ``[tag]`` (a command's progress lines); a no-op without one."""
    return (lambda _line: None) if progress is None else (lambda line: progress(f"[{tag}] {line}"))
