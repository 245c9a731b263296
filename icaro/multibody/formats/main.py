"""``icaro convert``: the same robot, closures included, in another format (:func:`.convert.convert`);
exit 0 written, 1 the written robot does not read back the same, bad input an error (exit 2)."""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path


@dataclasses.dataclass(frozen=True)
class ConvertOptions:
    """``icaro convert``'s options, as typed on the command line (``icaro convert --help``)."""

    robot: Path
    to: str
    out: Path
    closures: Path | None = None
    motors: list[str] | None = None
    gravity: tuple[float, float, float] = (0.0, 0.0, -9.81)


def run(options: ConvertOptions) -> int:
    """Run ``icaro convert`` with ``options``; the exit code."""
    from .convert import ConvertError, convert

    try:
        done = convert(options.robot, options.to, options.out, closures=options.closures, motors=options.motors,
                       gravity=options.gravity)
    except ConvertError as exc:
        print(f"icaro: convert failed: {exc}", file=sys.stderr)
        return 1
    for note in done.notes:
        print(f"note: {note}")
    c = done.comparison
    print(f"wrote {' and '.join(str(f) for f in done.files)} (read back: tree forces {c.forces:.1e}, closure "
          f"residuals {c.residuals:.1e} relative, {c.engine})")
    return 0


__all__ = ["ConvertOptions", "run"]
