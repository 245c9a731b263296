"""Writing outputs without ever losing what a user owns.

Every command that writes goes through here:

- a folder of outputs (``icaro validate --out DIR`` and the studies) is built in a fresh temporary
  folder beside it and renamed into place at the end (:func:`output_directory`). An existing
  folder is replaced only when icaro made it: the folder carries a marker file, :data:`MARKER`,
  that lists every file and folder icaro wrote there, and a folder holding anything else is refused. An empty
  folder is fine. A failure, Ctrl-C or SIGTERM leaves the previous folder as it was and no
  temporary behind; two runs into the same folder at once: the second is refused.
- a single file (``icaro urdf --out``, ``icaro bench --json``) is written through a temporary
  file and ``os.replace`` (:func:`write_output_file`); an existing file is replaced only when it
  carries icaro's signature (the text icaro writes at its top).

Every refusal is an :class:`~icaro.errors.OutputError` naming the path, what is wrong and what to
do, raised before any work starts where it can be (:func:`check_output_directory`).
"""

from __future__ import annotations

import errno
import fcntl
import json
import os
import shutil
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

from ._files import make_ordinary
from .errors import OutputError

MARKER = ".icaro-output"
"""The marker file of a folder icaro wrote: JSON with the icaro version, the command, the files and
the sub-folders."""

_LOCK_SIGNATURE = b"icaro output lock\n"
"""The text of a lock file (:func:`_lock`): only a file holding it (or nothing yet) is ever removed."""


def _version() -> str:
    from . import __version__

    return __version__


def _describe(exc: OSError) -> str:
    return exc.strerror or str(exc)


def _resolve(out: str | os.PathLike[str], flag: str) -> Path:
    """``out`` as an absolute path with symlinks resolved (a link is written through, into its target)."""
    text = os.fspath(out)
    if text.strip() == "":
        raise OutputError(f"{flag}: expected a path, got an empty string")
    return Path(os.path.realpath(os.path.abspath(text)))


def _icaro_files(folder: Path) -> set[str] | None:
    """The files icaro recorded in ``folder``'s marker, and its sub-folders with a trailing "/",
    or None when it has no valid marker."""
    try:
        data = json.loads((folder / MARKER).read_text(encoding="utf-8"))
        files, folders = data["files"], data.get("folders", [])
        if data.get("written_by") != "icaro" or not isinstance(files, list) or not isinstance(folders, list):
            return None
        return {str(f) for f in files} | {f"{d}/" for d in folders}
    except (OSError, ValueError, KeyError, TypeError):
        return None


def _foreign_entry(folder: Path, known: set[str]) -> str | None:
    """The first entry of ``folder`` (relative path) that icaro did not record, or None: a file not
    in ``known``, a symbolic link to a folder, or a folder that is neither recorded nor on the way
    to a recorded file (an empty folder someone made is not icaro's either)."""
    for root, dirs, files in os.walk(folder):
        rel_root = Path(root).relative_to(folder)
        for name in sorted(files):
            rel = (rel_root / name).as_posix()
            if rel != MARKER and rel not in known:
                return rel
        for name in sorted(dirs):
            rel = (rel_root / name).as_posix()
            if (Path(root) / name).is_symlink() or not any(k.startswith(rel + "/") for k in known):
                return rel
    return None


def _not_owned(folder: Path) -> str | None:
    """Why ``folder`` (an existing folder) may not be replaced, or None: it is empty, or it has
    icaro's marker and nothing the marker does not list."""
    if folder.is_symlink():
        return "is a symbolic link"
    if not folder.is_dir():
        return "is not a folder"
    try:
        entries = os.listdir(folder)
    except OSError as exc:
        return f"cannot be read ({_describe(exc)})"
    if not entries:
        return None
    known = _icaro_files(folder)
    if known is None:
        return f"is not empty and was not written by icaro (no {MARKER} marker)"
    foreign = _foreign_entry(folder, known)
    return None if foreign is None else f"holds {foreign!r}, which icaro did not write"


