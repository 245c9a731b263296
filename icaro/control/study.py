r"""The control study: every case × every controller in closed loop, the metrics, the outputs.

For each validation case the reference is the case's motion (``case.trajectory``) on the *model*
parameter set, sampled at the controller's instants; each controller of :mod:`.controllers` (the
paper's model on the model set) drives the plant of :mod:`.plant` (the Pinocchio model on the plant
set) along it, from the reference's first state. The runs are independent, so they go to a pool of
processes (``jobs``); the results do not depend on how many.

The controller's instants: a case of duration D runs K = ⌈D · rate⌉ periods of T = D / K
(:func:`.config.controller_periods`; the samples land on both ends of the motion, as ``case.trajectory``
samples them; T ≤ 1 / rate, shorter by less than 1 / K relative: 0.1 % for the shortest case at
1 kHz). The effective rate is in the summary.

The plant step: h = T / substeps with the fewest substeps making h ≤ ``max_plant_step_s`` (1 ms: one
RK4 step per period at 1 kHz, on every case since T ≤ 1 / rate). The runs of the controllers of
``StudyConfig.step_check`` (by default PD and full computed torque; "all": every run) are repeated
with h / 2 (same controller instants, same noise), and the summary gives the largest relative
change of their RMS and max errors per slider: the evidence that the plant's own integration error
is far below the tracking errors compared.

Output folder::

    summary.json                  the schema of :func:`summary_dict`
    rms_error.csv                 RMS tracking error norm, m: one row per case, one column per controller
    runs/<case>/<controller>.csv  per controller sample (:data:`CSV_COLUMNS`)
    figures/*.png, report.html, report.pdf

This module runs the study (:func:`run_study`); the rest is in modules of one concern each, their
names re-exported here: :mod:`.config` (the set-up), :mod:`.references` (a case's reference),
:mod:`.metrics` (a run's metrics, the claims), :mod:`.summary` (summary.json), :mod:`.outputs`
(the files), :mod:`.tables` and :mod:`.report` (the tables, the reports).
"""

from __future__ import annotations

import multiprocessing
import shutil
import signal
import time
from pathlib import Path
from typing import Any, Callable, Sequence

from .._machine import load_average, machine
from .._terminal import fit_terminal
from ..errors import InputError
from ..multibody.registry import distributions
from ..params import Params
from .config import DEFAULT_STEP_CHECK, StudyConfig, check_memory
from .controllers import CONTROLLERS, check_names, make_controller
from .metrics import RunOutput, claims, relative_change, run_metrics
from .outputs import CSV_COLUMNS, mkparent, run_csv_path, write_outputs, write_run_csv
from .plant import closed_loop, make_plant
from .references import CaseReference, case_duration, case_reference
from .summary import summary_dict


def _run_one(task: tuple[CaseReference, str, StudyConfig, Path | None]) -> RunOutput:
    """One (case, controller) run, and its repetition at half the plant step (module docstring);
    its CSV is written into the folder ``task[3]`` when given (in the worker: the pool writes in
    parallel)."""
    ref, name, config, folder = task
    plant_params, model_params = ref.plant_params, ref.model_params
    start = time.perf_counter()
    controller = make_controller(name, model_params, config.gains, config.controller_backend)
    plant = make_plant(plant_params, config.plant_engine)
    period = float(ref.t[1] - ref.t[0])
    n = config.substeps(period)
    args = (ref.t, ref.qa, ref.qda, ref.qdda, ref.p)
    # The noise stream is the motion's, not the case's name: a case run once for two names (run_study)
    # is then what running either alone gives, noise included.
    noise_key = ref.key()
    result = closed_loop(plant, controller, *args, substeps=n, sensor=config.sensor, noise_key=noise_key)
    m = run_metrics(result)
    m["effective_rate_hz"] = 1.0 / period
    if config.checks_step(name):
        fine = closed_loop(plant, make_controller(name, model_params, config.gains, config.controller_backend), *args, substeps=2 * n,
                           sensor=config.sensor, noise_key=noise_key, observe=False)
        mf = run_metrics(fine)
        check: dict[str, Any] = {"plant_step_s": fine.plant_step_s, "completed": mf["completed"]}
        if m["completed"] and mf["completed"]:
            check.update(rms_error_m=mf["rms_error_m"], max_error_m=mf["max_error_m"],
                         rms_relative_change=relative_change(m["rms_error_m"], mf["rms_error_m"]),
                         max_relative_change=relative_change(m["max_error_m"], mf["max_error_m"]))
        m["step_halving"] = check
    if folder is not None:
        write_run_csv(run_csv_path(folder, ref.name, name), result)
    return RunOutput(ref.name, name, result, m, time.perf_counter() - start)


