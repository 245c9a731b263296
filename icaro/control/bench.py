"""The control loop's cost, for ``icaro bench``: each controller's call along the harmonic
reference (the paper model's share of a control period) and one plant period (RK4 step of the
Pinocchio plant), as the median of repeated runs in the same process as the rest of the benchmark.
Nothing here asserts a time."""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from ..params import Params
from .._timing import put_timing, timing_stats
from .controllers import CONTROLLERS, make_controller
from .interface import Reference


def loop_costs(model_params: Params, plant_params: Params, *, calls: int = 1000, repeats: int = 5,
               rate_hz: float = 1000.0) -> dict[str, Any]:
    """µs per call of every built-in controller, µs per plant period, and each controller's share
    of the control period (1 / ``rate_hz``).

    The states are the harmonic validation case's, resampled at ``calls`` instants; the controller
    reads the reference itself as its measurement (the cost does not depend on the error).
    """
    from ..validation.cases import load_cases  # the motion only: the case file's law
    from .plant import PinocchioPlant

    (case,) = load_cases(["harmonic"])
    traj = case.trajectory(model_params, samples=max(calls, 100))
    refs = [Reference(traj.qa[k], traj.qda[k], traj.qdda[k]) for k in range(calls)]
    period_us = 1e6 / rate_hz
    out: dict[str, Any] = {"calls": calls, "repeats": repeats, "rate_hz": rate_hz, "controllers": {}}
    for name in CONTROLLERS:
        ctrl = make_controller(name, model_params)
        ctrl(0.0, refs[0].qa, refs[0].qda, refs[0])  # warm-up: caches
        runs = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            for k, r in enumerate(refs):
                ctrl(k / rate_hz, r.qa, r.qda, r)
            runs.append((time.perf_counter() - t0) / calls * 1e6)
        st = timing_stats(runs)
        out["controllers"][name] = {"us_per_call": st["median"], "range": [st["min"], st["max"]],
                                    "share_of_period": st["median"] / period_us}
    plant = PinocchioPlant(plant_params)
    plant.assemble(traj.qa[0], traj.qda[0])
    tau = np.zeros(3)
    steps = max(calls // 10, 20)
    runs = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        plant.integrate(tau, 1.0 / rate_hz, steps)
        runs.append((time.perf_counter() - t0) / steps * 1e6)
        plant.assemble(traj.qa[0], traj.qda[0])
    put_timing(out, "plant_step_us", timing_stats(runs))
    return out


def format_rows(r: dict[str, Any]) -> list[str]:
    """Rows for the benchmark's Markdown table."""
    rows = [f"| controller {name}, one call of the {r['rate_hz']:g} Hz loop (µs; share of the period) | "
            f"{c['us_per_call']:.3g} ({100 * c['share_of_period']:.2g} %) | {c['range'][0]:.3g} – {c['range'][1]:.3g} |"
            for name, c in r["controllers"].items()]
    lo, hi = r["plant_step_us_range"]
    rows.append(f"| plant (Pinocchio), one RK4 period of the loop (µs) | {r['plant_step_us']:.4g} | {lo:.4g} – {hi:.4g} |")
    return rows
