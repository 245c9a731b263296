"""icaro.paper.dynamics: energy balance, properties of M, V and G, the simplified models, bad input."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import icaro
from icaro.paper import dynamics as sm
from icaro.paper.kinematics import actuated_from_platform
from tests.helpers import paper_harmonic as harmonic


def energy(params, qa, qda):
    return sm.kinetic_energy(params, qa, qda) + sm.potential_energy(params, qa)


def energy_residual(params, n=2001, h=1e-3):
    """max_t |τ·q̇ - d/dt (T + U)| / max_t |τ·q̇| along the harmonic motion over 10 s.

    dE/dt by the fourth-order central difference (8 (E(t+h) - E(t-h)) - (E(t+2h) - E(t-2h))) / 12h,
    whose truncation error is ~h^4 |E^(5)| / 30.
    """
    t = np.linspace(0.0, 10.0, n)
    qa, qda, qdda = harmonic(params, t)
    power = np.einsum("ni,ni->n", sm.inverse_dynamics(params, qa, qda, qdda).total, qda)
    E = {k: energy(params, *harmonic(params, t + k * h)[:2]) for k in (-2, -1, 1, 2)}
    dE = (8 * (E[1] - E[-1]) - (E[2] - E[-2])) / (12 * h)
    return np.max(np.abs(power - dE)) / np.max(np.abs(power))


def test_energy_balance_along_a_harmonic_trajectory(params):
    # h = 1e-3 s: truncation ~1e-12 and round-off ~1e-16 |E| / h ~ 1e-11 of the power.
    residual = energy_residual(params)
    print(f"\nenergy balance residual over the harmonic motion: {residual:.2g} of max |tau . qd|")
    assert residual < 1e-9


def test_energy_balance_detects_a_wrong_inertia(params):
    """The energy check is not blind: drop the Coriolis terms and the balance breaks."""
    t = np.linspace(0.0, 10.0, 501)
    qa, qda, qdda = harmonic(params, t)
    tau = sm.inverse_dynamics(params, qa, qda, qdda, variant="no_coriolis").total
    h = 1e-4
    dE = (energy(params, *harmonic(params, t + h)[:2]) - energy(params, *harmonic(params, t - h)[:2])) / (2 * h)
    power = np.einsum("ni,ni->n", tau, qda)
    assert np.max(np.abs(power - dE)) / np.max(np.abs(power)) > 1e-4


def test_mass_matrix_spd_and_kinetic_energy(params, states):
    qa, qda, _ = states
    M = sm.mass_matrix(params, qa)
    np.testing.assert_allclose(M, np.swapaxes(M, -1, -2), atol=1e-13)
    assert np.linalg.eigvalsh(M).min() > 0
    T = sm.kinetic_energy(params, qa, qda)
    np.testing.assert_allclose(0.5 * np.einsum("ni,nij,nj->n", qda, M, qda), T, rtol=1e-13)


def test_kinetic_energy_independent_of_jacobians(params, states):
    """T from finite-difference velocities of the centres of mass and rotations, not from J."""
    from tests.helpers import com_and_rotation as _com_and_rotation  # the same finite differences as the Jacobian tests

    from icaro.paper.screws import body_kinematics, body_masses
    qa, qda, _ = states
    h = 1e-6
    (c_p, R_p), (c_m, R_m) = _com_and_rotation(params, qa + h * qda), _com_and_rotation(params, qa - h * qda)
    _, R0 = _com_and_rotation(params, qa)
    v = (c_p - c_m) / (2 * h)
    W = np.einsum("nbij,nbkj->nbik", (R_p - R_m) / (2 * h), R0)
    w = np.stack([W[..., 2, 1], W[..., 0, 2], W[..., 1, 0]], axis=-1)
    I0 = body_kinematics(params, qa, qda).inertia
    T = 0.5 * (np.einsum("b,nbk,nbk->n", body_masses(params), v, v) + np.einsum("nbk,nbkl,nbl->n", w, I0, w))
    np.testing.assert_allclose(sm.kinetic_energy(params, qa, qda), T, rtol=1e-8)


def test_gravity_is_the_gradient_of_the_potential(params, states):
    qa = states[0]
    G = sm.inverse_dynamics(params, qa, 0 * qa, 0 * qa).gravity
    h = 1e-6
    grad = np.stack([
        (sm.potential_energy(params, qa + h * e) - sm.potential_energy(params, qa - h * e)) / (2 * h)
        for e in np.eye(3)
    ], axis=-1)
    np.testing.assert_allclose(G, grad, rtol=0, atol=1e-6)


def test_at_rest_tau_is_gravity(params, states):
    qa = states[0]
    f = sm.inverse_dynamics(params, qa, np.zeros_like(qa), np.zeros_like(qa))
    np.testing.assert_array_equal(f.inertia, 0.0)
    np.testing.assert_allclose(f.coriolis, 0.0, atol=0)
    np.testing.assert_allclose(f.total, f.gravity, rtol=1e-15)
    # Holding the robot against gravity: the motors push up along -g on average.
    assert np.all(f.gravity @ -params.gravity > 0)


def test_split_adds_up_and_is_quadratic(params, states):
    qa, qda, qdda = states
    f = sm.inverse_dynamics(params, qa, qda, qdda)
    np.testing.assert_allclose(f.total, f.inertia + f.coriolis + f.gravity, rtol=1e-14)
    np.testing.assert_allclose(f.inertia, np.einsum("nij,nj->ni", sm.mass_matrix(params, qa), qdda), rtol=1e-12)
    f2 = sm.inverse_dynamics(params, qa, 2 * qda, qdda)
    np.testing.assert_allclose(f2.coriolis, 4 * f.coriolis, rtol=1e-12, atol=1e-12)


def test_total_matches_virtual_work_of_the_full_wrenches(params, states):
    """τ from one virtual-work sum of the complete wrenches (eq. 46) equals the split form (47)."""
    from icaro.paper import screws, virtual_work
    qa, qda, qdda = states
    k = screws.body_kinematics(params, qa, qda)
    acc = screws.body_accelerations(params, qa, qda, qdda)
    F = virtual_work.inertial_wrench(screws.body_masses(params), k.inertia, k.omega,
                                     acc[..., :3], acc[..., 3:], params.gravity)
    np.testing.assert_allclose(virtual_work.generalized_forces(k.jacobian, F),
                               sm.inverse_dynamics(params, qa, qda, qdda).total, rtol=1e-12)


def test_simplified_models(params, states):
    qa, qda, qdda = states
    full = sm.inverse_dynamics(params, qa, qda, qdda)
    nc = sm.inverse_dynamics(params, qa, qda, qdda, variant="no_coriolis")
    dm = sm.inverse_dynamics(params, qa, qda, qdda, variant="diagonal_mass")
    np.testing.assert_array_equal(nc.coriolis, 0.0)
    np.testing.assert_allclose(nc.total, full.inertia + full.gravity, rtol=1e-14)
    M = sm.mass_matrix(params, qa)
    np.testing.assert_allclose(dm.inertia, np.einsum("nii,ni->ni", M, qdda), rtol=1e-14)
    np.testing.assert_allclose(dm.total, dm.inertia + full.coriolis + full.gravity, rtol=1e-14)
    assert not np.allclose(dm.inertia, full.inertia)


def test_single_sample_matches_batch(params, states):
    qa, qda, qdda = states
    batch = sm.inverse_dynamics(params, qa, qda, qdda)
    one = sm.inverse_dynamics(params, qa[7], qda[7], qdda[7])
    assert one.total.shape == (3,)
    for b, o in zip(batch, one):
        np.testing.assert_allclose(o, b[7], rtol=1e-14)
    assert sm.mass_matrix(params, qa[7]).shape == (3, 3)


def test_cross_is_counted(params, states):
    qa, qda, qdda = states
    with_cross = sm.inverse_dynamics(params, qa, qda, qdda).total
    without = sm.inverse_dynamics(params.without("cross"), qa, qda, qdda).total
    # The crosses translate with the platform: they add 3 m_cross to the platform's mass.
    m3 = 3 * params.body("cross").mass
    np.testing.assert_allclose(with_cross - without, m3 * (qdda - params.gravity), rtol=1e-9)


def test_bad_input(params):
    home = actuated_from_platform(params, params.workspace_center)
    z = np.zeros(3)
    with pytest.raises(icaro.InputError, match="'qda': expected the same shape as 'qa'"):
        sm.inverse_dynamics(params, home, np.zeros((2, 3)), z)
    with pytest.raises(icaro.InputError, match="'qdda': non-finite value at sample 0"):
        sm.inverse_dynamics(params, home, z, [0, np.inf, 0])
    with pytest.raises(icaro.InputError, match="'variant': expected one of"):
        sm.inverse_dynamics(params, home, z, z, variant="lumped")
    singular = np.tile(home, (3, 1))
    singular[1, [0, 2]] = params.e / np.sqrt(2) + params.c   # D_2 on the y axis
    with pytest.raises(icaro.ReachError, match="sample 1, leg 2"):
        sm.inverse_dynamics(params, singular, 0 * singular, 0 * singular)
    with pytest.raises(icaro.ReachError, match="sample 0"):
        sm.mass_matrix(params, singular[1])


def test_importing_the_model_does_not_import_pinocchio():
    code = ("import sys, icaro, icaro.paper.dynamics, icaro.paper.screws, icaro.paper.kinematics, icaro.paper.virtual_work;"
            "bad = [m for m in ('pinocchio', 'mujoco', 'pydrake', 'matplotlib', 'pandas') if m in sys.modules];"
            "print(bad); sys.exit(1 if bad else 0)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr


@pytest.mark.parametrize("variant", sm.VARIANTS)
def test_factorised_sum_equals_the_body_by_body_sum(params, variant):
    """inverse_dynamics (factorised, eq. 46 through the leg joints) = the 13-body sum of eq. (46)."""
    from tests.helpers import random_states
    qa, qda, qdda = random_states(params, 3000, seed=11)
    fast = sm.inverse_dynamics(params, qa, qda, qdda, variant=variant)
    ref = sm.inverse_dynamics_by_bodies(params, qa, qda, qdda, variant=variant)
    scale = np.max(np.abs(ref.total))
    for f, r in zip(fast, ref):
        assert np.max(np.abs(f - r)) <= 1e-12 * scale
    # The single-state (scalar) path is the same arithmetic on floats.
    for n in range(0, 3000, 97):
        one = sm.inverse_dynamics(params, qa[n], qda[n], qdda[n], variant=variant)
        for f, r in zip(one, ref):
            assert np.max(np.abs(f - r[n])) <= 1e-12 * scale
    # Lists work as well as arrays on the scalar path.
    lst = sm.inverse_dynamics(params, list(qa[0]), list(qda[0]), list(qdda[0]), variant=variant)
    np.testing.assert_array_equal(lst.total, sm.inverse_dynamics(params, qa[0], qda[0], qdda[0], variant=variant).total)


def test_mass_matrix_equals_the_body_sum(params, states):
    from icaro.paper import screws, virtual_work
    qa = states[0]
    k = screws.body_kinematics(params, qa, 0 * qa)
    ref = virtual_work.mass_matrix(k.jacobian, screws.body_masses(params), k.inertia)
    np.testing.assert_allclose(sm.mass_matrix(params, qa), ref, rtol=0, atol=1e-12 * np.max(np.abs(ref)))


def test_chunked_batch_reports_the_global_sample(params, monkeypatch):
    """A bad sample in a later block is named by its index in the whole batch; nothing is returned."""
    monkeypatch.setattr(sm, "CHUNK", 4)
    home = actuated_from_platform(params, params.workspace_center)
    qa = np.tile(home, (10, 1))
    qa[9, 1:] = params.e / np.sqrt(2) + params.c
    with pytest.raises(icaro.ReachError, match="sample 9, leg 1"):
        sm.inverse_dynamics(params, qa, 0 * qa, 0 * qa)
    ok = sm.inverse_dynamics(params, qa[:9], 0 * qa[:9], 0 * qa[:9])
    np.testing.assert_allclose(ok.total, np.tile(ok.total[0], (9, 1)))


def test_scalar_path_errors(params):
    home = actuated_from_platform(params, params.workspace_center)
    z = np.zeros(3)
    exactly_singular = home.copy()
    exactly_singular[1:] = params.e / np.sqrt(2) + params.c
    with pytest.raises(icaro.ReachError, match="sample 0, leg 1"):
        sm.inverse_dynamics(params, exactly_singular, z, z)
    with pytest.raises(icaro.InputError, match="'qda': expected shape"):
        sm.inverse_dynamics(params, home, [0.0, 0.0], z)
    with pytest.raises(icaro.InputError, match="'qa': non-finite"):
        sm.inverse_dynamics(params, [np.nan, 0.5, 0.5], z, z)
