"""What icaro owns, decided by content: the marker file of a folder of outputs (:data:`MARKER`,
:func:`write_marker`, :func:`read_marker`), the SHA-256 of each file it records (:func:`sha256`),
why a folder is not icaro's (:func:`not_owned`: an entry it did not record, or whose content is
not the one recorded), the signatures of a swap's temporaries (:func:`signed_temporary`,
:func:`signed_old`) and the signature at the top of a single file (:func:`head`, :func:`signed`).

Nothing here writes outside a folder icaro is making, nor removes anything: removing is
:mod:`.removal`'s, on these answers.
"""

from __future__ import annotations

import hashlib
import json
import os
import stat
from pathlib import Path
from typing import Any

from .paths import describe

MARKER = ".icaro-output"
"""The marker file of a folder icaro wrote: JSON with the icaro version, the command, the files and
the sub-folders."""

SWAP_FILE = ".icaro-swap"
"""The signature file inside a folder ``.<out>.old-*`` that holds the previous outputs during a swap."""


def _version() -> str:
    from .. import __version__

    return __version__


READ_FLAGS = os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | getattr(os, "O_NOCTTY", 0)
"""How a file is opened to be judged (:func:`sha256`, :func:`head`): never through a symbolic link,
never blocking on a FIFO, never taking a terminal as the controlling one."""


def sha256(path: Path) -> str | None:
    """The SHA-256 of the regular file ``path`` (not followed if a link), or None when it is not a
    regular file or cannot be read (neither of which icaro wrote)."""
    try:
        fd = os.open(path, READ_FLAGS)
    except OSError:
        return None
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            return None
        h = hashlib.sha256()
        while chunk := os.read(fd, 1 << 20):
            h.update(chunk)
        return h.hexdigest()
    except OSError:
        return None
    finally:
        os.close(fd)


def read_marker(folder: Path, name: str = MARKER, *, written_by: str = "icaro") -> dict[str, Any] | None:
    """The JSON object of the marker file ``name`` in ``folder`` when it is a regular file (not a
    symbolic link) whose ``written_by`` is ``written_by``; None otherwise (absent, not a regular file,
    unreadable, not a JSON object, or another writer's). The one reader of icaro's markers: a folder
    of outputs' (:data:`MARKER`) and the codegen cache's (:data:`icaro.codegen.build.MARKER`)."""
    try:
        if not stat.S_ISREG(os.lstat(folder / name).st_mode):
            return None
        data = json.loads(Path(folder / name).read_text(encoding="utf-8"))
    except (OSError, ValueError, RecursionError):
        return None
    return data if isinstance(data, dict) and data.get("written_by") == written_by else None


def recorded_files(marker: dict[str, Any]) -> dict[str, str] | None:
    """The ``files`` a marker (:func:`read_marker`) records, file name -> SHA-256, or None when it
    records none in that form (a marker of an older icaro, a list of names without hashes, proves
    nothing: its files cannot be told from a user's)."""
    files = marker.get("files")
    if not isinstance(files, dict) or not all(isinstance(k, str) and isinstance(v, str) for k, v in files.items()):
        return None
    return files


def icaro_files(folder: Path) -> dict[str, str | None] | None:
    """What icaro recorded in ``folder``'s marker: relative file path -> SHA-256, and every
    sub-folder with a trailing "/" -> None; None when it has no valid marker (a marker of an older
    icaro, without hashes, is not valid: its files cannot be told from a user's)."""
    data = read_marker(folder)
    files = None if data is None else recorded_files(data)
    if data is None or files is None:
        return None
    folders = data.get("folders", [])
    if not isinstance(folders, list):
        return None
    return {**files, **{f"{d}/": None for d in folders if isinstance(d, str)}}


def _foreign_entry(folder: Path, known: dict[str, str | None]) -> str | None:
    """The first entry of ``folder`` (relative path, with why) that icaro did not record, or None:
    a file not in ``known`` or whose content is not the one recorded, anything that is not a
    regular file or a folder, a symbolic link, a folder that cannot be read, or a folder that is
    neither recorded nor on the way to a recorded file (an empty folder someone made is not
    icaro's either)."""
    pending = [Path(".")]
    while pending:
        rel_root = pending.pop()
        try:
            with os.scandir(folder / rel_root) as it:
                entries = sorted(it, key=lambda e: e.name)
        except OSError as exc:
            return f"{rel_root.as_posix()!r}, which cannot be read ({describe(exc)}), so icaro cannot tell it wrote"
        for entry in entries:
            rel = (rel_root / entry.name).as_posix()
            if rel == MARKER:
                continue
            if entry.is_dir(follow_symlinks=False):
                if not any(k.startswith(rel + "/") for k in known):
                    return f"{rel!r}, which icaro did not write"
                pending.append(rel_root / entry.name)
            elif rel not in known or known[rel] is None:
                return f"{rel!r}, which icaro did not write"
            elif sha256(Path(entry.path)) != known[rel]:
                return f"{rel!r}, which icaro did not write (its content is not the one icaro recorded)"
    return None


