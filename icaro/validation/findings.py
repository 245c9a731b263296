"""Our findings, in words: the sentence each case's summary carries beside the paper's finding,
and the number formatting the tables and reports share. From summary entries only (no arrays,
no model calls), so :mod:`.results` can phrase a finding without importing the report.
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np


def fmt_num(x: float, digits: int = 3) -> str:
    """A number for people: 3 significant digits, no exponent above 1e-3 (99.96 -> '100.0')."""
    if not np.isfinite(x):
        return str(x)
    if abs(x) >= 10:
        return f"{x:.1f}"
    if abs(x) >= 1e-3 or x == 0:
        return f"{x:.{digits}g}"
    return f"{x:.{max(digits - 1, 1)}e}"


def fmt_pct(values: Sequence[float], digits: int = 3) -> str:
    return " / ".join(fmt_num(100 * float(v), digits) for v in values)


def our_finding(c: dict[str, Any]) -> str:
    """Our finding for one case, from its summary entry (the numbers, phrased like the paper's)."""
    sh = c["shares"]
    peak = {k: max(v) for k, v in sh.items()}
    dominant = max(peak, key=peak.get)
    names = {"inertia": "inertia (tau_M)", "coriolis": "Coriolis/centripetal (tau_V)", "gravity": "gravity (tau_G)"}
    verdict = "under" if c["passed"] else "NOT under"
    gate_note = "" if c["gated"] else " (ungated case)"
    parts = [
        f"eq. 48: max {fmt_pct(c['max_error'])} %, mean {fmt_pct(c['mean_error'])} % per axis, "
        f"{verdict} the gate{gate_note}",
        f"{names[dominant]} dominates",
        f"tau_V share {fmt_pct(sh['coriolis'], 2)} % "
        f"({'negligible' if peak['coriolis'] < 0.02 else 'small' if peak['coriolis'] < 0.1 else 'NOT negligible'})",
        f"max|tau_M,i| = {fmt_pct(sh['inertia'], 2)} % of max|tau_i|",
        f"tau_G share {fmt_pct(sh['gravity'], 2)} %",
        f"M' overestimates |tau_M| by up to {max(c['eq51_max_overestimate_N']):.3g} N, "
        f"eq. 51 max {fmt_pct(c['eq51_max_error'])} %",
    ]
    lim = c["motor_limits"]
    parts.append(f"peak force {max(lim['max_force']):.4g} N ({100 * max(lim['force_ratio']):.3g} % of the limit"
                 f"{', EXCEEDED' if lim['force_exceeded'] else ''}), peak slider speed "
                 f"{max(lim['max_speed']):.3g} m/s{' (EXCEEDED)' if lim['speed_exceeded'] else ''}")
    return "; ".join(parts) + "."
