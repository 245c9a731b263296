"""The paper model's forward dynamics (eq. 47 solved for q̈_a) and its RK4 simulation."""

from __future__ import annotations

import numpy as np
import pytest

from icaro import paper
from icaro.errors import InputError, ReachError
from tests.helpers import small_harmonic


@pytest.mark.parametrize("variant", paper.VARIANTS)
def test_round_trip_with_inverse_dynamics(params, states, variant):
    """forward(inverse(q̈)) = q̈ and inverse(forward(τ)) = τ to round-off, batch and single sample."""
    qa, qd, qdd = states
    tau = paper.inverse_dynamics(params, qa, qd, qdd, variant=variant).total
    back = paper.forward_dynamics(params, qa, qd, tau, variant=variant)
    np.testing.assert_allclose(back, qdd, rtol=0, atol=1e-12)
    rng = np.random.default_rng(5)
    forces = rng.uniform(-400.0, 400.0, qa.shape)
    acc = paper.forward_dynamics(params, qa, qd, forces, variant=variant)
    np.testing.assert_allclose(paper.inverse_dynamics(params, qa, qd, acc, variant=variant).total, forces,
                               rtol=0, atol=1e-10)
    single = np.array([paper.forward_dynamics(params, qa[k], qd[k], tau[k], variant=variant) for k in range(20)])
    np.testing.assert_allclose(single, back[:20], rtol=0, atol=1e-12)
    assert single[0].shape == (3,)


def test_the_variants_differ(params, states):
    qa, qd, _ = states
    tau = np.full(qa.shape, 100.0)
    full = paper.forward_dynamics(params, qa, qd, tau)
    for variant in ("no_coriolis", "diagonal_mass"):
        assert np.max(np.abs(paper.forward_dynamics(params, qa, qd, tau, variant=variant) - full)) > 1e-4


def _feedforward(params, motion):
    def tau_of_t(t, qa, qda):
        return paper.inverse_dynamics(params, *motion(params, t)).total
    return tau_of_t


def test_simulation_reproduces_the_motion_its_forces_were_computed_for(params):
    tau_of_t = _feedforward(params, small_harmonic)
    q0, v0, _ = small_harmonic(params, 0.0)
    sim = paper.simulate(params, q0, v0, tau_of_t, 5e-3, 0.5)
    ref_q, ref_v, ref_a = small_harmonic(params, sim.t)
    assert sim.t.shape == (101,) and sim.qa.shape == sim.tau.shape == (101, 3)
    assert np.max(np.abs(sim.qa - ref_q)) < 1e-9
    assert np.max(np.abs(sim.qda - ref_v)) < 1e-8
    assert np.max(np.abs(sim.qdda - ref_a)) < 1e-7
    np.testing.assert_allclose(sim.tau, paper.inverse_dynamics(params, ref_q, ref_v, ref_a).total, atol=1e-5)


def test_rk4_converges_with_order_four(params):
    """Halving the step divides the end-point error by 2^4 = 16 (the exact solution is the motion)."""
    tau_of_t = _feedforward(params, small_harmonic)
    q0, v0, _ = small_harmonic(params, 0.0)
    errors = []
    for dt in (0.04, 0.02, 0.01):
        sim = paper.simulate(params, q0, v0, tau_of_t, dt, 0.8)
        errors.append(np.max(np.abs(sim.qa[-1] - small_harmonic(params, 0.8)[0])))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    print("errors", errors, "observed orders", orders)
    assert np.all(np.abs(orders - 4.0) < 0.15), orders


def test_energy_balance_without_motors(params):
    """τ = 0: kinetic + potential energy (the paper model's own) stay constant."""
    q0 = params.workspace_center + params.c
    sim = paper.simulate(params, q0, np.array([0.1, -0.2, 0.05]), lambda t, a, b: np.zeros(3), 2e-3, 0.2)
    E = paper.kinetic_energy(params, sim.qa, sim.qda) + paper.potential_energy(params, sim.qa)
    assert np.max(np.abs(E - E[0])) < 1e-9 * np.max(np.abs(E))
    assert np.all(np.diff(sim.qda @ params.gravity) > 0)  # it falls


def test_bad_input(params):
    q = params.workspace_center + params.c
    z = np.zeros(3)
    with pytest.raises(InputError, match="'tau'"):
        paper.forward_dynamics(params, q, z, [np.nan, 0.0, 0.0])
    with pytest.raises(InputError, match="same shape"):
        paper.forward_dynamics(params, [q, q], [z, z], [z])
    with pytest.raises(InputError, match="'variant'"):
        paper.forward_dynamics(params, q, z, z, variant="nope")
    with pytest.raises(InputError, match="'qa0'"):
        paper.simulate(params, [q, q], z, lambda t, a, b: z, 1e-3, 0.01)
    with pytest.raises(InputError, match="'dt'"):
        paper.simulate(params, q, z, lambda t, a, b: z, 0.0, 0.01)
    with pytest.raises(InputError, match="step 0"):
        paper.simulate(params, q, z, lambda t, a, b: np.zeros(2), 1e-3, 0.01)


def test_leaving_the_reach_names_the_step(params):
    q = params.workspace_center + params.c
    push = np.array([3000.0, 0.0, 0.0])  # drives slider 1 far out within a few steps
    with pytest.raises(ReachError, match=r"^simulation step \d+ \(t = "):
        paper.simulate(params, q, np.zeros(3), lambda t, a, b: push, 1e-2, 2.0)
    with pytest.raises(ReachError):
        paper.forward_dynamics(params, q + np.array([5.0, 0.0, 0.0]), np.zeros(3), np.zeros(3))



@pytest.mark.parametrize("variant", ["full", "no_coriolis", "diagonal_mass"])
def test_bias_and_mass_in_one_pass_equal_the_two_calls(params, variant):
    """The forward dynamics' single pass gives eq. 47's V + G and M as inverse_dynamics and mass_matrix do."""
    from icaro.paper.dynamics import bias_and_mass_matrix, inverse_dynamics, mass_matrix
    from tests.helpers import random_states

    qa, qda, _ = random_states(params, 500, seed=9)
    bias, M = bias_and_mass_matrix(params, qa, qda, variant=variant)
    np.testing.assert_allclose(bias, inverse_dynamics(params, qa, qda, np.zeros_like(qa), variant=variant).total,
                               rtol=0, atol=1e-10)
    np.testing.assert_allclose(M, mass_matrix(params, qa), rtol=0, atol=1e-12)
