"""Numbers for people: the one place a figure of a summary becomes text (the reports, the terminal,
the documents' blocks rendered by ``tools/readme.py``).

Significant digits come in the styles the documents and reports have printed all along, kept apart
because their strings differ at the edges (:func:`sig`):

- ``"document"`` (the documents' blocks): an exponent only below 1e-3 (``8.0e-14``), with its
  digits kept (``1.20e-05``); none for large figures (``1070``), nor for one that rounds up to
  ``10**digits`` (99.96 -> ``100``, where ``g`` prints ``1e+02``);
- ``"g"`` (the control report's µm): Python's ``g`` below ``10**digits`` (trailing zeros dropped,
  ``1.2e-05``; 999.7 -> ``1e+03``), no exponent from ``10**digits`` up (``1234``);
- ``"fixed"`` (the validation report and findings): one decimal from 10 up (99.96 -> ``100.0``),
  ``g`` from 1e-3 to 10, an exponent with ``digits - 1`` decimals below.

Zero, nan and ±inf print as ``g`` prints them (``0``, ``nan``, ``inf``, ``-inf``) in every style.

Beside it: :func:`fmt` (a format spec, and what a missing figure reads: the report modules' ``-``,
the control report's ``n/a``), :func:`micrometres`, :func:`minus` and :func:`signed` (the typeset
minus: the leading one, the documents', or every one, the identification report's),
:func:`percents`, :func:`share_percent`, :func:`value_range`, :func:`span`, :func:`slashed`,
:func:`fmt_bytes`. No numpy: the terminal imports this before any heavy work.
"""

from __future__ import annotations

import math
from typing import Iterable, Literal

Style = Literal["document", "g", "fixed"]


def sig(x: float, digits: int = 2, *, style: Style = "document") -> str:
    """``x`` to ``digits`` significant digits, in one of the styles of the module docstring."""
    x = float(x)
    a = abs(x)
    if a == 0 or not math.isfinite(x):
        return f"{x:g}"
    if style == "g":
        return f"{x:.{digits}g}" if a < 10**digits else f"{x:.0f}"
    if style == "fixed":
        if a >= 10:
            return f"{x:.1f}"
        return f"{x:.{digits}g}" if a >= 1e-3 else f"{x:.{max(digits - 1, 1)}e}"
    if a < 1e-3:
        return f"{x:.{digits - 1}e}"
    text = f"{x:.{digits}g}"
    return f"{x:.0f}" if "e" in text else text


def fmt(x: float | None, spec: str = ".3g", missing: str = "-") -> str:
    """``x`` in a format spec (``".2e"``, ``".3g"``), ``missing`` for None (a figure not measured)."""
    return missing if x is None else format(float(x), spec)


def micrometres(x: float | None) -> str:
    """A length in m written in µm, 3 significant digits (style ``"g"``); ``n/a`` for None."""
    return "n/a" if x is None else sig(1e6 * float(x), 3, style="g")


def minus(text: str, *, everywhere: bool = False) -> str:
    """A number's minus typeset (−): the leading one only (an exponent's left as it is), or with
    ``everywhere`` every one (the identification report's cells: ``−1.2e−05``)."""
    if everywhere:
        return text.replace("-", "−")
    return "−" + text[1:] if text.startswith("-") else text


def signed(x: float, spec: str = ".6g") -> str:
    """``x`` in ``spec`` with every minus typeset (:func:`minus` ``everywhere``)."""
    return minus(format(float(x), spec), everywhere=True)


def percents(xs: Iterable[float], digits: int = 2, *, style: Style = "document") -> str:
    """Fractions as per cent, ``a / b / c`` (one per axis)."""
    return " / ".join(sig(100 * float(x), digits, style=style) for x in xs)


def value_range(xs: Iterable[float], digits: int = 2, scale: float = 100.0) -> str:
    """The range of ``xs`` times ``scale`` (per cent by default), ``lo–hi``, or one figure when
    both ends print the same."""
    xs = list(xs)
    a, b = sig(min(xs) * scale, digits), sig(max(xs) * scale, digits)
    return a if a == b else f"{a}–{b}"


def span(lo: float, hi: float, fmt: str = "{:.3g}", unit: str = "") -> str:
    """A range in words: "54.2x" when both ends print the same, "1.3x to 2.2x" if not."""
    a, b = fmt.format(lo) + unit, fmt.format(hi) + unit
    return a if a == b else f"{a} to {b}"


def slashed(xs: Iterable[float], digits: int) -> str:
    """One figure per axis, ``a / b / c``, to ``digits`` significant digits with their trailing zeros
    kept (``1.000 / 0.2500``) and no bare point (``12.`` -> ``12``)."""
    return " / ".join(f"{x:#.{digits}g}".rstrip(".") for x in xs)


def share_percent(share: float) -> str:
    """``share`` (a fraction) in per cent, no decimals unless they are needed to keep a share below
    one from reading 100 or a share above zero from reading 0 (99.96 % is "99.96", not "100")."""
    for digits in range(7):
        text = f"{100 * share:.{digits}f}"
        if not ((text.strip("0.") == "1" and text.startswith("100") and share < 1)
                or (text.strip("0.") == "" and share > 0)):
            return text
    return f"{100 * share:.7g}"


def fmt_bytes(n: float) -> str:
    """``n`` bytes for people: 1.5 GiB, 320 MiB, 12 B."""
    for unit, size in (("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if n >= size:
            return f"{n / size:.3g} {unit}"
    return f"{n:.0f} B"


__all__ = ["fmt", "fmt_bytes", "micrometres", "minus", "percents", "share_percent", "sig", "signed", "slashed", "span",
           "value_range"]
