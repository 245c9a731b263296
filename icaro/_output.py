"""Writing outputs without ever losing what a user owns.

Every command that writes goes through here:

- a folder of outputs (``icaro validate --out DIR`` and the studies) is built in a fresh temporary
  folder beside it and renamed into place at the end (:func:`output_directory`). An existing
  folder is replaced only when icaro made it: the folder carries a marker file, :data:`MARKER`,
  that lists every file and folder icaro wrote there, and a folder holding anything else is refused. An empty
  folder is fine. A failure, Ctrl-C or SIGTERM leaves the previous folder as it was and no
  temporary behind; two runs into the same folder at once: the second is refused.
- a single file (``icaro urdf --out``, ``icaro bench --json``) is written through a temporary
  file moved into place at the end (:func:`write_output_file`); an existing file is replaced only
  when it carries icaro's signature (the text icaro writes at its top), and the move itself cannot
  replace a file that appeared meanwhile (a rename that never replaces, or an atomic exchange
  checked afterwards).

Ownership is decided by content: the marker records the SHA-256 of every file icaro wrote, and a
file whose content does not match (or that is not a regular file, or a folder that cannot be read)
is not icaro's, whatever its name. The swap at the end of a run (the previous folder moved aside,
the new one renamed into place, the previous one removed) runs with SIGINT, SIGTERM and SIGHUP
held back, so those signals land before or after it, never inside; a run killed inside it
(SIGKILL, a power cut) leaves signed temporaries that the next run into the same folder finds
under the lock: it restores the previous folder or finishes the swap, removes the temporaries that
carry its signature, and says so in one line on stderr (:func:`recover`).

Every refusal is an :class:`~icaro.errors.OutputError` naming the path, what is wrong and what to
do, raised before any work starts where it can be (:func:`check_output_directory`).
"""

from __future__ import annotations

import errno
import fcntl
import hashlib
import json
import os
import signal
import stat
import sys
import tempfile
import threading
from contextlib import contextmanager, suppress
from pathlib import Path
from typing import Callable, Iterator

from ._files import make_ordinary
from .errors import OutputError

MARKER = ".icaro-output"
"""The marker file of a folder icaro wrote: JSON with the icaro version, the command, the files and
the sub-folders."""

_SWAP_FILE = ".icaro-swap"
"""The signature file inside a folder ``.<out>.old-*`` that holds the previous outputs during a swap."""

_HELD_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
"""The signals held back during the swap (delivered right after it)."""

_after_step: Callable[[str], None] | None = None
"""Fault injection for the tests: called with the name of each step of the swap once it is done
(:data:`SWAP_STEPS`)."""

SWAP_STEPS = ("temporary-created", "marker-written", "old-created", "exchanged", "previous-moved", "new-moved",
              "previous-checked", "old-removed")
"""The steps of :func:`output_directory` (:func:`_swap`), in order; a run takes some of them:
"exchanged" where the system swaps two folders atomically, "new-moved" where it does not or when
there is no previous folder (which skips the steps from "old-created" on)."""

swapped = False
"""True once this process has renamed new outputs into place (the command line's message on a
signal that arrives right after the swap says so)."""


def notice(message: str) -> None:
    """One line on stderr about a recovery (:func:`recover`)."""
    print(f"icaro: {message}", file=sys.stderr, flush=True)


def _step(name: str) -> None:
    if _after_step is not None:
        _after_step(name)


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


_READ_FLAGS = os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | getattr(os, "O_NOCTTY", 0)
"""How a file is opened to be judged (:func:`_sha256`, :func:`_head`): never through a symbolic link,
never blocking on a FIFO, never taking a terminal as the controlling one."""


def _sha256(path: Path) -> str | None:
    """The SHA-256 of the regular file ``path`` (not followed if a link), or None when it is not a
    regular file or cannot be read (neither of which icaro wrote)."""
    try:
        fd = os.open(path, _READ_FLAGS)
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


