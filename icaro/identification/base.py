r"""Base parameters: the identifiable combinations of the standard inertial parameters.

A stacked regressor W (the rows of Y(q_a, q̇_a, q̈_a) over many states, shape (3N, 50)) has rank
r < 50: some standard parameters never move the actuators, others only in fixed combinations.
QR with column pivoting on the column-normalised W, W P = Q R, gives the rank r; r independent
columns W_1 are then taken in the standard parameters' order (the first ones independent of those
before them, which keeps the names readable), and the others follow as W_2 = W_1 K_d (K_d = R_11^{-1} R_12, solved in
least squares on the unscaled columns). Then

.. math:: \tau = W \pi = W_1 (\pi_1 + K_d \pi_2) = W_1 \beta, \qquad \beta = K \pi,

β being the r base parameters, each a standard parameter plus a combination of the dependent ones.

Rank tolerance: columns whose norm is below :data:`RANK_TOL` times the largest are zero columns
(round-off), then |R_kk| > :data:`RANK_TOL` |R_11| on the column-normalised matrix; the report gives the
gap (the last kept and the first dropped |R_kk| / |R_11|). On this robot the kept values are above
1e-2 and the dropped ones below 1e-14, so any tolerance in between gives the same rank.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ..errors import InputError

RANK_TOL = 1e-8
"""Relative tolerance on the diagonal of R (column-normalised W) that decides the rank."""

COEFFICIENT_TOL = 1e-9
"""|K_ij| below this (after rounding to round-off) is a zero coefficient in a combination."""


@dataclass(frozen=True)
class BaseParameters:
    """The base parameters of a regressor (module docstring).

    Attributes:
        standard_names: names of the standard parameters (columns of W), length n.
        independent: column indices of the r independent standard parameters (ascending).
        K: β = K π, shape (r, n); K[:, independent] = I.
        names: one name per base parameter: the leading standard parameter, with ``_R`` when it is
            regrouped with others.
        combinations: β_k written out, e.g. ``"m_slider + m_link1 + 3 m_link2 + ..."``.
        diagonal: |R_kk| / |R_11| of the pivoted QR, all n (descending).
        tolerance: the rank tolerance used.
    """

    standard_names: tuple[str, ...]
    independent: np.ndarray
    K: np.ndarray
    names: tuple[str, ...]
    combinations: tuple[str, ...]
    diagonal: np.ndarray
    tolerance: float

    @property
    def rank(self) -> int:
        return int(self.independent.size)

    def values(self, pi: object) -> np.ndarray:
        """β = K π for standard parameters π, shape (r,) (or (..., r))."""
        return np.asarray(pi, dtype=float) @ self.K.T

    def columns(self, Y: np.ndarray) -> np.ndarray:
        """The base regressor: Y's independent columns, (..., r); τ = Y_base β."""
        return np.asarray(Y)[..., self.independent]

    @property
    def gap(self) -> tuple[float, float]:
        """(last kept, first dropped) |R_kk| / |R_11|: how clear the rank is."""
        r = self.rank
        dropped = float(self.diagonal[r]) if r < self.diagonal.size else 0.0
        return float(self.diagonal[r - 1]), dropped


def _format_coefficient(c: float) -> str:
    for d in (1, 2, 3, 4, 6):  # short integers and simple fractions print as such
        if abs(c * d - round(c * d)) < 1e-9 and abs(round(c * d)) < 1000:
            n = int(round(c * d))
            return str(n) if d == 1 else f"{n}/{d}"
    return f"{c:.6g}"


def _combination(lead: str, coefs: list[tuple[float, str]]) -> str:
    text = lead
    for c, name in coefs:
        sign = "-" if c < 0 else "+"
        mag = _format_coefficient(abs(c))
        text += f" {sign} {name}" if mag == "1" else f" {sign} {mag} {name}"
    return text


def _first_independent(An: np.ndarray, r: int, tolerance: float) -> np.ndarray:
    """The first r columns, in the given order, that are independent of the ones kept before them.

    The pivoted QR fixes the rank r; which columns lead the base parameters is a naming choice, and
    the column order (the parameter set's body order, mass first) makes it readable: the translating
    mass is led by ``m_slider``, not by whichever column happens to have the largest norm.
    """
    kept: list[int] = []
    for k in range(An.shape[1]):
        if len(kept) == r:
            break
        R = np.linalg.qr(An[:, kept + [k]], mode="r")
        if abs(R[-1, -1]) > tolerance * max(abs(R[0, 0]), 1e-300):
            kept.append(k)
    return np.array(kept, dtype=int)


