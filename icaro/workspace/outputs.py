"""``icaro workspace``'s machine-readable outputs and its terminal summary.

The output folder:

- ``dataset/part-<chunk>.parquet``: one row per sample, the columns of
  :func:`icaro.workspace.evaluate.evaluate_chunk` (read it with ``pandas.read_parquet(OUT /
  "dataset")``); ``map/``: the report's map over two motors (the others at home), the same
  columns; ``crosscheck/<engine>/``: the cross-checked samples as each other engine computed them.
- ``summary.json`` (:func:`summary`): the robot, the sampling, the counts (assembled on home's
  branch, on another branch, not assembled, singular), the worst motor force and where, the
  agreement of the engines, the speed (samples per second, per worker) and the machine it was
  measured on (``machine``: its cores, processor, versions and the load average at the start and at
  the end of the samples' computation, :func:`icaro._machine.machine`).
- ``report.html``, ``report.pdf`` (:mod:`.report`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .._files import finite_or_none as _num, to_json
from .._machine import machine
from ..multibody.registry import distributions
from .._report import text_table
from .evaluate import STATUS_HOME, force_columns, motor_columns
from .run import WorkspaceResult, counts


def worst_forces(result: WorkspaceResult) -> list[dict]:
    """Per motor: the largest |static force| over the samples on home's branch, where, and the
    largest bound when velocities or accelerations were given."""
    p, d = result.problem, result.data
    home = d[d["status"] == STATUS_HOME]
    out = []
    mcols = motor_columns(p)
    for k, name in enumerate(p.mechanism.motor_names):
        col = force_columns(p)[k]
        entry: dict = {"motor": name, "column": col}
        if len(home):
            i = int(np.nanargmax(np.abs(home[col].to_numpy())))
            row = home.iloc[i]
            entry.update(static=_num(row[col]), sample=int(row["sample"]),
                         at={c: float(row[c]) for c in mcols})
            if p.dynamic:
                lo, hi = force_columns(p, "_min")[k], force_columns(p, "_max")[k]
                bound = np.maximum(np.abs(home[lo].to_numpy()), np.abs(home[hi].to_numpy()))
                j = int(np.nanargmax(bound))
                entry.update(bound=_num(bound[j]), bound_sample=int(home.iloc[j]["sample"]),
                             bound_at={c: float(home.iloc[j][c]) for c in mcols})
        out.append(entry)
    return out


def speed(result: WorkspaceResult) -> dict:
    t = result.timing
    computed = t["task_samples"].get("part", 0)
    busy = t["task_seconds"].get("part", 0.0)
    cpu = t["task_cpu_seconds"].get("part", 0.0)
    all_samples = sum(t["task_samples"].values())
    return {"workers": result.workers, "runner": result.runner, "chunk": result.chunk, "tasks": t["tasks"],
            "partitions_resumed": result.resumed, "samples_computed": computed,
            "wall_seconds": _num(t["wall_seconds"]),
            "samples_per_second": _num(all_samples / t["wall_seconds"]) if t["wall_seconds"] > 0 and all_samples else None,
            "samples_per_second_per_worker": _num(computed / busy) if busy > 0 else None,
            "samples_per_cpu_second": _num(computed / cpu) if cpu > 0 else None,
            "worker_seconds": {k: _num(v) for k, v in t["workers"].items()}}


def summary(result: WorkspaceResult, notes: tuple[str, ...] = ()) -> dict:
    p, s = result.problem, result.sampling
    m = p.mechanism
    c = counts(result)
    n = max(c["samples"], 1)
    home = result.data["status"].to_numpy() == STATUS_HOME
    cond = result.data["condition"].to_numpy()[home]
    return {
        "robot": {"name": m.name, "urdf": m.description.source, "motors": list(m.motor_names),
                  "idle": list(m.idle_names), "end": p.end, "gravity": [float(g) for g in m.description.gravity],
                  "home": dict(zip(m.joint_names, map(float, m.home))), "reference": p.engine},
        "sampling": {"kind": s.kind, "samples": s.count, "per_motor": s.per_motor or None,
                     "ranges": {name: [float(lo), float(hi)] for name, lo, hi in zip(m.motor_names, s.lower, s.upper)},
                     "range_sources": dict(zip(m.motor_names, s.sources)),
                     "velocity": p.velocity, "acceleration": p.acceleration},
        "counts": c,
        "fractions": {"assembled": c["home"] / n, "other_branch": c["other"] / n, "not_assembled": c["none"] / n,
                      "not_reached": c["unreached"] / n,
                      "singular": c["singular"] / n, "parallel_singular": c["parallel"] / n,
                      "serial_singular": c["serial"] / n},
        "condition": {"min": _num(np.min(cond)) if cond.size else None,
                      "median": _num(np.median(cond)) if cond.size else None,
                      "max": _num(np.max(cond)) if cond.size else None},
        "worst_motor_force": worst_forces(result),
        "agreement": {"tolerance": result.tolerance, "passed": result.passed,
                      "engines": {a.engine: {"samples": a.samples, "compared": a.compared,
                                             "status_mismatches": a.status_mismatches, "max_error": _num(a.max_error),
                                             "sigma_max_relative": _num(a.sigma_max_relative), "passed": a.passed}
                                  for a in result.agreements}},
        "speed": speed(result),
        "machine": machine(distributions((p.engine, *(a.engine for a in result.agreements))),
                           load_start=result.timing.get("load_average_start")),
        "notes": list(notes),
    }


def write_summary(result: WorkspaceResult, path: Path, notes: tuple[str, ...] = ()) -> None:
    path.write_text(to_json(summary(result, notes)), encoding="utf-8")


def format_result(result: WorkspaceResult, notes: tuple[str, ...] = ()) -> str:
    """The terminal summary."""
    sm = summary(result, notes)
    c, f = sm["counts"], sm["fractions"]
    lines = [f"{result.problem.mechanism.name}: {c['samples']} samples ({result.sampling.kind}), "
             f"{f['assembled']:.1%} on home's branch, {f['other_branch']:.1%} on another, "
             f"{f['not_assembled']:.1%} not assembled, {f['not_reached']:.1%} not reached; singular: {c['parallel']} parallel, {c['serial']} serial"]
    rows = []
    for w in sm["worst_motor_force"]:
        rows.append([w["motor"], "-" if w.get("static") is None else f"{w['static']:.4g}",
                     "-" if w.get("bound") is None else f"{w['bound']:.4g}",
                     ", ".join(f"{v:.4g}" for v in w.get("at", {}).values())])
    lines += text_table(("motor", "worst static force", "worst bound", "at (motors)"), rows, right_from=1)
    for a in result.agreements:
        lines.append(f"agreement {result.problem.engine}/{a.engine}: {a.max_error:.2e} over {a.compared} samples, "
                     f"{a.status_mismatches} status mismatches: {'passed' if a.passed else 'FAILED'}")
    sp = sm["speed"]
    if sp["samples_per_second_per_worker"]:
        lines.append(f"speed: {sp['samples_per_second_per_worker']:.0f} samples/s per worker, "
                     f"{sp['samples_per_second'] or 0:.0f} samples/s in all ({result.runner})")
    lines += [f"note: {n}" for n in notes]
    lines.append(f"gate (tolerance {result.tolerance:g}): {'passed' if result.passed else 'FAILED'}")
    return "\n".join(lines)


__all__ = ["format_result", "speed", "summary", "worst_forces", "write_summary"]