def _icaro_files(folder: Path) -> dict[str, str | None] | None:
    """What icaro recorded in ``folder``'s marker: relative file path -> SHA-256, and every
    sub-folder with a trailing "/" -> None; None when it has no valid marker (a marker of an older
    icaro, without hashes, is not valid: its files cannot be told from a user's)."""
    try:
        if not stat.S_ISREG(os.lstat(folder / MARKER).st_mode):
            return None
        data = json.loads(Path(folder / MARKER).read_text(encoding="utf-8"))
        files, folders = data["files"], data.get("folders", [])
        if data.get("written_by") != "icaro" or not isinstance(files, dict) or not isinstance(folders, list):
            return None
        if not all(isinstance(k, str) and isinstance(v, str) for k, v in files.items()):
            return None
        return {**files, **{f"{d}/": None for d in folders if isinstance(d, str)}}
    except (OSError, ValueError, KeyError, TypeError, AttributeError, RecursionError):
        return None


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
            return f"{rel_root.as_posix()!r}, which cannot be read ({_describe(exc)}), so icaro cannot tell it wrote"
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
            elif _sha256(Path(entry.path)) != known[rel]:
                return f"{rel!r}, which icaro did not write (its content is not the one icaro recorded)"
    return None


def _not_owned(folder: Path) -> str | None:
    """Why ``folder`` (an existing folder) may not be replaced, or None: it is empty, or it has
    icaro's marker and nothing but the files it lists, with the content it records."""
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
        return f"is not empty and was not written by icaro (no {MARKER} marker with the files' hashes)"
    foreign = _foreign_entry(folder, known)
    return None if foreign is None else f"holds {foreign}"


def check_output_directory(out: str | os.PathLike[str], *, flag: str = "--out", recovered: bool = False) -> Path:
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
    if not recovered and (_leftovers(target, "old") or _leftovers(target, "tmp")) and target.parent.is_dir():
        with _lock(target, flag, shown):  # what a killed run left, before the checks
            recover(target)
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
                # Non-blocking and never a controlling terminal: a FIFO or a device there is refused below.
                fd = os.open(path, os.O_RDWR | os.O_NOFOLLOW | os.O_NONBLOCK | getattr(os, "O_NOCTTY", 0))
                if not stat.S_ISREG(os.fstat(fd).st_mode):
                    os.close(fd)
                    raise OutputError(f"{flag} {shown}: {path} exists and is not a regular file, so not icaro's "
                                      "lock file; move it away or pick another folder") from None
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


def _write_marker(folder: Path, command: str, state: str = "complete") -> None:
    """The marker of ``folder``: every file with its SHA-256 and every sub-folder (``state``
    "in progress" for a temporary folder that is still being written: no files yet)."""
    files: dict[str, str] = {}
    folders: list[str] = []
    if state == "complete":
        for root, dirs, names in os.walk(folder):
            rel_root = Path(root).relative_to(folder)
            folders += [(rel_root / d).as_posix() for d in dirs if not (Path(root) / d).is_symlink()]
            for name in names:
                rel = (rel_root / name).as_posix()
                digest = _sha256(Path(root) / name)
                if rel != MARKER and digest is not None:
                    files[rel] = digest
    data = {"written_by": "icaro", "version": _version(), "command": command, "state": state,
            "files": dict(sorted(files.items())), "folders": sorted(folders)}
    # Written beside and renamed over: a run killed meanwhile leaves the previous marker whole.
    partial = folder / f"{MARKER}.partial"
    partial.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
    os.replace(partial, folder / MARKER)


def write_marker(folder: str | os.PathLike[str], command: str) -> None:
    """Record every file of ``folder`` (with its SHA-256) in its marker, as a run does at its end."""
    _write_marker(Path(folder), command)


