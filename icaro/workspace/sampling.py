r"""The samples of a workspace run: the motors' values, on a grid or a low-discrepancy sequence.

Each motor j ranges over :math:`[lo_j, hi_j]`: ``--ranges`` where given, else its URDF limits,
else the interval a probe finds assembled (:func:`probe_range`). The samples are either a grid of
K points per motor (:func:`grid_points`, C order: the last motor varies fastest; K^n samples) or
the first N points of a scrambled Sobol sequence (SciPy's :class:`scipy.stats.qmc.Sobol`, seeded:
the same N points on every run and in every worker; :func:`sobol_points`), mapped affinely onto the
box. A sample is addressed by its index alone, so a chunk of samples is made where it is evaluated.
The idle coordinates are held at home.
"""

from __future__ import annotations

import math
import warnings
from typing import NamedTuple

import numpy as np

from ..errors import ClosureError, InputError
from ..multibody import closed_chain as cc
from ..multibody.mechanism import Mechanism
from ..multibody.tree import TreeModel

SOBOL_SEED = 20261225
"""The seed of the Sobol sequence's scrambling (fixed: a run and its resume draw the same points)."""

PROBE_STEP = 0.02
"""rad or m: the probe's step along a motor without limits (:func:`probe_range`)."""

PROBE_SPAN = {"revolute": math.pi, "continuous": math.pi, "prismatic": 1.0}
"""How far from home (rad, m) the probe goes at most, each way, by joint type."""


class Sampling(NamedTuple):
    """How the samples are made.

    Attributes:
        kind: ``"grid"`` or ``"sobol"``.
        count: the number of samples (K^n for a grid).
        per_motor: K for a grid, 0 for Sobol.
        lower, upper: the motors' ranges (n_m,), rad or m, sidecar order.
        sources: per motor, where its range came from (``"--ranges"``, ``"limits"``, ``"probe"``).
    """

    kind: str
    count: int
    per_motor: int
    lower: np.ndarray
    upper: np.ndarray
    sources: tuple[str, ...]

    @property
    def motors(self) -> int:
        return len(self.lower)

    def points(self, start: int, count: int) -> np.ndarray:
        """Samples ``start`` .. ``start + count - 1``, (count, n_m), rad or m."""
        if self.kind == "grid":
            return grid_points(self.lower, self.upper, self.per_motor, start, count)
        return sobol_points(self.lower, self.upper, start, count)

    def points_at(self, idx: np.ndarray, block: int = 1 << 16) -> np.ndarray:
        """Samples ``idx`` (sorted indices), (len(idx), n_m): a grid's directly; a Sobol sequence's drawn
        once, in order, ``block`` points at a time by one generator, keeping the wanted ones (time
        linear in the last index, memory one block; :meth:`points` with its ``fast_forward`` per call
        would cost the square of the sample count over a run's chunks)."""
        idx = np.asarray(idx, dtype=np.int64)
        if self.kind == "grid" or not len(idx):
            u = np.stack(np.unravel_index(idx, (self.per_motor,) * self.motors), axis=1) / (self.per_motor - 1) \
                if self.kind == "grid" else np.zeros((0, self.motors))
            return self.lower + u * (self.upper - self.lower)
        from scipy.stats import qmc

        engine = qmc.Sobol(d=self.motors, scramble=True, seed=SOBOL_SEED)
        out, start, end = [], 0, int(idx[-1]) + 1
        lo = 0  # the first index of idx not taken yet
        with warnings.catch_warnings():  # as sobol_points
            warnings.simplefilter("ignore", UserWarning)
            while start < end:
                hi = int(np.searchsorted(idx, start + block))
                if hi == lo:  # nothing wanted in this block: skip it
                    engine.fast_forward(min(block, end - start))
                else:
                    u = engine.random(min(block, end - start))
                    out.append(u[idx[lo:hi] - start])
                lo, start = hi, start + block
        return self.lower + np.concatenate(out) * (self.upper - self.lower)



def grid_points(lower: np.ndarray, upper: np.ndarray, per_motor: int, start: int, count: int) -> np.ndarray:
    """Grid samples ``start`` .. ``start + count - 1`` of K = ``per_motor`` points per motor (the
    ends included), C order, (count, n_m)."""
    idx = np.unravel_index(np.arange(start, start + count), (per_motor,) * len(lower))
    u = np.stack(idx, axis=1) / (per_motor - 1)
    return lower + u * (upper - lower)


