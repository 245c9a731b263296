"""``icaro check``'s machine-readable outputs: summary.json and one CSV per engine.

- ``<engine>.csv``: one row per sample; columns ``t`` (s), ``q_<joint>`` for every joint of the
  tree in URDF order (rad or m), ``qd_<c>``, ``qdd_<c>``, ``tau_<c>`` for every independent
  coordinate c (motors, then idle joints; rad/s or m/s, rad/s² or m/s², N m or N), and
  ``closure_residual`` (max |r| of the closure rows, m or rad).
- ``summary.json``: the robot's structure (each closure's tree links ``frames``, the frames as the
  file named them ``names``, their ``kinds``: link, joint, fixed joint or site, and the ``source``
  it was read from; the reader's ``notes``), the coordinates, each engine's figures, the agreement,
  the idle forces, the ``--model``'s error, the gate and the machine its times were measured on
  (``machine``, :func:`icaro._machine.machine`: the load average when the summary is written)
  (:func:`summary`).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .._files import to_json
from .._machine import machine
from ..multibody.registry import distributions
from .run import CheckResult, engine_regularisation


def _num(x: float | None) -> float | None:
    return None if x is None or not math.isfinite(float(x)) else float(x)


def structure(result: CheckResult) -> dict:
    """The robot's part of summary.json."""
    m = result.mechanism
    s = m.structure
    return {"name": m.name, "urdf": m.description.source, "joints": list(m.joint_names),
            "fixed_joints": [j.name for j in m.description.fixed_joints],
            "closures": [{"frames": [c.frame_a, c.frame_b], "type": c.kind, "names": list(c.names),
                          "kinds": [m.description.frames[n].kind if n in m.description.frames else "link"
                                    for n in c.names],
                          "source": c.source} for c in m.description.closures],
            "notes": list(m.description.notes),
            "constraint_rows": s.rows, "constraint_rank": s.rank, "redundant_rows": s.rows - s.rank,
            "mobility": m.mobility, "motors": list(m.motor_names), "idle": list(m.idle_names),
            "massless_bodies": list(m.massless_bodies),
            "condition_at_home": _num(s.condition), "home_residual": _num(m.home_residual),
            "home": dict(zip(m.joint_names, map(float, m.home))),
            "gravity": [float(g) for g in m.description.gravity]}


def summary(result: CheckResult) -> dict:
    """summary.json (module docstring): every figure of the run."""
    m = result.mechanism
    engines = {}
    for name, r in result.engines.items():
        err = result.errors.get(name)
        engines[name] = {
            "max_error": 0.0 if name == result.reference else _num(float(np.max(err))),
            "max_error_per_coordinate": None if err is None else dict(zip(m.coordinate_names,
                                                                          map(_num, np.max(err, axis=0)))),
            "closure_residual": _num(float(np.max(r.motion.residual))),
            "round_trip": _num(r.round_trip),
            "native_forward_deviation_m": _num(r.native_forward_deviation_m),
            "energy_residual": _num(r.energy_residual),
            "native_max_error": _num(r.native_max_error),
            "us_per_sample": _num(r.us_per_sample),
            "condition_max": _num(float(np.max(r.motion.condition))),
            "native_regularisation": _num(r.native_regularisation),
            "regularisation": engine_regularisation(name),
            "notes": list(r.notes)}
    motion = result.motion
    out = {
        "robot": structure(result),
        "coordinates": list(m.coordinate_names),
        "motion": {"kind": motion.kind, "samples": int(len(motion.t)), "t_start": float(motion.t[0]),
                   "t_end": float(motion.t[-1])},
        "reference": result.reference,
        "engines": engines,
        "engine_failures": dict(result.failures),
        "engine_agreement": {k: _num(v) for k, v in result.agreement.items()},
        "engine_agreement_worst": None if not result.agreement else
        max(result.agreement.items(), key=lambda kv: kv[1] if math.isfinite(kv[1]) else math.inf)[0],
        "idle_force_max": _num(result.idle_force_max()),
        "idle_forces": {name: _num(float(np.max(np.abs(result.reference_result.inverse.tau[:, k]))))
                        for k, name in enumerate(m.coordinate_names) if k >= len(m.motor_names)},
        "idle_force_relative": _num(result.idle_force_max() / result.motor_force_max())
        if result.motor_force_max() > 0 else None,
        "motor_force_max": _num(result.motor_force_max()),
        "model": None if result.model_name is None else {
            "function": result.model_name, "max_error": _num(float(np.max(result.model_error))),
            "max_error_per_coordinate": dict(zip(m.coordinate_names, map(_num, np.max(result.model_error, axis=0))))},
        "gate": {"tolerance": result.tolerance, "passed": result.passed,
                 "checks": "every engine pair's eq. 48 per coordinate, every engine's round trip"
                           + (", the model's eq. 48" if result.model_name else "")},
        "notes": list(result.notes),
        "machine": machine(distributions(tuple(result.engines))),
    }
    return out


def write_summary(result: CheckResult, path: Path) -> None:
    """summary.json at ``path`` (in the folder :func:`icaro._output.output_directory` gives)."""
    path.write_text(to_json(summary(result)), encoding="utf-8")


def engine_frame(result: CheckResult, engine: str):
    """The CSV of ``engine`` as a pandas DataFrame (module docstring)."""
    import pandas as pd

    m, r = result.mechanism, result.engines[engine]
    cols: dict[str, np.ndarray] = {"t": result.motion.t}
    for k, name in enumerate(m.joint_names):
        cols[f"q_{name}"] = r.motion.q[:, k]
    c = m.structure.coordinates
    for k, name in enumerate(m.coordinate_names):
        cols[f"qd_{name}"] = r.motion.v[:, c[k]]
    for k, name in enumerate(m.coordinate_names):
        cols[f"qdd_{name}"] = r.motion.a[:, c[k]]
    for k, name in enumerate(m.coordinate_names):
        cols[f"tau_{name}"] = r.inverse.tau[:, k]
    cols["closure_residual"] = r.motion.residual
    return pd.DataFrame(cols)


def write_csvs(result: CheckResult, folder: Path) -> list[str]:
    """One ``<engine>.csv`` per engine in ``folder``; the file names."""
    names = []
    for engine in result.engines:
        engine_frame(result, engine).to_csv(folder / f"{engine}.csv", index=False, float_format="%.17g")
        names.append(f"{engine}.csv")
    return names


__all__ = ["engine_frame", "structure", "summary", "write_csvs", "write_summary"]
