r"""A whole workspace run: the chunks planned, computed where they are missing, the singular loci,
the cross-check of the other engines, and the figures of the summary.

The tasks (:mod:`.cluster`) of one run, all submitted at once:

- ``part``: the samples (:mod:`.sampling`) in chunks of ``chunk`` consecutive indices, with the
  reference engine;
- ``map``: the report's map, a grid of :data:`MAP_POINTS` per motor over two chosen motors'
  ranges, the other motors at home;
- ``check-<engine>``: a random :data:`CROSS_CHECK_FRACTION` of the samples (at least
  :data:`CROSS_CHECK_MIN`, seeded) computed by every other engine, each with its own tree
  closing its own loops from home.

**Agreement** (the gate, at ``icaro check``'s tolerance): for each other engine, over the
cross-checked samples on home's branch in both, the largest per-sample relative difference
:math:`\max_i |\tau_{e,i} - \tau_{ref,i}| / \max_i |\tau_{ref,i}|` (the static forces, and the bounds
when computed) at most ``tolerance`` (:data:`icaro.check.run.DEFAULT_TOLERANCE`, 1e-9), and the
same status (branch) at every cross-checked sample. Each sample is scaled by its own largest force,
not by a coordinate's largest over the samples as eq. 48 along a motion is (``icaro check``,
:func:`icaro.agreement.relative_error`): the samples are independent states, not a motion, and a
state whose forces are all small is held to the same relative bound. The singularity measures' relative differences are reported beside.
"""

from __future__ import annotations

import math
import time
from collections import defaultdict
from typing import Callable, NamedTuple

import numpy as np
import pandas as pd

from ..check.run import DEFAULT_TOLERANCE
from .cluster import Runner, Task
from .dataset import WorkFolder, partition_name
from .evaluate import STATUS_HOME, STATUS_NONE, STATUS_OTHER, STATUS_UNREACHED, force_columns, motor_columns
from .loci import flag_loci
from .problem import Problem
from .sampling import Sampling

MAP_POINTS = 41
"""Grid points per motor of the report's map (41 × 41 samples)."""

CROSS_CHECK_FRACTION = 0.01
CROSS_CHECK_MIN = 100
CROSS_CHECK_SEED = 25
DEFAULT_CHUNK = 500
"""Samples per chunk (task): about 0.5 s of work per task on the test robots, against the
scheduler's some 1-3 ms per task (``icaro/workspace/bench.py`` measures both)."""


class Agreement(NamedTuple):
    """One other engine against the reference over the cross-checked samples."""

    engine: str
    samples: int
    compared: int
    status_mismatches: int
    max_error: float
    sigma_max_relative: float
    passed: bool


class WorkspaceResult(NamedTuple):
    """Everything the outputs need (:mod:`.outputs`, :mod:`.report`)."""

    problem: Problem
    sampling: Sampling
    data: pd.DataFrame
    parallel: np.ndarray
    serial: np.ndarray
    map_motors: tuple[int, int]
    map_data: pd.DataFrame
    map_parallel: np.ndarray
    map_serial: np.ndarray
    map_lower: np.ndarray
    map_upper: np.ndarray
    agreements: tuple[Agreement, ...]
    tolerance: float
    chunk: int
    timing: dict
    runner: str
    workers: int
    resumed: int

    @property
    def passed(self) -> bool:
        return all(a.passed for a in self.agreements)


def cross_check_samples(count: int) -> np.ndarray:
    """The sorted indices of the cross-checked samples (seeded)."""
    k = min(count, max(CROSS_CHECK_MIN, math.ceil(CROSS_CHECK_FRACTION * count)))
    return np.sort(np.random.default_rng(CROSS_CHECK_SEED).choice(count, size=k, replace=False))