def sobol_points(lower: np.ndarray, upper: np.ndarray, start: int, count: int) -> np.ndarray:
    """Points ``start`` .. ``start + count - 1`` of the scrambled Sobol sequence in the box, (count, n_m)."""
    from scipy.stats import qmc

    engine = qmc.Sobol(d=len(lower), scramble=True, seed=SOBOL_SEED)
    if start:
        engine.fast_forward(start)
    with warnings.catch_warnings():  # balance properties need powers of two; any prefix is still low-discrepancy
        warnings.simplefilter("ignore", UserWarning)
        u = engine.random(count)
    return lower + u * (upper - lower)


def parse_ranges(text: str | None, mechanism: Mechanism) -> dict[str, tuple[float, float]]:
    """``--ranges JOINT=LO:HI,...`` -> motor name -> (lo, hi).

    Raises:
        InputError: a malformed item, a joint that is not a motor, or LO >= HI.
    """
    out: dict[str, tuple[float, float]] = {}
    if not text:
        return out
    for item in (x.strip() for x in text.split(",")):
        name, sep, span = item.rpartition("=")
        lo_text, colon, hi_text = span.partition(":")
        try:
            lo, hi = float(lo_text), float(hi_text)
        except ValueError:
            lo = hi = math.nan
        if not sep or not colon or not name or not (math.isfinite(lo) and math.isfinite(hi)):
            raise InputError(f"--ranges: expected JOINT=LO:HI[,JOINT=LO:HI...] (rad or m), got {item!r}")
        if name not in mechanism.motor_names:
            raise InputError(f"--ranges: {name!r} is not a motor of {mechanism.description.source} "
                             f"(motors: {', '.join(mechanism.motor_names)})")
        if not lo < hi:
            raise InputError(f"--ranges: {name}: expected LO < HI, got {lo:g}:{hi:g}")
        out[name] = (lo, hi)
    return out


def probe_range(tree: TreeModel, mechanism: Mechanism, motor: int,
                max_condition: float = cc.SINGULAR_CONDITION) -> tuple[float, float]:
    """The interval of motor ``motor`` (index among the motors) that closes by continuation from
    home, the other coordinates held: steps of :data:`PROBE_STEP` each way until Newton fails or
    the condition number passes ``max_condition``, at most :data:`PROBE_SPAN` from home."""
    s = mechanism.structure
    joint = mechanism.description.joints[s.motors[motor]]
    span = PROBE_SPAN.get(joint.type, 1.0)
    home = mechanism.home
    ends = []
    for direction in (-1.0, 1.0):
        q = home.copy()
        reached = 0.0
        for k in range(1, int(round(span / PROBE_STEP)) + 1):
            q_c = home[s.coordinates].copy()
            q_c[motor] += direction * k * PROBE_STEP
            try:
                q, J, _ = cc.close(tree, s, q, q_c)
                if cc.analyse(J, s.motors, nv=s.nv, idle=s.idle).condition > max_condition:
                    break
            except ClosureError:
                break
            reached = k * PROBE_STEP
        ends.append(home[s.motors[motor]] + direction * reached)
    return ends[0], ends[1]


def motor_ranges(mechanism: Mechanism, tree: TreeModel,
                 given: dict[str, tuple[float, float]]) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
    """(lower, upper, sources) of every motor: ``given``, else the URDF limits, else a probe.

    Raises:
        InputError: a motor whose range is empty (the probe found no motion about home).
    """
    lo_all, hi_all = mechanism.limits()
    lower, upper, sources = [], [], []
    for k, name in enumerate(mechanism.motor_names):
        j = mechanism.structure.motors[k]
        if name in given:
            lo, hi = given[name]
            src = "--ranges"
        elif np.isfinite(lo_all[j]) and np.isfinite(hi_all[j]) and lo_all[j] < hi_all[j]:
            lo, hi, src = float(lo_all[j]), float(hi_all[j]), "limits"
        else:
            lo, hi = probe_range(tree, mechanism, k)
            src = "probe"
            if not lo < hi:
                raise InputError(f"motor {name}: no limits and the probe found no assembled motion about home; "
                                 "give its range with --ranges")
        lower.append(lo)
        upper.append(hi)
        sources.append(src)
    return np.array(lower), np.array(upper), tuple(sources)


__all__ = ["PROBE_SPAN", "PROBE_STEP", "SOBOL_SEED", "Sampling", "grid_points", "motor_ranges", "parse_ranges",
           "probe_range", "sobol_points"]
