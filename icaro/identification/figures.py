"""The identification study's figures, from the run's arrays (matplotlib's, the Agg backend selected
by :mod:`icaro._report`; the interactive ones by :mod:`icaro._plotly`), and their captions.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._report import Figure  # matplotlib's, the Agg backend selected there
from ..validation.metrics import eq48_error

CAPTIONS = {
    "forces": "One period of the exciting motion: measured motor forces (dots, every 20th sample), the plant's "
              "noise-free forces and the identified model's prediction from the estimated states.",
    "parameters": "Base parameters. Left: the identified value's error in units of its σ (the band: ±3σ). Right: "
                  "the identified values' and the reference set's errors relative to the true (plant) values, %, "
                  "on a log scale (a parameter whose true value is 0 is relative to its σ instead).",
    "cross_check": "Circle case (not used by the identification): the plant's forces, the reference set's model "
                   "and the identified model, with their eq. 48 errors in % (dotted: 1 %).",
    "excitation": "The exciting motion: slider positions and speeds over one period, with the workspace and "
                  "speed limits.",
    "validation": "Second exciting motion (not used by the identification): measured motor forces (dots, every "
                  "20th sample) and the forces predicted from the estimated states by the prior model and the "
                  "identified ones (top three); prediction error of each (bottom three).",
    "monte_carlo": "Monte-Carlo: z = (identified - true) / reported sigma of the weighted least squares over the "
                   "trials, every base parameter (left: per parameter; right: pooled, against the standard normal "
                   "density); right: sigma of every base parameter against the experiment's length, relative to the shortest, "
                   "with the 1/sqrt(length) of white noise.",
}


def forces_figure(tr: dict[str, Any]) -> Figure:
    fig = Figure(figsize=(8.0, 5.6), layout="constrained")
    axes = fig.subplots(3, 1, sharex=True)
    t = tr["t"] - tr["t"][0]
    for i, ax in enumerate(axes):
        ax.plot(t[::20], tr["measured"][::20, i], ".", ms=2, color="0.6", label="measured")
        ax.plot(t, tr["plant"][:, i], color="k", lw=1.0, label="plant (noise-free)")
        ax.plot(t, tr["fit"][:, i], "--", color="tab:red", lw=1.0, label="identified model")
        ax.set_ylabel(f"τ{i + 1} (N)")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8, ncol=3)
    axes[-1].set_xlabel("time t (s)")
    fig.suptitle("Measured and predicted motor forces on the exciting motion")
    return fig


def parameters_figure(summary: dict[str, Any]) -> Figure:
    """Left: (identified − true)/σ per base parameter, the ±3σ band. Right: |error| relative to the
    true value, %, identified and reference set, log scale."""
    rows = summary["base_parameters"]
    fig = Figure(figsize=(8.0, 4.2), layout="constrained")
    ax, ax2 = fig.subplots(1, 2, width_ratios=(1, 1.2))
    x = np.arange(len(rows))
    z = np.array([r["error_over_sigma"] for r in rows])
    ax.axhspan(-3, 3, color="0.92")
    ax.axhline(0.0, color="k", lw=0.8)
    ax.plot(x, z, "o", color="tab:red", label="identified")
    top = max(3.5, float(np.max(np.abs(z))) * 1.15)
    ax.set_ylim(-top, top)
    ax.set_xticks(x, [r["name"] for r in rows], rotation=35, ha="right", fontsize=8)
    ax.set_ylabel("(identified − true) / σ")
    ax.grid(alpha=0.3, axis="y")
    true = np.array([r["true"] for r in rows])
    sig = np.array([r["sigma"] for r in rows])
    scale = np.where(np.abs(true) > 0, np.abs(true), sig)
    ident = np.abs(np.array([r["identified"] for r in rows]) - true) / scale * 100
    ref = np.abs(np.array([r["reference"] for r in rows]) - true) / scale * 100
    w = 0.38
    ax2.bar(x - w / 2, np.maximum(ident, 1e-6), w, color="tab:red", label="identified")
    ax2.bar(x + w / 2, np.maximum(ref, 1e-6), w, color="tab:blue", label="reference set (before)")
    ax2.set_yscale("log")
    ax2.set_xticks(x, [r["name"] for r in rows], rotation=35, ha="right", fontsize=8)
    ax2.set_ylabel("|error| (% of the true value)")
    ax2.grid(alpha=0.3, axis="y", which="major")
    ax2.legend(fontsize=8)
    fig.suptitle("Base parameters: identified and reference against the plant's", fontsize=11)
    return fig


def cross_check_errors(tr: dict[str, Any]) -> dict[str, np.ndarray]:
    """eq. 48 in % of the reference set's model ("before") and of the identified one ("after")
    against the plant's forces on the circle case, per sample and axis, shape (N, 3)."""
    return {key: 100 * eq48_error(tr["plant"], tr[key]) for key in ("before", "after")}


