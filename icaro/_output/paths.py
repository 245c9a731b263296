"""Where an output goes: its path resolved, the folder that will hold it checked, its missing parents
made (and removed again, if still empty, when the write fails).

Shared by the folders of outputs (:mod:`.folder`), the single files (:mod:`.files`) and the
workspace's work folder (:mod:`icaro.workspace.dataset`).
"""

from __future__ import annotations

import os
from pathlib import Path

from ..errors import OutputError


def describe(exc: OSError) -> str:
    """The system's words for ``exc`` (its ``strerror``), for a message."""
    return exc.strerror or str(exc)


def resolve(out: str | os.PathLike[str], flag: str) -> Path:
    """``out`` as an absolute path with symlinks resolved (a link is written through, into its target)."""
    text = os.fspath(out)
    if text.strip() == "":
        raise OutputError(f"{flag}: expected a path, got an empty string")
    return Path(os.path.realpath(os.path.abspath(text)))


def check_parent(target: Path, flag: str, shown: str) -> None:
    """OutputError unless the nearest existing ancestor of ``target`` is a folder we may write in."""
    parent = _existing_ancestor(target.parent)
    if not parent.is_dir():
        raise OutputError(f"{flag} {shown}: {parent} is a file, not a folder; pick another folder")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise OutputError(f"{flag} {shown}: cannot write in {parent} (permission denied); pick another folder")


def _existing_ancestor(path: Path) -> Path:
    while not path.exists():
        path = path.parent
    return path


def make_parents(folder: Path, flag: str, shown: str) -> list[Path]:
    """Create ``folder`` and its missing ancestors; returns those created (outermost first), for
    :func:`remove_created`.

    Raises:
        OutputError: one cannot be created (those already created are removed again); the message
            starts with ``flag shown``.
    """
    missing = []
    p = folder
    while not p.exists():
        missing.append(p)
        p = p.parent
    created = []
    for p in reversed(missing):
        try:
            p.mkdir()
        except FileExistsError:
            continue
        except OSError as exc:
            remove_created(created)
            raise OutputError(f"{flag} {shown}: cannot create {p} ({describe(exc)})") from None
        created.append(p)
    return created


def remove_created(created: list[Path]) -> None:
    """Remove the folders :func:`make_parents` created, innermost first, each only while it is still
    empty (never anything else)."""
    for p in reversed(created):
        try:
            p.rmdir()  # only if still empty: never removes anything else
        except OSError:
            pass
