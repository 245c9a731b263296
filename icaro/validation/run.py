"""Run validation cases: the same actuated-joint motion through the paper's model and the multibody
model, the metrics of :mod:`.metrics`, and the outputs (CSV, summary.json, figures, reports), written
atomically.

Output folder layout::

    summary.json            the run's summary (schema in :func:`summary_dict`)
    <case>.csv              per sample: t, qa_i, qda_i, qdda_i, tau_model_i, tau_multibody_i,
                            tau_M_i, tau_V_i, tau_G_i, err_i (SI units; err_i is eq. 48)
    <case>_eq51.csv         per sample: t, tau_M_i, tau_Mdiag_i, err51_i (eq. 51)
    figures/<case>_*.png    the figures of the report
    report.html, report.pdf
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterator, Sequence

import numpy as np

from .._files import make_ordinary
from ..errors import InputError
from ..params import Params
from ..trajectories import Trajectory
from . import metrics
from .cases import Case

DEFAULT_GATE = 0.01
"""The paper's bound on eq. 48: max_t ε_i < 1 % on every axis."""

SHARE_DEFINITION = "share_X,i = max_t |tau_X,i| / max_t |tau_i| (the paper's |tau_M,i|max / |tau_i|max, Fig. 11)"


@dataclass
class CaseResult:
    """The arrays and the metrics of one case (forces N, (N, 3); see the module docstring)."""

    case: Case
    trajectory: Trajectory
    tau_model: np.ndarray       # τ_m, the paper's model (eq. 47)
    tau_multibody: np.ndarray   # τ_r, the multibody reference
    tau_M: np.ndarray
    tau_V: np.ndarray
    tau_G: np.ndarray
    tau_M_diag: np.ndarray      # τ_M' = M' q̈_a, M' = diag M (eqs 49, 50)
    eps: np.ndarray             # eq. 48
    eps51: np.ndarray           # eq. 51
    params_model: Params
    params_multibody: Params
    gate: float
    timing: dict[str, float] = field(default_factory=dict)

    @property
    def passed(self) -> bool:
        return metrics.gate_passed(self.eps, self.gate)

    def summary(self) -> dict[str, Any]:
        """This case's entry of summary.json."""
        from .report import our_finding

        e48, e51 = metrics.error_stats(self.eps), metrics.error_stats(self.eps51)
        t = self.trajectory.t
        out: dict[str, Any] = {
            "title": self.case.title,
            "kind": self.case.kind,
            "file": str(self.case.path),
            "max_error": e48["max"],
            "mean_error": e48["mean"],
            "passed": self.passed,
            "gated": self.case.gated,
            "gated_note": self.case.gated_note,
            "samples": int(t.size),
            "duration_s": float(t[-1] - t[0]),
            "paper_model_neglects": list(self.case.paper_model_neglects),
            "multibody_neglects": list(self.case.multibody_neglects),
            "eq51_max_error": e51["max"],
            "eq51_mean_error": e51["mean"],
            "eq51_max_abs_N": np.max(np.abs(self.tau_M - self.tau_M_diag), axis=0).tolist(),
            "eq51_max_overestimate_N": np.max(np.abs(self.tau_M_diag) - np.abs(self.tau_M), axis=0).tolist(),
            "shares": metrics.shares(self.tau_model, self.tau_M, self.tau_V, self.tau_G),
            "motor_limits": metrics.motor_limits(
                self.tau_multibody, self.trajectory.qda,
                max_force=self.params_multibody.max_force, max_speed=self.params_multibody.max_speed),
            "timing_s": dict(self.timing),
            "paper_figures": self.case.paper_figures,
            "paper_finding": self.case.paper_finding,
            "description": self.case.description,
            "source": self.case.source,
        }
        out["our_finding"] = our_finding(out)
        return out


def run_case(case: Case, params: Params, multibody_params: Params | None = None, *,
             gate: float = DEFAULT_GATE, samples: int | None = None,
             trajectory: Trajectory | None = None) -> CaseResult:
    """Drive both models with the case's motion and compute the metrics.

    Args:
        case: the case.
        params: the paper's model's parameters (the case's ``paper_model_neglects`` removed).
        multibody_params: the multibody model's (default ``params``; its ``multibody_neglects``
            removed).
        gate: the bound on max_t ε_i (eq. 48).
        samples: resample the motion at this many instants (default: the case's dt).
        trajectory: the case's motion, if already generated (``case.trajectory(params, samples=...)``).

    Raises:
        ReachError: the motion leaves the workspace or the legs' reach.
    """
    from .. import pinocchio_model, screw_model

    pm = params.without(*case.paper_model_neglects)
    pr = (multibody_params or params).without(*case.multibody_neglects)
    t0 = time.perf_counter()
    traj = case.trajectory(params, samples=samples) if trajectory is None else trajectory
    t1 = time.perf_counter()
    forces = screw_model.inverse_dynamics(pm, traj.qa, traj.qda, traj.qdda, model="full")
    diag = screw_model.inverse_dynamics(pm, traj.qa, traj.qda, traj.qdda, model="diagonal_mass")
    t2 = time.perf_counter()
    tau_r = np.asarray(pinocchio_model.inverse_dynamics(pr, traj.qa, traj.qda, traj.qdda), dtype=float)
    t3 = time.perf_counter()
    return CaseResult(
        case=case, trajectory=traj,
        tau_model=np.asarray(forces.total), tau_multibody=tau_r,
        tau_M=np.asarray(forces.inertia), tau_V=np.asarray(forces.coriolis), tau_G=np.asarray(forces.gravity),
        tau_M_diag=np.asarray(diag.inertia),
        eps=metrics.eq48_error(tau_r, forces.total), eps51=metrics.eq51_error(forces.inertia, diag.inertia),
        params_model=pm, params_multibody=pr, gate=gate,
        timing={"trajectory": t1 - t0, "paper_model": t2 - t1, "multibody": t3 - t2},
    )


