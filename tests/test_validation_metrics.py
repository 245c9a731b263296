"""icaro.validation.metrics on hand-made arrays: eq. 48, eq. 51, shares, motor limits, the gate."""

from __future__ import annotations

import numpy as np
import pytest

from icaro.errors import InputError
from icaro.validation import metrics as m


def test_eq48_by_hand():
    ref = np.array([[100.0, -50.0, 10.0], [-200.0, 25.0, 20.0], [50.0, 50.0, -40.0]])
    mod = np.array([[101.0, -50.0, 10.4], [-198.0, 25.5, 20.0], [50.0, 49.0, -40.0]])
    eps = m.eq48_error(ref, mod)
    # max_t |tau_r| per axis: 200, 50, 40.
    expected = np.array([[1 / 200, 0.0, 0.4 / 40], [2 / 200, 0.5 / 50, 0.0], [0.0, 1 / 50, 0.0]])
    assert np.allclose(eps, expected)
    stats = m.error_stats(eps)
    assert np.allclose(stats["max"], [0.01, 0.02, 0.01])
    assert np.allclose(stats["mean"], [0.015 / 3, 0.03 / 3, 0.01 / 3])
    # The max on axes 1 and 3 is exactly 1 %, axis 2 is 2 %: the 1 % gate fails, a 3 % gate passes.
    assert not m.gate_passed(eps, 0.01)
    assert m.gate_passed(eps, 0.03)
    # The reference is the multibody model: swapping the arguments changes the denominator.
    assert not np.allclose(m.eq48_error(mod, ref), eps)


def test_eq48_identical_passes_and_just_under():
    ref = np.array([[100.0, 200.0, 300.0], [-100.0, 50.0, 10.0]])
    assert m.gate_passed(m.eq48_error(ref, ref), 0.01)
    assert m.gate_passed(m.eq48_error(ref, ref * (1 + 0.0099)), 0.01)
    assert not m.gate_passed(m.eq48_error(ref, ref * (1 + 0.0101)), 0.01)


def test_non_finite_fails():
    ref = np.array([[1.0, 2.0, 3.0], [2.0, 3.0, 4.0]])
    mod = ref.copy()
    mod[1, 2] = np.nan
    eps = m.eq48_error(ref, mod)
    assert not np.isfinite(eps[1, 2])
    assert not m.gate_passed(eps, 0.01)
    # A reference that is zero throughout on an axis: the error is undefined and fails.
    zero = ref.copy()
    zero[:, 0] = 0.0
    assert not m.gate_passed(m.eq48_error(zero, zero + 1e-3), 0.01)
    assert not m.gate_passed(m.eq48_error(zero, zero), 0.01)
    assert not m.gate_passed(np.empty((0, 3)), 0.01)


def test_shape_errors():
    with pytest.raises(InputError):
        m.eq48_error(np.zeros((4, 3)), np.zeros((5, 3)))
    with pytest.raises(InputError):
        m.eq48_error(np.zeros(3), np.zeros(3))


def test_eq51_by_hand():
    tau_M = np.array([[10.0, -4.0, 2.0], [-20.0, 8.0, 1.0]])
    tau_Md = np.array([[12.0, -4.0, 2.5], [-24.0, 6.0, 1.0]])
    eps51 = m.eq51_error(tau_M, tau_Md)
    assert np.allclose(eps51, [[2 / 20, 0.0, 0.5 / 2], [4 / 20, 2 / 8, 0.0]])


def test_shares():
    total = np.array([[100.0, 10.0, -50.0], [80.0, -20.0, 40.0]])
    M = np.array([[20.0, 5.0, 0.0], [-10.0, 0.0, 10.0]])
    V = np.array([[1.0, 0.0, 0.0], [0.0, 0.1, 0.0]])
    G = total - M - V
    sh = m.shares(total, M, V, G)
    assert np.allclose(sh["inertia"], [0.2, 0.25, 0.2])
    assert np.allclose(sh["coriolis"], [0.01, 0.005, 0.0])
    assert np.allclose(sh["gravity"], np.max(np.abs(G), axis=0) / [100, 20, 50])


def test_motor_limits():
    tau = np.array([[100.0, -430.0, 10.0], [0.0, 0.0, 0.0]])
    qd = np.array([[0.6, 0.1, -0.2], [0.0, 0.0, 0.0]])
    lim = m.motor_limits(tau, qd, max_force=420.0, max_speed=0.6)
    assert lim["force_exceeded"] and not lim["speed_exceeded"]  # exactly 0.6 m/s is allowed
    assert np.allclose(lim["max_force"], [100, 430, 10])
    assert np.allclose(lim["force_ratio"], np.array([100, 430, 10]) / 420)
    lim = m.motor_limits(tau / 2, qd * 1.01, max_force=420.0, max_speed=0.6)
    assert not lim["force_exceeded"] and lim["speed_exceeded"]