def check_output_directory(out: str | os.PathLike[str], *, flag: str = "--out") -> Path:
    """Check that ``out`` may be written as a folder of outputs; returns its resolved path.

    Raises:
        OutputError: ``out`` is empty, is the current folder or one of its parents, is a file, is
            a folder that icaro did not make (not empty, no marker, or holding files the marker does
            not list), or its parent cannot be written.
    """
    target = _resolve(out, flag)
    shown = os.fspath(out)
    cwd = Path(os.path.realpath(os.getcwd()))
    if target == cwd or target in cwd.parents:
        raise OutputError(f"{flag} {shown}: is the current folder or contains it; pick a new or empty folder")
    if target.parent == target:
        raise OutputError(f"{flag} {shown}: is the root of the file system; pick a new or empty folder")
    if target.exists() and not target.is_dir():
        raise OutputError(f"{flag} {shown}: exists and is not a folder; pick a new or empty folder")
    if target.is_dir():
        why = _not_owned(target)
        if why is not None:
            raise OutputError(f"{flag} {shown}: {why}; move it away or pick a new or empty folder")
    _check_parent(target, flag, shown)
    return target


def _check_parent(target: Path, flag: str, shown: str) -> None:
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


def _make_parents(folder: Path, flag: str, shown: str) -> list[Path]:
    """Create the missing ancestors of ``folder``; returns those created (outermost first)."""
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
            _remove_created(created)
            raise OutputError(f"{flag} {shown}: cannot create {p} ({_describe(exc)})") from None
        created.append(p)
    return created


def _remove_created(created: list[Path]) -> None:
    for p in reversed(created):
        try:
            p.rmdir()  # only if still empty: never removes anything else
        except OSError:
            pass


@contextmanager
def _lock(target: Path, flag: str, shown: str) -> Iterator[None]:
    """An exclusive lock on ``target`` for this process (a lock file beside it, flock'ed).

    The kernel drops the lock when the process dies, so a killed run leaves no stale lock. The
    file holds :data:`_LOCK_SIGNATURE`; a file of that name that holds anything else, or a symbolic
    link there, is not icaro's: it is refused, never locked through or removed.
    """
    path = target.parent / f".{target.name}.icaro-lock"
    while True:
        try:
            try:
                fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW, 0o644)
                os.write(fd, _LOCK_SIGNATURE)
            except FileExistsError:
                fd = os.open(path, os.O_RDWR | os.O_NOFOLLOW)
        except FileNotFoundError:
            continue  # the run holding it finished and removed it between the two opens
        except OSError as exc:
            if exc.errno == errno.ELOOP:
                raise OutputError(f"{flag} {shown}: {path} is a symbolic link, not icaro's lock file; "
                                  "remove it or pick another folder") from None
            raise OutputError(f"{flag} {shown}: cannot write in {target.parent} ({_describe(exc)}); "
                              "pick another folder") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            os.close(fd)
            if exc.errno in (errno.EAGAIN, errno.EACCES):
                raise OutputError(f"{flag} {shown}: another icaro run is writing this folder; "
                                  "wait for it to finish or pick another folder") from None
            raise OutputError(f"{flag} {shown}: cannot lock {path} ({_describe(exc)})") from None
        # An empty file is a lock another run has just created and not yet signed.
        if os.pread(fd, len(_LOCK_SIGNATURE) + 1, 0) not in (b"", _LOCK_SIGNATURE):
            os.close(fd)
            raise OutputError(f"{flag} {shown}: {path} exists and is not icaro's lock file; "
                              "move it away or pick another folder")
        try:  # the file we locked must still be the one at the path (a finishing run unlinks it)
            same = os.fstat(fd).st_ino == os.stat(path, follow_symlinks=False).st_ino
        except FileNotFoundError:
            same = False
        if same:
            break
        os.close(fd)
    try:
        yield
    finally:
        try:  # only the file we locked: whatever else has come to the path meanwhile stays
            if os.stat(path, follow_symlinks=False).st_ino == os.fstat(fd).st_ino:
                os.unlink(path)
        except OSError:
            pass
        os.close(fd)


def _write_marker(folder: Path, command: str) -> None:
    entries = sorted(folder.rglob("*"))
    files = [p.relative_to(folder).as_posix() for p in entries if p.is_file()]
    folders = [p.relative_to(folder).as_posix() for p in entries if p.is_dir() and not p.is_symlink()]
    data = {"written_by": "icaro", "version": _version(), "command": command, "files": files, "folders": folders}
    (folder / MARKER).write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")


