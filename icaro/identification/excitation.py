r"""An exciting motion: a finite Fourier series per slider, optimised for the base regressor's condition.

Each slider follows (Swevers et al.'s periodic excitation)

.. math:: q_{a,i}(t) = q_{0,i} + \sum_{k=1}^{H} \frac{a_{ik}}{k\omega_f}\sin(k\omega_f t)
          - \frac{b_{ik}}{k\omega_f}\cos(k\omega_f t),\qquad \omega_f = 2\pi / T,

periodic with period T (:data:`PERIOD` = 6 s) and :data:`HARMONICS` = 4 harmonics (up to 0.67 Hz),
3 (2H + 1) = 27 coefficients in all; velocities and accelerations are its exact derivatives.

The coefficients minimise cond(W_b), the 2-norm condition number of the stacked base regressor
(rows of Y_b over :data:`GRID` samples of one period, SI units, no column scaling), subject to, at
every grid sample: the platform inside the workspace cube, every q_{3,i} inside its stroke, every
|q̇_{a,i}| ≤ max_speed and every |τ_i| ≤ max_force, τ from the identification's own model (the
reference set, since the plant is unknown). ``scipy.optimize.minimize`` (SLSQP, finite-difference
gradients) from :data:`STARTS` seeded random starts; the best feasible one is kept, and its limits are
re-checked on a grid ten times finer (at the full limits; the optimiser works at :data:`MARGIN` of them).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.optimize

from ..errors import IcaroError
from ..paper.kinematics import leg_geometry
from ..params import Params
from ..paper.regressor import regressor_total, standard_parameters
from .base import BaseParameters

PERIOD = 6.0
"""s, the period T of the series."""
HARMONICS = 4
"""H, harmonics per slider."""
GRID = 60
"""Samples of one period on which the condition number and the limits are evaluated."""
STARTS = 2
"""Random starts of the optimiser."""
MARGIN = 0.98
"""The limits are imposed at 98 % of the cube, the stroke, 0.6 m/s and 420 N (round-off, fine grid)."""


class ExcitationError(IcaroError, RuntimeError):
    """No feasible exciting motion was found."""


@dataclass(frozen=True)
class FourierMotion:
    """The series of the module docstring: offsets q0 (3,) m; a, b (3, H) m/s; period T s."""

    q0: np.ndarray
    a: np.ndarray
    b: np.ndarray
    period: float

    @property
    def harmonics(self) -> int:
        return int(self.a.shape[1])

    def __call__(self, t: object) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q_a, q̇_a, q̈_a) at times t (s, shape (N,)): m, m/s, m/s², each (N, 3)."""
        t = np.asarray(t, dtype=float).reshape(-1)
        w = 2.0 * math.pi / self.period
        k = np.arange(1, self.harmonics + 1)
        wt = w * np.outer(t, k)                      # (N, H)
        s, c = np.sin(wt), np.cos(wt)
        kw = k * w
        q = self.q0 + (s / kw) @ self.a.T - (c / kw) @ self.b.T
        qd = c @ self.a.T + s @ self.b.T
        qdd = -(s * kw) @ self.a.T + (c * kw) @ self.b.T
        return q, qd, qdd

    @classmethod
    def from_vector(cls, x: np.ndarray, harmonics: int, period: float) -> "FourierMotion":
        H = harmonics
        return cls(np.array(x[:3]), np.array(x[3:3 + 3 * H]).reshape(3, H),
                   np.array(x[3 + 3 * H:]).reshape(3, H), period)

    def as_dict(self) -> dict:
        return {"period_s": self.period, "harmonics": self.harmonics, "q0_m": self.q0.tolist(),
                "a_m_per_s": self.a.tolist(), "b_m_per_s": self.b.tolist()}


