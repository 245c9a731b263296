r"""The control study: every case × every controller in closed loop, the metrics, the outputs.

For each validation case the reference is the case's motion (``case.trajectory``) on the *model*
parameter set, sampled at the controller's instants; each controller of :mod:`.controllers` (the
paper's model on the model set) drives the plant of :mod:`.plant` (the Pinocchio model on the plant
set) along it, from the reference's first state. The runs are independent, so they go to a pool of
processes (``jobs``); the results do not depend on how many.

The controller's instants: a case of duration D runs K = ⌈D · rate⌉ periods of T = D / K
(:func:`controller_periods`; the samples land on both ends of the motion, as ``case.trajectory``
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
"""

from __future__ import annotations

import hashlib
import math
import multiprocessing
import shutil
import signal
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Callable, NamedTuple, Sequence

import numpy as np

from .._machine import load_average, machine
from .._files import to_json
from .._numbers import fmt_bytes, span
from .._resources import available_memory
from .._terminal import fit_terminal
from ..errors import InputError
from ..multibody.registry import REFERENCE_ENGINE, distributions
from ..params import Params
from ..paper.dynamics import inverse_dynamics, mass_matrix
from ..validation.trajectories import MIN_SAMPLES
from .controllers import CONTROLLERS, Gains, check_backend, check_names, make_controller
from .plant import PLANT_ENGINES, LoopResult, Sensor, closed_loop, make_plant, plant_description

DEFAULT_RATE_HZ = 1000.0
MAX_PLANT_STEP_S = 1e-3
"""Largest plant step h, s (RK4); the study halves it to show it is fine enough."""

DEFAULT_STEP_CHECK: tuple[str, ...] = ("pd", "computed_torque_full")
"""The controllers whose runs the study repeats at half the plant step by default."""

CLAIM_CASE = "fast_circle"
"""The case the paper's claims are measured on first (the paper's own stress test: 420 N)."""


@dataclass(frozen=True)
class StudyConfig:
    """Everything a run depends on besides the cases and the two parameter sets.

    Attributes:
        rate_hz: the controller's rate, Hz.
        gains: the gain rule (:class:`~.controllers.Gains`).
        sensor: the measurement model (:class:`~.plant.Sensor`).
        max_plant_step_s: bound on the RK4 step, s.
        step_check: the controllers whose runs are repeated with the step halved, on every case
            ("all" for every controller, () for none). The default, PD and full computed
            torque, are the largest and the smallest tracking errors, so the largest forces and
            the largest relative sensitivity to the plant's own error.
        duration_cap_s: stop every case at this time, s (None: the whole motion).
        plant_engine: the engine of the robot stand-in (:func:`~.plant.make_plant`).
        controller_backend: how the model-based controllers evaluate the paper's model, "numpy"
            or "c" (the generated C, :mod:`icaro.codegen`; :data:`~.controllers.BACKENDS`).
    """

    rate_hz: float = DEFAULT_RATE_HZ
    gains: Gains = field(default_factory=Gains)
    sensor: Sensor = field(default_factory=Sensor)
    max_plant_step_s: float = MAX_PLANT_STEP_S
    step_check: tuple[str, ...] | str = DEFAULT_STEP_CHECK
    duration_cap_s: float | None = None
    plant_engine: str = REFERENCE_ENGINE
    controller_backend: str = "numpy"

    def __post_init__(self) -> None:
        def positive(name: str, value: Any) -> None:
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
                raise InputError(f"{name}: expected a positive finite number, got {value!r}")

        positive("rate", self.rate_hz)
        positive("max_plant_step_s", self.max_plant_step_s)
        if self.duration_cap_s is not None:
            positive("duration cap", self.duration_cap_s)
        if self.step_check != "all":
            check_names(list(self.step_check))
        if self.plant_engine not in PLANT_ENGINES:
            raise InputError(f"plant engine {self.plant_engine!r}: expected one of {', '.join(PLANT_ENGINES)}")
        check_backend(self.controller_backend)

    def checks_step(self, controller: str) -> bool:
        """Whether ``controller``'s runs are repeated at half the plant step."""
        return self.step_check == "all" or controller in self.step_check

    def substeps(self, period: float) -> int:
        """RK4 steps per control period: the fewest with h = period / n ≤ max_plant_step_s."""
        return max(1, math.ceil(period / self.max_plant_step_s - 1e-9))