def _signed_temporary(folder: Path) -> str | None:
    """The state ("in progress" or "complete") of the marker an icaro run writes into its temporary
    folder ``folder`` (``.<out>.tmp-*``) the moment it creates it, or None when there is none."""
    try:
        data = json.loads((folder / MARKER).read_text(encoding="utf-8"))
        if isinstance(data, dict) and data.get("written_by") == "icaro" and data.get("state") in ("in progress",
                                                                                                 "complete"):
            return data["state"]
    except (OSError, ValueError, RecursionError):
        pass
    return None


def _swap_signature(target: Path) -> str:
    return json.dumps({"written_by": "icaro", "swap_of": target.name}) + "\n"


def _signed_old(folder: Path, target: Path) -> bool:
    try:
        return (folder / _SWAP_FILE).read_text(encoding="utf-8") == _swap_signature(target)
    except (OSError, ValueError):
        return False


_RWX = stat.S_IRUSR | stat.S_IWUSR | stat.S_IXUSR


def _open_folder(name: str, dir_fd: int | None) -> int:
    """A descriptor of the folder ``name`` (relative to ``dir_fd``), never through a symbolic link
    (ELOOP or ENOTDIR if it is one, or not a folder); an icaro folder without u+rwx is given them
    first (one that cannot be read cannot be opened)."""
    flags = os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW
    try:
        fd = os.open(name, flags, dir_fd=dir_fd)
    except PermissionError:
        mode = os.stat(name, dir_fd=dir_fd, follow_symlinks=False).st_mode
        if not stat.S_ISDIR(mode):
            raise
        os.chmod(name, mode | _RWX, dir_fd=dir_fd)
        fd = os.open(name, flags, dir_fd=dir_fd)
    mode = os.fstat(fd).st_mode
    if mode & _RWX != _RWX:
        os.chmod(fd, mode | _RWX)  # the folder just opened, not whatever comes to its name
    return fd


def _clear_folder(fd: int) -> None:
    """Remove everything in the folder open as ``fd``, relative to it (a folder swapped for a link
    meanwhile is not gone through: only the link goes), the signature files last."""
    try:
        names = os.listdir(fd)
    except OSError:
        return
    for name in sorted(names, key=lambda n: n in (MARKER, _SWAP_FILE)):
        try:
            is_dir = stat.S_ISDIR(os.stat(name, dir_fd=fd, follow_symlinks=False).st_mode)
        except OSError:
            continue
        if is_dir:
            try:
                sub = _open_folder(name, fd)
            except OSError as exc:
                if exc.errno in (errno.ELOOP, errno.ENOTDIR):  # no longer a folder: that entry alone goes
                    with suppress(OSError):
                        os.unlink(name, dir_fd=fd)
                continue
            try:
                _clear_folder(sub)
            finally:
                os.close(sub)
            with suppress(OSError):
                os.rmdir(name, dir_fd=fd)
        else:
            with suppress(OSError):
                os.unlink(name, dir_fd=fd)


def _remove_tree(path: Path) -> bool:
    """Remove ``path`` (a folder icaro owns), making read-only sub-folders writable on the way;
    whether it is gone. Each folder is gone through by a descriptor opened without following links
    (as ``shutil.rmtree`` does), so that a folder swapped for a link meanwhile never leads outside.
    The folder that holds ``path`` is the user's: its permissions are never changed (when it cannot
    be written, ``path`` stays). In every folder the signature files (:data:`MARKER`,
    :data:`_SWAP_FILE`) go last, so that a run killed during the removal leaves a folder the next
    run still knows as icaro's (:func:`recover`)."""
    top = os.path.abspath(path)
    try:
        fd = _open_folder(top, None)
    except OSError:
        return not os.path.lexists(path)
    try:
        _clear_folder(fd)
    finally:
        os.close(fd)
    with suppress(OSError):
        os.rmdir(top)
    return not os.path.lexists(path)