def limits_margin(params: Params, qa: np.ndarray, qda: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """The limits as g ≥ 0, shape (N, 18): cube (6), stroke (6), speed (3), force (3).

    Each margin is a fraction of its limit's range (half the cube's edge, half the stroke, the
    speed, the force) less 1 - :data:`MARGIN`: g = 0 at 98 % of the limit, g = -0.02 at the limit.
    """
    lo, hi = params.workspace_bounds
    p = qa - params.c
    half = 0.5 * params.workspace_edge
    q3 = leg_geometry(params, qa).q3
    q3lo, q3hi = params.q3_range
    span3 = 0.5 * (q3hi - q3lo)
    return np.concatenate([
        (hi - p) / half - (1 - MARGIN), (p - lo) / half - (1 - MARGIN),
        (q3 - q3lo) / span3 - (1 - MARGIN), (q3hi - q3) / span3 - (1 - MARGIN),
        MARGIN - np.abs(qda) / params.max_speed,
        MARGIN - np.abs(tau) / params.max_force,
    ], axis=1)


def fine_grid(period: float) -> np.ndarray:
    """s, the grid ten times finer than :data:`GRID` over one period: where the limits are re-checked
    and the reported condition number is taken."""
    return np.arange(10 * GRID) * (period / (10 * GRID))


def condition_number(base: BaseParameters, Y: np.ndarray) -> float:
    """cond_2 of the stacked base regressor (SI units, unscaled columns)."""
    W = base.columns(Y).reshape(-1, base.rank)
    s = np.linalg.svd(W, compute_uv=False)
    return float(s[0] / s[-1]) if s[-1] > 0 else math.inf


def optimise_excitation(model_params: Params, base: BaseParameters, *, period: float = PERIOD,
                        harmonics: int = HARMONICS, starts: int = STARTS, seed: int = 0,
                        max_iterations: int = 60) -> tuple[FourierMotion, float]:
    """The exciting motion of the module docstring and its condition number on the fine grid.

    Args:
        model_params: the identification's parameter set (geometry, limits and the model's forces).
        base: the base parameters whose regressor's condition number is minimised.

    Raises:
        ExcitationError: no start led to a motion within every limit.
    """
    return optimise_excitations(model_params, base, period=period, harmonics=harmonics, starts=starts, seed=seed,
                                max_iterations=max_iterations)[0]


def optimise_excitations(model_params: Params, base: BaseParameters, *, period: float = PERIOD,
                         harmonics: int = HARMONICS, starts: int = STARTS, seed: int = 0,
                         max_iterations: int = 60) -> list[tuple[FourierMotion, float]]:
    """Every start's exciting motion within the limits, best (:func:`optimise_excitation`'s) first:
    the others are exciting motions too, different ones (the validation's second motion).

    Raises:
        ExcitationError: the best start's motion is not within every limit (the others are left out
            when they are not).
    """
    pi = standard_parameters(model_params)
    t = np.arange(GRID) * (period / GRID)
    home = model_params.workspace_center + model_params.c
    rng = np.random.default_rng(seed)
    H = harmonics

    def evaluate(x):
        m = FourierMotion.from_vector(x, H, period)
        q, qd, qdd = m(t)
        Y = regressor_total(model_params, q, qd, qdd, check=False)
        if not np.all(np.isfinite(Y)):
            return m, q, qd, None, None
        return m, q, qd, Y, Y @ pi

    cache: dict[bytes, tuple] = {}

    def cached(x):
        key = x.tobytes()
        if key not in cache:
            if len(cache) > 256:
                cache.clear()
            cache[key] = evaluate(x)
        return cache[key]

    def objective(x):
        _, _, _, Y, _ = cached(x)
        if Y is None:
            return 1e3
        c = condition_number(base, Y)
        return math.log(c) if math.isfinite(c) else 1e3

    def constraints(x):
        _, q, qd, Y, tau = cached(x)
        if Y is None:
            return -np.ones(18 * GRID)
        return limits_margin(model_params, q, qd, tau).ravel()

    feasible: list[tuple[float, np.ndarray]] = []
    for _ in range(starts):
        # A start well inside the limits: small amplitudes (m/s) about home.
        x0 = np.concatenate([home, rng.normal(0.0, 0.06, 6 * H) / np.tile(np.arange(1, H + 1), 6)])
        res = scipy.optimize.minimize(objective, x0, method="SLSQP",
                                      constraints=[{"type": "ineq", "fun": constraints}],
                                      options={"maxiter": max_iterations, "ftol": 1e-6})
        x = res.x
        if np.min(constraints(x)) < -(1 - MARGIN):  # beyond a limit itself (not just its margin)
            continue
        feasible.append((objective(x), x))
    if not feasible:
        raise ExcitationError("no exciting motion within the workspace, stroke, speed and force limits was found")
    feasible.sort(key=lambda fx: fx[0])  # stable: among equal objectives the earlier start leads
    out = []
    for k, (_, x) in enumerate(feasible):
        checked = _within_fine_grid(model_params, base, FourierMotion.from_vector(x, H, period), pi)
        if checked is None and k == 0:
            raise ExcitationError("the exciting motion breaks a limit between the optimiser's grid samples")
        if checked is not None:
            out.append(checked)
    return out


def _within_fine_grid(model_params: Params, base: BaseParameters, motion: FourierMotion, pi: np.ndarray
                      ) -> tuple[FourierMotion, float] | None:
    """The limits between the optimiser's grid samples: on a grid ten times finer, at the full limits.
    Where the optimum overshoots there, its oscillating part shrinks by 0.5 % steps (the cube is
    convex about q0, and speeds and inertial forces scale with it); None after 60 steps."""
    period = motion.period
    fine = fine_grid(period)
    for _ in range(60):
        q, qd, qdd = motion(fine)
        Y = regressor_total(model_params, q, qd, qdd, check=False)
        ok = np.all(np.isfinite(Y))
        if ok:
            g = limits_margin(model_params, q, qd, Y @ pi)
            if np.min(g) >= -(1 - MARGIN):
                return motion, condition_number(base, Y)
        motion = FourierMotion(motion.q0, 0.995 * motion.a, 0.995 * motion.b, period)
    return None


__all__ = ["ExcitationError", "FourierMotion", "HARMONICS", "PERIOD", "condition_number", "fine_grid",
           "limits_margin", "optimise_excitation", "optimise_excitations"]
