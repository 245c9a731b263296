r"""Forward dynamics of the paper's model and its simulation: eq. (47) solved for the accelerations.

The paper writes the robot's dynamics on the three actuated coordinates (eq. 47),

.. math:: \tau = M(q_a)\,\ddot q_a + V(q_a, \dot q_a) + G(q_a),

so its forward dynamics is the 3 x 3 solve

.. math:: \ddot q_a = M(q_a)^{-1}\,\big(\tau - V(q_a, \dot q_a) - G(q_a)\big),

with V + G and M from one pass of the factorised virtual-work sum (eqs 40-46) at q̈_a = 0
(:func:`.dynamics.bias_and_mass_matrix`; the scalar path of one state does the same per leg).
M is symmetric positive definite over the reachable workspace, so the solve is well posed. The
simplified variants carry over: ``"no_coriolis"`` drops V, ``"diagonal_mass"`` solves with
M' = diag(M) (eq. 50).

:func:`simulate` integrates this 3-dof ODE in (q_a, q̇_a) with the classical fourth-order
Runge-Kutta method (:func:`icaro._rk4.rk4_step`; global error O(dt⁴) for smooth forces): the
paper's model needs no closure, since q_a is a full set of coordinates of this parallel robot
(docs/model.md section 3).

Units: q_a m, q̇_a m/s, q̈_a m/s², τ N (τ_i the force motor i exerts on slider i along +a_i),
all in {0}. Numpy only.
"""

from __future__ import annotations

import math
from typing import Callable, NamedTuple

import numpy as np

from .._arrays import as_force, as_initial_state, as_motion
from .._rk4 import rk4_step
from ..errors import ReachError
from ..params import Params
# The single-state path shares the dynamics module's closed form of one leg (its private helpers,
# on purpose: one arithmetic for both directions of eq. 47).
from .dynamics import _PERM_TUPLES, VARIANTS, Variant, _check_variant, _constants, _leg_forces, bias_and_mass_matrix
from .kinematics import check_reach

TauFunction = Callable[[float, np.ndarray, np.ndarray], object]
"""``tau_of_t(t, qa, qda) -> tau``: s, m (3,), m/s (3,) -> N (3,): the actuator forces of a simulation."""


class PaperSimulation(NamedTuple):
    """A simulated motion of the paper's model, K = number of steps + 1 samples.

    Attributes:
        t: s, shape (K,).
        qa, qda, qdda: sliders, m, m/s, m/s², shape (K, 3), in {0}.
        tau: the applied actuator forces at the samples, N, shape (K, 3).
    """

    t: np.ndarray
    qa: np.ndarray
    qda: np.ndarray
    qdda: np.ndarray
    tau: np.ndarray


def _accelerations(params: Params, qa: np.ndarray, qda: np.ndarray, tau: np.ndarray,
                   variant: Variant) -> np.ndarray:
    """q̈_a of a block (N, 3) of checked states: M⁻¹ (τ − V − G), batched 3 x 3 solves."""
    bias, M = bias_and_mass_matrix(params, qa, qda, variant=variant)  # V + G (G only for no_coriolis), M
    if variant == "diagonal_mass":
        return (tau - bias) / np.diagonal(M, axis1=-2, axis2=-1)
    return np.linalg.solve(M, (tau - bias)[..., None])[..., 0]


def _accelerations_one(params: Params, q: list[float], v: list[float], f: list[float],
                       variant: Variant) -> list[float]:
    """q̈_a of one checked state (lists of 3 floats): :func:`one_state_accelerations` on floats,
    then the reach check (a control loop's or an RK4 stage's call)."""
    k, g = _constants(params)
    try:
        qdda, q3 = one_state_accelerations(k, g, q, v, f, variant)
    except ZeroDivisionError:  # q_3 = 0: D_i on the leg's axis
        qdda, q3 = [math.nan] * 3, (math.nan,) * 3
    if not all(k.q3_lo <= x <= k.q3_hi for x in q3):
        check_reach(params, np.array(q))
    return qdda


def one_state_bias_and_mass(k, g, q, v, variant: Variant = "full") -> tuple[list, list, tuple]:
    """(V + G, M, q_3 of the legs) of one state, unchecked: the scalar arithmetic of the paper
    model's single-sample path (:func:`.dynamics._leg_forces` per leg at q̈_a = 0, with the leg's
    mass matrix). V is dropped for ``"no_coriolis"``; M (3 lists of 3, kg) is the full matrix.
    Floats, or the symbols of :mod:`icaro.codegen.trace`: plain arithmetic, no branch on the state."""
    c = k.c
    bias = [-k.m_T * g[0], -k.m_T * g[1], -k.m_T * g[2]]  # the translating mass's gravity
    M = [[k.m_T, 0.0, 0.0], [0.0, k.m_T, 0.0], [0.0, 0.0, k.m_T]]
    q3s = []
    for perm in _PERM_TUPLES:  # leg i's coordinates of x are x[perm] (R_iᵀ x, eq. 5)
        i0, i1, i2 = perm
        _, tau_V, tau_G, q3, (M_yy, M_zz, M_yz) = _leg_forces(
            k, (q[i0] - c, q[i1] - c, q[i2] - c), (v[i0], v[i1], v[i2]), (0.0, 0.0, 0.0),
            (g[i0], g[i1], g[i2]), mass=True)
        q3s.append(q3)
        # Leg coordinate j is component perm[j] of {0}; the leg's mass matrix is
        # [[m_a, 0, 0], [0, M_yy, M_yz], [0, M_yz, M_zz]] in leg coordinates.
        for j in range(3):
            bias[perm[j]] += tau_G[j] + (0.0 if variant == "no_coriolis" else tau_V[j])
        M[i0][i0] += k.m_a
        M[i1][i1] += M_yy
        M[i2][i2] += M_zz
        M[i1][i2] += M_yz
        M[i2][i1] += M_yz
    return bias, M, tuple(q3s)


