"""How a run of the command line ends when it does not end well: a signal (Ctrl-C, SIGTERM, SIGHUP) or an
exception turned into one line on stderr and an exit code, no traceback (2 bad input, 130
interrupted, 143 terminated); a bug (an exception of no kind listed here) is raised again."""

from __future__ import annotations

import signal
import sys

from ..errors import IcaroError
from ..multibody.registry import REGISTRY


def _kept() -> str:
    """What an interrupted run left at its output: the signal lands before or after the swap
    (:mod:`icaro._output` holds it back during the swap), never inside it."""
    folder = sys.modules.get("icaro._output.folder")  # loaded only once a run has written outputs
    if folder is not None and folder.swapped:
        return "the new outputs were already in place"
    return "previous outputs are kept"


def _stopped(*, terminated: bool) -> int:
    """A run a signal stopped: its one line on stderr and its exit code (130 Ctrl-C; 143 SIGTERM or
    SIGHUP), whether the signal landed while the command line loaded, in a command or in a library."""
    print(f"icaro: {'terminated' if terminated else 'interrupted'}; {_kept()}", file=sys.stderr)
    return 143 if terminated else 130


# A package the numpy-only install lacks -> the extra that brings it.
_EXTRAS = {"pandas": "validation", "matplotlib": "validation", "yaml": "validation", "scipy": "validation",
           "plotly": "validation", "reportlab": "validation", "casadi": "codegen", "dask": "workspace",
           "distributed": "workspace", "pyarrow": "workspace", "tqdm": "workspace",
           **{e.package: e.extra for e in REGISTRY}}  # an engine's package: the registry's extra


class Terminated(BaseException):
    """Raised in the main thread on SIGTERM, so that every ``finally`` (temporary outputs) runs."""


_SIGNALLED: list[int] = []
"""The signals :func:`main` received (SIGINT, SIGTERM, SIGHUP), first first. A library being imported
when one lands may turn the exception it raises into its own error (numpy: an ImportError saying
"PyCapsule_Import could not import module"; pydrake: "initialization failed"): that error, after a
signal, is the interruption, not a failure (:func:`_failed`)."""


def _on_sigterm(signum: int, frame: object) -> None:
    _SIGNALLED.append(signum)
    raise Terminated()


def _on_sigint(signum: int, frame: object) -> None:
    _SIGNALLED.append(signum)
    raise KeyboardInterrupt


def _failed(exc: Exception) -> int | None:
    """The exit code of what a command raised, its one line printed on stderr; None for a bug (which
    :func:`main` raises again)."""
    if isinstance(exc, OSError):  # the file system refused a path of the user's: bad input, one line
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"icaro: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2
    if _SIGNALLED:  # what a library (or a --model module) made of a signal that landed in its import
        return _stopped(terminated=_SIGNALLED[0] != signal.SIGINT)
    if isinstance(exc, IcaroError):
        print(f"icaro: error: {exc}", file=sys.stderr)
        return 2
    extra = _EXTRAS.get((exc.name or "").split(".")[0]) if isinstance(exc, ModuleNotFoundError) else None
    if extra is None:
        return None
    print(f"icaro: error: this command needs the package {exc.name!r}, which is not installed: "
          f"pip install 'icaro[{extra}]'", file=sys.stderr)
    return 2
