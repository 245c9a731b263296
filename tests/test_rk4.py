"""The classical RK4 step every simulation of icaro takes (icaro._rk4): exact where its Taylor
polynomial is known in closed form, its stages called once each in order, fourth order."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from icaro._rk4 import rk4_step

ROUND_OFF = 8 * np.finfo(float).eps
"""Relative to the state's scale: a step is a dozen additions and multiplications, each rounding once."""


@pytest.mark.parametrize("h", [0.01, 0.3, 1.0])
def test_a_step_of_the_harmonic_oscillator_is_its_fourth_order_taylor_polynomial(h):
    """v̇ = −q is linear, y' = A y with A² = −I: one step multiplies (q, v) by Σ_{j≤4} (hA)^j / j!,
    i.e. q⁺ = c q + s v, v⁺ = −s q + c v with c = 1 − h²/2 + h⁴/24, s = h − h³/6."""
    q, v = np.array([1.0, -0.4, 2.5]), np.array([0.3, 1.2, -0.7])
    q1, v1, a1 = rk4_step(lambda t, q, v: -q, 0.0, q, v, h)
    c, s = 1 - h**2 / 2 + h**4 / 24, h - h**3 / 6
    tol = ROUND_OFF * max(np.abs(q).max(), np.abs(v).max())
    np.testing.assert_allclose(q1, c * q + s * v, rtol=0, atol=tol)
    np.testing.assert_allclose(v1, -s * q + c * v, rtol=0, atol=tol)
    np.testing.assert_array_equal(a1, -q)


def test_the_stages_see_their_times_a_quadratic_force_of_time_is_integrated_exactly():
    """q̈ = f(t): v⁺ − v is Simpson's rule (exact for cubics) and q⁺ − q − h v is
    h²/6 (f(t) + 2 f(t + h/2)), exact for quadratics; so f = 1 + 2t + 3t² from t₀ = 0.3 is exact."""
    def f(t, q, v):
        return np.array([1 + 2 * t + 3 * t**2])

    t0, h, q, v = 0.3, 0.5, np.array([0.2]), np.array([-1.0])
    q1, v1, _ = rk4_step(f, t0, q, v, h)
    t1 = t0 + h
    V = lambda t: t + t**2 + t**3  # noqa: E731 (antiderivatives of f)
    Q = lambda t: t**2 / 2 + t**3 / 3 + t**4 / 4  # noqa: E731
    assert v1[0] == pytest.approx(v[0] + V(t1) - V(t0), rel=0, abs=ROUND_OFF * 4)
    assert q1[0] == pytest.approx(q[0] + h * (v[0] - V(t0)) + Q(t1) - Q(t0), rel=0, abs=ROUND_OFF * 4)


def test_the_stages_are_called_once_each_in_order_and_a_given_a1_is_not_recomputed():
    calls = []

    def a(t, q, v):
        calls.append((t, q.copy(), v.copy()))
        return -np.sin(q) - 0.5 * v

    t, h, q, v = 1.0, 0.2, np.array([0.7, -0.1]), np.array([0.4, 0.9])
    out = rk4_step(a, t, q, v, h)
    assert [c[0] for c in calls] == [t, t + h / 2, t + h / 2, t + h]
    np.testing.assert_array_equal(calls[0][1], q)
    np.testing.assert_array_equal(calls[0][2], v)
    np.testing.assert_array_equal(out[2], a(t, q, v))
    calls.clear()
    again = rk4_step(a, t, q, v, h, out[2])
    assert [c[0] for c in calls] == [t + h / 2, t + h / 2, t + h]
    for x, y in zip(out, again):
        np.testing.assert_array_equal(x, y)
    assert again[2] is out[2]
    np.testing.assert_array_equal(q, [0.7, -0.1])  # the inputs are left alone
    np.testing.assert_array_equal(v, [0.4, 0.9])


def test_a_damped_nonlinear_pendulum_converges_at_fourth_order():
    """θ̈ = −(g/l) sin θ − c θ̇ over 2 s from a large swing: halving h divides the error by about 2⁴."""
    def a(t, q, v):
        return -9.81 * np.sin(q) - 0.3 * v

    q0, v0, T = np.array([2.5]), np.array([0.0]), 2.0
    ref = solve_ivp(lambda t, y: [y[1], a(t, y[:1], y[1:])[0]], (0.0, T), [q0[0], v0[0]], method="DOP853",
                    rtol=1e-13, atol=1e-13).y[:, -1]

    def error(n):
        q, v, h = q0, v0, T / n
        for k in range(n):
            q, v, _ = rk4_step(a, k * h, q, v, h)
        return float(np.hypot(q[0] - ref[0], v[0] - ref[1]))

    errors = [error(n) for n in (100, 200, 400)]
    ratios = [errors[0] / errors[1], errors[1] / errors[2]]
    assert errors[0] > 1e-8, errors  # well above the reference's own error
    assert all(14 < r < 18 for r in ratios), (errors, ratios)