def remove_output(path: str | os.PathLike[str], *, signature: str | None = None) -> str | None:
    """Remove what icaro wrote at ``path`` (``make clean``): a folder only when icaro owns it whole
    (its marker, and nothing but the files the marker lists, with the content it records; an empty
    folder has no marker: it stays), checked again once moved aside (:func:`_remove_owned_folder`);
    a file only when it is a regular file with ``signature`` in its first 4 KiB (:func:`_head`),
    and still the file that was read when it is unlinked. Returns None when ``path`` is gone (or
    was never there), else why it was kept; nothing else is ever removed. A symbolic link is never
    removed: icaro writes through links (:func:`_resolve`) and makes none, so a link there is the
    user's."""
    target = Path(path)
    try:
        before = os.lstat(target)
    except FileNotFoundError:
        return None
    except OSError as exc:
        return f"cannot be examined ({_describe(exc)})"
    if stat.S_ISLNK(before.st_mode):
        return "is a symbolic link, which icaro does not make (it writes through links, into their targets)"
    if stat.S_ISDIR(before.st_mode):
        why = _not_owned(target)
        if why is None and _icaro_files(target) is None:
            why = f"is an empty folder without icaro's {MARKER} marker"
        if why is not None:
            return why
        try:
            return _remove_owned_folder(target)
        except OSError as exc:
            return f"could not be removed ({_describe(exc)})"
    if signature is None:
        return "is a file, and no signature says icaro wrote it"
    if not stat.S_ISREG(before.st_mode):
        return "is not a regular file (a FIFO, device or socket), so not a file icaro wrote"
    if not _signed(target, signature):
        return f"does not carry the signature of its writer ({signature}) in its first 4 KiB"
    try:
        if not os.path.samestat(os.lstat(target), before):
            return "was replaced while it was checked"
        target.unlink()
    except OSError as exc:
        return f"could not be removed ({_describe(exc)})"
    return None


def _remove_owned_folder(target: Path) -> str | None:
    """Remove the folder ``target``, found icaro's: moved aside first into a signed ``.<out>.old-*``
    folder (as a swap does, :func:`_swap`), checked once more there, where no other program reaches
    it by its name, then removed; a file put in it meanwhile has it moved back (None: removed, else
    why it was kept). A removal killed midway leaves what :func:`recover` puts back."""
    old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old-", dir=target.parent))
    (old / _SWAP_FILE).write_text(_swap_signature(target), encoding="utf-8")
    previous = old / "previous"
    try:
        os.rename(target, previous)
    except OSError:
        _remove_tree(old)
        raise
    why = _not_owned(previous)
    if why is not None:
        try:
            rename_no_replace(previous, target)
        except OSError as exc:
            return f"{why} (changed while it was checked); it is in {previous} ({_describe(exc)} at its name)"
        _remove_tree(old)
        return f"{why} (changed while it was checked)"
    return None if _remove_tree(old) else f"could not be removed whole (what is left is in {old})"


def _leftovers(target: Path, kind: str) -> list[Path]:
    """The folders ``.<out>.<kind>-*`` beside ``target`` (``kind`` "tmp" or "old"); a name with a dot
    after the prefix belongs to another output folder (``.<out>.tmp-b.tmp-*`` is ``<out>.tmp-b``'s)."""
    try:
        names = os.listdir(target.parent)
    except OSError:
        return []
    prefix = f".{target.name}.{kind}-"
    return sorted(target.parent / n for n in names if n.startswith(prefix) and "." not in n[len(prefix):])


def recover(target: Path, *, say: Callable[[str], None] = notice) -> None:
    """Finish what a killed run left at ``target`` (call with the lock held): a previous folder moved
    aside (``.<out>.old-*`` signed with :data:`_SWAP_FILE`) is moved back when ``target`` is
    missing, or removed when ``target`` holds the new outputs and the previous folder is icaro's
    alone (by content); temporary folders signed by icaro are removed, and so are empty ones of
    those names (which hold nothing). Anything else is left where it is, and said so."""
    shown = os.fspath(target)
    try:
        _recover(target, shown, say)
    except OSError as exc:  # a read-only parent, say: the leftovers stay, and the run goes on
        say(f"{shown}: could not recover what a killed run left beside it ({_describe(exc)})")


