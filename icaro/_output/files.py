"""A single output file (``icaro urdf --out``, ``icaro bench --json``): checked before any work
(:func:`check_output_file`), written to a temporary beside it and moved into place at the end
(:func:`write_output_file`). An existing file is replaced only when it carries icaro's signature
(the text icaro writes at its top, :func:`~.ownership.signed`), and the move itself cannot replace
a file that appeared meanwhile (a rename that never replaces, or an atomic exchange checked
afterwards: :func:`_put_file`).
"""

from __future__ import annotations

import os
import stat
import tempfile
from contextlib import suppress
from pathlib import Path

from .._files import make_ordinary
from ..errors import OutputError
from .ownership import head, signed
from .paths import check_parent, describe, make_parents, remove_created, resolve
from .renames import exchange, rename_no_replace


def check_output_file(path: str | os.PathLike[str], *, signature: str, flag: str, suffix: str | None = None) -> Path:
    """Check that ``path`` may be written as a file icaro owns; returns its resolved path.

    Raises:
        OutputError: the path is empty, is a folder, lacks ``suffix``, exists without ``signature``
            in its first 4 KiB (icaro did not write it), or its folder cannot be written.
    """
    shown = os.fspath(path)
    target = resolve(path, flag)
    if target.is_dir():
        raise OutputError(f"{flag} {shown}: is a folder; expected a file path")
    if suffix is not None and target.suffix != suffix:
        raise OutputError(f"{flag} {shown}: expected a file name ending in {suffix}")
    _refuse_special(path, target, flag, shown)
    if target.exists():
        try:
            top = head(target)
        except OSError as exc:
            raise OutputError(f"{flag} {shown}: exists and cannot be read ({describe(exc)})") from None
        if signature not in top:
            raise OutputError(f"{flag} {shown}: exists and was not written by icaro; pick a new path")
    check_parent(target, flag, shown)
    return target


def _refuse_special(path: str | os.PathLike[str], target: Path, flag: str, shown: str) -> None:
    """OutputError when ``path`` (followed through its links) or ``target`` exists and is not a
    regular file: a FIFO would block, a device or a terminal (``/dev/stdout``) is not a file to replace."""
    for p in (os.fspath(path), os.fspath(target)):
        try:
            mode = os.stat(p).st_mode
        except OSError:
            continue
        if not (stat.S_ISREG(mode) or stat.S_ISDIR(mode)):
            raise OutputError(f"{flag} {shown}: exists and is not a regular file (a FIFO, device, terminal or "
                              "socket); expected a file path")


def _put_file(tmp: str, target: Path, signature: str, flag: str, shown: str) -> None:
    """Move the written temporary ``tmp`` to ``target`` without ever replacing a file icaro did not write.

    No file there: renamed without replacing (:func:`rename_no_replace`: a file that appeared since
    the check makes it fail). A file there: the two exchanged in one atomic step (:func:`exchange`),
    and the one moved out checked for ``signature``; if it lacks it (it was put there during the
    run) the exchange is undone and the run refused. Where the system cannot exchange,
    ``os.replace`` after one more check.
    """
    try:
        rename_no_replace(tmp, target)
        return
    except FileExistsError:
        pass  # icaro's file, checked before the write, or one that appeared since: judged below
    appeared = f"{flag} {shown}: a file not written by icaro appeared there during the run"
    if exchange(Path(tmp), target):
        if signed(tmp, signature):
            os.unlink(tmp)  # the previous file icaro wrote
            return
        try:  # not icaro's: put back; the caller removes the temporary (it checks which file it is)
            exchange(Path(tmp), target)
        except OSError as exc:
            raise OutputError(f"{appeared}; it could not be put back ({describe(exc)}): it is at {tmp}") from None
        raise OutputError(f"{appeared}; it is kept; pick a new path")
    if not signed(target, signature):
        raise OutputError(f"{appeared}; it is kept; pick a new path")
    os.replace(tmp, target)


def write_output_file(path: str | os.PathLike[str], text: str, *, signature: str, flag: str) -> Path:
    """Write ``text`` (which must contain ``signature`` near its top) to ``path`` atomically, never
    replacing a file icaro did not write, not even one that appears while it writes (:func:`_put_file`).

    Raises:
        OutputError: as :func:`check_output_file`, or the write fails (the old file is kept), or a
            file without the signature appeared at ``path`` during the write (it is kept).
    """
    if signature not in text[:4096]:
        raise ValueError("the text to write must carry its signature near its top")
    target = check_output_file(path, signature=signature, flag=flag)
    shown = os.fspath(path)
    created = make_parents(target.parent, flag, shown)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    except OSError as exc:
        remove_created(created)
        raise OutputError(f"{flag} {shown}: cannot write in {target.parent} ({describe(exc)})") from None
    written = os.fstat(fd)  # the temporary, known by its inode: whatever else comes to its name is not removed
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        make_ordinary(tmp, 0o666)
        _put_file(tmp, target, signature, flag, shown)
    except BaseException as exc:  # the temporary first, so that the folders made for it are empty again
        with suppress(FileNotFoundError):
            if os.path.samestat(os.lstat(tmp), written):
                os.unlink(tmp)
        remove_created(created)
        if isinstance(exc, OSError):
            raise OutputError(f"{flag} {shown}: writing failed ({describe(exc)}); "
                              "the previous file, if any, is kept") from None
        raise
    return target