def map_points(problem: Problem, sampling: Sampling, motors: tuple[int, int]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(points (MAP_POINTS², n_m), lower, upper) of the map: the two motors over their ranges (C
    order, the second fastest), the others at home."""
    m = problem.mechanism
    home = m.home[m.structure.motors]
    lo, hi = sampling.lower[list(motors)], sampling.upper[list(motors)]
    grid = Sampling("grid", MAP_POINTS ** 2, MAP_POINTS, lo, hi, ()).points(0, MAP_POINTS ** 2)
    pts = np.tile(home, (len(grid), 1))
    pts[:, motors[0]], pts[:, motors[1]] = grid[:, 0], grid[:, 1]
    return pts, lo, hi


def _chunks(family: str, engine: str, samples: np.ndarray, points: Callable[[np.ndarray], np.ndarray],
            chunk: int, done: Callable[[str], bool]) -> list[Task]:
    """The tasks of the chunks of ``samples`` not ``done`` yet; their points made for them only, by one
    call of ``points`` on every sample they hold (in order)."""
    todo = [(partition_name(family, k), samples[s:s + chunk]) for k, s in enumerate(range(0, len(samples), chunk))]
    todo = [(name, idx) for name, idx in todo if not done(name)]
    if not todo:
        return []
    pts = points(np.concatenate([idx for _, idx in todo]))
    cuts = np.cumsum([len(idx) for _, idx in todo])[:-1]
    return [Task(name, engine, idx, p) for (name, idx), p in zip(todo, np.split(pts, cuts))]


def run_workspace(problem: Problem, sampling: Sampling, others: list[str], runner: Runner, work: WorkFolder, *,
                  chunk: int = DEFAULT_CHUNK, map_motors: tuple[int, int] = (0, 1),
                  tolerance: float = DEFAULT_TOLERANCE,
                  progress: bool = True) -> WorkspaceResult:
    """Compute what ``work`` lacks, then read it all back (module docstring)."""
    n = sampling.count
    all_samples = np.arange(n, dtype=np.int64)
    todo = _chunks("part", problem.engine, all_samples, sampling.points_at, chunk, work.has)
    n_m = sampling.motors
    if n_m >= 2:
        mpts, mlo, mhi = map_points(problem, sampling, map_motors)
        todo += _chunks("map", problem.engine, np.arange(len(mpts), dtype=np.int64), lambda i: mpts[i], chunk,
                        work.has)
    else:
        mlo, mhi = sampling.lower, sampling.upper
    checked = cross_check_samples(n)
    for e in others:  # the same points for every engine: the checked samples' (drawn once per engine, in order)
        todo += _chunks(f"check-{e}", e, checked, sampling.points_at, chunk, work.has)
    timing: dict = {"task_seconds": defaultdict(float), "task_cpu_seconds": defaultdict(float),
                    "task_samples": defaultdict(int), "workers": defaultdict(float), "tasks": 0}

    def done(t: Task, data: bytes, seconds: tuple[float, float], worker: str) -> None:
        work.write(t.name, data)
        family = t.name.rsplit("-", 1)[0]
        seconds, cpu = seconds
        timing["task_seconds"][family] += seconds
        timing["task_cpu_seconds"][family] += cpu
        timing["task_samples"][family] += len(t.samples)
        timing["workers"][worker] += seconds
        timing["tasks"] += 1

    from .._machine import load_average

    timing["load_average_start"] = load_average()
    start = time.perf_counter()
    runner.run(problem, todo, done, progress=progress)
    timing["wall_seconds"] = time.perf_counter() - start
    timing = {k: dict(v) if isinstance(v, defaultdict) else v for k, v in timing.items()}
    data = work.read("part")
    mcols = motor_columns(problem)
    parallel, serial = flag_loci(data, sampling.kind, sampling.per_motor, sampling.lower, sampling.upper, mcols)
    if n_m >= 2:
        map_data = work.read("map")
        cols = [mcols[map_motors[0]], mcols[map_motors[1]]]
        mp, ms = flag_loci(map_data, "grid", MAP_POINTS, mlo, mhi, cols)
    else:
        map_data, mp, ms = data.iloc[:0], np.zeros(0, bool), np.zeros(0, bool)
    agreements = tuple(_agreement(problem, data, work.read(f"check-{e}"), e, tolerance) for e in others)
    return WorkspaceResult(problem, sampling, data, parallel, serial, map_motors, map_data, mp, ms, mlo, mhi,
                           agreements, tolerance, chunk, timing, runner.description, runner.workers, work.resumed)


def _agreement(problem: Problem, data: pd.DataFrame, other: pd.DataFrame, engine: str, tolerance: float) -> Agreement:
    cols = force_columns(problem)
    if problem.dynamic:
        cols += force_columns(problem, "_min") + force_columns(problem, "_max")
    ref = data.set_index("sample").loc[other["sample"].to_numpy()]
    oth = other.set_index("sample")
    mismatches = int(np.count_nonzero(ref["status"].to_numpy() != oth["status"].to_numpy()))
    both = (ref["status"].to_numpy() == STATUS_HOME) & (oth["status"].to_numpy() == STATUS_HOME)
    r, o = ref[cols].to_numpy()[both], oth[cols].to_numpy()[both]
    scale = np.abs(r).max(axis=1) if r.size else np.zeros(0)
    err = np.abs(o - r).max(axis=1) / np.where(scale > 0, scale, 1.0) if r.size else np.zeros(0)
    sig = []
    for c in ("parallel_sigma", "serial_sigma", "condition"):
        a, b = ref[c].to_numpy()[both], oth[c].to_numpy()[both]
        fin = np.isfinite(a) & np.isfinite(b) & (a != 0)
        sig.append(float(np.max(np.abs(b[fin] - a[fin]) / np.abs(a[fin]))) if fin.any() else 0.0)
    max_error = float(err.max()) if err.size else 0.0
    return Agreement(engine, len(other), int(both.sum()), mismatches, max_error, max(sig),
                     bool(mismatches == 0 and max_error <= tolerance and both.any()))


def counts(result: WorkspaceResult) -> dict[str, int]:
    st = result.data["status"].to_numpy()
    return {"samples": int(len(st)), "home": int(np.count_nonzero(st == STATUS_HOME)),
            "other": int(np.count_nonzero(st == STATUS_OTHER)), "none": int(np.count_nonzero(st == STATUS_NONE)),
            "unreached": int(np.count_nonzero(st == STATUS_UNREACHED)),
            "parallel": int(result.parallel.sum()), "serial": int(result.serial.sum()),
            "singular": int((result.parallel | result.serial).sum()),
            "outside_limits": int(np.count_nonzero((st == STATUS_HOME) & ~result.data["within_limits"].to_numpy()))}


__all__ = ["Agreement", "CROSS_CHECK_FRACTION", "CROSS_CHECK_MIN", "DEFAULT_CHUNK", "MAP_POINTS", "WorkspaceResult",
           "counts", "cross_check_samples", "map_points", "run_workspace"]
