"""Closed-chain costs for ``icaro bench`` (issue 19's speed figures), measured, not judged.

- ``<robot>_<engine>_us``: µs per sample along the harmonic motion of :mod:`.motions` (closing the
  loops by continuation, then the constrained inverse dynamics: what ``icaro check`` times), for
  I.Ca.Ro. (``urdf/icaro.urdf`` with its parameter set's gravity, 15 joints, 12 rows) and
  :func:`~icaro.multibody.synthetic.five_bar_chain` (6) (30 joints, 36 rows);
- ``big_structure_s``: loading, assembling and analysing
  :func:`~icaro.multibody.synthetic.four_bar_ladder` (26) (78 joints, 26 loops) with the reference
  engine, from a start 0.05 rad off its assembled shape on every joint (the design pose itself
  would need no iteration).

- robots exported from CAD (the committed files of ``robots/cad/``, written by
  ``robots/cad/make_cad_robots.py``; skipped when the repository's ``robots/`` is not there):
  ``<robot>_<engine>_us`` along the harmonic motion for ``digit_leg`` (27 joints, 18 rows; issue 26's
  target 1 ms per sample) and ``leg_and_waist`` (42 joints, 30 rows; 2 ms), and
  ``cad_big_<engine>_s``: reading ``biped`` (78 joints, 10 loops) and building its mechanism with
  each engine's tree: assembly from q = 0, the pose CAD tools export (not assembled: max |r| 0.4 m),
  then the structure (2 s).

Every figure is the median of ``repeats`` runs, with min and max; the engines take turns within
each round of runs.
"""

from __future__ import annotations

import functools
import math
import time
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from ..multibody.description import describe, load_description
from ..multibody.mechanism import build_mechanism, tree_model
from ..multibody.synthetic import five_bar_chain, four_bar_ladder
from .._timing import put_timing, range_cell, timing_stats
from . import motions
from ..multibody.registry import choose_engines
from .run import timed_inverse_dynamics


CAD_ROBOTS = Path(__file__).resolve().parents[2] / "robots" / "cad"
"""The folder of the CAD-export test robots (the repository's ``robots/cad``)."""
CAD_TIMED = (("digit_leg", "Digit-like leg"), ("leg_and_waist", "leg and waist"))
CAD_BIG = "biped"


def _per_sample(trees: dict, m, motion, repeats: int, samples: int) -> dict[str, list[float]]:
    """µs per sample of :func:`.run.timed_inverse_dynamics` in each engine, ``repeats`` rounds, the
    engines in turn within each round (a change of the machine's speed falls on every engine alike)."""
    runs: dict[str, list[float]] = {e: [] for e in trees}
    for _ in range(repeats):
        for e, tree in trees.items():
            runs[e].append(1e6 * timed_inverse_dynamics(tree, m, motion)[2] / samples)
    return runs


def cad_costs(names: Sequence[str], reference: str, out: dict, *, samples: int, repeats: int,
              progress: Callable[[str], None]) -> None:
    """The CAD robots' figures (module docstring) into ``out``; nothing when ``robots/cad`` is absent."""
    if not (CAD_ROBOTS / f"{CAD_BIG}.urdf").is_file():
        progress(f"closed chain: {CAD_ROBOTS} not found, the CAD robots are skipped")
        return
    for label, _ in CAD_TIMED:
        m = build_mechanism(load_description(CAD_ROBOTS / f"{label}.urdf"), engine=reference)
        motion = motions.harmonic(m, samples=samples, duration=2.0)
        out[f"{label}_joints"], out[f"{label}_rows"] = m.nv, m.structure.rows
        progress(f"closed chain: {label} ({m.nv} joints, {m.structure.rows} rows), {', '.join(names)}")
        runs = _per_sample({e: tree_model(m, e) for e in names}, m, motion, repeats, samples)
        for e in names:
            put_timing(out, f"{label}_{e}_us", timing_stats(runs[e]))
    path = CAD_ROBOTS / f"{CAD_BIG}.urdf"
    times: dict[str, list[float]] = {e: [] for e in names}
    for _ in range(repeats):
        for e in names:
            t0 = time.perf_counter()
            d = load_description(path)
            m = build_mechanism(d, home=np.zeros(d.nv), engine=e)  # from q = 0: not assembled (residual 0.4)
            times[e].append(time.perf_counter() - t0)
    out.update(cad_big_joints=m.nv, cad_big_loops=len(m.description.closures), cad_big_rows=m.structure.rows)
    progress(f"closed chain: loading and structure of {CAD_BIG} ({m.nv} joints), {', '.join(names)}")
    for e in names:
        put_timing(out, f"cad_big_{e}_s", timing_stats(times[e]))


