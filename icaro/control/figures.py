"""Figures of the control study, from the runs' arrays.

Each function returns a :class:`matplotlib.figure.Figure` built without pyplot (no global state,
Agg-compatible); the caller saves and discards it. Time in s, errors in µm, forces in N.
"""

from __future__ import annotations

from typing import Any, Mapping, Sequence

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import FuncFormatter, LogLocator, NullLocator

from .plant import LoopResult

CONTROLLER_STYLE: Mapping[str, dict[str, Any]] = {
    "pd": dict(color="tab:red", lw=1.3, label="PD"),
    "pd_gravity": dict(color="tab:orange", lw=1.3, label="PD + gravity"),
    "feedforward": dict(color="tab:purple", lw=1.2, label="PD + feedforward"),
    "computed_torque_full": dict(color="black", lw=1.4, label="computed torque, full"),
    "computed_torque_no_coriolis": dict(color="tab:green", lw=1.1, label="computed torque, no Coriolis"),
    "computed_torque_diagonal_mass": dict(color="tab:blue", lw=1.1, label="computed torque, diagonal M'"),
}
FIGSIZE = (8.0, 5.8)
MAX_POINTS = 1500
"""Points drawn per curve (every k-th sample, keeping each stride's largest |value| for the error
plots so no peak is lost)."""


def _plain(value: float, _pos: int) -> str:
    """A tick label in plain text (1000, 10, 0.1): mathtext labels cost more than the curves."""
    return f"{value:g}"


PLAIN = FuncFormatter(_plain)


def _style(name: str, k: int) -> dict[str, Any]:
    fallback = ("tab:brown", "tab:pink", "tab:gray", "tab:olive", "tab:cyan")
    return dict(CONTROLLER_STYLE.get(name, dict(color=fallback[k % len(fallback)], lw=1.1, label=name)))