def cross_check_figure(tr: dict[str, Any]) -> Figure:
    fig = Figure(figsize=(8.0, 5.8), layout="constrained")
    axes = fig.subplots(3, 2, sharex=True)
    t = tr["t"]
    eps = cross_check_errors(tr)
    for i in range(3):
        ax = axes[i, 0]
        ax.plot(t, tr["plant"][:, i], "k", lw=1.2, label="plant")
        ax.plot(t, tr["before"][:, i], "--", color="tab:blue", lw=1, label="reference set")
        ax.plot(t, tr["after"][:, i], ":", color="tab:red", lw=1.2, label="identified")
        ax.set_ylabel(f"τ{i + 1} (N)")
        ax.grid(alpha=0.3)
        ax = axes[i, 1]
        for key, style, color in (("before", "--", "tab:blue"), ("after", ":", "tab:red")):
            ax.semilogy(t, eps[key][:, i] + 1e-10, style, color=color)
        ax.axhline(1.0, color="k", ls=":", lw=0.8)
        ax.set_ylabel(f"ε{i + 1} (eq. 48, %)")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    axes[-1, 0].set_xlabel("time t (s)")
    axes[-1, 1].set_xlabel("time t (s)")
    fig.suptitle("Cross-check on the circle case")
    return fig


def excitation_figure(tr: dict[str, Any], summary: dict[str, Any], params) -> Figure:
    fig = Figure(figsize=(8.0, 4.2), layout="constrained")
    ax1, ax2 = fig.subplots(1, 2)
    t = tr["t"] - tr["t"][0]
    q, v = tr["qa"], tr["qda"]
    lo, hi = params.workspace_bounds
    for i in range(3):
        ax1.plot(t, q[:, i] - params.c, label=f"p{i + 1} = q{i + 1} - c")
        ax2.plot(t, v[:, i], label=f"q̇{i + 1}")
    for y in np.unique(np.concatenate([lo, hi])):  # the cube's faces on every axis
        ax1.axhline(y, color="k", ls=":", lw=0.8)
    for y in (-params.max_speed, params.max_speed):
        ax2.axhline(y, color="k", ls=":", lw=0.8)
    ax1.set_ylabel("platform position (m)")
    ax2.set_ylabel("slider speed (m/s)")
    for ax in (ax1, ax2):
        ax.set_xlabel("time t (s)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    e = summary["excitation"]
    fig.suptitle(f"Exciting motion: Fourier series, period {e['period_s']:g} s, {e['harmonics']} harmonics; "
                 f"cond = {summary['condition_number']['excitation']:.3g}")
    return fig


def validation_figure(tr: dict[str, Any]) -> Figure:
    fig = Figure(figsize=(11, 8), layout="constrained")
    axes = fig.subplots(6, 1, sharex=True)
    t = tr["t"] - tr["t"][0]
    styles = {"prior": ("--", "tab:blue"), "wls": ("-", "tab:red"), "pc_wls": (":", "k"), "ols": ("-.", "tab:green")}
    for i in range(3):
        ax = axes[i]
        ax.plot(t[::20], tr["measured"][::20, i], ".", ms=2, color="0.6", label="measured")
        for key in ("prior", "ols", "wls", "pc_wls"):
            ls, c = styles[key]
            ax.plot(t, tr[key][:, i], ls, color=c, lw=0.9, label=key)
        ax.set_ylabel(f"τ{i + 1} (N)")
        ax.grid(alpha=0.3)
        ax = axes[3 + i]
        for key in ("prior", "wls", "pc_wls"):
            ls, c = styles[key]
            ax.plot(t, tr["measured"][:, i] - tr[key][:, i], ls, color=c, lw=0.5, label=key)
        ax.set_ylabel(f"error τ{i + 1} (N)")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=7, ncol=5)
    axes[3].legend(loc="upper right", fontsize=7, ncol=3)
    axes[-1].set_xlabel("t (s)")
    fig.suptitle("Validation: predicted against measured motor forces on a motion never used for fitting")
    return fig


