"""The run's partitions: a work folder icaro marks as its own beside the output, one Parquet file
per chunk renamed in once complete, and the final dataset copied into the output.

Within the safe-output rules (:mod:`icaro._output`): the output folder ``OUT`` is written only at
the end, by :func:`icaro._output.output_directory` (complete or absent, never replacing what a user
owns). What must survive a kill lives meanwhile in the work folder ``.OUT.icaro-workspace`` beside
``OUT``:

- ``run.json``, written first: the signature :data:`SIGNATURE` and the run's parameters (the
  robot's text, the sampling, the options: :func:`run_key`). Only a folder with this file, holding
  nothing but the files below, is icaro's: anything else there is refused, never removed.
- ``<family>-<chunk>.parquet``: one partition per chunk (families ``part`` the samples, ``map``
  the report's map, ``check-<engine>`` the cross-check), each written to a temporary
  ``.<name>.tmp-<pid>`` and renamed in without replacing anything (:func:`WorkFolder.write`): a
  partition is complete or absent whatever kills the run. Each carries icaro's signature in its
  Parquet metadata, and a partition or temporary is removed only when it does (:func:`is_icaros`):
  a file of such a name that icaro did not write is never removed (a killed write's truncated
  temporary stays too).

The run holds the lock of the work folder, ``..OUT.icaro-workspace.icaro-lock`` beside it
(:func:`icaro._output.lock`, the lock of every output folder: a second run of the same output is
refused while one runs; the kernel drops the lock of a killed run). Its missing parents are made as
an output folder's are (:func:`icaro._output.make_parents`).

A new run with the same parameters resumes: it keeps the partitions there, removes stale
temporaries, and computes only the missing chunks. Every value of a sample depends on that sample
alone (:mod:`.evaluate`), and a partition's bytes on its values alone (pyarrow, no timestamps), so
the resumed dataset is byte for byte the uninterrupted one. A run with other parameters discards
the old partitions (saying so). The work folder is removed once the output is in place.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import stat
import re
import shutil
from contextlib import ExitStack
from pathlib import Path

import pandas as pd

from .._files import to_json
from .._output import lock, make_parents, notice, remove_created, rename_no_replace
from ..errors import OutputError

SIGNATURE = "icaro workspace work folder"
_NAME = re.compile(r"^(part|map|check-[a-z]+)-\d{6}\.parquet$")
_TEMPORARY = re.compile(r"^\.((part|map|check-[a-z]+)-\d{6}\.parquet|run\.json)\.tmp-\d+$")
_OWN = ("run.json", ".lock")
"""The work folder's own files by name: the run's record, and the lock file an earlier icaro kept inside
it (empty; a work folder it left is still resumed, and its lock file removed with it)."""


def partition_name(family: str, chunk: int) -> str:
    return f"{family}-{chunk:06d}.parquet"


def to_parquet_bytes(frame: pd.DataFrame) -> bytes:
    """The frame as Parquet bytes (pyarrow, no index, snappy), signed in the file's key-value metadata
    (``written_by`` :data:`SIGNATURE`: how :func:`is_icaros` tells icaro's partitions from a file of the
    same name): the same bytes for the same values."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = pa.Table.from_pandas(frame, preserve_index=False)
    table = table.replace_schema_metadata({**(table.schema.metadata or {}), b"written_by": SIGNATURE.encode()})
    buf = io.BytesIO()
    pq.write_table(table, buf)
    return buf.getvalue()


def is_icaros(path: Path) -> bool:
    """Whether the file at ``path`` is a complete partition icaro wrote (its signature read from the
    Parquet footer: ownership by content, as :mod:`icaro._output` decides it, not by name)."""
    import pyarrow.parquet as pq

    try:
        meta = pq.read_metadata(path).metadata or {}
    except Exception:  # not Parquet, truncated (a killed write), unreadable: not known to be icaro's
        return False
    return meta.get(b"written_by") == SIGNATURE.encode()


def run_key(parameters: dict) -> str:
    """The SHA-256 of the run's parameters (JSON, keys sorted)."""
    return hashlib.sha256(json.dumps(parameters, sort_keys=True, default=str).encode()).hexdigest()


def work_path(out: Path) -> Path:
    return out.parent / f".{out.name}.icaro-workspace"


