"""icaro.validation.trajectories: exact derivatives, the v_max / a_max bounds, continuity, the refusals."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from icaro import load_params
from icaro.errors import InputError, ReachError
from icaro.validation import trajectories as T


@pytest.fixture(scope="module")
def params():
    return load_params()


def _fd_check(tr, *, v_tol, a_tol):
    """Central differences of the analytic positions (velocities) and velocities (accelerations)."""
    t, q, qd, qdd = tr
    h = t[1] - t[0]
    assert np.allclose(np.diff(t), h)
    v_fd = (q[2:] - q[:-2]) / (2 * h)
    a_fd = (qd[2:] - qd[:-2]) / (2 * h)
    assert np.max(np.abs(v_fd - qd[1:-1])) < v_tol
    assert np.max(np.abs(a_fd - qdd[1:-1])) < a_tol


def test_harmonic_derivatives_and_peak_speed(params):
    A = np.array([0.25, 0.22, 0.20])
    tr = T.harmonic(params, A, peak_speed=0.6, duration=6.0, dt=1e-3)
    # O(h^2) truncation: |v_fd - v| <= h^2/6 max|q'''| = h^2/6 A w^3.
    w = 0.6 / A
    h = 1e-3
    _fd_check(tr, v_tol=h**2 / 6 * np.max(A * w**3) * 1.01 + 1e-12, a_tol=h**2 / 6 * np.max(A * w**4) * 1.01 + 1e-12)
    assert np.allclose(np.max(np.abs(tr.qda), axis=0), 0.6, rtol=1e-6)
    assert np.all(np.max(np.abs(tr.qda), axis=0) <= 0.6 + 1e-12)
    # q_a = p + c (1,1,1), p about home.
    assert np.allclose(tr.qa[0], params.workspace_center + params.c)
    # Three different frequencies.
    assert len(set(np.round(w, 6))) == 3


def test_harmonic_frequency_and_phase(params):
    tr = T.harmonic(params, 0.1, frequency=[0.5, 1.0, 2.0], phase=[0.0, 1.0, 2.0], duration=1.0, samples=101)
    t = tr.t
    expected = params.workspace_center + params.c + 0.1 * np.sin(2 * np.pi * np.array([0.5, 1.0, 2.0]) * t[:, None] + [0, 1, 2])
    assert np.allclose(tr.qa, expected)
    with pytest.raises(InputError):
        T.harmonic(params, 0.1, frequency=1.0, peak_speed=0.6, duration=1.0, dt=0.1)


@pytest.mark.parametrize("length,v,a,j", [
    (0.5, 0.6, 1.4, 7.0),      # the paper's line: cruise reached
    (0.3, 0.6, 1.4, 7.0),      # no cruise, a_max reached
    (0.02, 0.6, 1.4, 7.0),     # neither v_max nor a_max reached
    (0.15, 0.6, 0.75, 0.9375),  # the circle's approach, triangular acceleration
])
def test_scurve_bounds_and_ends(length, v, a, j):
    prof = T.scurve(length, v_max=v, a_max=a, j_max=j)
    t = np.linspace(0, prof.duration, 20001)
    s, sd, sdd = prof(t)
    assert s[0] == 0 and abs(s[-1] - length) < 1e-12
    assert abs(sd[-1]) < 1e-12 and abs(sdd[-1]) < 1e-12
    assert np.all(sd >= -1e-12) and np.max(sd) <= v * (1 + 1e-12)
    assert np.max(np.abs(sdd)) <= a * (1 + 1e-12)
    # Acceleration continuous: jumps between samples bounded by j_max dt.
    assert np.max(np.abs(np.diff(sdd))) <= j * (t[1] - t[0]) * (1 + 1e-9)
    # Monotone: a rest-to-rest move never goes back.
    assert np.all(np.diff(s) >= -1e-15)


def test_line_bounds_continuity_and_derivatives(params):
    d = np.array([1.0, -1.0, 1.0]) / np.sqrt(3)
    end = params.workspace_center + 0.5 * d
    h = 5e-4
    tr = T.line(params, end, v_max=0.6, a_max=1.4, j_max=7.0, dt=h)
    speed = np.linalg.norm(tr.qda, axis=1)
    acc = np.linalg.norm(tr.qdda, axis=1)
    assert np.max(speed) <= 0.6 * (1 + 1e-12) and np.max(speed) > 0.6 * (1 - 1e-9)  # reaches v_max
    assert np.max(acc) <= 1.4 * (1 + 1e-12) and np.max(acc) > 1.4 * (1 - 1e-9)
    assert np.allclose(tr.qa[-1] - params.c, end) and np.allclose(tr.qda[[0, -1]], 0)
    assert np.allclose(tr.qdda[[0, -1]], 0, atol=1e-12)
    # Continuous acceleration: the jerk is bounded by j_max.
    assert np.max(np.linalg.norm(np.diff(tr.qdda, axis=0), axis=1)) <= 7.0 * h * (1 + 1e-9)
    # Velocity is C^2 piecewise: O(h^2 j); acceleration FD sees the jerk steps: <= j h.
    _fd_check(tr, v_tol=7.0 * h**2, a_tol=7.0 * h)


def test_circle_approach_then_turns(params):
    h = 1e-3
    tr = T.circle(params, radius=0.15, v_max=0.6, a_max=0.75, laps=2, dt=h)
    p = tr.qa - params.c
    home = params.workspace_center
    u, w, n = T.horizontal_basis(params)
    assert np.allclose(n, np.ones(3) / np.sqrt(3))  # gravity along -(1,1,1)/sqrt(3)
    assert np.allclose(p[0], home) and np.allclose(tr.qda[[0, -1]], 0)
    # Horizontal: every point in the plane through home perpendicular to the vertical.
    assert np.max(np.abs((p - home) @ n)) < 1e-12
    speed = np.linalg.norm(tr.qda, axis=1)
    assert np.max(speed) <= 0.6 * (1 + 1e-12) and np.max(speed) > 0.6 * (1 - 1e-9)
    # On the circle (after the approach) the radius is 0.15 m and the tangential acceleration <= a_max.
    r = np.linalg.norm(p - home, axis=1)
    on = np.abs(r - 0.15) < 1e-12
    assert on.sum() > 0.7 * len(r)
    vel, acc = tr.qda[on], tr.qdda[on]
    moving = np.linalg.norm(vel, axis=1) > 1e-6
    tang = np.einsum("ni,ni->n", vel[moving], acc[moving]) / np.linalg.norm(vel[moving], axis=1)
    assert np.max(np.abs(tang)) <= 0.75 * (1 + 1e-9)
    # Acceleration continuous across the approach/circle junction too (no jump > normal-acc change).
    j_bound = 0.75**2 / 0.6 + 2 * 0.6 * 0.75 / 0.15 + 0.6**3 / 0.15**2  # |d/dt (s'' t - s'^2/r n)|
    assert np.max(np.linalg.norm(np.diff(tr.qdda, axis=0), axis=1)) <= j_bound * h * 1.01
    _fd_check(tr, v_tol=10 * h**2, a_tol=j_bound * h)


def test_constant_speed_circle(params):
    h = 2e-4
    tr = T.constant_speed_circle(params, radius=0.05, speed=0.6, laps=2, dt=h)
    p = tr.qa - params.c
    home = params.workspace_center
    assert np.allclose(np.linalg.norm(tr.qda, axis=1), 0.6)  # from the first sample
    assert np.allclose(np.linalg.norm(p - home, axis=1), 0.05)
    assert np.allclose(np.linalg.norm(tr.qdda, axis=1), 0.6**2 / 0.05)
    assert abs(tr.t[-1] - 2 * 2 * np.pi * 0.05 / 0.6) < 1e-12
    w = 0.6 / 0.05
    _fd_check(tr, v_tol=0.05 * w**3 * h**2 / 6 * 1.01, a_tol=0.05 * w**4 * h**2 / 6 * 1.01)


def test_samples_override(params):
    tr = T.constant_speed_circle(params, radius=0.05, speed=0.6, samples=107)
    assert tr.t.shape == (107,) and tr.qa.shape == tr.qda.shape == tr.qdda.shape == (107, 3)
    with pytest.raises(InputError):
        T.constant_speed_circle(params, radius=0.05, speed=0.6, samples=107, dt=0.01)
    with pytest.raises(InputError):
        T.constant_speed_circle(params, radius=0.05, speed=0.6)


def test_refuses_leaving_the_cube(params):
    with pytest.raises(ReachError, match=r"sample \d+ .*p_x.*workspace cube"):
        T.harmonic(params, [0.35, 0.1, 0.1], frequency=0.5, duration=2.0, dt=0.01)
    end = params.workspace_center + np.array([0.0, 0.0, 0.31])
    with pytest.raises(ReachError, match=r"sample \d+ .*p_z"):
        T.line(params, end, v_max=0.6, a_max=1.4, j_max=7.0, dt=0.01)
    with pytest.raises(ReachError, match="workspace cube"):
        T.circle(params, radius=0.4, v_max=0.6, a_max=0.75, dt=0.01)


def test_refuses_the_singularity_margin(params):
    # A larger cube, so that the motion reaches q_3 < q3_range[0] before leaving the cube.
    big = dataclasses.replace(params, workspace_edge=1.0, source="test: larger cube")
    end = np.array([0.5, 0.1, 0.1])  # D_1 comes within 0.04 m of the axis a_1
    with pytest.raises(ReachError, match=r"sample \d+, leg 1: .*singularity margin"):
        T.line(big, end, v_max=0.6, a_max=1.4, j_max=7.0, dt=0.01)


def test_bad_arguments(params):
    with pytest.raises(InputError):
        T.line(params, params.workspace_center, v_max=0.6, a_max=1.4, j_max=7.0, dt=0.01)  # zero length
    with pytest.raises(InputError):
        T.line(params, params.workspace_center + 0.1, v_max=-1, a_max=1.4, j_max=7.0, dt=0.01)
    with pytest.raises(InputError):
        T.scurve(0.0, v_max=1, a_max=1, j_max=1)