def one_state_accelerations(k, g, q, v, f, variant: Variant = "full") -> tuple[list, tuple]:
    """q̈_a = M⁻¹ (τ − V − G) of one state (eq. 47), unchecked, and the legs' q_3: the 3 x 3 solve
    by cofactors (M' = diag M for ``"diagonal_mass"``). Floats or symbols, as :func:`one_state_bias_and_mass`."""
    bias, M, q3s = one_state_bias_and_mass(k, g, q, v, variant)
    b = [f[0] - bias[0], f[1] - bias[1], f[2] - bias[2]]
    if variant == "diagonal_mass":
        return [b[0] / M[0][0], b[1] / M[1][1], b[2] / M[2][2]], q3s
    (a, bb, cc), (d, e, ff), (gg, h, i) = M
    A, B, C = e * i - ff * h, ff * gg - d * i, d * h - e * gg  # cofactors of the first row
    det = a * A + bb * B + cc * C
    inv = [[A, cc * h - bb * i, bb * ff - cc * e],
           [B, a * i - cc * gg, cc * d - a * ff],
           [C, bb * gg - a * h, a * e - bb * d]]
    return [(inv[r][0] * b[0] + inv[r][1] * b[1] + inv[r][2] * b[2]) / det for r in range(3)], q3s


def forward_dynamics(params: Params, qa: object, qda: object, tau: object, *,
                     variant: Variant = "full") -> np.ndarray:
    r"""Slider accelerations under actuator forces: :math:`\ddot q_a = M^{-1}(\tau - V - G)` (eq. 47).

    Args:
        params: the parameter set.
        qa: actuated positions q_{1,i}, m, shape (3,) or (N, 3).
        qda: actuated velocities, m/s, same shape.
        tau: actuator forces, N (force of motor i on slider i along +a_i), same shape.
        variant: "full"; "no_coriolis" (V dropped, after eq. 47); "diagonal_mass" (M' = diag M, eq. 50).

    Returns:
        q̈_a, m/s², the shape of ``qa``. ``inverse_dynamics(params, qa, qda, forward_dynamics(params,
        qa, qda, tau)).total`` gives back ``tau`` to round-off (same variant).

    Raises:
        InputError: wrong shapes or non-finite values (naming the argument and the sample), or an
            unknown variant.
        ReachError: a state outside the legs' reach or within the singularity margin.
    """
    _check_variant(variant)
    a, ad, f, single = as_motion(qa, qda, tau, names=("qa", "qda", "tau"))
    if single:
        return np.array(_accelerations_one(params, a[0].tolist(), ad[0].tolist(), f[0].tolist(), variant))
    return _accelerations(params, a, ad, f, variant)


def simulate(params: Params, qa0: object, qda0: object, tau_of_t: TauFunction, dt: float, duration: float,
             *, variant: Variant = "full") -> PaperSimulation:
    r"""Integrate the paper's model from (q_a0, q̇_a0) under ``tau_of_t``: RK4 on (q_a, q̇_a).

    One step of the classical Runge-Kutta method, x = (q_a, q̇_a), f(t, x) = (q̇_a, q̈_a(t, x))
    with q̈_a from :func:`forward_dynamics` and τ = ``tau_of_t(t, q_a, q̇_a)`` at each stage
    (t_k, t_k + dt/2 twice, t_k + dt):

    .. math:: x_{k+1} = x_k + \tfrac{dt}{6}\,(k_1 + 2 k_2 + 2 k_3 + k_4),

    fourth order: halving dt divides the error by about 16 when τ(t) is smooth.

    Args:
        qa0: m, shape (3,); qda0: m/s, shape (3,).
        tau_of_t: ``tau_of_t(t, qa, qda) -> tau``, s, m, m/s -> N, shape (3,); a function of time
            alone ignores the last two (open loop).
        dt: s, step (> 0); duration: s (>= 0), rounded to a whole number of steps.
        variant: as in :func:`forward_dynamics`.

    Returns:
        :class:`PaperSimulation`, samples at t_k = k dt; ``qdda[k]`` and ``tau[k]`` are those of
        the first stage of step k.

    Raises:
        InputError: bad arguments or a force of the wrong shape or not finite (naming the step).
        ReachError: the motion leaves the legs' reach (naming the step and its time).
    """
    _check_variant(variant)
    q0, v0, dt, duration = as_initial_state(qa0, qda0, dt, duration)
    steps = int(round(duration / dt))
    K = steps + 1
    t_out = np.arange(K) * dt
    out_q, out_v, out_a, out_tau = (np.empty((K, 3)) for _ in range(4))

    def accel(t: float, q: np.ndarray, v: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
        raw = tau_of_t(t, q.copy(), v.copy())
        f = as_force(f"tau_of_t at step {k}", raw)
        try:
            return np.array(_accelerations_one(params, q.tolist(), v.tolist(), f.tolist(), variant)), f
        except ReachError as exc:
            raise ReachError(f"simulation step {k} (t = {t:.6g} s): {exc}") from None

    q, v = q0.copy(), v0.copy()
    for k in range(K):
        t = float(t_out[k])
        a1, f = accel(t, q, v, k)
        out_q[k], out_v[k], out_a[k], out_tau[k] = q, v, a1, f
        if k == steps:
            break
        q, v, _ = rk4_step(lambda ts, qs, vs: accel(ts, qs, vs, k)[0], t, q, v, dt, a1)
    return PaperSimulation(t_out, out_q, out_v, out_a, out_tau)


__all__ = ["VARIANTS", "PaperSimulation", "TauFunction", "forward_dynamics", "simulate"]
