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

from icaro._output import MARKER, remove_output  # noqa: E402
from icaro.validation.bench import JSON_SIGNATURE  # noqa: E402
from icaro.workspace.bench import JSON_SIGNATURE as WORKSPACE_BENCH_SIGNATURE  # noqa: E402

REPORTS = ROOT / "reports"
FOLDERS = ("latest", "gate", "control", "identify", "identify-mc")
"""Output folders of make validate, test, control, identify and identify-mc (each one run's)."""
PER_ROBOT = ("robots", "identify-robots", "simulate", "workspace")
"""Folders holding one output folder per robot (make robots, identify-robots, simulate, workspace),
directly or in a group of their own (robots/cad/<robot>, simulate/no-limits/<robot>, ...)."""
GROUP_DEPTH = 2
"""How deep a folder without icaro's marker is gone through for the output folders in it."""
FILES = {"bench.json": JSON_SIGNATURE, "robot_facts.json": '"written_by": "robots/check_robots.py"',
         "workspace-bench.json": WORKSPACE_BENCH_SIGNATURE}
"""Files, with the signature their writer puts at their top (icaro bench, robots/check_robots.py,
tools/workspace_bench.py)."""


def _outputs(folder: Path, depth: int, kept: list[str]) -> list[Path]:
    """The output folders in ``folder``: each sub-folder with icaro's marker, and those of a
    sub-folder without one (a group: robots/cad), ``depth`` levels down. A link is the user's (as
    :func:`remove_output` keeps one): named, not gone through."""
    out = []
    for sub in sorted(folder.iterdir()):
        if sub.is_symlink() or not sub.is_dir() or (sub / MARKER).exists() or depth == 0:
            out.append(sub)
        else:
            out += _outputs(sub, depth - 1, kept)
    return out


def _remove_empty_groups(folder: Path, depth: int, kept: list[str]) -> None:
    """The group folders under ``folder`` and ``folder`` itself, each once empty (deepest first)."""
    if depth > 0:
        for sub in sorted(folder.iterdir()):
            if sub.is_dir() and not sub.is_symlink() and not (sub / MARKER).exists():
                _remove_empty_groups(sub, depth - 1, kept)
    if not any(folder.iterdir()):
        try:
            folder.rmdir()
        except OSError as exc:
            kept.append(f"kept {folder.relative_to(ROOT)}: could not be removed ({exc.strerror or exc})")


def main() -> int:
    kept: list[str] = []
    targets: list[tuple[Path, str | None]] = [(REPORTS / f, None) for f in FOLDERS]
    targets += [(REPORTS / name, sig) for name, sig in FILES.items()]
    for group in PER_ROBOT:
        folder = REPORTS / group
        if folder.is_symlink():
            kept.append(f"kept {folder.relative_to(ROOT)}: is a symbolic link, which icaro does not make")
        elif folder.is_dir():
            targets += [(sub, None) for sub in _outputs(folder, GROUP_DEPTH, kept)]
    for path, signature in targets:
        why = remove_output(path, signature=signature)
        if why is not None:
            kept.append(f"kept {path.relative_to(ROOT)}: {why}")
    for group in PER_ROBOT:  # the per-robot folders and their groups, once empty
        folder = REPORTS / group
        if folder.is_dir() and not folder.is_symlink():
            _remove_empty_groups(folder, GROUP_DEPTH, kept)
    for line in kept:
        print(f"make clean: {line}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