def _recover(target: Path, shown: str, say: Callable[[str], None]) -> None:
    for old in _leftovers(target, "old"):
        if old.is_symlink() or not old.is_dir():
            continue
        if not _signed_old(old, target):
            try:
                old.rmdir()  # empty: a run killed between creating it and signing it
            except OSError:
                pass
            continue
        previous = old / "previous"
        if os.path.lexists(previous):
            if not os.path.lexists(target):
                os.rename(previous, target)
                say(f"{shown}: restored the previous outputs, which a run killed during its swap had moved "
                    f"aside to {old.name}")
            else:
                why = _not_owned(previous)
                if why is not None:
                    say(f"{shown}: a killed run left the previous outputs in {previous}; kept there, since it {why}")
                    continue
                if not _remove_tree(previous):
                    say(f"{shown}: could not remove {previous}, the previous outputs a killed run left behind")
                    continue
                say(f"{shown}: finished the swap of a killed run (removed the previous outputs it had moved aside)")
        try:
            (old / _SWAP_FILE).unlink()
            old.rmdir()
        except OSError:
            pass
    removed = 0
    for tmp in _leftovers(target, "tmp"):
        if tmp.is_symlink() or not tmp.is_dir():
            continue
        state = _signed_temporary(tmp)
        if state == "in progress" or (state == "complete" and _not_owned(tmp) is None):
            removed += _remove_tree(tmp)
        elif state == "complete":
            say(f"{shown}: kept {tmp}, left by a killed run, since it {_not_owned(tmp)}")
        else:
            try:
                tmp.rmdir()
                removed += 1
            except OSError:
                pass
    if removed:
        say(f"{shown}: removed {removed} temporary folder(s) left by killed runs")


