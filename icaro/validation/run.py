"""Run validation cases: the same actuated-joint motion through the paper's model and the multibody
model, the metrics of :mod:`.metrics`, and the outputs (CSV, summary.json, figures, reports), written
atomically.

Output folder layout (written through :func:`icaro._output.output_directory`)::

    summary.json            the run's summary (schema in :func:`.results.summary_dict`)
    <case>.csv              per sample, the columns of :data:`.results.CSV_COLUMNS`
    <case>_eq51.csv         per sample: t, tau_M_i, tau_Mdiag_i, err51_i (eq. 51)
    <case>_engines.csv      per sample: t, tau_<engine>_i, native_<engine>_i of every engine run
    figures/<case>_*.png    the figures of the report
    report.html, report.pdf
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from .._files import to_json
from .._output import output_directory
from .._resources import available_memory
from .._terminal import fit_terminal
from ..multibody import REFERENCE_ENGINE
from ..params import Params
from .trajectories import Trajectory
from . import metrics
from .cases import Case
from .results import DEFAULT_GATE, CaseResult, engines_frame, eq51_frame, results_frame, summary_dict


BYTES_PER_SAMPLE = 4096
"""Memory a validation run needs per sample, all outputs and figures included: measured at about
2 KiB (peak resident memory of the harmonic case at 1e5 samples with figures), doubled."""

PROGRESS_BLOCK = 20_000
"""Samples per block of the multibody engine's loop; a longer case reports its progress per block."""


FIGURE_KEYS = ("error", "contributions", "diagonal_mass", "robot", "motion", "engines", "native")
"""The figures a case may have in ``figures/<case>_<key>.png`` (:mod:`.report`)."""

CASE_FILES = ("{case}.csv", "{case}_eq51.csv", "{case}_engines.csv",
              *(f"figures/{{case}}_{key}.png" for key in FIGURE_KEYS))
"""Every file a case writes, as a pattern of its name (the module docstring's layout)."""


def check_output_names(cases: Sequence[Case]) -> None:
    """Refuse, before any work, cases whose output files would collide (``harmonic`` and
    ``harmonic_eq51`` would both write ``harmonic_eq51.csv``): every name is unique by construction.

    Raises:
        CaseError: naming both case files and the file they would share.
    """
    from ..errors import CaseError

    owner: dict[str, Case] = {}
    for case in cases:
        for pattern in CASE_FILES:
            name = pattern.format(case=case.name)
            first = owner.setdefault(name, case)
            if first.name != case.name:
                raise CaseError(f"cases {first.name!r} ({first.path}) and {case.name!r} ({case.path}) would both "
                                f"write {name}; rename one of the two case files")


def sample_budget() -> int:
    """How many samples a run may hold in all on this machine (60 % of the memory available now)."""
    return int(0.6 * available_memory() / BYTES_PER_SAMPLE)


def run_case(case: Case, params: Params, multibody_params: Params | None = None, *,
             gate: float = DEFAULT_GATE, samples: int | None = None,
             trajectory: Trajectory | None = None, engines: Sequence[str] | None = None,
             forward: bool = True, progress: Callable[[str], None] | None = None) -> CaseResult:
    """Drive the paper's model and every engine with the case's motion and compute the metrics.

    Args:
        case: the case.
        params: the paper's model's parameters (the case's ``paper_model_neglects`` removed).
        multibody_params: the multibody model's (default ``params``; its ``multibody_neglects``
            removed).
        gate: the bound on max_t ε_i (eq. 48).
        samples: resample the motion at this many instants (default: the case's dt).
        trajectory: the case's motion, if already generated (``case.trajectory(params, samples=...)``).
        progress: called with a line per block of :data:`PROGRESS_BLOCK` samples of a long case.
        engines: the engines to run (:func:`.engines.resolve_engines`; default every installed
            one); the reference (Pinocchio) always runs, its forces are ``tau_multibody``.
        forward: also cross-validate the forward dynamics (:mod:`.forward`) over the case's first
            :data:`.forward.WINDOW_S` seconds, independent of ``samples``.

    Raises:
        ReachError: the motion leaves the workspace or the legs' reach.
        EngineError: an engine asked for is unknown or not installed.
    """
    from .. import icaro_robot, multibody
    from ..paper import dynamics as paper_dynamics
    from . import engines as engines_mod, forward as forward_mod

    names = engines_mod.resolve_engines(engines)

    pm = case.paper_model_params(params)
    pr = case.multibody_params(multibody_params or params)
    t0 = time.perf_counter()
    traj = case.trajectory(params, samples=samples) if trajectory is None else trajectory
    t1 = time.perf_counter()
    forces = paper_dynamics.inverse_dynamics(pm, traj.qa, traj.qda, traj.qdda, variant="full")
    diag = paper_dynamics.inverse_dynamics(pm, traj.qa, traj.qda, traj.qdda, variant="diagonal_mass")
    t_paper = time.perf_counter()
    reference = icaro_robot.engine(multibody.REFERENCE_ENGINE)
    reference.inverse_dynamics(pr, traj.qa[:1], traj.qda[:1], traj.qdda[:1])  # model build and cache, untimed
    t2 = time.perf_counter()
    n = traj.t.size
    tau_multibody = np.empty((n, 3))
    for start in range(0, n, PROGRESS_BLOCK):
        sl = slice(start, start + PROGRESS_BLOCK)
        tau_multibody[sl] = reference.inverse_dynamics(pr, traj.qa[sl], traj.qda[sl], traj.qdda[sl])
        if progress is not None and n > PROGRESS_BLOCK:
            progress(f"    {case.name}: multibody engine, {min(start + PROGRESS_BLOCK, n)}/{n} samples")
    t3 = time.perf_counter()
    runs = engines_mod.run_engines(names, pr, traj.qa, traj.qda, traj.qdda, np.asarray(forces.total),
                                   reference_tau=tau_multibody, reference_seconds=t3 - t2)
    t4 = time.perf_counter()
    fwd = {}
    if forward:
        grid = forward_mod.stage_grid(case, params)
        fwd = {name: forward_mod.cross_validate(name, grid, pm, pr, gated=case.gated) for name in names}
    t5 = time.perf_counter()
    return CaseResult(
        case=case, trajectory=traj,
        tau_paper=np.asarray(forces.total), tau_multibody=tau_multibody,
        tau_M=np.asarray(forces.inertia), tau_V=np.asarray(forces.coriolis), tau_G=np.asarray(forces.gravity),
        tau_M_diag=np.asarray(diag.inertia),
        eps=runs[multibody.REFERENCE_ENGINE].eps,  # eq. 48 of the reference, computed by run_engines
        eps51=metrics.eq51_error(forces.inertia, diag.inertia),
        params_paper=pm, params_multibody=pr, gate=gate,
        timing={"trajectory": t1 - t0, "paper": t_paper - t1, "multibody": t3 - t2, "engines": t4 - t3,
                "forward": t5 - t4},
        engines=runs, forward=fwd,
    )