@contextmanager
def output_directory(out: str | os.PathLike[str], *, command: str, flag: str = "--out") -> Iterator[Path]:
    """A fresh temporary folder to write outputs into, renamed onto ``out`` when the block succeeds.

    ``out`` is checked first (:func:`check_output_directory`) and locked against a second run.
    When the block raises (an error, KeyboardInterrupt, the SIGTERM the command line turns into
    an exception), the temporary folder is removed and ``out`` is left as it was. On success the
    marker file is written, then the previous ``out`` (an icaro folder or an empty one) is
    moved aside, checked once more (a file another program put there meanwhile keeps it: it is
    moved back and the run refused) and removed.

    Args:
        out: the output folder (a symlink is written through, into its target).
        command: the command writing it, recorded in the marker ("validate", "control", ...).
        flag: the option that named ``out``, for messages.

    Raises:
        OutputError: as :func:`check_output_directory`, or the file system refuses the writes.
    """
    shown = os.fspath(out)
    target = check_output_directory(out, flag=flag)
    created = _make_parents(target.parent, flag, shown)
    try:
        with _lock(target, flag, shown):
            try:
                tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.tmp-", dir=target.parent))
            except OSError as exc:
                raise OutputError(f"{flag} {shown}: cannot write in {target.parent} ({_describe(exc)})") from None
            try:
                make_ordinary(tmp, 0o777)
                yield tmp
                _write_marker(tmp, command)
                check_output_directory(target, flag=flag)  # again: it may have changed meanwhile
                old = None
                if target.exists() or target.is_symlink():
                    old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old-", dir=target.parent))
                    os.rename(target, old / "previous")
                    # Once more, now that no other program can reach it by its name: what is about
                    # to be removed must still be icaro's alone.
                    why = _not_owned(old / "previous")
                    if why is not None:
                        os.rename(old / "previous", target)
                        os.rmdir(old)
                        raise OutputError(f"{flag} {shown}: {why} (changed during the run); "
                                          "it is kept; move it away or pick a new or empty folder")
                try:
                    os.rename(tmp, target)
                except BaseException:
                    if old is not None:
                        os.rename(old / "previous", target)
                    raise
                if old is not None:
                    shutil.rmtree(old, ignore_errors=True)
            except OSError as exc:
                raise OutputError(f"{flag} {shown}: writing failed ({_describe(exc)}); "
                                  "the previous contents, if any, are kept") from None
            finally:
                if tmp.exists():
                    shutil.rmtree(tmp, ignore_errors=True)
    except BaseException:
        _remove_created(created)
        raise


def check_output_file(path: str | os.PathLike[str], *, signature: str, flag: str, suffix: str | None = None) -> Path:
    """Check that ``path`` may be written as a file icaro owns; returns its resolved path.

    Raises:
        OutputError: the path is empty, is a folder, lacks ``suffix``, exists without ``signature``
            in its first 4 KiB (icaro did not write it), or its folder cannot be written.
    """
    shown = os.fspath(path)
    target = _resolve(path, flag)
    if target.is_dir():
        raise OutputError(f"{flag} {shown}: is a folder; expected a file path")
    if suffix is not None and target.suffix != suffix:
        raise OutputError(f"{flag} {shown}: expected a file name ending in {suffix}")
    if target.exists():
        try:
            with open(target, "rb") as f:
                head = f.read(4096).decode("utf-8", errors="replace")
        except OSError as exc:
            raise OutputError(f"{flag} {shown}: exists and cannot be read ({_describe(exc)})") from None
        if signature not in head:
            raise OutputError(f"{flag} {shown}: exists and was not written by icaro; pick a new path")
    _check_parent(target, flag, shown)
    return target


def write_output_file(path: str | os.PathLike[str], text: str, *, signature: str, flag: str) -> Path:
    """Write ``text`` (which must contain ``signature`` near its top) to ``path`` atomically.

    Raises:
        OutputError: as :func:`check_output_file`, or the write fails (the old file is kept).
    """
    if signature not in text[:4096]:
        raise ValueError("the text to write must carry its signature near its top")
    target = check_output_file(path, signature=signature, flag=flag)
    shown = os.fspath(path)
    created = _make_parents(target.parent, flag, shown)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    except OSError as exc:
        _remove_created(created)
        raise OutputError(f"{flag} {shown}: cannot write in {target.parent} ({_describe(exc)})") from None
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        make_ordinary(tmp, 0o666)
        os.replace(tmp, target)
    except OSError as exc:
        _remove_created(created)
        raise OutputError(f"{flag} {shown}: writing failed ({_describe(exc)}); the previous file, if any, is kept") from None
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return target