@contextmanager
def _signals_held() -> Iterator[None]:
    """SIGINT, SIGTERM and SIGHUP held back for the block and delivered right after it, to the
    handlers the process had. (Their Python handlers are swapped for one that only records them: a
    signal mask would not do, since a process-directed signal goes to any thread that does not
    block it, numpy's among them.) Outside the main thread nothing is held."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    pending: list[int] = []
    previous = {}
    for sig in _HELD_SIGNALS:
        if signal.getsignal(sig) is not None:
            previous[sig] = signal.signal(sig, lambda signum, _frame: pending.append(signum))
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        for sig in dict.fromkeys(pending):
            os.kill(os.getpid(), sig)  # now, to the run's own handler (or the default action)


@contextmanager
def output_directory(out: str | os.PathLike[str], *, command: str, flag: str = "--out") -> Iterator[Path]:
    """A fresh temporary folder to write outputs into, renamed onto ``out`` when the block succeeds.

    ``out`` is checked first (:func:`check_output_directory`) and locked against a second run for
    the whole block (what a killed run left there is recovered first, :func:`recover`).
    When the block raises (an error, KeyboardInterrupt, the SIGTERM the command line turns into
    an exception), the temporary folder is removed and ``out`` is left as it was. On success the
    marker file is written (every file's SHA-256), then, with SIGINT, SIGTERM and SIGHUP held
    back, the previous ``out`` (an icaro folder or an empty one) is moved aside into a signed
    ``.<out>.old-*`` folder, checked once more (a file another program put there meanwhile keeps
    it: it is moved back and the run refused), the new folder renamed into place and the previous
    one removed (:data:`SWAP_STEPS`).

    Args:
        out: the output folder (a symlink is written through, into its target).
        command: the command writing it, recorded in the marker ("validate", "control", ...).
        flag: the option that named ``out``, for messages.

    Raises:
        OutputError: as :func:`check_output_directory`, or the file system refuses the writes.
    """
    global swapped
    swapped = False
    shown = os.fspath(out)
    target = check_output_directory(out, flag=flag)
    created = _make_parents(target.parent, flag, shown)
    try:
        with _lock(target, flag, shown):
            recover(target)
            target = check_output_directory(out, flag=flag, recovered=True)
            tmp: Path | None = None
            try:
                with _signals_held():  # created and signed at once, so that a signal cannot leave it unsigned
                    try:
                        tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.tmp-", dir=target.parent))
                        _write_marker(tmp, command, state="in progress")
                    except OSError as exc:
                        raise OutputError(f"{flag} {shown}: cannot write in {target.parent} "
                                          f"({_describe(exc)})") from None
                _step("temporary-created")
                make_ordinary(tmp, 0o777)
                yield tmp
                _write_marker(tmp, command)
                _step("marker-written")
                check_output_directory(target, flag=flag, recovered=True)  # again: it may have changed meanwhile
                with _signals_held():
                    _swap(tmp, target, flag, shown)
            except OSError as exc:
                raise OutputError(f"{flag} {shown}: writing failed ({_describe(exc)}); "
                                  "the previous contents, if any, are kept") from None
            finally:
                if tmp is not None and os.path.lexists(tmp):
                    with _signals_held():  # a second Ctrl-C does not leave it half removed
                        _remove_tree(tmp)
    except BaseException:
        _remove_created(created)
        raise


_RENAME_NOREPLACE, _RENAME_EXCHANGE = 1, 2


def _renameat2(a: Path, b: Path, flags: int) -> bool:
    """Linux ``renameat2(a, b, flags)``: True when done; False when this system or file system
    cannot (then nothing changed); any other failure raises OSError (FileExistsError included)."""
    if not sys.platform.startswith("linux"):
        return False
    import ctypes

    try:
        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd = -100
    if renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), flags) == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP, errno.EOPNOTSUPP):
        return False
    raise OSError(err, os.strerror(err), os.fspath(b))


def _exchange(a: Path, b: Path) -> bool:
    """Swap the paths ``a`` and ``b`` in one atomic step (``renameat2(RENAME_EXCHANGE)``); False
    when this system or file system cannot (then nothing changed)."""
    return _renameat2(a, b, _RENAME_EXCHANGE)


_NO_HARD_LINKS = (errno.EPERM, errno.ENOTSUP, errno.EOPNOTSUPP, errno.EXDEV, errno.EMLINK)
"""The errors of ``os.link`` that mean the file system cannot make the link (not that a file is there)."""


def rename_no_replace(src: str | os.PathLike[str], dst: str | os.PathLike[str]) -> None:
    """Rename ``src`` to ``dst`` in one step that fails, FileExistsError, if anything is at ``dst``
    (``renameat2(RENAME_NOREPLACE)``; a plain rename would replace a file or an empty folder there).
    Where the system cannot: a file is hard-linked to ``dst`` (which fails likewise), then ``src``
    unlinked; a folder (or a file where hard links fail too) is checked for, then renamed: only what
    appears in between (an empty folder, or a file) could be replaced.

    Raises:
        FileExistsError: something is at ``dst``; OSError: the rename fails otherwise.
    """
    src, dst = Path(src), Path(dst)
    if _renameat2(src, dst, _RENAME_NOREPLACE):
        return
    if not stat.S_ISDIR(os.lstat(src).st_mode):
        try:
            os.link(src, dst, follow_symlinks=False)
        except OSError as exc:
            if exc.errno not in _NO_HARD_LINKS:
                raise  # FileExistsError included
        else:
            os.unlink(src)
            return
    if os.path.lexists(dst):
        raise FileExistsError(errno.EEXIST, os.strerror(errno.EEXIST), os.fspath(dst))
    os.rename(src, dst)


def _swap(tmp: Path, target: Path, flag: str, shown: str) -> None:
    """Put ``tmp`` in the place of ``target`` and remove the previous ``target``.

    With a previous folder: a signed ``.<out>.old-*`` folder is made, then the two folders are
    exchanged in one atomic step where the system can (so ``target`` holds the previous outputs or
    the new ones at every instant, whatever kills the run), else the previous one is renamed aside
    and the new one into place (two steps: :func:`recover` mends a kill between them). The previous
    folder, in the old folder, is checked once more (now that no other program reaches it by its
    name: a file put there during the run puts it back and refuses the run), then removed.
    """
    global swapped
    if not os.path.lexists(target):
        os.rename(tmp, target)
        swapped = True
        _step("new-moved")
        return
    old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old-", dir=target.parent))
    (old / _SWAP_FILE).write_text(_swap_signature(target), encoding="utf-8")
    _step("old-created")
    previous = old / "previous"
    if _exchange(tmp, target):
        _step("exchanged")
        os.rename(tmp, previous)
        _step("previous-moved")
    else:
        os.rename(target, previous)
        _step("previous-moved")
        try:
            os.rename(tmp, target)
        except BaseException:
            os.rename(previous, target)
            raise
        _step("new-moved")
    why = _not_owned(previous)
    if why is not None:  # put it back, and the new outputs away
        if not _exchange(previous, target):
            os.rename(target, tmp)
            os.rename(previous, target)
            previous = tmp
        _remove_tree(previous)
        (old / _SWAP_FILE).unlink()
        os.rmdir(old)
        raise OutputError(f"{flag} {shown}: {why} (changed during the run); "
                          "it is kept; move it away or pick a new or empty folder")
    swapped = True
    _step("previous-checked")
    if _remove_tree(old):
        _step("old-removed")
    else:
        notice(f"{shown}: the new outputs are in place, but the previous ones could not be removed from {old}")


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
    _refuse_special(path, target, flag, shown)
    if target.exists():
        try:
            head = _head(target)
        except OSError as exc:
            raise OutputError(f"{flag} {shown}: exists and cannot be read ({_describe(exc)})") from None
        if signature not in head:
            raise OutputError(f"{flag} {shown}: exists and was not written by icaro; pick a new path")
    _check_parent(target, flag, shown)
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


def _head(path: str | os.PathLike[str]) -> str:
    """The first 4 KiB of the file at ``path`` as text, where a signature is looked for ("" when it is
    not a regular file; a symbolic link is not followed, and a FIFO or a terminal never blocks).

    Raises:
        OSError: it cannot be opened or read (ELOOP: it is a symbolic link).
    """
    fd = os.open(path, _READ_FLAGS)
    try:
        return os.read(fd, 4096).decode("utf-8", errors="replace") if stat.S_ISREG(os.fstat(fd).st_mode) else ""
    finally:
        os.close(fd)


def _signed(path: str | os.PathLike[str], signature: str) -> bool:
    """Whether ``path`` is a regular file (not a link) with ``signature`` in its first 4 KiB (:func:`_head`)."""
    try:
        return signature in _head(path)
    except OSError:
        return False


def _put_file(tmp: str, target: Path, signature: str, flag: str, shown: str) -> None:
    """Move the written temporary ``tmp`` to ``target`` without ever replacing a file icaro did not write.

    No file there: renamed without replacing (:func:`rename_no_replace`: a file that appeared since
    the check makes it fail). A file there: the two exchanged in one atomic step (:func:`_exchange`),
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
    if _exchange(Path(tmp), target):
        if _signed(tmp, signature):
            os.unlink(tmp)  # the previous file icaro wrote
            return
        try:  # not icaro's: put back; the caller removes the temporary (it checks which file it is)
            _exchange(Path(tmp), target)
        except OSError as exc:
            raise OutputError(f"{appeared}; it could not be put back ({_describe(exc)}): it is at {tmp}") from None
        raise OutputError(f"{appeared}; it is kept; pick a new path")
    if not _signed(target, signature):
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
    created = _make_parents(target.parent, flag, shown)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    except OSError as exc:
        _remove_created(created)
        raise OutputError(f"{flag} {shown}: cannot write in {target.parent} ({_describe(exc)})") from None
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
        _remove_created(created)
        if isinstance(exc, OSError):
            raise OutputError(f"{flag} {shown}: writing failed ({_describe(exc)}); "
                              "the previous file, if any, is kept") from None
        raise
    return target