def run_validation(cases: Sequence[Case], params: Params, multibody_params: Params | None = None, *,
                   out: str | Path, gate: float = DEFAULT_GATE, samples: int | None = None,
                   figures: bool = True, progress: Callable[[str], None] | None = None,
                   engines: Sequence[str] | None = None, forward: bool = True) -> dict[str, Any]:
    """Run ``cases`` and write every output to ``out`` atomically; returns the summary.

    ``engines`` and ``forward`` as in :func:`run_case`.

    Raises:
        IcaroError: a case's motion is refused, or an engine is unknown or not installed (nothing
            is written; an existing ``out`` is kept).
    """
    from .engines import resolve_engines

    say = progress or (lambda _msg: None)
    start = time.perf_counter()
    check_output_names(cases)
    # Every motion first: a refused one (out of reach, too coarse, or more samples than the memory
    # can hold, all cases together) fails the run before any model is evaluated.
    budget = sample_budget()
    motions = []
    for case in cases:
        case.paper_model_params(params), case.multibody_params(multibody_params or params)  # CaseError now, not later
        motions.append(case.trajectory(params, samples=samples, max_samples=budget))
        budget -= motions[-1].t.size
    names = resolve_engines(engines)
    with output_directory(out, command="validate") as tmp:
        results = []
        for k, (case, motion) in enumerate(zip(cases, motions), 1):
            r = run_case(case, params, multibody_params, gate=gate, samples=samples, trajectory=motion,
                         engines=names, forward=forward, progress=say)
            results.append(r)
            e = metrics.error_stats(r.eps)
            tag = ("pass" if r.passed else "FAIL") if case.gated else \
                ("under the gate (ungated)" if r.passed else "over the gate (ungated)")
            fwd = ""
            if r.forward:
                worst = max((max(f.get("max_deviation_m", [np.inf])) for f in r.forward.values() if f["gated"]),
                            default=None)
                if worst is not None:
                    fwd = f", forward {1e6 * worst:.2g} µm {'pass' if r.forward_passed else 'FAIL'}"
            seconds = r.timing["multibody"] + r.timing["engines"] + r.timing["forward"]
            say(fit_terminal([f"[{k}/{len(cases)}] {case.name}: {r.trajectory.t.size} samples, max eq. 48 "
                              + "/".join(f"{100 * v:.2g}" for v in e["max"]) + f" %  {tag}{fwd}  ({seconds:.1f} s)"]))
            csv, eq51, engines_csv = (pattern.format(case=case.name) for pattern in CASE_FILES[:3])
            results_frame(r).to_csv(tmp / csv, index=False, float_format="%.10g")
            eq51_frame(r).to_csv(tmp / eq51, index=False, float_format="%.10g")
            engines_frame(r).to_csv(tmp / engines_csv, index=False, float_format="%.12g")
        meta = {
            "params": params.source,
            "multibody_params": (multibody_params or params).source,
            "samples_override": samples,
            "engines": list(names),
            "reference_engine": REFERENCE_ENGINE,
            "created": time.strftime("%Y-%m-%d %H:%M:%S %z"),
        }
        summary = summary_dict(results, gate=gate, meta=meta)
        summary["timing_s"] = {"models": time.perf_counter() - start}
        if figures:
            from .report import write_reports

            say("writing figures and reports ...")
            write_reports(tmp, summary, results)
        summary["timing_s"]["total"] = time.perf_counter() - start
        (tmp / "summary.json").write_text(to_json(summary), encoding="utf-8")
    return summary
