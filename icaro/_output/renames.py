"""Renames that never replace what is there: Linux ``renameat2`` with ``RENAME_NOREPLACE``
(:func:`rename_no_replace`) and ``RENAME_EXCHANGE`` (:func:`exchange`), and what is done where the
system or the file system cannot.

Used by the swap of a folder of outputs (:mod:`.folder`), the move of a single file into place
(:mod:`.files`), the removal of an owned folder (:mod:`.removal`), the workspace's partitions and
the codegen cache.
"""

from __future__ import annotations

import errno
import os
import stat
import sys
from pathlib import Path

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


def exchange(a: Path, b: Path) -> bool:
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