def base_parameters(W: object, standard_names: tuple[str, ...], *, tolerance: float = RANK_TOL) -> BaseParameters:
    """The base parameters of a stacked regressor ``W`` of shape (rows, n) or (N, 3, n).

    Raises:
        InputError: ``W`` not 2- or 3-dimensional with ``len(standard_names)`` columns, rank 0, or a
            rank that the in-order column selection does not reproduce (a column at the tolerance).
    """
    A = np.asarray(W, dtype=float)
    if A.ndim == 3:
        A = A.reshape(-1, A.shape[-1])
    n = len(standard_names)
    if A.ndim != 2 or A.shape[1] != n or not np.all(np.isfinite(A)):
        raise InputError(f"argument 'W': expected a finite (rows, {n}) or (N, 3, {n}) array, got {np.shape(W)}")
    norms = np.linalg.norm(A, axis=0)
    # A column at round-off level (exactly zero but for the arithmetic, as in an engine's regressor)
    # is a zero column, not a unit vector of noise once normalised.
    A = np.where(norms > tolerance * float(np.max(norms)), A, 0.0)
    norms = np.linalg.norm(A, axis=0)
    An = A / np.where(norms > 0, norms, 1.0)
    _, R, _ = scipy.linalg.qr(An, mode="economic", pivoting=True)
    d = np.abs(np.diag(R))
    diag = np.zeros(n)
    diag[:d.size] = d / d[0] if d.size and d[0] > 0 else 0.0
    r = int(np.sum(diag > tolerance))
    if r == 0:
        raise InputError("argument 'W': the regressor is zero (no motion, no gravity?)")
    independent = _first_independent(An, r, tolerance)
    if independent.size != r:
        # The two counts use the same tolerance; they differ only when a column sits at it.
        raise InputError(f"argument 'W': the rank is not clear at tolerance {tolerance:g} (pivoted QR: {r}, "
                         f"columns in order: {independent.size}); use more or richer states")
    dependent = np.setdiff1d(np.arange(n), independent)
    Kd = np.linalg.lstsq(A[:, independent], A[:, dependent], rcond=None)[0] if dependent.size else np.zeros((r, 0))
    scale = max(1.0, float(np.max(np.abs(Kd)))) if Kd.size else 1.0
    Kd = np.where(np.abs(Kd) < COEFFICIENT_TOL * scale, 0.0, Kd)
    # Coefficients are integers or geometry-dependent reals; snap integers spoilt by round-off.
    Kd = np.where(np.abs(Kd - np.round(Kd)) < 1e-9, np.round(Kd), Kd)
    K = np.zeros((r, n))
    K[np.arange(r), independent] = 1.0
    K[:, dependent] = Kd
    names, combos = [], []
    for k, j in enumerate(independent):
        coefs = [(float(Kd[k, m]), standard_names[dependent[m]]) for m in range(dependent.size) if Kd[k, m] != 0.0]
        names.append(standard_names[j] + ("_R" if coefs else ""))
        combos.append(_combination(standard_names[j], coefs))
    return BaseParameters(tuple(standard_names), independent, K, tuple(names), tuple(combos), diag, tolerance)


def excited_by(Y_part: object, base: BaseParameters, *, tolerance: float = RANK_TOL) -> list[str]:
    """The base parameters a part of the regressor (gravity, velocity or acceleration alone) moves.

    A base parameter counts as excited when its column of the part, stacked over the states, has a
    norm above ``tolerance`` times the largest column norm of that part.
    """
    cols = base.columns(np.asarray(Y_part, dtype=float)).reshape(-1, base.rank)
    norms = np.linalg.norm(cols, axis=0)
    top = float(np.max(norms)) if norms.size else 0.0
    return [name for name, v in zip(base.names, norms) if top > 0 and v > tolerance * top]


def parameter_unit(name: str) -> str:
    """The SI unit of the standard parameter ``<kind>_<body>`` from its kind (a base parameter is
    named after its leading standard parameter, :attr:`BaseParameters.names`): a mass m (kg), a
    first moment mx, my, mz (kg m), else an inertia (kg m^2)."""
    return {"m": "kg", "mx": "kg m", "my": "kg m", "mz": "kg m"}.get(name.split("_")[0], "kg m^2")


__all__ = ["BaseParameters", "COEFFICIENT_TOL", "RANK_TOL", "base_parameters", "excited_by", "parameter_unit"]