class CaseReference(NamedTuple):
    """A case's reference at the controller's instants (SI units, shapes (K,) and (K, 3)), with the
    two parameter sets it runs on (the case's ``[models]`` neglects applied)."""

    name: str
    t: np.ndarray
    qa: np.ndarray
    qda: np.ndarray
    qdda: np.ndarray
    p: np.ndarray
    full_duration_s: float
    plant_params: Params
    model_params: Params

    def key(self) -> str:
        """Equal for two references whose runs are bound to be identical: the same instants and
        motion, and the same physical parameter sets (their sources aside)."""
        h = hashlib.sha256()
        for a in (self.t, self.qa, self.qda, self.qdda):
            h.update(np.ascontiguousarray(a, dtype=float).tobytes())
        h.update(params_fingerprint(self.plant_params))
        h.update(params_fingerprint(self.model_params))
        return h.hexdigest()


def params_fingerprint(params: Params) -> bytes:
    """The physical content of a parameter set (every number, not its source) as bytes."""
    numbers = [params.c, params.e, *params.q3_range, *params.gravity, params.max_force, params.max_speed,
               *params.workspace_center, params.workspace_edge]
    for name in sorted(params.bodies):
        b = params.bodies[name]
        numbers += [b.mass, *b.com, *np.ravel(b.inertia)]
    return np.asarray(numbers, dtype=float).tobytes()


BYTES_PER_RUN_SAMPLE = 4096
"""Memory one closed-loop sample costs the study, its CSV and figures included: about 30 floats
of arrays per sample plus the text of the CSV, estimated at 1 KiB and taken four times over."""


def controller_periods(duration: float, rate_hz: float) -> int:
    """K = ⌈D · rate⌉ (at least 1): the periods T = D / K of a motion of ``duration`` D (s) at
    ``rate_hz``, so that T ≤ 1 / rate (the round-off of D · rate an integer forgiven)."""
    return max(1, math.ceil(duration * rate_hz - 1e-9))


def _check_memory(durations: Sequence[float], config: StudyConfig, controllers: int) -> None:
    """Refuse, before any motion is sampled at the loop's rate, a study whose runs would not fit in
    the memory (:data:`BYTES_PER_RUN_SAMPLE`; every case times every controller, an upper bound).

    Args:
        durations: each case's duration, s (:func:`case_duration`).
    """
    samples = 0
    for duration in durations:
        if config.duration_cap_s is not None:
            duration = min(duration, config.duration_cap_s)
        samples += (controller_periods(duration, config.rate_hz) + 1) * controllers
    need, available = samples * BYTES_PER_RUN_SAMPLE, available_memory()
    if need > 0.6 * available:
        raise InputError(f"--rate {config.rate_hz:g}: {len(durations)} cases x {controllers} controllers hold "
                         f"{samples:.3g} samples in all, about {fmt_bytes(need)}, and {fmt_bytes(available)} is available; lower "
                         "--rate or run fewer cases or controllers")


def _model_set(case: Any, model_params: Params) -> Params:
    """The model set without the case's ``paper_model_neglects`` (as ``icaro validate`` applies them)."""
    return case.paper_model_params(model_params)


def case_duration(case: Any, model_params: Params) -> float:
    """The duration D of the case's motion on the model set, s (sampled at the case's own dt: cheap).

    Raises:
        ReachError: the motion leaves the workspace or the legs' reach.
    """
    return float(case.trajectory(_model_set(case, model_params), samples=MIN_SAMPLES).t[-1])  # the same last instant


