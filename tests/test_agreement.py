"""The headline result: the paper's model and the independent Pinocchio engine agree to round-off
on identical parameters (1000 random states, a trajectory, every validation case), forward dynamics
round-trips, and a 1 % mass change is seen. ``icaro bench`` prints the measured figures."""

from __future__ import annotations

import numpy as np
import pytest

import icaro.icaro_robot.pinocchio as pm
from icaro import paper
from icaro.validation.cases import load_cases
from tests.helpers import random_states as _random_states, small_harmonic as harmonic


def random_states(params, n, seed):
    """Random (qa, qda, qdda) with qa over the workspace cube, |qda| <= 0.6 m/s, |qdda| <= 4 m/s^2."""
    return _random_states(params, n, seed, accel=4.0)


N_RANDOM = 1000


@pytest.fixture(scope="module")
def compared(params):
    qa, qd, qdd = random_states(params, N_RANDOM, seed=20130185)
    tau_paper = paper.inverse_dynamics(params, qa, qd, qdd).total
    tau_pin = pm.inverse_dynamics(params, qa, qd, qdd)
    return qa, qd, qdd, tau_paper, tau_pin


def _relative(tau_a, tau_b):
    return np.max(np.abs(tau_a - tau_b), axis=0) / np.max(np.abs(tau_b), axis=0)


def test_agrees_with_the_paper_model_on_random_states(compared):
    *_, tau_paper, tau_pin = compared
    eps = _relative(tau_pin, tau_paper)
    assert np.all(eps < 1e-9), eps


def test_agrees_with_the_paper_model_along_a_trajectory(params):
    """Same check along a trajectory (every sample closed by Newton from the geometric guess)."""
    qa, qd, qdd = harmonic(params, np.linspace(0.0, 3.0, 301))
    eps = _relative(pm.inverse_dynamics(params, qa, qd, qdd), paper.inverse_dynamics(params, qa, qd, qdd).total)
    assert np.all(eps < 1e-9), eps


def test_round_trip_through_forward_dynamics(params, compared):
    qa, qd, qdd, tau_paper, _ = compared
    back = pm.forward_dynamics(params, qa, qd, tau_paper)
    np.testing.assert_allclose(back, qdd, rtol=0, atol=1e-8)


@pytest.mark.parametrize("body", ["link2", "platform", "link1", "slider"])
def test_a_one_percent_mass_change_is_detected(params, compared, body):
    qa, qd, qdd, tau_paper, tau_pin = compared
    heavier = params.with_body(body, mass=1.01 * params.body(body).mass)
    eps_pin = _relative(pm.inverse_dynamics(heavier, qa[:200], qd[:200], qdd[:200]), tau_paper[:200])
    eps_paper = _relative(tau_pin[:200], paper.inverse_dynamics(heavier, qa[:200], qd[:200], qdd[:200]).total)
    assert np.max(eps_pin) > 1e-4 and np.max(eps_paper) > 1e-4


def test_simulation_follows_the_paper_model_feedforward(params):
    """The paper model's forces along a motion, applied open loop, reproduce that motion."""
    def tau_of_t(t, qa, qda):
        return paper.inverse_dynamics(params, *harmonic(params, t)).total

    q0, qd0, _ = harmonic(params, 0.0)
    sim = pm.simulate(params, q0, qd0, tau_of_t, 2e-3, 0.4)
    ref_q, ref_qd, ref_qdd = harmonic(params, sim.t)
    assert np.max(np.abs(sim.qa - ref_q)) < 1e-7
    assert np.max(np.abs(sim.qdda - ref_qdd)) < 1e-5
    assert np.max(sim.residual) < 1e-10




def test_massless_crosses_as_in_the_paper(params):
    """The paper's model neglects the U-joint crosses; both models agree on that set too, and forward
    dynamics still works (the leaves of legs 2, 3 carry their share of the platform)."""
    light = params.without("cross")
    qa, qd, qdd = random_states(light, 200, seed=7)
    tau_paper = paper.inverse_dynamics(light, qa, qd, qdd).total
    tau_pin = pm.inverse_dynamics(light, qa, qd, qdd)
    assert np.all(_relative(tau_pin, tau_paper) < 1e-9)
    np.testing.assert_allclose(pm.forward_dynamics(light, qa, qd, tau_paper), qdd, rtol=0, atol=1e-8)
    # and the crosses matter: the full set differs
    assert np.max(_relative(pm.inverse_dynamics(params, qa, qd, qdd), tau_paper)) > 1e-4


@pytest.mark.parametrize("case", [c.name for c in load_cases(None)])
def test_agrees_with_the_paper_model_along_every_case(params, case):
    """Along every validation motion (resampled to 400 instants), with the case's own neglects."""
    (c,) = load_cases([case])
    traj = c.trajectory(params, samples=400)
    pm_params = params.without(*c.paper_model_neglects)
    tau_paper = paper.inverse_dynamics(pm_params, traj.qa, traj.qda, traj.qdda).total
    tau_pin = pm.inverse_dynamics(pm_params, traj.qa, traj.qda, traj.qdda)
    assert np.all(_relative(tau_pin, tau_paper) < 1e-9)
