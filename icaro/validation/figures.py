"""Figures of a validation case, from arrays (like the paper's Figs 8-13), plus a 3D sketch.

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
    "inertia": dict(color="tab:blue", lw=1.2, label="τ_M inertia"),
    "coriolis": dict(color="tab:green", lw=1.2, label="τ_V Coriolis/centripetal"),
    "gravity": dict(color="tab:red", lw=1.2, label="τ_G gravity"),
}
FIGSIZE = (10.0, 7.0)
_SUB = ("₁", "₂", "₃")


def _finish(fig: Figure, title: str, *, right: float = 0.98, wspace: float = 0.28) -> Figure:
    # Fixed margins rather than tight_layout: the layout pass costs more than the drawing.
    fig.suptitle(title, fontsize=11)
    fig.subplots_adjust(left=0.08, right=right, bottom=0.08, top=0.85, hspace=0.18, wspace=wspace)
    return fig


def error_figure(t: np.ndarray, tau_ref: np.ndarray, tau_paper: np.ndarray, eps: np.ndarray, *,
                 gate: float | None, title: str) -> Figure:
    """Left: τ_r (multibody) and τ_m (paper's model) per motor. Right: eq. 48, ε_i(t) in %, with
    the gate (like the paper's Fig. 8); on a log scale when the errors sit decades below it."""
    fig = Figure(figsize=FIGSIZE)
    axes = fig.subplots(3, 2, sharex=True)
    pct = 100 * np.asarray(eps, dtype=float)
    positive = pct[np.isfinite(pct) & (pct > 0)]
    floor = max(float(positive.min()) if positive.size else 1e-14, 1e-14) / 3
    # A log scale when the errors span decades (or sit far below the gate), linear otherwise.
    log = positive.size > 0 and (floor * 3 < 1e-3 * float(positive.max()) or
                                 (gate is not None and float(positive.max()) < 1e-3 * 100 * gate))
    for i in range(3):
        a, b = axes[i, 0], axes[i, 1]
        a.plot(t, tau_ref[:, i], color=AXIS_COLORS[i], lw=1.8, label="τ_r multibody")
        a.plot(t, tau_paper[:, i], color="black", lw=1.0, ls="--", label="τ_m paper's model")
        a.set_ylabel(f"motor {i + 1} force [N]")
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
        b.set_ylabel(f"ε{_SUB[i]} [%]")
        b.grid(alpha=0.3)
        if i == 0:  # the same curves on every row: one legend, above the first
            a.legend(fontsize=7, loc="lower left", bbox_to_anchor=(0, 1.0), ncol=2, frameon=False)
            b.legend(fontsize=7, loc="lower left", bbox_to_anchor=(0, 1.0), ncol=2, frameon=False)
    axes[2, 0].set_xlabel("time t [s]")
    axes[2, 1].set_xlabel("time t [s]")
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
        ax.set_ylabel(f"motor {i + 1} force [N]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.0, 0.5))
    axes[-1].set_xlabel("time t [s]")
    return _finish(fig, title, right=0.76)


def diagonal_mass_figure(t: np.ndarray, tau_M: np.ndarray, tau_M_diag: np.ndarray, eps51: np.ndarray, *,
                         title: str) -> Figure:
    """Left: τ_M = M q̈ and τ_M' = M' q̈ (eq. 49, 50). Right: eq. 51, ε'_i(t) in % (like Fig. 13)."""
    fig = Figure(figsize=FIGSIZE)
    axes = fig.subplots(3, 2, sharex=True)
    for i in range(3):
        a, b = axes[i, 0], axes[i, 1]
        a.plot(t, tau_M[:, i], color=AXIS_COLORS[i], lw=1.6, label="τ_M = M q̈_a")
        a.plot(t, tau_M_diag[:, i], color="black", lw=1.0, ls="--", label="τ_M' = M' q̈_a")
        a.set_ylabel(f"motor {i + 1} [N]")
        a.grid(alpha=0.3)
        if i == 0:
            a.legend(fontsize=7, loc="lower left", bbox_to_anchor=(0, 1.0), ncol=2, frameon=False)
        b.plot(t, 100 * eps51[:, i], color=AXIS_COLORS[i], lw=1.2, label=f"ε'{_SUB[i]} (eq. 51)")
        b.set_ylabel(f"ε'{_SUB[i]} [%]")
        b.grid(alpha=0.3)
    axes[2, 0].set_xlabel("time t [s]")
    axes[2, 1].set_xlabel("time t [s]")
    return _finish(fig, title)


def robot_sketch(params: "Params", qa: np.ndarray, *, t: np.ndarray | None = None, title: str,
                 instants: int = 3) -> Figure:
    """A 3D sketch of the robot at a few instants along the motion, with the platform's path and
    the workspace cube, in {0} (m). Uses :func:`icaro.paper.kinematics.joint_origins`."""
    from ..paper import kinematics

    qa = np.asarray(qa, dtype=float)
    p_path = kinematics.platform_position(params, qa)
    # Fractions of the run that do not fall on whole turns of the periodic cases.
    idx = np.unique((np.linspace(0.0, 0.8, instants) * (len(qa) - 1)).round().astype(int))
    pts = kinematics.joint_origins(params, qa[idx])
    fig = Figure(figsize=(7.5, 7.0))
    ax = fig.add_subplot(projection="3d")
    lo, hi = params.workspace_bounds
    # Workspace cube (the 12 edges).
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    for a in range(8):
        for b in range(a + 1, 8):
            if np.sum(corners[a] != corners[b]) == 1:
                ax.plot(*corners[[a, b]].T, color="lightgrey", lw=0.8)
    reach = float(np.max(np.concatenate([pts["S"].ravel(), hi]))) * 1.1
    for i in range(3):  # the actuated axes a_i through the origin of {0}
        end = np.zeros(3)
        end[i] = reach
        ax.plot(*np.stack([np.zeros(3), end]).T, color=AXIS_COLORS[i], lw=2.5, alpha=0.5)
        ax.text(*end, f"a{_SUB[i]}", color=AXIS_COLORS[i])
    ax.plot(*p_path.T, color="black", lw=1.5, label="platform path p(t)")
    shades = np.linspace(0.35, 1.0, len(idx))
    for k, alpha in enumerate(shades):
        S, A, D, p = pts["S"][k], pts["A"][k], pts["D"][k], pts["p"][k]
        for i in range(3):
            ax.plot(*np.stack([S[i], A[i], D[i]]).T, color=AXIS_COLORS[i], lw=2.0, alpha=alpha,
                    marker="o", ms=3, label=f"leg {i + 1}" if k == len(idx) - 1 else None)
        tri = np.vstack([D, D[:1]])
        ax.plot(*tri.T, color="dimgrey", lw=1.5, alpha=alpha)
        ax.scatter(*p, color="black", s=12, alpha=alpha)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_xlim(0, reach)
    ax.set_ylim(0, reach)
    ax.set_zlim(0, reach)
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=22, azim=35)
    ax.legend(fontsize=7, loc="upper left")
    when = ", ".join(f"{t[k]:.2f}" for k in idx) + " s" if t is not None else f"samples {idx.tolist()}"
    ax.set_title(f"{title}\nrobot drawn at t = {when} (faint to dark); grey: workspace cube", fontsize=9)
    return fig


def case_figures(result: "CaseResult") -> dict[str, Figure]:
    """The four figures of a case: "error" (eq. 48), "contributions", "diagonal_mass" (eq. 51),
    "sketch"."""
    c, tr = result.case, result.trajectory
    name = f"{c.name}: {c.title}"
    return {
        "error": error_figure(tr.t, result.tau_multibody, result.tau_paper, result.eps,
                              gate=result.gate,  # drawn for ungated cases too, for scale
                              title=f"{name}\nactuator forces and eq. 48 error"),
        "contributions": contributions_figure(tr.t, result.tau_paper, result.tau_M, result.tau_V, result.tau_G,
                                              max_force=result.params_paper.max_force,
                                              title=f"{name}\ncontributions to the actuator forces (eq. 47, paper's model)"),
        "diagonal_mass": diagonal_mass_figure(tr.t, result.tau_M, result.tau_M_diag, result.eps51,
                                              title=f"{name}\ninertia term with M and with M' = diag M (eqs 49-51)"),
        "sketch": robot_sketch(result.params_paper, tr.qa, t=tr.t, title=name),
    }


def native_figure(result: "CaseResult") -> Figure | None:
    """The engines' native closed-chain answers against the right one, along one case: per motor,
    the paper model's τ, each engine's projected τ (through its welds) and its native τ (e.g.
    MuJoCo's ``mj_inverse`` at the sliders, Drake's ``CalcInverseDynamics``), N. None when no
    engine of the run has a native answer."""
    natives = {n: r for n, r in result.engines.items() if r.native is not None}
    if not natives:
        return None
    t = result.trajectory.t
    fig = Figure(figsize=(10.0, 6.0))
    axes = fig.subplots(3, 1, sharex=True)
    styles = ("--", ":", "-.")
    for i, ax in enumerate(axes):
        ax.plot(t, result.tau_paper[:, i], color="black", lw=2.2, label="paper model")
        for k, (name, run) in enumerate(result.engines.items()):
            ax.plot(t, run.tau[:, i], lw=1.0, ls=styles[k % 3], label=f"{name}, projected")
        for k, (name, run) in enumerate(natives.items()):
            ax.plot(t, run.native[:, i], lw=1.4, color=("tab:red", "tab:purple", "tab:brown")[k % 3],
                    ls=styles[k % 3], label=f"{name}, native")
        ax.set_ylabel(f"motor {i + 1} [N]")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=7, ncol=6, loc="upper center", bbox_to_anchor=(0.5, 0.925))
    return _finish(fig, f"{result.case.name}: the engines' native closed-chain inverse dynamics against the "
                        "projected one and the paper model")