def monte_carlo_figure(summary: dict[str, Any], runs: dict[str, Any], beta_true: np.ndarray) -> Figure:
    fig = Figure(figsize=(11, 4.5), layout="constrained")
    ax1, ax2, ax3 = fig.subplots(1, 3)
    names = [r["name"] for r in summary["base_parameters"]]
    k = list(summary["monte_carlo"]["estimators"]).index("wls")
    z = (runs["beta"][:, k] - beta_true) / runs["sigma"][:, k]
    for j in range(z.shape[1]):
        ax1.plot(np.full(z.shape[0], j) + np.linspace(-0.25, 0.25, z.shape[0]), z[:, j], ".", ms=3)
    ax1.axhline(3, color="k", ls=":", lw=0.8)
    ax1.axhline(-3, color="k", ls=":", lw=0.8)
    ax1.set_xticks(range(len(names)), names, rotation=30, fontsize=7)
    ax1.set_ylabel("z = (identified − true) / σ")
    ax1.grid(alpha=0.3)
    ax2.hist(z.ravel(), bins=min(30, max(5, z.size // 10)), density=True, color="0.7")
    x = np.linspace(-4, 4, 200)
    ax2.plot(x, np.exp(-x**2 / 2) / np.sqrt(2 * np.pi), "k", lw=1, label="N(0, 1)")
    ax2.set_xlabel("z (all base parameters)")
    ax2.set_ylabel("density (1/unit z)")
    ax2.legend(fontsize=8)
    ax2.grid(alpha=0.3)
    ls = summary["length_study"]
    d = np.array([r["duration_s"] for r in ls])
    for n in names:
        s = np.array([r["sigma"][n] for r in ls])
        ax3.loglog(d, s / s[0], "o-", ms=3, lw=0.8, label=n)
    ax3.loglog(d, np.sqrt(d[0] / d), "k--", lw=1.2, label="1/√length")
    ax3.set_xticks(d, [f"{x:g}" for x in d])
    ax3.minorticks_off()
    ax3.set_xlabel("experiment length (s)")
    ax3.set_ylabel("σ / σ at the shortest length")
    ax3.legend(fontsize=6)
    ax3.grid(alpha=0.3, which="both")
    fig.suptitle(f"Monte-Carlo over {summary['monte_carlo']['trials']} noise draws (wls), and σ against the length")
    return fig


def robot_along(params: Any, ex_tr: dict[str, Any]):
    """(t, points, segments) along one period of the exciting motion, from Pinocchio's frames
    (:func:`icaro.validation.figures.stick_figure_along`), or None where the robot cannot be assembled."""
    from ..errors import IcaroError
    from ..validation.figures import stick_figure_along

    try:
        return stick_figure_along(params, ex_tr["t"] - ex_tr["t"][0], ex_tr["qa"])
    except IcaroError:
        return None


def interactive(tr: dict[str, Any]) -> dict[str, str]:
    from .._plotly import stacked_html

    ex = tr["excitation"]
    t = ex["t"] - ex["t"][0]
    out = {"forces": stacked_html(t, [{"measured": ex["measured"][:, i], "plant (noise-free)": ex["plant"][:, i],
                                       "identified model": ex["fit"][:, i]} for i in range(3)],
                                  title="Measured and predicted motor forces, one period", xlabel="time t (s)",
                                  ylabels=[f"τ<sub>{i + 1}</sub> (N)" for i in range(3)],
                                  color={"measured": "#aaaaaa", "plant (noise-free)": "#000000",
                                         "identified model": "#d62728"}, dash={"identified model": "dash"})}
    c = tr["circle"]
    eps = cross_check_errors(c)
    rows = []
    for i in range(3):
        rows.append({"plant": c["plant"][:, i], "reference set": c["before"][:, i], "identified": c["after"][:, i]})
        rows.append({"reference set": eps["before"][:, i], "identified": eps["after"][:, i]})
    labels = []
    for i in range(3):
        labels += [f"τ<sub>{i + 1}</sub> (N)", f"ε<sub>{i + 1}</sub> (%)"]
    out["cross_check"] = stacked_html(c["t"], rows, title="Cross-check on the circle case", xlabel="time t (s)",
                                      ylabels=labels, columns=2, log_y=[False, True] * 3, hlines=[],
                                      color={"plant": "#000000", "reference set": "#1f77b4", "identified": "#d62728"})
    return out


__all__ = ["CAPTIONS", "cross_check_errors", "cross_check_figure", "excitation_figure", "forces_figure", "interactive",
           "monte_carlo_figure", "parameters_figure", "robot_along", "validation_figure"]