def _worker_signals() -> None:
    """In a worker: SIGTERM ends it quietly (the pool's terminate), Ctrl-C is the main process's."""
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def run_study(cases: Sequence[Any], controllers: Sequence[str] | None, plant_params: Params, model_params: Params,
              config: StudyConfig | None = None, *, jobs: int = 1, csv_folder: Path | None = None,
              progress: Callable[[str], None] | None = None) -> tuple[dict[str, Any], list[RunOutput],
                                                                     list[CaseReference]]:
    """Run every case × controller; returns (summary, outputs, references).

    Writes nothing unless ``csv_folder`` is given: then each run's CSV goes to
    ``runs/<case>/<controller>.csv`` in it, written by the process that ran it.

    Args:
        cases: validation cases (:func:`icaro.validation.cases.load_cases`).
        controllers: names among :data:`~.controllers.CONTROLLERS` (None: all).
        plant_params: the robot stand-in's set; model_params: the controllers' set.
        jobs: worker processes (1: in this process).

    Raises:
        InputError: bad controller names or jobs; ReachError: a case's motion is refused.
    """
    say = progress or (lambda _m: None)
    config = config or StudyConfig()
    names = check_names(list(controllers) if controllers else list(CONTROLLERS))
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise InputError(f"--jobs: expected an integer >= 1, got {jobs!r}")
    start = time.perf_counter()
    load_start = load_average()
    if config.controller_backend == "c":  # generated and compiled once, here, before any run (bad input fails now)
        from ..codegen import load

        load(model_params)
    durations = [case_duration(c, model_params) for c in cases]
    check_memory(durations, config, len(names))
    refs = [case_reference(c, plant_params, model_params, config, duration=d)  # every motion first
            for c, d in zip(cases, durations)]
    # A case whose runs are bound to equal an earlier case's (same motion, same physical parameter
    # sets: paper_fidelity and harmonic under the default sets) is run once and reported under both names.
    first: dict[str, str] = {}
    same_as: dict[str, str] = {}
    for ref in refs:
        k = ref.key()
        if k in first:
            same_as[ref.name] = first[k]
        else:
            first[k] = ref.name
    tasks = [(ref, n, config, csv_folder) for ref in refs if ref.name not in same_as for n in names]
    tasks.sort(key=lambda task: -task[0].t.size)  # longest first: the pool ends together

    outputs: list[RunOutput] = []
    # Simulations, the repetitions at half the plant step included, so the counts add up.
    n_sims = sum(1 + bool(config.checks_step(task[1])) for task in tasks)
    sims = [0]

    def done(o: RunOutput) -> None:
        outputs.append(o)
        m = o.metrics
        sims[0] += 1 + ("step_halving" in m)
        state = "" if m["completed"] else f"  STOPPED: {m['failure']}"
        rms = m.get("rms_error_norm_m")
        again = " + h/2" if "step_halving" in m else ""
        say(fit_terminal([f"[{len(outputs)}/{len(tasks)} runs, {sims[0]}/{n_sims} simulations] {o.case} "
                          f"{o.controller}{again}: RMS {'n/a' if rms is None else f'{rms * 1e6:.4g} µm'}, "
                          f"{m.get('saturated_samples', 0)} saturated ({o.wall_s:.1f} s){state}"]))

    if jobs == 1 or len(tasks) == 1:
        for task in tasks:
            done(_run_one(task))
    else:
        # multiprocessing's Pool, not concurrent.futures: leaving the block terminates the workers,
        # so on an error, Ctrl-C or SIGTERM none of them runs on (or writes into csv_folder) after
        # the caller has removed its temporary outputs.
        with multiprocessing.get_context().Pool(min(jobs, len(tasks)), initializer=_worker_signals) as pool:
            for o in pool.imap_unordered(_run_one, tasks, chunksize=1):
                done(o)
    for dup, orig in same_as.items():
        outputs += [o._replace(case=dup) for o in outputs if o.case == orig]
        if csv_folder is not None:
            for n in names:
                shutil.copyfile(run_csv_path(csv_folder, orig, n), mkparent(run_csv_path(csv_folder, dup, n)))
        say(f"{dup}: the same motion and parameter sets as {orig}: its runs are {orig}'s")
    sim_s = time.perf_counter() - start
    order = {(r.name, n): k for k, (r, n) in enumerate((r, n) for r in refs for n in names)}
    outputs.sort(key=lambda o: order[(o.case, o.controller)])
    meta = {"timing_s": {"simulations": sim_s, "jobs": jobs,
                         "run_wall_s": {f"{o.case}/{o.controller}": o.wall_s for o in outputs
                                        if o.case not in same_as}},
            # the runs reported, those simulated (a case equal to another is not), and the repetitions at h/2
            "runs": {"reported": len(refs) * len(names), "simulated": len(tasks), "step_halving": n_sims - len(tasks)},
            "machine": machine(distributions((config.plant_engine,)), load_start),
            "created": time.strftime("%Y-%m-%d %H:%M:%S %z")}
    summary = summary_dict(outputs, refs, cases, names, plant_params, model_params, config, meta, same_as)
    return summary, outputs, refs


__all__ = ["CSV_COLUMNS", "DEFAULT_STEP_CHECK", "StudyConfig", "case_reference", "claims", "run_study", "write_outputs"]
