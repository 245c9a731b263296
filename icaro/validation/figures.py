"""Figures of a validation case, from arrays (like the paper's Figs 8-13), the sliders' motion,
each engine over time, and the robot in 3D from the Pinocchio engine's frames.

Each function returns a :class:`matplotlib.figure.Figure` built without pyplot (no global state,
Agg-compatible); the caller saves and discards it. Forces are in N, time in s, errors in %.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import LogLocator, NullLocator

if TYPE_CHECKING:  # pragma: no cover
    from ..params import Params
    from .results import CaseResult

AXIS_COLORS = ("tab:blue", "tab:orange", "tab:green")
PART_STYLE = {
    "total": dict(color="black", lw=1.8, label="τ total"),
    "inertia": dict(color="tab:blue", lw=1.2, label="τ$_M$ inertia"),
    "coriolis": dict(color="tab:green", lw=1.2, label="τ$_V$ Coriolis/centripetal"),
    "gravity": dict(color="tab:red", lw=1.2, label="τ$_G$ gravity"),
}
FIGSIZE = (8.0, 5.8)
"""Inches: at the PDF's text width (174 mm) a figure keeps 0.85 of its size, its legends about 7 pt."""
LEGEND_PT = 8.5
_SUB = ("₁", "₂", "₃")


def _finish(fig: Figure, title: str, *, right: float = 0.98, wspace: float = 0.28) -> Figure:
    # Fixed margins rather than tight_layout: the layout pass costs more than the drawing.
    fig.suptitle(title, fontsize=11)
    fig.subplots_adjust(left=0.08, right=right, bottom=0.08, top=0.85, hspace=0.18, wspace=wspace)
    return fig


def error_scale(pct: np.ndarray, gate: float | None) -> tuple[bool, float]:
    """(log, floor): a log scale when the errors (%) span decades or sit far below the gate, and
    the floor of its axis (a third of the smallest positive error, at least 1e-14 %)."""
    positive = pct[np.isfinite(pct) & (pct > 0)]
    floor = max(float(positive.min()) if positive.size else 1e-14, 1e-14) / 3
    log = positive.size > 0 and (floor * 3 < 1e-3 * float(positive.max()) or
                                 (gate is not None and float(positive.max()) < 1e-3 * 100 * gate))
    return bool(log), floor


def error_figure(t: np.ndarray, tau_ref: np.ndarray, tau_paper: np.ndarray, eps: np.ndarray, *,
                 gate: float | None, title: str) -> Figure:
    """Left: τ_r (multibody) and τ_m (paper's model) per motor. Right: eq. 48, ε_i(t) in %, with
    the gate (like the paper's Fig. 8); on a log scale when the errors sit decades below it."""
    fig = Figure(figsize=FIGSIZE)
    axes = fig.subplots(3, 2, sharex=True)
    pct = 100 * np.asarray(eps, dtype=float)
    log, floor = error_scale(pct, gate)
    for i in range(3):
        a, b = axes[i, 0], axes[i, 1]
        a.plot(t, tau_ref[:, i], color=AXIS_COLORS[i], lw=1.8, label="τ$_r$ multibody")
        a.plot(t, tau_paper[:, i], color="black", lw=1.0, ls="--", label="τ$_m$ paper's model")
        a.set_ylabel(f"motor {i + 1} force (N)")
        a.grid(alpha=0.3)
        top = max(float(np.nanmax(pct[:, i])) if np.any(np.isfinite(pct[:, i])) else 1.0,
                  100 * gate if gate is not None else 0.0)
        if log:
            b.semilogy(t, np.where(pct[:, i] > 0, pct[:, i], np.nan), color=AXIS_COLORS[i], lw=1.2,
                       label=f"ε{_SUB[i]} (eq. 48)")
            b.set_ylim(floor, top * 3)
            b.yaxis.set_major_locator(LogLocator(numticks=6))
            b.yaxis.set_minor_locator(NullLocator())
        else:
            b.plot(t, pct[:, i], color=AXIS_COLORS[i], lw=1.2, label=f"ε{_SUB[i]} (eq. 48)")
            b.set_ylim(0, top * 1.15)
        if gate is not None:
            b.axhline(100 * gate, color="red", ls=":", lw=1.2, label=f"gate {100 * gate:g} %")
        b.set_ylabel(f"ε{_SUB[i]} (%)")
        b.grid(alpha=0.3)
        if i == 0:  # the same curves on every row: one legend, above the first
            a.legend(fontsize=LEGEND_PT, loc="lower left", bbox_to_anchor=(0, 1.0), ncol=2, frameon=False)
            b.legend(fontsize=LEGEND_PT, loc="lower left", bbox_to_anchor=(0, 1.0), ncol=2, frameon=False)
    axes[2, 0].set_xlabel("time t (s)")
    axes[2, 1].set_xlabel("time t (s)")
    return _finish(fig, title)


