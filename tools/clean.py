"""``make clean``: the outputs the Makefile's targets write, removed only where icaro wrote them.

A folder goes only when icaro owns it whole (:func:`icaro._output.remove_output`: its marker and
nothing else), a file only when it opens with the signature of the command that wrote it; anything
else is kept and named. The virtual environment is removed by the Makefile itself, after this.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from icaro._output import remove_output  # noqa: E402
from icaro.validation.bench import JSON_SIGNATURE  # noqa: E402

REPORTS = ROOT / "reports"
FOLDERS = ("latest", "gate", "control", "identify", "identify-mc")
"""Output folders of make validate, test, control, identify and identify-mc (each one run's)."""
PER_ROBOT = ("robots", "identify-robots")
"""Folders holding one output folder per robot (make robots, make identify-robots)."""
FILES = {"bench.json": JSON_SIGNATURE, "robot_facts.json": '"written_by": "robots/check_robots.py"'}
"""Files, with the signature their writer puts at their top (icaro bench, robots/check_robots.py)."""


def main() -> int:
    kept = []
    targets: list[tuple[Path, str | None]] = [(REPORTS / f, None) for f in FOLDERS]
    targets += [(REPORTS / name, sig) for name, sig in FILES.items()]
    for group in PER_ROBOT:  # a link there is the user's (as remove_output keeps one): not gone through
        folder = REPORTS / group
        if folder.is_symlink():
            kept.append(f"kept {folder.relative_to(ROOT)}: is a symbolic link, which icaro does not make")
        elif folder.is_dir():
            targets += [(sub, None) for sub in sorted(folder.iterdir())]
    for path, signature in targets:
        why = remove_output(path, signature=signature)
        if why is not None:
            kept.append(f"kept {path.relative_to(ROOT)}: {why}")
    for group in PER_ROBOT:  # the per-robot folders themselves, once empty
        folder = REPORTS / group
        if folder.is_dir() and not folder.is_symlink() and not any(folder.iterdir()):
            try:
                folder.rmdir()
            except OSError as exc:
                kept.append(f"kept {folder.relative_to(ROOT)}: could not be removed ({exc.strerror or exc})")
    for line in kept:
        print(f"make clean: {line}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
