"""Our findings, in words: the sentence each case's summary carries beside the paper's finding
(its numbers by :mod:`icaro._numbers`). From summary entries only (no arrays, no model calls), so
:mod:`.results` can phrase a finding without importing the report.
"""

from __future__ import annotations

from typing import Any

from .._numbers import percents


def our_finding(c: dict[str, Any]) -> str:
    """Our finding for one case, from its summary entry (the numbers, phrased like the paper's)."""
    sh = c["shares"]
    peak = {k: max(v) for k, v in sh.items()}
    dominant = max(peak, key=peak.get)
    names = {"inertia": "inertia (tau_M)", "coriolis": "Coriolis/centripetal (tau_V)", "gravity": "gravity (tau_G)"}
    verdict = "under" if c["passed"] else "NOT under"
    gate_note = "" if c["gated"] else " (ungated case)"
    parts = [
        f"eq. 48: max {percents(c['max_error'], 3, style='fixed')} %, mean {percents(c['mean_error'], 3, style='fixed')} % per axis, "
        f"{verdict} the gate{gate_note}",
        f"{names[dominant]} dominates",
        f"tau_V share {percents(sh['coriolis'], 2, style='fixed')} % "
        f"({'negligible' if peak['coriolis'] < 0.02 else 'small' if peak['coriolis'] < 0.1 else 'NOT negligible'})",
        f"max|tau_M,i| = {percents(sh['inertia'], 2, style='fixed')} % of max|tau_i|",
        f"tau_G share {percents(sh['gravity'], 2, style='fixed')} %",
        f"M' overestimates |tau_M| by up to {max(c['eq51_max_overestimate_N']):.3g} N, "
        f"eq. 51 max {percents(c['eq51_max_error'], 3, style='fixed')} %",
    ]
    lim = c["motor_limits"]
    parts.append(f"peak force {max(lim['max_force']):.4g} N ({100 * max(lim['force_ratio']):.3g} % of the limit"
                 f"{', EXCEEDED' if lim['force_exceeded'] else ''}), peak slider speed "
                 f"{max(lim['max_speed']):.3g} m/s{' (EXCEEDED)' if lim['speed_exceeded'] else ''}")
    return "; ".join(parts) + "."