def contributions_figure(t: np.ndarray, total: np.ndarray, inertia: np.ndarray, coriolis: np.ndarray,
                         gravity: np.ndarray, *, max_force: float | None, title: str) -> Figure:
    """τ_i and its three parts τ_M, τ_V, τ_G of eq. 47 per motor (like the paper's Figs 9-12).
    The motor limit is drawn when a force comes within 80 % of it."""
    fig = Figure(figsize=FIGSIZE)
    axes = fig.subplots(3, 1, sharex=True)
    parts = {"total": total, "inertia": inertia, "coriolis": coriolis, "gravity": gravity}
    for i, ax in enumerate(axes):
        for name, arr in parts.items():
            ax.plot(t, arr[:, i], **PART_STYLE[name])
        peak = float(np.max(np.abs(total[:, i])))
        if max_force is not None and peak > 0.8 * max_force:
            for s in (1, -1):
                ax.axhline(s * max_force, color="grey", ls="--", lw=1.0,
                           label=f"motor limit ±{max_force:g} N" if s == 1 else None)
        ax.set_ylabel(f"motor {i + 1} force (N)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=LEGEND_PT, loc="center left", bbox_to_anchor=(1.0, 0.5))
    axes[-1].set_xlabel("time t (s)")
    return _finish(fig, title, right=0.76)


def diagonal_mass_figure(t: np.ndarray, tau_M: np.ndarray, tau_M_diag: np.ndarray, eps51: np.ndarray, *,
                         title: str) -> Figure:
    """Left: τ_M = M q̈ and τ_M' = M' q̈ (eq. 49, 50). Right: eq. 51, ε'_i(t) in % (like Fig. 13)."""
    fig = Figure(figsize=FIGSIZE)
    axes = fig.subplots(3, 2, sharex=True)
    for i in range(3):
        a, b = axes[i, 0], axes[i, 1]
        a.plot(t, tau_M[:, i], color=AXIS_COLORS[i], lw=1.6, label="τ$_M$ = M q̈$_a$")
        a.plot(t, tau_M_diag[:, i], color="black", lw=1.0, ls="--", label="τ$_{M'}$ = M' q̈$_a$")
        a.set_ylabel(f"motor {i + 1} (N)")
        a.grid(alpha=0.3)
        if i == 0:
            a.legend(fontsize=LEGEND_PT, loc="lower left", bbox_to_anchor=(0, 1.0), ncol=2, frameon=False)
        b.plot(t, 100 * eps51[:, i], color=AXIS_COLORS[i], lw=1.2, label=f"ε'{_SUB[i]} (eq. 51)")
        b.set_ylabel(f"ε'{_SUB[i]} (%)")
        b.grid(alpha=0.3)
    axes[2, 0].set_xlabel("time t (s)")
    axes[2, 1].set_xlabel("time t (s)")
    return _finish(fig, title)


def case_figures(result: "CaseResult", stick: "object | None" = None) -> dict[str, Figure]:
    """The figures of a case: "robot" (from the engine's frames), "motion", "error" (eq. 48),
    "contributions", "diagonal_mass" (eq. 51) and "engines" (each engine over time, when any ran).
    ``stick``: the (t, points, segments) of :func:`robot_frames`, if already computed."""
    c, tr = result.case, result.trajectory
    name = f"{c.name}: {c.title}"
    figs = {
        "robot": robot_figure(result, stick),
        "motion": motion_figure(result),
        "error": error_figure(tr.t, result.tau_multibody, result.tau_paper, result.eps,
                              gate=result.gate,  # drawn for ungated cases too, for scale
                              title=f"{name}\nactuator forces and eq. 48 error"),
        "contributions": contributions_figure(tr.t, result.tau_paper, result.tau_M, result.tau_V, result.tau_G,
                                              max_force=result.params_paper.max_force,
                                              title=f"{name}\ncontributions to the actuator forces (eq. 47, paper's model)"),
        "diagonal_mass": diagonal_mass_figure(tr.t, result.tau_M, result.tau_M_diag, result.eps51,
                                              title=f"{name}\ninertia term with M and with M' = diag M (eqs 49-51)"),
    }
    eng = engines_figure(result)
    if eng is not None:
        figs["engines"] = eng
    return figs


def native_figure(result: "CaseResult") -> Figure | None:
    """The engines' native closed-chain answers against the right one, along one case: per motor,
    the paper model's τ and each engine's native τ (MuJoCo's ``mj_inverse`` at the sliders, Drake's
    ``CalcInverseDynamics``), N. The engines' projected answers are not drawn: they lie on the paper
    model's curve to round-off (the caption gives the figure). None when no engine has a native answer."""
    natives = {n: r for n, r in result.engines.items() if r.native is not None}
    if not natives:
        return None
    t = result.trajectory.t
    fig = Figure(figsize=(8.0, 5.0))
    axes = fig.subplots(3, 1, sharex=True)
    styles = ("--", "-.", ":")
    for i, ax in enumerate(axes):
        ax.plot(t, result.tau_paper[:, i], color="black", lw=2.0, label="paper model (= every engine, projected)")
        for k, (name, run) in enumerate(natives.items()):
            ax.plot(t, run.native[:, i], lw=1.4, color=("tab:red", "tab:purple", "tab:brown")[k % 3],
                    ls=styles[k % 3], label=f"{name}, native")
        ax.set_ylabel(f"τ{_SUB[i]} (N)")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("time t (s)")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=LEGEND_PT, ncol=3, loc="upper center", bbox_to_anchor=(0.5, 0.915),
               frameon=False)
    return _finish(fig, f"{result.case.name}: the engines' native closed-chain inverse dynamics")