def case_reference(case: Any, plant_params: Params, model_params: Params, config: StudyConfig, *,
                   duration: float | None = None) -> CaseReference:
    """The case's motion on the model set, sampled at K + 1 instants over its duration, K =
    ⌈D · rate⌉ (:func:`controller_periods`), cut at ``config.duration_cap_s``; the plant set without
    the case's ``multibody_neglects``, the model set without its ``paper_model_neglects`` (as
    ``icaro validate`` applies them).

    The platform reference is p_ref = q_ref − c (1, 1, 1): the robot is Cartesian (eqs 17-19,
    J_x = J_q = I), with the model set's c.

    Args:
        duration: D, s, when the caller has it (:func:`case_duration`).

    Raises:
        ReachError: the motion leaves the workspace or the legs' reach.
    """
    plant_c = case.multibody_params(plant_params)
    model_c = _model_set(case, model_params)
    if duration is None:
        duration = case_duration(case, model_params)
    K = controller_periods(duration, config.rate_hz)
    if K + 1 < MIN_SAMPLES:
        raise InputError(f"--rate {config.rate_hz:g}: case {case.name!r} lasts {duration:.4g} s, which gives "
                         f"{K + 1} controller instants; expected at least {MIN_SAMPLES}")
    tr = case.trajectory(model_c, samples=K + 1)
    keep = tr.t.size
    if config.duration_cap_s is not None:
        keep = min(keep, int(np.searchsorted(tr.t, config.duration_cap_s + 1e-12, side="right")))
        keep = max(keep, 2)
    sl = slice(0, keep)
    qa = np.ascontiguousarray(tr.qa[sl])
    return CaseReference(case.name, tr.t[sl].copy(), qa, np.ascontiguousarray(tr.qda[sl]),
                         np.ascontiguousarray(tr.qdda[sl]), qa - model_c.c, duration, plant_c, model_c)


def run_metrics(r: LoopResult) -> dict[str, Any]:
    """The metrics of one run (SI units; per slider lists are in the order of q_a)."""
    e = r.error
    if e.shape[0] == 0:
        return {"completed": False, "failure": r.failure}
    rms = np.sqrt(np.mean(e**2, axis=0))
    p_err = np.linalg.norm(r.p - r.p_ref, axis=1)
    us = r.compute_us  # every kept sample was timed (closed_loop cuts the arrays at the last one)
    return {
        "rms_error_m": rms.tolist(),
        "max_error_m": np.max(np.abs(e), axis=0).tolist(),
        "rms_error_norm_m": float(np.sqrt(np.mean(np.sum(e**2, axis=1)))),
        "platform_error_max_m": float(np.max(p_err)),
        "peak_force_n": np.max(np.abs(r.tau), axis=0).tolist(),
        "peak_command_n": np.max(np.abs(r.tau_cmd), axis=0).tolist(),
        "saturation_fraction": np.mean(r.saturated, axis=0).tolist(),
        "saturated_samples": int(np.sum(np.any(r.saturated, axis=1))),
        "applied_within_limit": bool(np.all(np.abs(r.tau) <= r.max_force)),
        "closure_residual_max": float(np.max(r.residual)),
        "compute_us": {"median": float(np.median(us)), "mean": float(np.mean(us)),
                       "p99": float(np.percentile(us, 99)), "max": float(np.max(us))},
        "samples": int(r.t.size),
        "duration_s": float(r.t[-1] - r.t[0]),
        "plant_step_s": r.plant_step_s,
        "completed": r.failure is None,
        "failure": r.failure,
    }


def _relative_change(a: Sequence[float], b: Sequence[float]) -> float:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.max(np.abs(b - a) / np.maximum(np.abs(a), 1e-300)))


class RunOutput(NamedTuple):
    """What a worker sends back for one (case, controller)."""

    case: str
    controller: str
    result: LoopResult
    metrics: dict[str, Any]
    wall_s: float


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
                         rms_relative_change=_relative_change(m["rms_error_m"], mf["rms_error_m"]),
                         max_relative_change=_relative_change(m["max_error_m"], mf["max_error_m"]))
        m["step_halving"] = check
    if folder is not None:
        write_run_csv(run_csv_path(folder, ref.name, name), result)
    return RunOutput(ref.name, name, result, m, time.perf_counter() - start)


CSV_COLUMNS: tuple[str, ...] = ("t_s",) + tuple(
    f"{name}_{i}_{unit}"
    for name, unit in (("qa_ref", "m"), ("qa", "m"), ("qa_meas", "m"), ("qda_ref", "m_s"), ("qda", "m_s"),
                       ("qda_meas", "m_s"), ("e", "m"), ("tau_cmd", "n"), ("tau", "n"), ("saturated", "flag"))
    for i in (1, 2, 3)
) + ("platform_error_m", "closure_residual")
"""Columns of ``runs/<case>/<controller>.csv``: t (s); per slider i the reference, the plant's and the
measured positions (m) and velocities (m/s), the error e = q_ref − q_a (m), the commanded and the
applied forces (N), 1 where the command was clipped; the platform position error |p − p_ref| (m)
and the weld residual (rad / m). No timing: the same inputs give the same bytes."""