CSV_COLUMNS: tuple[str, ...] = ("t",) + tuple(
    f"{name}_{i}" for name in ("qa", "qda", "qdda", "tau_model", "tau_multibody", "tau_M", "tau_V", "tau_G", "err")
    for i in (1, 2, 3)
)
"""Columns of ``<case>.csv``: s, m, m/s, m/s^2, N (five times), eq. 48 (dimensionless)."""


def results_frame(result: CaseResult):
    """The per-sample table of a case as a pandas DataFrame with the columns :data:`CSV_COLUMNS`."""
    import pandas as pd

    tr = result.trajectory
    blocks = [tr.qa, tr.qda, tr.qdda, result.tau_model, result.tau_multibody,
              result.tau_M, result.tau_V, result.tau_G, result.eps]
    return pd.DataFrame(np.column_stack([tr.t, *blocks]), columns=list(CSV_COLUMNS))


def eq51_frame(result: CaseResult):
    """t, tau_M_i, tau_Mdiag_i, err51_i (s, N, N, eq. 51) as a DataFrame."""
    import pandas as pd

    cols = ["t"] + [f"{n}_{i}" for n in ("tau_M", "tau_Mdiag", "err51") for i in (1, 2, 3)]
    data = np.column_stack([result.trajectory.t, result.tau_M, result.tau_M_diag, result.eps51])
    return pd.DataFrame(data, columns=cols)


def summary_dict(results: Sequence[CaseResult], *, gate: float, meta: dict[str, Any] | None = None) -> dict[str, Any]:
    """summary.json: {"passed", "gate", "cases": {name: {...}}, ...}; "passed" is True when every
    gated case passes (a non-finite error fails)."""
    cases = {r.case.name: r.summary() for r in results}
    passed = all(c["passed"] for c in cases.values() if c["gated"])
    out: dict[str, Any] = {"passed": passed, "gate": gate, "share_definition": SHARE_DEFINITION}
    out.update(meta or {})
    out["cases"] = cases
    return out


@contextmanager
def atomic_directory(out: str | Path) -> Iterator[Path]:
    """A fresh temporary folder beside ``out``, renamed to ``out`` when the block succeeds (the
    previous ``out`` is replaced only then) and deleted when it fails."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise InputError(f"--out {out}: exists and is not a directory")
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.tmp-", dir=out.parent))
    make_ordinary(tmp, 0o777)
    try:
        yield tmp
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    old = None
    if out.exists():
        old = out.parent / f".{out.name}.old-{os.getpid()}-{time.time_ns()}"
        os.rename(out, old)
    try:
        os.rename(tmp, out)
    except BaseException:
        if old is not None:
            os.rename(old, out)
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def _json_default(x: Any) -> Any:
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    return str(x)


def _clean(x: Any) -> Any:
    """Non-finite floats are not JSON: write them as the strings "nan", "inf" (and still fail)."""
    if isinstance(x, float) and not np.isfinite(x):
        return str(x)
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    return x


def run_validation(cases: Sequence[Case], params: Params, multibody_params: Params | None = None, *,
                   out: str | Path, gate: float = DEFAULT_GATE, samples: int | None = None,
                   figures: bool = True, progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Run ``cases`` and write every output to ``out`` atomically; returns the summary.

    Raises:
        IcaroError: a case's motion is refused (nothing is written; an existing ``out`` is kept).
    """
    say = progress or (lambda _msg: None)
    start = time.perf_counter()
    # Every motion first: a refused one fails the run before any model is evaluated.
    motions = [case.trajectory(params, samples=samples) for case in cases]
    with atomic_directory(out) as tmp:
        results = []
        for k, (case, motion) in enumerate(zip(cases, motions), 1):
            r = run_case(case, params, multibody_params, gate=gate, samples=samples, trajectory=motion)
            results.append(r)
            e = metrics.error_stats(r.eps)
            tag = "pass" if r.passed else "FAIL"
            if not case.gated:
                tag += " (ungated)"
            say(f"[{k}/{len(cases)}] {case.name}: {r.trajectory.t.size} samples, max eq.48 error "
                + "/".join(f"{100 * v:.3g}" for v in e["max"]) + f" %  {tag}  "
                f"(multibody {r.timing['multibody']:.2f} s)")
            results_frame(r).to_csv(tmp / f"{case.name}.csv", index=False, float_format="%.10g")
            eq51_frame(r).to_csv(tmp / f"{case.name}_eq51.csv", index=False, float_format="%.10g")
        meta = {
            "params": params.source,
            "multibody_params": (multibody_params or params).source,
            "samples_override": samples,
            "created": time.strftime("%Y-%m-%d %H:%M:%S %z"),
        }
        summary = summary_dict(results, gate=gate, meta=meta)
        summary["timing_s"] = {"models": time.perf_counter() - start}
        if figures:
            from .report import write_reports

            say("writing figures and reports ...")
            write_reports(tmp, summary, results)
        summary["timing_s"]["total"] = time.perf_counter() - start
        (tmp / "summary.json").write_text(
            json.dumps(_clean(summary), indent=2, default=_json_default, allow_nan=False) + "\n", encoding="utf-8")
    return summary