class WorkFolder:
    """The work folder of a run (module docstring); use as a context manager (it holds the lock)."""

    def __init__(self, out: Path, parameters: dict, flag: str = "--out") -> None:
        self.out, self.path, self.flag = out, work_path(out), flag
        self.parameters, self.key = parameters, run_key(parameters)
        self._held: ExitStack | None = None
        self.resumed = 0
        self._ours = False  # the folder is icaro's: made by this run, or holding icaro's run.json when opened

    def __enter__(self) -> "WorkFolder":
        p, shown = self.path, os.fspath(self.out)
        created = make_parents(p.parent, self.flag, shown)
        held = ExitStack()
        try:
            held.enter_context(lock(p, self.flag, shown))
            self._open()
        except BaseException:
            held.close()
            remove_created(created)
            raise
        self._held = held
        return self

    def _open(self) -> None:
        """With the lock held: the work folder made, or checked icaro's; the partitions of a run with
        other parameters and stale temporaries removed (only icaro's); ``run.json`` written."""
        p = self.path
        if os.path.lexists(p):
            self._ours = self._check_owned()
        else:
            p.mkdir()
            self._ours = True
        run = p / "run.json"
        try:
            old = json.loads(run.read_text(encoding="utf-8")) if run.exists() else None
        except (OSError, ValueError):
            old = None
        if old is not None and old.get("key") != self.key:
            notice(f"{p}: discarding the partitions of a run with other parameters")
        for entry in os.listdir(p):  # only files icaro wrote, by their content (a killed write's is kept)
            if ((_TEMPORARY.match(entry) and not entry.startswith(".run.json"))
                    or (old is None or old.get("key") != self.key) and _NAME.match(entry)) and is_icaros(p / entry):
                os.unlink(p / entry)
        self.resumed = sum(1 for e in os.listdir(p) if _NAME.match(e))
        if old is None or old.get("key") != self.key:
            _atomic_write(run, to_json({"written_by": SIGNATURE, "key": self.key, "parameters": self.parameters}))

    def __exit__(self, *exc: object) -> None:
        if self._held is not None:
            self._held.close()  # the lock released, its file removed
            self._held = None

    def _check_owned(self) -> bool:
        """OutputError unless the existing work folder may be written into: empty (it is then used
        but not icaro's: never removed, False), or holding icaro's run.json and only the files icaro
        writes there (True)."""
        p, shown = self.path, f"{self.flag} {self.out}"
        if p.is_symlink() or not p.is_dir():
            raise OutputError(f"{shown}: {p} exists and is not icaro's work folder; move it away")
        entries = os.listdir(p)
        if not entries:
            return False
        ok = _signed_run(p / "run.json")
        foreign = [e for e in entries if e not in _OWN and not _NAME.match(e) and not _TEMPORARY.match(e)]
        if not ok or foreign:
            what = f"holds {foreign[0]!r}, which icaro did not write" if foreign else f"has no {SIGNATURE} run.json"
            raise OutputError(f"{shown}: {p} {what}; move it away")
        return True

    def has(self, name: str) -> bool:
        return (self.path / name).is_file()

    def write(self, name: str, data: bytes) -> None:
        """Partition ``name`` written to a temporary, flushed to disk, renamed in."""
        tmp = self.path / f".{name}.tmp-{os.getpid()}"
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        rename_no_replace(tmp, self.path / name)  # never over a file there (a resumed chunk is skipped)

    def names(self, family: str) -> list[str]:
        return sorted(e for e in os.listdir(self.path) if _NAME.match(e) and e.rsplit("-", 1)[0] == family)

    def read(self, family: str, columns: list[str] | None = None) -> pd.DataFrame:
        """Every partition of ``family``, in chunk order, as one frame."""
        parts = [pd.read_parquet(self.path / n, columns=columns) for n in self.names(family)]
        return pd.concat(parts, ignore_index=True) if parts else pd.DataFrame(columns=columns)

    def export(self, family: str, folder: Path) -> None:
        """The partitions of ``family`` into ``folder`` (made), as ``part-<chunk>.parquet``: hard links
        where the file system allows (the same bytes, no copy), else copies."""
        make_parents(folder, self.flag, os.fspath(self.out))
        for n in self.names(family):
            dst = folder / ("part-" + n.rsplit("-", 1)[1])
            try:
                os.link(self.path / n, dst)
            except OSError:
                shutil.copyfile(self.path / n, dst)

    def remove(self) -> None:
        """icaro's files removed from the work folder, each recognised by its content (a signed
        partition or run.json, the empty lock file an earlier icaro kept there), and the folder
        itself when it is icaro's (made by this run or found with icaro's run.json) and then empty."""
        for e in os.listdir(self.path):
            path = self.path / e
            if ((e == "run.json" and _signed_run(path)) or (e == ".lock" and _empty_file(path))
                    or ((_NAME.match(e) or _TEMPORARY.match(e)) and is_icaros(path))):
                os.unlink(path)
        if self._ours:
            try:
                os.rmdir(self.path)
            except OSError:  # not empty: something icaro did not write is in it, and stays
                pass


def _signed_run(path: Path) -> bool:
    """Whether ``path`` is a run.json icaro wrote (``written_by`` :data:`SIGNATURE`)."""
    try:
        return json.loads(path.read_text(encoding="utf-8")).get("written_by") == SIGNATURE
    except (OSError, ValueError, AttributeError):
        return False


def _empty_file(path: Path) -> bool:
    """Whether ``path`` is an empty regular file (not a link): the lock file an earlier icaro kept."""
    try:
        st = os.lstat(path)
    except OSError:
        return False
    return stat.S_ISREG(st.st_mode) and st.st_size == 0


def _atomic_write(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


__all__ = ["SIGNATURE", "WorkFolder", "is_icaros", "partition_name", "run_key", "to_parquet_bytes", "work_path"]
