"""The chunks of a run as Dask tasks: a local cluster on the machine's cores by default, or the
cluster of a scheduler at ``--scheduler ADDRESS``; a progress bar with the time left (tqdm).

Each task evaluates one chunk (:func:`compute_chunk`) and returns its partition as Parquet bytes
with the seconds it computed, so the workers need no file system in common with the client: the
client writes every partition into the work folder as it arrives (:mod:`.dataset`). The problem
(robot, options) is scattered to the workers once. The workers need icaro installed (the same
version), with its workspace extra and the engines used (``docs/workspace.md``).

Why Dask's distributed scheduler: the same code runs on the local machine and on a cluster of
many, with futures that complete in any order (each partition written as it arrives, so a kill
loses only the chunks in flight), work stealing between workers, and a scheduler a user already
runs (``dask scheduler``, ``dask worker``, dask-jobqueue, Kubernetes, ...).
"""

from __future__ import annotations

import os
import sys
import time
from contextlib import contextmanager
from typing import Callable, Iterator, NamedTuple, Sequence

import numpy as np

from ..errors import InputError
from .dataset import to_parquet_bytes
from .evaluate import evaluate_chunk
from .problem import Problem, models

CONNECT_TIMEOUT = 5.0
"""s: how long the client waits for a ``--scheduler`` before refusing it."""


class Task(NamedTuple):
    """One chunk: the partition's ``name``, the problem's ``engine``, the sample indices (n,) and
    their motor values (n, n_m)."""

    name: str
    engine: str
    samples: np.ndarray
    points: np.ndarray


def compute_chunk(problem: Problem, engine: str, samples: np.ndarray, points: np.ndarray
                  ) -> tuple[bytes, tuple[float, float], str]:
    """(Parquet bytes, (wall, CPU) seconds of the computation, the worker's name) of one chunk (the
    CPU seconds count what the worker itself computed, whatever else the machine runs; a worker's
    loading of the engine's models, once, is not counted)."""
    p = problem if engine == problem.engine else problem.for_engine(engine)
    models(p)
    start, cpu = time.perf_counter(), time.process_time()
    frame = evaluate_chunk(p, points, samples)
    data = to_parquet_bytes(frame)
    return data, (time.perf_counter() - start, time.process_time() - cpu), f"{os.uname().nodename}:{os.getpid()}"


class Runner:
    """Where the tasks run: ``workers`` = 0 in this process (no Dask), else a Dask client."""

    def __init__(self, client: object | None, description: str) -> None:
        self.client, self.description = client, description

    @property
    def workers(self) -> int:
        if self.client is None:
            return 1
        return max(1, len(self.client.scheduler_info().get("workers", {})))  # type: ignore[attr-defined]

    def run(self, problem: Problem, tasks: Sequence[Task], done: Callable[[Task, bytes, tuple[float, float], str], None], *,
            progress: bool = True, label: str = "samples") -> None:
        """Every task, ``done(task, bytes, (wall, CPU) seconds, worker)`` called in this process as each finishes."""
        from tqdm import tqdm

        total = int(sum(len(t.samples) for t in tasks))
        bar = tqdm(total=total, unit="sample", desc=label, file=sys.stderr, disable=not progress or not total,
                   smoothing=0.1, dynamic_ncols=True)
        try:
            if self.client is None:
                for t in tasks:
                    data, seconds, worker = compute_chunk(problem, t.engine, t.samples, t.points)
                    done(t, data, seconds, worker)
                    bar.update(len(t.samples))
                return
            from distributed import as_completed

            client = self.client
            shared = client.scatter(problem, broadcast=True)  # type: ignore[attr-defined]
            futures = {client.submit(compute_chunk, shared, t.engine, t.samples, t.points, key=f"{t.name}-{problem.key}",  # type: ignore[attr-defined]
                                     pure=False): t for t in tasks}
            for future in as_completed(futures):
                t = futures[future]
                data, seconds, worker = future.result()
                done(t, data, seconds, worker)
                bar.update(len(t.samples))
                del futures[future]
        finally:
            bar.close()


def check_address(address: str) -> None:
    """InputError unless ``address`` looks like a Dask scheduler address (``tcp://HOST:PORT``, ``HOST:PORT``)."""
    text = address.split("://", 1)[-1]
    host, _, port = text.rpartition(":")
    if not host or not port.isdigit():
        raise InputError(f"--scheduler: expected a Dask scheduler address such as tcp://HOST:8786, got {address!r}")


@contextmanager
def runner(*, scheduler: str | None, workers: int | None) -> Iterator[Runner]:
    """The :class:`Runner` of a run: ``scheduler`` an address (a client of that cluster; refused in one
    line if it cannot be reached within :data:`CONNECT_TIMEOUT`), else ``workers`` processes of a
    local cluster (one thread each; default the machine's cores), ``workers`` = 0 this process.

    Raises:
        InputError: a malformed or unreachable scheduler address.
    """
    if scheduler is not None:
        check_address(scheduler)
        from distributed import Client

        try:
            client = Client(scheduler, timeout=CONNECT_TIMEOUT)
        except (OSError, TimeoutError) as exc:
            raise InputError(f"--scheduler {scheduler}: no Dask scheduler answered there within "
                             f"{CONNECT_TIMEOUT:g} s ({type(exc).__name__}); start one with 'dask scheduler' or fix "
                             "the address") from None
        try:
            yield Runner(client, f"Dask cluster at {scheduler}")
        finally:
            client.close()
        return
    n = (os.cpu_count() or 1) if workers is None else workers
    if n == 0:
        yield Runner(None, "this process (no Dask)")
        return
    with local_cluster(n) as client:
        yield Runner(client, f"local Dask cluster, {n} worker process{'es' if n > 1 else ''} of one thread")


@contextmanager
def environment_kept() -> Iterator[None]:
    """The process's environment variables on exit as they were on entry (a variable added removed,
    one changed or removed set back)."""
    saved = dict(os.environ)
    try:
        yield
    finally:
        for name in set(os.environ) - set(saved):
            del os.environ[name]
        for name, value in saved.items():
            if os.environ.get(name) != value:
                os.environ[name] = value


@contextmanager
def local_cluster(n: int) -> Iterator[object]:
    """A client of a local Dask cluster of ``n`` worker processes of one thread each; on exit the
    client and the cluster closed and the process's environment as it was (:func:`environment_kept`).

    Dask's nanny writes its ``distributed.nanny.pre-spawn-environ`` (``OMP_NUM_THREADS``,
    ``MKL_NUM_THREADS`` and ``OPENBLAS_NUM_THREADS`` = 1, ``MALLOC_TRIM_THRESHOLD_``,
    ``PYTHONHASHSEED``) into ``os.environ`` of the process that starts the workers, for them to
    inherit, and leaves it there: every later subprocess of that process would run its BLAS on one
    thread, and what that changes is not round-off everywhere (``icaro identify``'s exciting motion,
    optimised by SLSQP on finite differences, ends elsewhere on a flat optimum: every identification
    figure moves, some by 1e-3 relative)."""
    import logging
    import warnings

    from distributed import Client, LocalCluster

    with environment_kept():
        with warnings.catch_warnings():  # its HTTP server moves to a free port when 8787 is taken: nothing to tell
            warnings.filterwarnings("ignore", message="Port .* is already in use")
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                                   silence_logs=logging.ERROR)
        try:
            client = Client(cluster)
            try:
                yield client
            finally:
                client.close()
        finally:
            cluster.close()


__all__ = ["CONNECT_TIMEOUT", "Runner", "Task", "check_address", "compute_chunk", "environment_kept", "local_cluster",
           "runner"]