def _decimate_peaks(t: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """At most about MAX_POINTS points: per stride, the sample of largest |y| (peaks kept, those of
    the last, shorter stride too)."""
    n = t.size
    stride = max(1, int(np.ceil(n / MAX_POINTS)))
    if stride == 1:
        return t, y
    m = (n // stride) * stride
    blocks = np.abs(y[:m]).reshape(-1, stride)
    idx = np.arange(0, m, stride) + np.argmax(blocks, axis=1)
    if m < n:
        idx = np.append(idx, m + int(np.argmax(np.abs(y[m:]))))
    return t[idx], y[idx]


def _decimate(t: np.ndarray, *ys: np.ndarray) -> tuple[np.ndarray, ...]:
    """Every k-th sample, at most about MAX_POINTS (for the force curves, which are smooth)."""
    stride = max(1, int(np.ceil(t.size / MAX_POINTS)))
    return (t[::stride],) + tuple(y[::stride] for y in ys)


def _finish(fig: Figure, title: str, *, right: float = 0.70) -> Figure:
    fig.suptitle(title, fontsize=11)
    fig.subplots_adjust(left=0.09, right=right, bottom=0.08, top=0.88, hspace=0.15)
    return fig


def error_figure(runs: Mapping[str, LoopResult], *, title: str) -> Figure:
    """|e_i(t)| = |q_ref,i − q_a,i| per controller, one axis per slider, log scale (µm)."""
    fig = Figure(figsize=FIGSIZE)
    axes = fig.subplots(3, 1, sharex=True)
    floor = np.inf
    top = 0.0
    for k, (name, r) in enumerate(runs.items()):
        err = np.abs(r.error) * 1e6
        for i, ax in enumerate(axes):
            tt, yy = _decimate_peaks(r.t, err[:, i])
            positive = yy[yy > 0]
            if positive.size:
                floor = min(floor, float(np.percentile(positive, 5)))
                top = max(top, float(positive.max()))
            ax.semilogy(tt, np.where(yy > 0, yy, np.nan), **(_style(name, k) if i == 0 else
                                                              {**_style(name, k), "label": None}))
    for i, ax in enumerate(axes):
        ax.set_ylabel(f"|e{i + 1}| (µm)")
        ax.grid(alpha=0.3, which="both")
        if np.isfinite(floor) and top > 0:
            ax.set_ylim(max(floor / 3, top * 1e-6), top * 2)
        ax.yaxis.set_major_locator(LogLocator(numticks=6))
        ax.yaxis.set_minor_locator(NullLocator())
        ax.yaxis.set_major_formatter(PLAIN)
    axes[0].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    axes[-1].set_xlabel("time t (s)")
    return _finish(fig, title)


def force_figure(runs: Mapping[str, LoopResult], *, title: str) -> Figure:
    """Applied force τ_i per controller (N); the motors' limit ±max_force drawn when a force comes
    within 80 % of it; samples clipped at the limit marked (at the applied force, the limit: the
    clipped command itself never reached the robot)."""
    fig = Figure(figsize=FIGSIZE)
    axes = fig.subplots(3, 1, sharex=True)
    limit = None
    peak = 0.0
    for k, (name, r) in enumerate(runs.items()):
        limit = r.max_force
        st = _style(name, k)
        tt, tau = _decimate(r.t, r.tau)
        peak = max(peak, float(np.max(np.abs(r.tau))) if r.tau.size else 0.0)
        for i, ax in enumerate(axes):
            ax.plot(tt, tau[:, i], **st)
            sat = r.saturated[:, i]
            if np.any(sat):
                ax.plot(r.t[sat], r.tau[sat, i], ls="none", marker="x", ms=3.5, color=st["color"],
                        label=f"{st['label']}: clipped at the limit")
    for i, ax in enumerate(axes):
        if limit is not None and peak > 0.8 * limit:
            for s in (1, -1):
                ax.axhline(s * limit, color="red", ls="--", lw=1.0, label=f"motor limit ±{limit:g} N")
        ax.set_ylabel(f"τ{i + 1} (N)")
        ax.grid(alpha=0.3)
    # One legend for the three axes (a label drawn on several axes once).
    seen: dict[str, Any] = {}
    for ax in axes:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            seen.setdefault(label, handle)
    fig.legend(list(seen.values()), list(seen), fontsize=8, loc="center left", bbox_to_anchor=(0.70, 0.5))
    axes[-1].set_xlabel("time t (s)")
    return _finish(fig, title, right=0.69)


def rms_bar_figure(summary: Mapping[str, Any], *, title: str) -> Figure:
    """RMS tracking error norm (µm, log scale) per controller, grouped by case."""
    cases = list(summary["cases"])
    controllers: Sequence[str] = summary["controllers"]
    fig = Figure(figsize=(8.0, 4.6))
    ax = fig.add_subplot()
    width = 0.8 / max(len(controllers), 1)
    x = np.arange(len(cases))
    shown: list[float] = []
    for k, ctrl in enumerate(controllers):
        vals = [summary["cases"][c][ctrl]["rms_error_norm_m"] * 1e6
                if summary["cases"][c][ctrl].get("completed") else np.nan for c in cases]
        ax.bar(x + (k - (len(controllers) - 1) / 2) * width, vals, width, color=_style(ctrl, k)["color"],
               label=_style(ctrl, k)["label"])
        shown += [v for v in vals if np.isfinite(v) and v > 0]
    ax.set_yscale("log")
    if shown:  # from the decade below the smallest bar (a stopped run has none)
        ax.set_ylim(bottom=10.0 ** np.floor(np.log10(min(shown))))
    ax.yaxis.set_major_formatter(PLAIN)
    ax.yaxis.set_minor_locator(NullLocator())
    ax.set_xticks(x)
    ax.set_xticklabels(cases)
    ax.set_ylabel("RMS tracking error |e| (µm)")
    ax.grid(alpha=0.3, axis="y", which="both")
    ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5))
    fig.suptitle(title, fontsize=11)
    fig.subplots_adjust(left=0.08, right=0.70, bottom=0.1, top=0.9)
    return fig


__all__ = ["error_figure", "force_figure", "rms_bar_figure"]