def _run_columns(r: LoopResult) -> np.ndarray:
    return np.column_stack([r.t, r.qa_ref, r.qa, r.qa_meas, r.qda_ref, r.qda, r.qda_meas, r.error, r.tau_cmd,
                            r.tau, r.saturated.astype(float), np.linalg.norm(r.p - r.p_ref, axis=1), r.residual])


def run_frame(r: LoopResult):
    """The per-sample table of one run as a pandas DataFrame with :data:`CSV_COLUMNS`."""
    import pandas as pd

    return pd.DataFrame(_run_columns(r), columns=list(CSV_COLUMNS))


def write_run_csv(path: Path, r: LoopResult) -> None:
    """The table of :func:`run_frame` as CSV, 12 significant digits (deterministic text; numpy's
    writer, several times faster than pandas' on these sizes)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savetxt(path, _run_columns(r), fmt="%.12g", delimiter=",", header=",".join(CSV_COLUMNS), comments="",
               encoding="utf-8")


def _mkparent(path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    return path


def run_csv_path(folder: Path, case: str, controller: str) -> Path:
    """Where the CSV of (case, controller) goes in an output folder."""
    return Path(folder) / "runs" / case / f"{controller}.csv"


def claims(summary_cases: dict[str, dict[str, Any]],
           case_info: dict[str, dict[str, Any]] | None = None) -> list[dict[str, Any]]:
    """The paper's three claims about control (its conclusions and section 6, in its
    words) beside our measured answers.

    Each ratio is the RMS tracking error norm of one controller over another's, on
    :data:`CLAIM_CASE` when it was run (else the first case), with the range over every case.
    Verdict rules, fixed here: claim 1 holds when computed torque's error is below PD's on every
    case; claim 2 holds when dropping V raises the error by at most 10 % on every case; claim 3
    holds when |M' q̈_ref| exceeds |M q̈_ref| somewhere along the case's reference (the paper's
    model on the model set; the overestimate, in N, from ``case_info``'s ``model_terms_n``),
    reported with what M' does to the error in the loop.
    """
    names = list(summary_cases)
    if not names:
        return []
    case = CLAIM_CASE if CLAIM_CASE in summary_cases else names[0]

    def ratio(c: str, num: str, den: str) -> float | None:
        runs = summary_cases[c]
        if num not in runs or den not in runs or not (runs[num].get("completed") and runs[den].get("completed")):
            return None
        return runs[num]["rms_error_norm_m"] / runs[den]["rms_error_norm_m"]

    def rms(c: str, ctrl: str) -> float | None:
        r = summary_cases[c].get(ctrl)
        return r["rms_error_norm_m"] if r and r.get("completed") else None

    def row(claim: str, paper: str, num: str, den: str, verdict: Callable[[float, list[float]], str]) -> dict:
        r = ratio(case, num, den)
        every = {c: ratio(c, num, den) for c in names}
        known = [v for v in every.values() if v is not None]
        out = {"claim": claim, "paper": paper, "case": case, "numerator": num, "denominator": den,
               "ratio": r, "rms_numerator_m": rms(case, num), "rms_denominator_m": rms(case, den),
               "ratio_by_case": every,
               "ratio_range": [min(known), max(known)] if known else None}
        out["verdict"] = verdict(r, known) if r is not None and known else "not measured (controllers not run)"
        return out

    def v1(r: float, known: list[float]) -> str:
        if max(known) < 1:
            text = (f"holds: computed torque's RMS error is {1 / r:.3g}x smaller than PD's on {case}, "
                    f"{span(1 / max(known), 1 / min(known), unit='x')} over the cases")
        else:
            text = f"does not hold on every case: ratio up to {max(known):.3g}"
        g = ratio(case, "computed_torque_full", "pd_gravity")
        return text + ("" if g is None else f"; {1 / g:.3g}x smaller than PD + gravity's on {case}")

    terms = (case_info or {}).get(case, {}).get("model_terms_n", {})

    def term(key: str) -> float | None:
        return max(terms[key]) if key in terms else None

    def v2(r: float, known: list[float]) -> str:
        v = term("coriolis_max_n")
        size = "" if v is None else f"; the omitted tau_V is up to {v:.3g} N along the reference"
        if max(known) <= 1.10:
            return (f"holds: dropping V changes the RMS error by {100 * (min(known) - 1):+.3g} % to "
                    f"{100 * (max(known) - 1):+.3g} % over the cases" + size)
        pd = ratio(case, "computed_torque_no_coriolis", "pd")
        vs_pd = ("" if pd is None else f", {1 / pd:.3g}x below PD's there" if pd < 1 else
                 f", {pd:.3g}x PD's there")
        return (f"not for tracking: dropping V multiplies the RMS error by {r:.3g} on {case} "
                f"({span(min(known), max(known))} over the cases){vs_pd}" + size)

    def v3(r: float, known: list[float]) -> str:
        excess, change = term("diagonal_mass_excess_max_n"), term("diagonal_mass_change_max_n")
        if excess is None:
            head = "the inertia terms were not evaluated"
        elif excess > 0:
            head = (f"holds: along the reference |M' qdd| exceeds |M qdd| by up to {excess:.3g} N "
                    f"(they differ by up to {change:.3g} N)")
        else:
            head = "does not hold: |M' qdd| never exceeds |M qdd| along the reference"
        return (head + f"; in the loop M' multiplies the RMS error by {r:.3g} on {case} "
                f"({span(min(known), max(known))} over the cases)")

    out = [
        row("A control based on the dynamic model improves the performance",
            "\"a control based on the dynamic model can actually improve the performances\" (conclusions)",
            "computed_torque_full", "pd", v1),
        row("The Coriolis terms may be omitted",
            "the Coriolis terms \"may be omitted\" (tau_V negligible in Figs 8-12; tau ~ M qdd + G, after eq. 47)",
            "computed_torque_no_coriolis", "computed_torque_full", v2),
        row("The diagonal mass matrix M' overestimates the inertia term",
            "M' = diag M \"overestimates the inertia term\": by up to 30 N, eps' <= 18 % (eqs 50, 51, Fig 13)",
            "computed_torque_diagonal_mass", "computed_torque_full", v3),
    ]
    return out


def summary_dict(outputs: Sequence[RunOutput], refs: Sequence[CaseReference], cases: Sequence[Any],
                 controllers: Sequence[str], plant_params: Params, model_params: Params, config: StudyConfig,
                 meta: dict[str, Any], same_as: dict[str, str] | None = None) -> dict[str, Any]:
    """summary.json: ``{"cases": {case: {controller: metrics}}, "claims": [...], ...}`` (SI units).

    Per run (:func:`run_metrics`): ``rms_error_m``, ``max_error_m``, ``peak_force_n``,
    ``saturation_fraction`` (per slider), ``rms_error_norm_m``, ``platform_error_max_m``,
    ``compute_us``, ``closure_residual_max``, ``step_halving``, ``completed``, ``failure``.

    ``same_as``: case -> the earlier case whose runs it reports (:func:`run_study`); such a case
    is marked ``same_runs_as`` in ``case_info`` and not counted twice in the controllers' cost.
    """
    same_as = same_as or {}
    by = {(o.case, o.controller): o for o in outputs}
    info = {c.name: c for c in cases}
    summary_cases: dict[str, dict[str, Any]] = {}
    case_info: dict[str, Any] = {}
    for ref in refs:
        summary_cases[ref.name] = {ctrl: by[(ref.name, ctrl)].metrics for ctrl in controllers}
        c = info[ref.name]
        case_info[ref.name] = {"title": c.title, "file": str(c.path), "kind": c.kind,
                               "duration_s": float(ref.t[-1]), "full_duration_s": ref.full_duration_s,
                               "capped": bool(ref.t[-1] < ref.full_duration_s - 1e-9),
                               "samples": int(ref.t.size), "effective_rate_hz": 1.0 / float(ref.t[1] - ref.t[0]),
                               "plant_neglects": list(c.multibody_neglects),
                               "model_neglects": list(c.paper_model_neglects),
                               "model_terms_n": (case_info[same_as[ref.name]]["model_terms_n"] if ref.name in same_as
                                                 else model_terms(ref))}
        if ref.name in same_as:
            case_info[ref.name]["same_runs_as"] = same_as[ref.name]
    halving = [o.metrics.get("step_halving", {}) for o in outputs]
    changes = [max(h["rms_relative_change"], h["max_relative_change"]) for h in halving if "rms_relative_change" in h]
    costs = {ctrl: float(np.median([by[(r.name, ctrl)].metrics["compute_us"]["median"] for r in refs
                                    if r.name not in same_as and "compute_us" in by[(r.name, ctrl)].metrics]))
             for ctrl in controllers}
    period_us = 1e6 / config.rate_hz
    kp, kd = config.gains.decentralised(model_params)
    return {
        "plant_params": plant_params.source,
        "model_params": model_params.source,
        "plant": plant_description(config.plant_engine),
        "plant_engine": config.plant_engine,
        "controllers": list(controllers),
        "rate_hz": config.rate_hz,
        "gains": {"omega_n_rad_s": config.gains.omega_n, "natural_frequency_hz": config.gains.omega_n / (2 * math.pi),
                  "zeta": config.gains.zeta, "kp_1_s2": config.gains.kp, "kd_1_s": config.gains.kd,
                  "decentralised_kp_n_m": kp.tolist(), "decentralised_kd_n_s_m": kd.tolist(),
                  "rule": "same closed-loop omega_n and zeta for all: computed torque kp = omega_n^2, "
                          "kd = 2 zeta omega_n; decentralised Kp_i = M_ii(home) omega_n^2, "
                          "Kd_i = 2 zeta omega_n M_ii(home), M the paper model's on the model set"},
        "sensor": asdict(config.sensor),
        "max_force_n": plant_params.max_force,
        "plant_vs_model": parameter_differences(plant_params, model_params),
        "gravity_gap_at_home": gravity_gap(plant_params, model_params, config.gains),
        "plant_step_s": max((p / config.substeps(p) for p in (float(r.t[1] - r.t[0]) for r in refs)),
                            default=config.max_plant_step_s),
        "step_halving_max_relative_change": max(changes) if changes else None,
        "step_halving_controllers": (list(controllers) if config.step_check == "all" else
                                     [c for c in controllers if c in config.step_check]),
        "duration_cap_s": config.duration_cap_s,
        "controller_backend": config.controller_backend,
        "controller_cost_us": costs,
        "controller_cost_fraction_of_period": {k: v / period_us for k, v in costs.items()},
        "case_info": case_info,
        "cases": summary_cases,
        "claims": claims(summary_cases, case_info),
        **meta,
    }


def parameter_differences(plant_params: Params, model_params: Params) -> dict[str, list[float]]:
    """Where the plant's set and the controllers' differ, "<key>": [plant value, model value]
    (SI units; body masses, centres of mass and inertias, geometry, gravity, limits)."""
    out: dict[str, list[float]] = {}

    def cmp(key: str, a: Any, b: Any) -> None:
        a, b = np.atleast_1d(np.asarray(a, dtype=float)), np.atleast_1d(np.asarray(b, dtype=float))
        if not np.array_equal(a, b):
            out[key] = [a.tolist() if a.size > 1 else float(a[0]), b.tolist() if b.size > 1 else float(b[0])]

    for key in ("c", "e", "q3_range", "gravity", "max_force", "max_speed", "workspace_center", "workspace_edge"):
        cmp(key, getattr(plant_params, key), getattr(model_params, key))
    for name in plant_params.bodies:
        pb, mb = plant_params.body(name), model_params.body(name)
        cmp(f"{name}.mass", pb.mass, mb.mass)
        cmp(f"{name}.com", pb.com, mb.com)
        cmp(f"{name}.inertia", pb.inertia, mb.inertia)
    return out


def _worker_signals() -> None:
    """In a worker: SIGTERM ends it quietly (the pool's terminate), Ctrl-C is the main process's."""
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def gravity_gap(plant_params: Params, model_params: Params, gains: Gains) -> dict[str, list[float]]:
    """What the controllers miss at rest at home, and the error it costs: ΔG, the force holding the
    plant at home (the engine's constrained inverse dynamics at q̇_a = q̈_a = 0) less the paper
    model's G on the model set, N per motor; and e = M̂⁻¹ ΔG / ω_n², m, the static error computed
    torque is left with (ë + k_d ė + k_p e = M̂⁻¹ ΔG), M̂ the model's mass matrix at home. When the
    sets differ by bodies that only weigh, like the crosses, this is the size of the model-based
    controllers' errors."""
    from ..multibody.pinocchio import inverse_dynamics as engine_inverse_dynamics

    home = np.asarray(model_params.workspace_center, dtype=float) + model_params.c
    zero = np.zeros(3)
    gap = np.asarray(engine_inverse_dynamics(plant_params, home, zero, zero)) - \
        inverse_dynamics(model_params, home, zero, zero).total
    e = np.linalg.solve(mass_matrix(model_params, home), gap) / gains.kp
    return {"force_n": gap.tolist(), "static_error_m": np.abs(e).tolist()}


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
    _check_memory(durations, config, len(names))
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
                shutil.copyfile(run_csv_path(csv_folder, orig, n), _mkparent(run_csv_path(csv_folder, dup, n)))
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


def model_terms(ref: CaseReference) -> dict[str, list[float]]:
    """The paper model's terms the simplified controllers change, along the case's reference (the
    controllers' parameter set), N per slider: max_t |τ_V| (what no_coriolis drops),
    max_t |τ_M' − τ_M| and max_t (|τ_M'| − |τ_M|) (what diagonal_mass changes and by how much it
    overestimates, eqs 50, 51)."""
    full = inverse_dynamics(ref.model_params, ref.qa, ref.qda, ref.qdda)
    diag = inverse_dynamics(ref.model_params, ref.qa, ref.qda, ref.qdda, variant="diagonal_mass")
    return {"coriolis_max_n": np.max(np.abs(full.coriolis), axis=0).tolist(),
            "diagonal_mass_change_max_n": np.max(np.abs(diag.inertia - full.inertia), axis=0).tolist(),
            "diagonal_mass_excess_max_n": np.max(np.abs(diag.inertia) - np.abs(full.inertia), axis=0).tolist()}


def rms_table_frame(summary: dict[str, Any]):
    """RMS tracking error norm, m: cases × controllers, as a pandas DataFrame (NaN: not completed)."""
    import pandas as pd

    rows = {case: {ctrl: (m["rms_error_norm_m"] if m.get("completed") else math.nan) for ctrl, m in runs.items()}
            for case, runs in summary["cases"].items()}
    frame = pd.DataFrame.from_dict(rows, orient="index", columns=summary["controllers"])
    frame.index.name = "case"
    return frame


def write_outputs(folder: Path, summary: dict[str, Any], outputs: Sequence[RunOutput], *, reports: bool = True,
                  progress: Callable[[str], None] | None = None, started: float | None = None) -> None:
    """Write the CSVs, the figures and reports (unless ``reports`` is false) and summary.json into
    ``folder`` (which the caller makes safe: ``icaro control`` writes into the temporary folder of
    :func:`icaro._output.output_directory`).

    ``started``: the ``time.perf_counter()`` of the command's start; summary.json then records the
    whole wall time as ``timing_s.total`` (inputs, simulations, outputs), written last."""
    say = progress or (lambda _m: None)
    folder = Path(folder)
    start = time.perf_counter()
    for o in outputs:
        path = run_csv_path(folder, o.case, o.controller)
        if not path.exists():  # run_study(csv_folder=folder) wrote them already
            write_run_csv(path, o.result)
    rms_table_frame(summary).to_csv(folder / "rms_error.csv", float_format="%.6g", lineterminator="\n")
    if reports:
        from .report import write_reports

        say("writing figures and reports ...")
        write_reports(folder, summary, outputs)
    timing = summary.setdefault("timing_s", {})
    timing["outputs"] = time.perf_counter() - start
    if started is not None:
        timing["total"] = time.perf_counter() - started
    (folder / "summary.json").write_text(to_json(summary), encoding="utf-8")


__all__ = ["CSV_COLUMNS", "CaseReference", "RunOutput", "StudyConfig", "case_duration", "case_reference", "claims",
           "controller_periods", "rms_table_frame", "run_frame", "run_metrics", "run_study", "summary_dict",
           "write_outputs"]