def motion_figure(result: "CaseResult") -> Figure:
    """The sliders' motion q_a,i(t) (mm, about the first sample), velocity (m/s) and acceleration (m/s²)."""
    tr = result.trajectory
    fig = Figure(figsize=(8.0, 4.6))
    axes = fig.subplots(1, 3, sharex=True)
    for i in range(3):
        axes[0].plot(tr.t, 1e3 * (tr.qa[:, i] - tr.qa[0, i]), color=AXIS_COLORS[i], lw=1.4, label=f"slider {i + 1}")
        axes[1].plot(tr.t, tr.qda[:, i], color=AXIS_COLORS[i], lw=1.4)
        axes[2].plot(tr.t, tr.qdda[:, i], color=AXIS_COLORS[i], lw=1.4)
    for ax, lab in zip(axes, ("q$_{a,i}$ − q$_{a,i}$(0) (mm)", "q̇$_{a,i}$ (m/s)", "q̈$_{a,i}$ (m/s²)")):
        ax.set_ylabel(lab)
        ax.set_xlabel("time t (s)")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=LEGEND_PT, loc="lower left", bbox_to_anchor=(0, 1.0), ncol=3, frameon=False)
    fig.suptitle(f"{result.case.name}: the sliders' motion (the input of both models)", fontsize=11)
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.13, top=0.80, wspace=0.42)
    return fig


def engines_figure(result: "CaseResult") -> Figure | None:
    """Every engine against the paper model over time: eq. 48 with the engine's closed-chain τ as
    τ_r, per motor, on a log scale (round-off sits near 1e-14 %). None with fewer than one engine."""
    if not result.engines:
        return None
    t = result.trajectory.t
    fig = Figure(figsize=(8.0, 4.6))
    axes = fig.subplots(1, 3, sharex=True, sharey=True)
    for i, ax in enumerate(axes):
        for k, (name, run) in enumerate(result.engines.items()):
            pct = 100 * np.asarray(run.eps[:, i], dtype=float)
            ax.semilogy(t, np.where(pct > 0, pct, np.nan), ls="none", marker=(".", "x", "+")[k % 3], ms=2.5,
                        alpha=0.7, label=name)  # dots: round-off has no curve to follow
        ax.set_title(f"motor {i + 1}", fontsize=9)
        ax.set_xlabel("time t (s)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("ε$_i$ (eq. 48) of the engine's τ (%)")
    axes[0].legend(fontsize=LEGEND_PT, loc="lower left", bbox_to_anchor=(0, 1.08), ncol=3, frameon=False)
    fig.suptitle(f"{result.case.name}: each engine against the paper model over time", fontsize=11)
    fig.subplots_adjust(left=0.1, right=0.98, bottom=0.13, top=0.78, wspace=0.12)
    return fig


def robot_figure(result: "CaseResult", stick: "object | None" = None) -> Figure:
    """The robot at four instants and the platform's path, from the Pinocchio engine's own frames
    (:func:`icaro.icaro_robot.pinocchio.robot_stick_figure`), not the paper's kinematics."""
    from .._viewer import robot_view_figure

    t, pts, segs = stick if stick is not None else robot_frames(result)
    return robot_view_figure(t, pts, segs, path=pts.get("platform"), title=f"{result.case.name}: the robot "
                             "(Pinocchio's frames) and the platform's path", instants=4, size=(6.4, 5.4))


ROBOT_SAMPLES = 240
"""Samples of a case at which the robot's frames are evaluated for its 3D view (evenly spaced)."""


def stick_figure_along(params: "Params", t: np.ndarray, qa: np.ndarray, samples: int = ROBOT_SAMPLES
                       ) -> tuple[np.ndarray, dict[str, np.ndarray], list]:
    """(t, points, segments) of the robot along the motion (t s, q_a m, (K, 3)): Pinocchio's joint
    and link frames at the assembled configurations of ``samples`` evenly spaced instants (m, frame
    {0}); what every report's 3D view of the robot shows.

    Raises:
        IcaroError: a sample the robot cannot be assembled at.
    """
    from .._plotly import evenly_spaced
    from ..icaro_robot.pinocchio import robot_stick_figure

    idx = evenly_spaced(np.asarray(t).size, samples)
    sf = robot_stick_figure(params, np.asarray(qa)[idx])
    return np.asarray(t)[idx], sf.points, sf.segments


def robot_frames(result: "CaseResult", samples: int = ROBOT_SAMPLES) -> tuple[np.ndarray, dict[str, np.ndarray], list]:
    """(t, points, segments) of the robot along the case (:func:`stick_figure_along`)."""
    tr = result.trajectory
    return stick_figure_along(result.params_multibody, tr.t, tr.qa, samples)
