"""The command line's argument types: each turns one option's text into its value, or refuses it with
one line saying what was expected (:class:`argparse.ArgumentTypeError`, which the parser
(:class:`_Parser`) prints as ``icaro COMMAND: error: ...`` with exit code 2)."""

from __future__ import annotations

import argparse
import math
import os
from pathlib import Path
from typing import Callable


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2, as for any bad input
        self.exit(2, f"{self.prog}: error: {message}\n")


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


def _float(text: str) -> float:
    """``text`` as a float, NaN when it is none (refused with the option's own message)."""
    try:
        return float(text)
    except ValueError:
        return math.nan


def _vector3(text: str) -> tuple[float, float, float]:
    try:
        values = tuple(float(x) for x in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected three comma-separated numbers GX,GY,GZ, got {text!r}") from None
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"expected three finite comma-separated numbers GX,GY,GZ, got {text!r}")
    return values  # type: ignore[return-value]


def _joint_values(text: str) -> dict[str, float]:
    out = {}
    for item in (x.strip() for x in text.split(",")):
        name, sep, value = item.rpartition("=")
        out[name] = _float(value)
        if not sep or not name or not math.isfinite(out[name]):
            raise argparse.ArgumentTypeError(f"expected JOINT=VALUE[,JOINT=VALUE...], got {item!r}")
    return out


def _perturbation(text: str) -> tuple[str, str, float]:
    engine, _, rest = text.partition(":")
    link, _, factor = rest.rpartition(":")
    value = _float(factor)
    if not engine or not link or not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"expected ENGINE:LINK:FACTOR with FACTOR > 0, got {text!r}")
    return engine, link, value


def _initial(text: str) -> dict[str, float] | str:
    """``--initial``: JOINT=VALUE[,...] (a mapping) or the name of a CSV file (kept as text)."""
    return _joint_values(text) if "=" in text else text


def _payload(text: str) -> tuple[str, float]:
    link, _, mass = text.rpartition(":")
    value = _float(mass)
    if not link or not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"expected LINK:MASS with MASS > 0 (kg), got {text!r}")
    return link, value
