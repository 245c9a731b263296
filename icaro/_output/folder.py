"""A folder of outputs, written whole or not at all: built in a fresh temporary folder beside it and
swapped into place at the end (:func:`output_directory`), under a lock against a second run
(:func:`lock`), with SIGINT, SIGTERM and SIGHUP held back during the swap (:func:`_signals_held`),
and what a run killed inside the swap left mended by the next run (:func:`recover`).

An existing folder is replaced only when icaro owns it (:func:`check_output_directory`, on
:func:`~.ownership.not_owned`); a failure, Ctrl-C or SIGTERM leaves the previous folder as it was
and no temporary behind. The steps of the swap are :data:`SWAP_STEPS`; the tests inject faults
after each (:data:`_after_step`).
"""

from __future__ import annotations

import errno
import fcntl
import os
import signal
import stat
import sys
import tempfile
import threading
from contextlib import contextmanager
from pathlib import Path
from typing import Callable, Iterator

from .._files import make_ordinary
from ..errors import OutputError
from .ownership import SWAP_FILE, not_owned, signed_old, signed_temporary, swap_signature, write_marker
from .paths import check_parent, describe, make_parents, remove_created, resolve
from .removal import remove_tree
from .renames import exchange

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
"""The text of a lock file (:func:`lock`): only a file holding it (or nothing yet) is ever removed."""


@contextmanager
def lock(target: Path, flag: str, shown: str) -> Iterator[None]:
    """An exclusive lock on ``target`` for this process for the block (a lock file beside it,
    ``.<name>.icaro-lock``, flock'ed; a second holder, this process's or another's, is refused).
    Messages start with ``flag shown``.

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
            raise OutputError(f"{flag} {shown}: cannot write in {target.parent} ({describe(exc)}); "
                              "pick another folder") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            os.close(fd)
            if exc.errno in (errno.EAGAIN, errno.EACCES):
                raise OutputError(f"{flag} {shown}: another icaro run is writing this folder; "
                                  "wait for it to finish or pick another folder") from None
            raise OutputError(f"{flag} {shown}: cannot lock {path} ({describe(exc)})") from None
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


def check_output_directory(out: str | os.PathLike[str], *, flag: str = "--out", recovered: bool = False) -> Path:
    """Check that ``out`` may be written as a folder of outputs; returns its resolved path.

    Raises:
        OutputError: ``out`` is empty, is the current folder or one of its parents, is a file, is
            a folder that icaro did not make (not empty, no marker, or holding files the marker does
            not list), or its parent cannot be written.
    """
    target = resolve(out, flag)
    shown = os.fspath(out)
    cwd = Path(os.path.realpath(os.getcwd()))
    if target == cwd or target in cwd.parents:
        raise OutputError(f"{flag} {shown}: is the current folder or contains it; pick a new or empty folder")
    if target.parent == target:
        raise OutputError(f"{flag} {shown}: is the root of the file system; pick a new or empty folder")
    if not recovered and (_leftovers(target, "old") or _leftovers(target, "tmp")) and target.parent.is_dir():
        with lock(target, flag, shown):  # what a killed run left, before the checks
            recover(target)
    if target.exists() and not target.is_dir():
        raise OutputError(f"{flag} {shown}: exists and is not a folder; pick a new or empty folder")
    if target.is_dir():
        why = not_owned(target)
        if why is not None:
            raise OutputError(f"{flag} {shown}: {why}; move it away or pick a new or empty folder")
    check_parent(target, flag, shown)
    return target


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
    aside (``.<out>.old-*`` signed with :data:`SWAP_FILE`) is moved back when ``target`` is
    missing, or removed when ``target`` holds the new outputs and the previous folder is icaro's
    alone (by content); temporary folders signed by icaro are removed, and so are empty ones of
    those names (which hold nothing). Anything else is left where it is, and said so."""
    shown = os.fspath(target)
    try:
        _recover(target, shown, say)
    except OSError as exc:  # a read-only parent, say: the leftovers stay, and the run goes on
        say(f"{shown}: could not recover what a killed run left beside it ({describe(exc)})")


def _recover(target: Path, shown: str, say: Callable[[str], None]) -> None:
    for old in _leftovers(target, "old"):
        if old.is_symlink() or not old.is_dir():
            continue
        if not signed_old(old, target):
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
                why = not_owned(previous)
                if why is not None:
                    say(f"{shown}: a killed run left the previous outputs in {previous}; kept there, since it {why}")
                    continue
                if not remove_tree(previous):
                    say(f"{shown}: could not remove {previous}, the previous outputs a killed run left behind")
                    continue
                say(f"{shown}: finished the swap of a killed run (removed the previous outputs it had moved aside)")
        try:
            (old / SWAP_FILE).unlink()
            old.rmdir()
        except OSError:
            pass
    removed = 0
    for tmp in _leftovers(target, "tmp"):
        if tmp.is_symlink() or not tmp.is_dir():
            continue
        state = signed_temporary(tmp)
        if state == "in progress" or (state == "complete" and not_owned(tmp) is None):
            removed += remove_tree(tmp)
        elif state == "complete":
            say(f"{shown}: kept {tmp}, left by a killed run, since it {not_owned(tmp)}")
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
    created = make_parents(target.parent, flag, shown)
    try:
        with lock(target, flag, shown):
            recover(target)
            target = check_output_directory(out, flag=flag, recovered=True)
            tmp: Path | None = None
            try:
                with _signals_held():  # created and signed at once, so that a signal cannot leave it unsigned
                    try:
                        tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.tmp-", dir=target.parent))
                        write_marker(tmp, command, state="in progress")
                    except OSError as exc:
                        raise OutputError(f"{flag} {shown}: cannot write in {target.parent} "
                                          f"({describe(exc)})") from None
                _step("temporary-created")
                make_ordinary(tmp, 0o777)
                yield tmp
                write_marker(tmp, command)
                _step("marker-written")
                check_output_directory(target, flag=flag, recovered=True)  # again: it may have changed meanwhile
                with _signals_held():
                    _swap(tmp, target, flag, shown)
            except OSError as exc:
                raise OutputError(f"{flag} {shown}: writing failed ({describe(exc)}); "
                                  "the previous contents, if any, are kept") from None
            finally:
                if tmp is not None and os.path.lexists(tmp):
                    with _signals_held():  # a second Ctrl-C does not leave it half removed
                        remove_tree(tmp)
    except BaseException:
        remove_created(created)
        raise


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
    (old / SWAP_FILE).write_text(swap_signature(target), encoding="utf-8")
    _step("old-created")
    previous = old / "previous"
    if exchange(tmp, target):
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
    why = not_owned(previous)
    if why is not None:  # put it back, and the new outputs away
        if not exchange(previous, target):
            os.rename(target, tmp)
            os.rename(previous, target)
            previous = tmp
        remove_tree(previous)
        (old / SWAP_FILE).unlink()
        os.rmdir(old)
        raise OutputError(f"{flag} {shown}: {why} (changed during the run); "
                          "it is kept; move it away or pick a new or empty folder")
    swapped = True
    _step("previous-checked")
    if remove_tree(old):
        _step("old-removed")
    else:
        notice(f"{shown}: the new outputs are in place, but the previous ones could not be removed from {old}")
