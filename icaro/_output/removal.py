"""Removing what icaro owns, and nothing else: a folder icaro made, gone through by descriptors that
never follow a link (:func:`remove_tree`), a folder of outputs moved aside and checked once more
before it goes (:func:`remove_owned_folder`), and ``make clean``'s :func:`remove_output` (a folder
icaro owns whole, or a file that carries its writer's signature).

Ownership itself is decided in :mod:`.ownership`.
"""

from __future__ import annotations

import errno
import os
import stat
import tempfile
from contextlib import suppress
from pathlib import Path

from .ownership import MARKER, SWAP_FILE, icaro_files, not_owned, signed, swap_signature
from .paths import describe
from .renames import rename_no_replace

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
    for name in sorted(names, key=lambda n: n in (MARKER, SWAP_FILE)):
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


def remove_tree(path: Path) -> bool:
    """Remove ``path`` (a folder icaro owns), making read-only sub-folders writable on the way;
    whether it is gone. Each folder is gone through by a descriptor opened without following links
    (as ``shutil.rmtree`` does), so that a folder swapped for a link meanwhile never leads outside.
    The folder that holds ``path`` is the user's: its permissions are never changed (when it cannot
    be written, ``path`` stays). In every folder the signature files (:data:`~.ownership.MARKER`,
    :data:`~.ownership.SWAP_FILE`) go last, so that a run killed during the removal leaves a folder
    the next run still knows as icaro's (:func:`icaro._output.folder.recover`)."""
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
    folder has no marker: it stays), checked again once moved aside (:func:`remove_owned_folder`);
    a file only when it is a regular file with ``signature`` in its first 4 KiB
    (:func:`~.ownership.head`), and still the file that was read when it is unlinked. Returns None
    when ``path`` is gone (or was never there), else why it was kept; nothing else is ever removed.
    A symbolic link is never removed: icaro writes through links (:func:`~.paths.resolve`) and makes
    none, so a link there is the user's."""
    target = Path(path)
    try:
        before = os.lstat(target)
    except FileNotFoundError:
        return None
    except OSError as exc:
        return f"cannot be examined ({describe(exc)})"
    if stat.S_ISLNK(before.st_mode):
        return "is a symbolic link, which icaro does not make (it writes through links, into their targets)"
    if stat.S_ISDIR(before.st_mode):
        why = not_owned(target)
        if why is None and icaro_files(target) is None:
            why = f"is an empty folder without icaro's {MARKER} marker"
        if why is not None:
            return why
        try:
            return remove_owned_folder(target)
        except OSError as exc:
            return f"could not be removed ({describe(exc)})"
    if signature is None:
        return "is a file, and no signature says icaro wrote it"
    if not stat.S_ISREG(before.st_mode):
        return "is not a regular file (a FIFO, device or socket), so not a file icaro wrote"
    if not signed(target, signature):
        return f"does not carry the signature of its writer ({signature}) in its first 4 KiB"
    try:
        if not os.path.samestat(os.lstat(target), before):
            return "was replaced while it was checked"
        target.unlink()
    except OSError as exc:
        return f"could not be removed ({describe(exc)})"
    return None


def remove_owned_folder(target: Path) -> str | None:
    """Remove the folder ``target``, found icaro's: moved aside first into a signed ``.<out>.old-*``
    folder (as a swap does, :func:`icaro._output.folder.output_directory`), checked once more there,
    where no other program reaches it by its name, then removed; a file put in it meanwhile has it
    moved back (None: removed, else why it was kept). A removal killed midway leaves what
    :func:`icaro._output.folder.recover` puts back."""
    old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old-", dir=target.parent))
    (old / SWAP_FILE).write_text(swap_signature(target), encoding="utf-8")
    previous = old / "previous"
    try:
        os.rename(target, previous)
    except OSError:
        remove_tree(old)
        raise
    why = not_owned(previous)
    if why is not None:
        try:
            rename_no_replace(previous, target)
        except OSError as exc:
            return f"{why} (changed while it was checked); it is in {previous} ({describe(exc)} at its name)"
        remove_tree(old)
        return f"{why} (changed while it was checked)"
    return None if remove_tree(old) else f"could not be removed whole (what is left is in {old})"