def closed_chain_costs(engines: Sequence[str] | None = None, *, samples: int = 101, repeats: int = 3,
                       progress: Callable[[str], None] = lambda s: None) -> dict:
    """The figures of the module docstring, as a dict (keys as there; ``*_range`` = [min, max])."""
    from ..icaro_robot.closure import description as icaro_description
    from ..params import load_params

    params = load_params()
    reference, names, _ = choose_engines(engines)  # EngineError if one named (or the reference) cannot run
    chain = five_bar_chain(6)
    robots = {"icaro": icaro_description(params),
              "chain30": describe(chain.urdf(), chain.sidecar())}
    out: dict = {"engines": list(names), "samples": samples, "repeats": repeats}
    for label, desc in robots.items():
        m = build_mechanism(desc, engine=reference)
        motion = motions.harmonic(m, samples=samples, duration=2.0)
        out[f"{label}_joints"], out[f"{label}_rows"] = m.nv, m.structure.rows
        progress(f"closed chain: {label} ({m.nv} joints, {m.structure.rows} rows), {', '.join(names)}, "
                 f"{samples} samples, {repeats} rounds")
        runs = _per_sample({e: tree_model(m, e) for e in names}, m, motion, repeats, samples)
        for e in names:
            put_timing(out, f"{label}_{e}_us", timing_stats(runs[e]))
    ladder = four_bar_ladder(26)
    desc = describe(ladder.urdf(), ladder.sidecar())
    working = ladder.working()
    start = {j.name: working[j.name] + 0.05 * math.sin(3.0 * k) for k, j in enumerate(desc.joints)}
    progress(f"closed chain: structure and assembly of {desc.nv} joints, {len(desc.closures)} loops ({reference})")
    runs, residual = [], math.nan
    for _ in range(repeats):
        t0 = time.perf_counter()
        m = build_mechanism(describe(ladder.urdf(), ladder.sidecar()), home=start, engine=reference)
        runs.append(time.perf_counter() - t0)
        residual = m.home_residual
    out.update(big_joints=desc.nv, big_loops=len(desc.closures))
    put_timing(out, "big_structure_s", timing_stats(runs))
    out.update(big_residual=float(residual), big_mobility=int(m.mobility))
    cad_costs(names, reference, out, samples=samples, repeats=repeats, progress=progress)
    return out


def format_rows(r: dict) -> list[str]:
    """Markdown rows (``| measurement | median | min – max |``) of :func:`closed_chain_costs`."""
    rng = functools.partial(range_cell, r)
    lines = []
    for label, what in (("icaro", "I.Ca.Ro."), ("chain30", "five-bar chain")):
        for e in r["engines"]:
            k = f"{label}_{e}_us"
            lines.append(f"| closed chain, {what} ({r[label + '_joints']} joints, {r[label + '_rows']} rows), {e}, "
                         f"close + inverse dynamics (µs/sample) | {r[k]:.4g} | {rng(k)} |")
    lines.append(f"| closed chain, structure and assembly of {r['big_joints']} joints, {r['big_loops']} loops (s; "
                 f"residual {r['big_residual']:.1e}) | {r['big_structure_s']:.3g} | {rng('big_structure_s')} |")
    for label, what in CAD_TIMED:
        for e in r["engines"]:
            k = f"{label}_{e}_us"
            if k in r:
                lines.append(f"| CAD export, {what} ({r[label + '_joints']} joints, {r[label + '_rows']} rows), {e}, "
                             f"close + inverse dynamics (µs/sample) | {r[k]:.4g} | {rng(k)} |")
    for e in r["engines"]:
        k = f"cad_big_{e}_s"
        if k in r:
            lines.append(f"| CAD export, {CAD_BIG} ({r['cad_big_joints']} joints, {r['cad_big_loops']} loops), {e}, "
                         f"loading, assembly from q = 0 and structure (s) | {r[k]:.3g} | {rng(k)} |")
    return lines


__all__ = ["CAD_ROBOTS", "cad_costs", "closed_chain_costs", "format_rows"]
