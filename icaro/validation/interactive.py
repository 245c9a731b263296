"""The interactive counterparts of :mod:`.figures` for report.html (plotly fragments: zoom, hover
values, curves toggled from the legend) and the robot's 3D view along a case.

Each function takes a :class:`~.results.CaseResult` and returns an HTML fragment; the page carries
plotly.js once (:mod:`icaro._plotly`). Units: forces N, errors %, time s; the robot in m, frame {0},
from the Pinocchio engine's frames (:func:`.figures.robot_frames`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .._plotly import stacked_html
from .._viewer import robot_view_html
from .figures import error_scale

if TYPE_CHECKING:  # pragma: no cover
    from .results import CaseResult

_MOTOR = ("τ<sub>1</sub> (N)", "τ<sub>2</sub> (N)", "τ<sub>3</sub> (N)")


def forces_plot(r: "CaseResult") -> str:
    """τ_r (multibody, the reference) and τ_m (paper's model), per motor."""
    rows = [{"τ<sub>r</sub> multibody": r.tau_multibody[:, i], "τ<sub>m</sub> paper's model": r.tau_paper[:, i]}
            for i in range(3)]
    return stacked_html(r.trajectory.t, rows, title=f"{r.case.name}: actuator forces", xlabel="time t (s)",
                        ylabels=_MOTOR, dash={"τ<sub>m</sub> paper's model": "dash"},
                        color={"τ<sub>r</sub> multibody": "#1f77b4", "τ<sub>m</sub> paper's model": "#000000"})


def error_plot(r: "CaseResult") -> str:
    """ε_i(t) of eq. 48, %, per motor, with the gate (log scale when the errors span decades)."""
    pct = 100 * np.asarray(r.eps, dtype=float)
    log, _ = error_scale(pct, r.gate)
    rows = [{f"ε<sub>{i + 1}</sub> (eq. 48)": np.where(pct[:, i] > 0, pct[:, i], np.nan) if log else pct[:, i]}
            for i in range(3)]
    return stacked_html(r.trajectory.t, rows, title=f"{r.case.name}: eq. 48 error (dotted: the {100 * r.gate:g} % gate)",
                        xlabel="time t (s)", ylabels=[f"ε<sub>{i + 1}</sub> (%)" for i in range(3)], log_y=log,
                        hlines=[(100 * r.gate, "gate")], height_px=460)


def contributions_plot(r: "CaseResult") -> str:
    """τ and its parts τ_M, τ_V, τ_G (eq. 47, paper's model), per motor."""
    rows = [{"τ total": r.tau_paper[:, i], "τ<sub>M</sub> inertia": r.tau_M[:, i],
             "τ<sub>V</sub> Coriolis/centripetal": r.tau_V[:, i], "τ<sub>G</sub> gravity": r.tau_G[:, i]}
            for i in range(3)]
    return stacked_html(r.trajectory.t, rows, title=f"{r.case.name}: contributions to the forces (eq. 47)",
                        xlabel="time t (s)", ylabels=_MOTOR,
                        color={"τ total": "#000000", "τ<sub>M</sub> inertia": "#1f77b4",
                               "τ<sub>V</sub> Coriolis/centripetal": "#2ca02c", "τ<sub>G</sub> gravity": "#d62728"})


def diagonal_mass_plot(r: "CaseResult") -> str:
    """τ_M = M q̈ and τ_M' = M' q̈ (eqs 49, 50), and ε'_i of eq. 51, per motor."""
    rows = []
    for i in range(3):
        rows.append({"τ<sub>M</sub> = M q̈<sub>a</sub>": r.tau_M[:, i], "τ<sub>M'</sub> = M' q̈<sub>a</sub>": r.tau_M_diag[:, i]})
        rows.append({"ε' (eq. 51)": 100 * r.eps51[:, i]})
    labels = []
    for i in range(3):
        labels += [f"τ<sub>M,{i + 1}</sub> (N)", f"ε'<sub>{i + 1}</sub> (%)"]
    return stacked_html(r.trajectory.t, rows, title=f"{r.case.name}: inertia term with M and with M' = diag M",
                        xlabel="time t (s)", ylabels=labels, columns=2,
                        dash={"τ<sub>M'</sub> = M' q̈<sub>a</sub>": "dash"})


def motion_plot(r: "CaseResult") -> str:
    """The sliders' positions (mm about the first sample), velocities and accelerations."""
    tr = r.trajectory
    names = [f"slider {i + 1}" for i in range(3)]
    rows = [{n: 1e3 * (tr.qa[:, i] - tr.qa[0, i]) for i, n in enumerate(names)},
            {n: tr.qda[:, i] for i, n in enumerate(names)},
            {n: tr.qdda[:, i] for i, n in enumerate(names)}]
    return stacked_html(tr.t, rows, title=f"{r.case.name}: the sliders' motion", xlabel="time t (s)",
                        ylabels=["q<sub>a</sub> − q<sub>a</sub>(0) (mm)", "q̇<sub>a</sub> (m/s)", "q̈<sub>a</sub> (m/s²)"],
                        height_px=480)


def engines_plot(r: "CaseResult") -> str | None:
    """Each engine's eq. 48 against the paper model over time, per motor, %, log scale."""
    if not r.engines:
        return None
    rows = []
    for i in range(3):
        rows.append({name: np.where(run.eps[:, i] > 0, 100 * run.eps[:, i], np.nan) for name, run in r.engines.items()})
    return stacked_html(r.trajectory.t, rows, title=f"{r.case.name}: each engine against the paper model (eq. 48)",
                        xlabel="time t (s)", ylabels=[f"ε<sub>{i + 1}</sub> (%)" for i in range(3)], log_y=True,
                        height_px=460)


def native_plot(r: "CaseResult") -> str | None:
    """The paper model's τ and each engine's native closed-chain answer, per motor (N)."""
    natives = {n: run for n, run in r.engines.items() if run.native is not None}
    if not natives:
        return None
    rows = [{"paper model (= every engine, projected)": r.tau_paper[:, i],
             **{f"{n}, native": run.native[:, i] for n, run in natives.items()}} for i in range(3)]
    return stacked_html(r.trajectory.t, rows, title=f"{r.case.name}: the engines' native closed-chain inverse dynamics",
                        xlabel="time t (s)", ylabels=_MOTOR, color={"paper model (= every engine, projected)": "#000000"})


def robot_view(r: "CaseResult", stick: tuple[np.ndarray, dict[str, np.ndarray], list]) -> str:
    """The robot along the case, in 3D (rotate, play, scrub), from :func:`.figures.robot_frames`."""
    t, pts, segs = stick
    return robot_view_html(t, pts, segs, path=pts.get("platform"),
                           title=f"{r.case.name}: the robot from Pinocchio's frames (drag to rotate)")