def not_owned(folder: Path) -> str | None:
    """Why ``folder`` (an existing folder) may not be replaced, or None: it is empty, or it has
    icaro's marker and nothing but the files it lists, with the content it records."""
    if folder.is_symlink():
        return "is a symbolic link"
    if not folder.is_dir():
        return "is not a folder"
    try:
        entries = os.listdir(folder)
    except OSError as exc:
        return f"cannot be read ({describe(exc)})"
    if not entries:
        return None
    known = icaro_files(folder)
    if known is None:
        return f"is not empty and was not written by icaro (no {MARKER} marker with the files' hashes)"
    foreign = _foreign_entry(folder, known)
    return None if foreign is None else f"holds {foreign}"


def write_marker(folder: str | os.PathLike[str], command: str, *, state: str = "complete") -> None:
    """Write the marker of ``folder``, as a run does at its end: every file with its SHA-256 and
    every sub-folder (``state`` "in progress" for a temporary folder that is still being written:
    no files yet). Written beside and renamed over, so a run killed meanwhile leaves the previous
    marker whole."""
    folder = Path(folder)
    files: dict[str, str] = {}
    folders: list[str] = []
    if state == "complete":
        for root, dirs, names in os.walk(folder):
            rel_root = Path(root).relative_to(folder)
            folders += [(rel_root / d).as_posix() for d in dirs if not (Path(root) / d).is_symlink()]
            for name in names:
                rel = (rel_root / name).as_posix()
                digest = sha256(Path(root) / name)
                if rel != MARKER and digest is not None:
                    files[rel] = digest
    data = {"written_by": "icaro", "version": _version(), "command": command, "state": state,
            "files": dict(sorted(files.items())), "folders": sorted(folders)}
    # Written beside and renamed over: a run killed meanwhile leaves the previous marker whole.
    partial = folder / f"{MARKER}.partial"
    partial.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
    os.replace(partial, folder / MARKER)


def signed_temporary(folder: Path) -> str | None:
    """The state ("in progress" or "complete") of the marker an icaro run writes into its temporary
    folder ``folder`` (``.<out>.tmp-*``) the moment it creates it, or None when there is none."""
    data = read_marker(folder)  # a regular file only: a link or a FIFO of that name is not icaro's
    state = None if data is None else data.get("state")
    return state if state in ("in progress", "complete") else None


def swap_signature(target: Path) -> str:
    """The text of the :data:`SWAP_FILE` that signs the ``.<out>.old-*`` folder of a swap of ``target``."""
    return json.dumps({"written_by": "icaro", "swap_of": target.name}) + "\n"


def signed_old(folder: Path, target: Path) -> bool:
    """Whether ``folder`` is signed as the ``.<out>.old-*`` folder of a swap of ``target``."""
    try:
        return (folder / SWAP_FILE).read_text(encoding="utf-8") == swap_signature(target)
    except (OSError, ValueError):
        return False


def head(path: str | os.PathLike[str]) -> str:
    """The first 4 KiB of the file at ``path`` as text, where a signature is looked for ("" when it is
    not a regular file; a symbolic link is not followed, and a FIFO or a terminal never blocks).

    Raises:
        OSError: it cannot be opened or read (ELOOP: it is a symbolic link).
    """
    fd = os.open(path, READ_FLAGS)
    try:
        return os.read(fd, 4096).decode("utf-8", errors="replace") if stat.S_ISREG(os.fstat(fd).st_mode) else ""
    finally:
        os.close(fd)


def signed(path: str | os.PathLike[str], signature: str) -> bool:
    """Whether ``path`` is a regular file (not a link) with ``signature`` in its first 4 KiB (:func:`head`)."""
    try:
        return signature in head(path)
    except OSError:
        return False
