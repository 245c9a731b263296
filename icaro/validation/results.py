"""The results of a validation run: one :class:`CaseResult` per case (arrays and metrics), its
per-sample tables (the CSV files) and the run's summary (summary.json).

Columns of ``<case>.csv`` (SI units): t, qa_i, qda_i, qdda_i, tau_paper_i (τ_m, the paper's model),
tau_multibody_i (τ_r, the multibody engine, the reference), tau_M_i, tau_V_i, tau_G_i (the paper
model's parts), err_i (eq. 48). ``<case>_eq51.csv``: t, tau_M_i, tau_Mdiag_i, err51_i (eq. 51).
``<case>_engines.csv``: t, then per engine tau_<engine>_i (its closed-chain inverse dynamics) and,
when it has one, native_<engine>_i (its native API's answer, a finding), N.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from ..params import Params
from . import metrics
from .cases import Case
from .engines import EngineRun, pairwise_agreement
from .findings import our_finding
from .trajectories import Trajectory

DEFAULT_GATE = 0.01
"""The paper's bound on eq. 48: max_t ε_i < 1 % on every axis."""

SHARE_DEFINITION = "share_X,i = max_t |tau_X,i| / max_t |tau_i| (the paper's |tau_M,i|max / |tau_i|max, Fig. 11)"


@dataclass
class CaseResult:
    """The arrays and the metrics of one case (forces N, (N, 3); see the module docstring)."""

    case: Case
    trajectory: Trajectory
    tau_paper: np.ndarray       # τ_m, the paper's model (eq. 47)
    tau_multibody: np.ndarray   # τ_r, the multibody engine's (the reference)
    tau_M: np.ndarray
    tau_V: np.ndarray
    tau_G: np.ndarray
    tau_M_diag: np.ndarray      # τ_M' = M' q̈_a, M' = diag M (eqs 49, 50)
    eps: np.ndarray             # eq. 48
    eps51: np.ndarray           # eq. 51
    params_paper: Params
    params_multibody: Params
    gate: float
    timing: dict[str, float] = field(default_factory=dict)
    engines: dict[str, EngineRun] = field(default_factory=dict)  # every engine's inverse dynamics
    forward: dict[str, dict[str, Any]] = field(default_factory=dict)  # per engine, :mod:`.forward`

    @property
    def passed(self) -> bool:
        """The 1 % gate (eq. 48) on the reference engine."""
        return metrics.gate_passed(self.eps, self.gate)

    @property
    def forward_passed(self) -> bool:
        """Every gated forward cross-validation (the exact pair) within its tolerance (True if none)."""
        return all(f["within_tolerance"] for f in self.forward.values() if f["gated"])

    @property
    def engine_agreement(self) -> dict[str, float]:
        """{"a/b": max eq. 48 of engine b against engine a} along this case."""
        return pairwise_agreement({name: run.tau for name, run in self.engines.items()})

    def summary(self) -> dict[str, Any]:
        """This case's entry of summary.json."""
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
            "shares": metrics.shares(self.tau_paper, self.tau_M, self.tau_V, self.tau_G),
            "motor_limits": metrics.motor_limits(
                self.tau_multibody, self.trajectory.qda,
                max_force=self.params_multibody.max_force, max_speed=self.params_multibody.max_speed),
            "timing_s": dict(self.timing),
            "paper_figures": self.case.paper_figures,
            "paper_finding": self.case.paper_finding,
            "description": self.case.description,
            "source": self.case.source,
            "engines": {name: run.summary() for name, run in self.engines.items()},
            "engine_agreement": self.engine_agreement,
            "forward": self.forward,
            "forward_passed": self.forward_passed,
        }
        out["our_finding"] = our_finding(out)
        return out


CSV_COLUMNS: tuple[str, ...] = ("t",) + tuple(
    f"{name}_{i}" for name in ("qa", "qda", "qdda", "tau_paper", "tau_multibody", "tau_M", "tau_V", "tau_G", "err")
    for i in (1, 2, 3)
)
"""Columns of ``<case>.csv``: s, m, m/s, m/s^2, N (five times), eq. 48 (dimensionless)."""


def results_frame(result: CaseResult):
    """The per-sample table of a case as a pandas DataFrame with the columns :data:`CSV_COLUMNS`."""
    import pandas as pd

    tr = result.trajectory
    blocks = [tr.qa, tr.qda, tr.qdda, result.tau_paper, result.tau_multibody,
              result.tau_M, result.tau_V, result.tau_G, result.eps]
    return pd.DataFrame(np.column_stack([tr.t, *blocks]), columns=list(CSV_COLUMNS))


def eq51_frame(result: CaseResult):
    """t, tau_M_i, tau_Mdiag_i, err51_i (s, N, N, eq. 51) as a DataFrame."""
    import pandas as pd

    cols = ["t"] + [f"{n}_{i}" for n in ("tau_M", "tau_Mdiag", "err51") for i in (1, 2, 3)]
    data = np.column_stack([result.trajectory.t, result.tau_M, result.tau_M_diag, result.eps51])
    return pd.DataFrame(data, columns=cols)


def engines_frame(result: CaseResult):
    """t, tau_<engine>_i and native_<engine>_i (N) of every engine along a case, as a DataFrame."""
    import pandas as pd

    cols, blocks = ["t"], [result.trajectory.t[:, None]]
    for name, run in result.engines.items():
        cols += [f"tau_{name}_{i}" for i in (1, 2, 3)]
        blocks.append(run.tau)
        if run.native is not None:
            cols += [f"native_{name}_{i}" for i in (1, 2, 3)]
            blocks.append(run.native)
    return pd.DataFrame(np.hstack(blocks), columns=cols)


def summary_dict(results: Sequence[CaseResult], *, gate: float, meta: dict[str, Any] | None = None) -> dict[str, Any]:
    """summary.json: {"passed", "gate", "forward_gate", "engine_agreement", "cases": {name: {...}}, ...}.

    "passed" is True when every gated case passes the 1 % gate (a non-finite error fails) and its
    gated forward cross-validation (:mod:`.forward`) is within tolerance. "engine_agreement":
    {"a/b": the worst eq. 48 of engine b against engine a over the cases}.
    """
    from . import forward

    cases = {r.case.name: r.summary() for r in results}
    eq48 = all(c["passed"] for c in cases.values() if c["gated"])
    fwd = all(c["forward_passed"] for c in cases.values() if c["gated"])
    agreement: dict[str, float] = {}
    for c in cases.values():
        for pair, e in c["engine_agreement"].items():
            agreement[pair] = max(agreement.get(pair, 0.0), e) if np.isfinite(e) else float("nan")
    out: dict[str, Any] = {"passed": eq48 and fwd, "gate": gate, "share_definition": SHARE_DEFINITION,
                           "gate_eq48_passed": eq48,
                           "forward_gate": {"passed": fwd, "tolerance_m": forward.GATE_M, "step_s": forward.STEP_S,
                                            "window_s": forward.WINDOW_S, "engines": list(forward.GATED_ENGINES),
                                            "ran": any(c["forward"] for c in cases.values())}}
    out.update(meta or {})
    out["engine_agreement"] = agreement
    out["cases"] = cases
    return out
