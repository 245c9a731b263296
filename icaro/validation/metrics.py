r"""Metrics of the validation, on arrays only (no model calls): eq. 48, eq. 51, the contributions'
shares and the motor-limit flags.

All force arrays have shape (N, 3): N samples, one column per motor (N, along +a_i).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..agreement import relative_error as _relative
from ..errors import InputError


def _pair(name_a: str, a: object, name_b: str, b: object) -> tuple[np.ndarray, np.ndarray]:
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if x.ndim != 2 or x.shape[1] != 3 or x.shape[0] < 1:
        raise InputError(f"argument '{name_a}': expected shape (N, 3), got {x.shape}")
    if y.shape != x.shape:
        raise InputError(f"argument '{name_b}': expected shape {x.shape} like '{name_a}', got {y.shape}")
    return x, y


def eq48_error(tau_ref: object, tau_paper: object) -> np.ndarray:
    r"""The paper's eq. (48), per axis and sample:

    .. math:: \varepsilon_i(t) = \frac{|\tau_{r,i}(t) - \tau_{m,i}(t)|}{\max_t |\tau_{r,i}(t)|}

    Args:
        tau_ref: τ_r, the multibody model's forces (the reference), N, shape (N, 3).
        tau_paper: τ_m, the paper's model's forces, N, same shape.

    Returns:
        ε, dimensionless (0.01 = 1 %), shape (N, 3). Non-finite inputs, or a reference that is
        zero throughout on an axis, give non-finite entries (which fail the gate).
    """
    ref, mod = _pair("tau_ref", tau_ref, "tau_paper", tau_paper)
    return _relative(ref, mod)


def eq51_error(tau_M: object, tau_M_diag: object) -> np.ndarray:
    r"""The paper's eq. (51): the error of the diagonal-mass model (eqs 49, 50) on the inertia term,

    .. math:: \varepsilon'_i(t) = \frac{|\tau_{M,i}(t) - \tau_{M',i}(t)|}{\max_t |\tau_{M,i}(t)|},
              \qquad \tau_M = M \ddot q_a, \quad \tau_{M'} = M' \ddot q_a, \quad M' = \mathrm{diag}(M)

    Args:
        tau_M, tau_M_diag: N, shape (N, 3).

    Returns:
        ε', dimensionless, shape (N, 3).
    """
    m, md = _pair("tau_M", tau_M, "tau_M_diag", tau_M_diag)
    return _relative(m, md)


def error_stats(eps: object) -> dict[str, list[float]]:
    """{"max": max_t ε_i, "mean": mean_t ε_i} per axis (lists of 3 floats; nan propagates)."""
    e = np.asarray(eps, dtype=float)
    return {"max": np.max(e, axis=0).tolist(), "mean": np.mean(e, axis=0).tolist()}


def gate_passed(eps: object, gate: float) -> bool:
    """True when every ε_i(t) is finite and max_t ε_i < ``gate`` on every axis (eq. 48's 1 %)."""
    e = np.asarray(eps, dtype=float)
    return bool(e.size > 0 and np.all(np.isfinite(e)) and np.all(e < gate))


def shares(total: object, inertia: object, coriolis: object, gravity: object) -> dict[str, list[float]]:
    r"""The share of each contribution of eq. (47) in each motor's force, defined as the paper
    does for Fig. 11 (":math:`|\tau_{M,i}|_{max} \approx 20\,\% \, |\tau_i|_{max}`"):

    .. math:: \mathrm{share}_{X,i} = \frac{\max_t |\tau_{X,i}(t)|}{\max_t |\tau_i(t)|},
              \qquad X \in \{M, V, G\}

    The shares need not add up to 1 (the peaks fall at different instants).

    Returns:
        {"inertia": [3], "coriolis": [3], "gravity": [3]}, dimensionless.
    """
    tot = np.asarray(total, dtype=float)
    peak = np.max(np.abs(tot), axis=0)
    out = {}
    for name, part in (("inertia", inertia), ("coriolis", coriolis), ("gravity", gravity)):
        _, x = _pair("total", tot, name, part)
        with np.errstate(divide="ignore", invalid="ignore"):
            out[name] = (np.max(np.abs(x), axis=0) / peak).tolist()
    return out


def motor_limits(tau: object, qda: object, *, max_force: float, max_speed: float) -> dict[str, Any]:
    """The largest force and speed of each motor against the motors' limits (flagged, not refused).

    Args:
        tau: N, (N, 3), the forces to check (the reference's).
        qda: m/s, (N, 3), the sliders' speeds.
        max_force: N; max_speed: m/s (``params.max_force``, ``params.max_speed``).

    Returns:
        {"max_force": [3] N, "force_ratio": [3] (of max_force), "force_exceeded": bool,
        "max_speed": [3] m/s, "speed_ratio": [3], "speed_exceeded": bool}. A speed equal to the
        limit (the paper drives the motors at exactly 0.6 m/s) is not an excess: the comparison
        allows a relative 1e-9 for round-off.
    """
    f, v = _pair("tau", tau, "qda", qda)
    fmax, vmax = np.max(np.abs(f), axis=0), np.max(np.abs(v), axis=0)
    return {
        "max_force": fmax.tolist(),
        "force_ratio": (fmax / max_force).tolist(),
        "force_exceeded": bool(np.any(fmax > max_force * (1 + 1e-9))),
        "max_speed": vmax.tolist(),
        "speed_ratio": (vmax / max_speed).tolist(),
        "speed_exceeded": bool(np.any(vmax > max_speed * (1 + 1e-9))),
    }


__all__ = ["eq48_error", "eq51_error", "error_stats", "gate_passed", "motor_limits", "shares"]
