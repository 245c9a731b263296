"""``icaro simulate``'s costs for ``icaro bench``, measured, not judged.

For I.Ca.Ro. (``urdf/icaro.urdf``'s description with its parameter set's gravity, 15 joints, 12
rows) and :func:`~icaro.multibody.synthetic.five_bar_chain` (6) (30 joints, 36 rows), passive
motion from rest at home over :data:`SPAN` s:

- ``<robot>_<engine>_us_step``: µs per accepted step of the error-controlled integration through
  the shared algebra (:func:`.integrate.integrate`, DOP853 at :data:`RTOL`), and
  ``<robot>_<engine>_s_per_s``: wall seconds per simulated second;
- ``<robot>_pinocchio_native_us_step`` and ``..._s_per_s``: the same of Pinocchio's own
  ``constraintDynamics`` stepping (its ``native_forward``: RK4 at :data:`NATIVE_DT`, four
  constraintDynamics calls per step) on the same robot in the same run.

Every figure is the median of ``repeats`` runs (min and max kept); the engines take turns within
each round.
"""

from __future__ import annotations

import functools
import time
from typing import Callable, Sequence

import numpy as np

from .._timing import put_timing, range_cell, timing_stats
from ..multibody.registry import REFERENCE_ENGINE

SPAN = 0.2
"""s of simulated motion per run."""

RTOL = 1e-9
ATOL = 1e-11
NATIVE_DT = 1e-3
"""s: Pinocchio's native RK4 step."""


def simulate_costs(engines: Sequence[str] | None = None, *, repeats: int = 3,
                   progress: Callable[[str], None] = lambda s: None) -> dict:
    """The figures of the module docstring, as a dict (``*_range`` = [min, max])."""
    from ..check.run import choose_engines
    from ..multibody.description import describe
    from ..icaro_robot.closure import description as icaro_description
    from ..multibody.mechanism import build_mechanism, tree_model
    from ..multibody import adapter
    from ..multibody.synthetic import five_bar_chain
    from ..params import load_params
    from .forces import checked, no_forces
    from .integrate import integrate

    reference, names, _ = choose_engines(engines)
    native_forward = adapter(reference, "native").native_forward  # the reference's own closed-loop path
    chain = five_bar_chain(6)
    robots = {"icaro": icaro_description(load_params()), "chain30": describe(chain.urdf(), chain.sidecar())}
    out: dict = {"engines": list(names), "span_s": SPAN, "rtol": RTOL, "repeats": repeats}
    t_out = np.linspace(0.0, SPAN, 11)
    for label, desc in robots.items():
        m = build_mechanism(desc, engine=reference)
        out[f"{label}_joints"], out[f"{label}_rows"] = m.nv, m.structure.rows
        progress(f"simulate: {label} ({m.nv} joints, {m.structure.rows} rows), {', '.join(names)}, {SPAN:g} s, "
                 f"{repeats} rounds")
        trees = {e: tree_model(m, e) for e in names}
        forces = checked(no_forces, m.nv)
        step: dict[str, list[float]] = {e: [] for e in names}
        per_s: dict[str, list[float]] = {e: [] for e in names}
        steps: dict[str, int] = {}
        native_step, native_per_s = [], []
        pin_tree = tree_model(m, reference) if reference in names else None  # the reference's native path
        zero = np.zeros(m.nv)
        for _ in range(repeats):
            for e in names:
                run = integrate(trees[e], m, m.home, np.zeros(m.mobility), forces, t_out, rtol=RTOL, atol=ATOL,
                                limits=False)
                steps[e] = run.steps
                step[e].append(1e6 * run.seconds / max(run.steps, 1))
                per_s[e].append(run.seconds / float(run.t[-1]))
            if pin_tree is not None:
                t0 = time.perf_counter()
                native_forward(pin_tree, m.home, zero, lambda t: zero, NATIVE_DT, SPAN)
                s = time.perf_counter() - t0
                native_step.append(1e6 * s / round(SPAN / NATIVE_DT))
                native_per_s.append(s / SPAN)
        for e in names:
            put_timing(out, f"{label}_{e}_us_step", timing_stats(step[e]))
            put_timing(out, f"{label}_{e}_s_per_s", timing_stats(per_s[e]))
            out[f"{label}_{e}_steps"] = steps[e]
        if native_step:
            put_timing(out, f"{label}_{reference}_native_us_step", timing_stats(native_step))
            put_timing(out, f"{label}_{reference}_native_s_per_s", timing_stats(native_per_s))
    return out


def format_rows(r: dict) -> list[str]:
    """Markdown rows (``| measurement | median | min – max |``) of :func:`simulate_costs`."""
    rng = functools.partial(range_cell, r)
    lines = []
    for label, what in (("icaro", "I.Ca.Ro."), ("chain30", "five-bar chain")):
        head = f"simulate, {what} ({r[label + '_joints']} joints, {r[label + '_rows']} rows)"
        for e in r["engines"]:
            k = f"{label}_{e}_us_step"
            lines.append(f"| {head}, {e}, DOP853 rtol {r['rtol']:g} ({r[f'{label}_{e}_steps']} steps / "
                         f"{r['span_s']:g} s): µs/step | {r[k]:.4g} | {rng(k)} |")
            k = f"{label}_{e}_s_per_s"
            lines.append(f"| {head}, {e}: wall s per simulated s | {r[k]:.3g} | {rng(k)} |")
        k = f"{label}_{REFERENCE_ENGINE}_native_us_step"
        if k in r:
            lines.append(f"| {head}, Pinocchio's own constraintDynamics RK4 at {NATIVE_DT * 1e3:g} ms: µs/step | "
                         f"{r[k]:.4g} | {rng(k)} |")
            k = f"{label}_{REFERENCE_ENGINE}_native_s_per_s"
            lines.append(f"| {head}, Pinocchio's own constraintDynamics: wall s per simulated s | {r[k]:.3g} | "
                         f"{rng(k)} |")
    return lines


__all__ = ["simulate_costs", "format_rows"]
