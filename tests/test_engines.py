"""Every installed multibody engine, through the engine protocol only (``icaro.multibody.engine``):
against the paper model and against each other on random states and along every case, to 1e-9;
forward dynamics against the paper model's; the native closed-chain API, a finding, computed.
(Engine-specific traps are in each engine's own tests.)"""

from __future__ import annotations

import importlib
import itertools

import numpy as np
import pytest

from icaro.icaro_robot import engine as icaro_engine
from icaro import multibody, paper
from icaro.validation.cases import load_cases
from icaro.validation.engines import AGREEMENT_TOLERANCE
from tests.helpers import random_states

ENGINES = multibody.available_engines()
PAIRS = list(itertools.combinations(ENGINES, 2))
N_RANDOM = 1000


def _relative(tau_ref, tau):
    """eq. 48's form, worst per axis: max_t |Δτ_i| / max_t |τ_ref,i|."""
    return np.max(np.abs(tau - tau_ref), axis=0) / np.max(np.abs(tau_ref), axis=0)


@pytest.fixture(scope="module")
def states(params):
    return random_states(params, N_RANDOM, seed=20130185, accel=4.0)


@pytest.fixture(scope="module")
def taus(params, states):
    """Each engine's inverse dynamics on the random states (computed once per engine)."""
    qa, qd, qdd = states
    return {name: icaro_engine(name).inverse_dynamics(params, qa, qd, qdd) for name in ENGINES}


def test_the_reference_engine_is_installed():
    assert multibody.REFERENCE_ENGINE in ENGINES


@pytest.mark.parametrize("name", ENGINES)
def test_engine_agrees_with_the_paper_model_on_random_states(params, states, taus, name):
    tau_paper = paper.inverse_dynamics(params, *states).total
    eps = _relative(taus[name], tau_paper)
    print(name, "vs paper, 1000 random states:", eps)
    assert np.all(eps < AGREEMENT_TOLERANCE), eps


@pytest.mark.parametrize("a,b", PAIRS)
def test_engines_agree_with_each_other_on_random_states(taus, a, b):
    eps = _relative(taus[a], taus[b])
    print(f"{a}/{b}, 1000 random states:", eps)
    assert np.all(eps < AGREEMENT_TOLERANCE), eps


@pytest.mark.parametrize("case", [c.name for c in load_cases(None)])
def test_engines_agree_along_every_case(params, case):
    """Along every validation motion (400 instants), with the case's own bodies, each engine against
    the paper model (where both carry the same bodies) and against every other engine."""
    (c,) = load_cases([case])
    traj = c.trajectory(params, samples=400)
    pr = params.without(*c.multibody_neglects)
    tau = {n: icaro_engine(n).inverse_dynamics(pr, traj.qa, traj.qda, traj.qdda) for n in ENGINES}
    if sorted(c.paper_model_neglects) == sorted(c.multibody_neglects):
        tau_paper = paper.inverse_dynamics(pr, traj.qa, traj.qda, traj.qdda).total
        for n in ENGINES:
            assert np.all(_relative(tau[n], tau_paper) < AGREEMENT_TOLERANCE), n
    for a, b in PAIRS:
        assert np.all(_relative(tau[a], tau[b]) < AGREEMENT_TOLERANCE), (a, b)


@pytest.mark.parametrize("name", ENGINES)
def test_engine_forward_dynamics_inverts_the_paper_model(params, states, name):
    """The engine's forward dynamics of the paper model's forces gives back the accelerations, and
    agrees with the paper model's own forward dynamics."""
    qa, qd, qdd = (x[:200] for x in states)
    tau_paper = paper.inverse_dynamics(params, qa, qd, qdd).total
    back = icaro_engine(name).forward_dynamics(params, qa, qd, tau_paper)
    np.testing.assert_allclose(back, qdd, rtol=0, atol=1e-8)
    rng = np.random.default_rng(11)
    forces = rng.uniform(-300.0, 300.0, qa.shape)
    np.testing.assert_allclose(icaro_engine(name).forward_dynamics(params, qa, qd, forces),
                               paper.forward_dynamics(params, qa, qd, forces), rtol=0, atol=1e-8)


@pytest.mark.parametrize("name", ENGINES)
def test_native_closed_chain_api_is_a_finding(params, states, taus, name):
    """None, or the engine's own closed-chain answer: far from the truth for this closed chain
    (MuJoCo's mj_inverse at the sliders, Drake's CalcInverseDynamics), which the projection
    through the welds (the engine's inverse_dynamics) fixes."""
    qa, qd, qdd = (x[:200] for x in states)
    native = icaro_engine(name).native_inverse_dynamics(params, qa, qd, qdd)
    if native is None:
        assert name == "pinocchio"  # the one without a closed-chain inverse dynamics of its own
        return
    native = np.asarray(native)
    assert native.shape == qa.shape and np.all(np.isfinite(native))
    tau_paper = paper.inverse_dynamics(params, qa, qd, qdd).total
    wrong = _relative(native, tau_paper)
    print(name, "native vs paper:", wrong, "projected:", _relative(taus[name][:200], tau_paper))
    assert np.all(wrong > 0.1)


@pytest.mark.parametrize("name", ENGINES)
def test_engine_sees_a_one_percent_mass_change(params, states, taus, name):
    qa, qd, qdd = (x[:100] for x in states)
    heavier = params.with_body("link2", mass=1.01 * params.body("link2").mass)
    tau = icaro_engine(name).inverse_dynamics(heavier, qa, qd, qdd)
    assert np.max(_relative(taus[name][:100], tau)) > 1e-4


@pytest.mark.parametrize("sidecar, message", [
    ("closed_loop: 3\ntype: [6d]\nname_mot: [leg1_q1]\n", "closed_loop: expected a list of frame pairs"),
    ("closed_loop: [[a, b, c]]\ntype: [6d]\nname_mot: [leg1_q1]\n", r"closed_loop\[0\]: expected a pair of frame names"),
    ("closed_loop: [[a, b]]\ntype: [3d]\nname_mot: [leg1_q1]\n", "only 6d closures"),
    ("closed_loop: [[a, b]]\ntype: [6d]\nname_mot: leg1_q1\n", "name_mot: expected a list of joint names"),
])
@pytest.mark.parametrize("name", ENGINES)
def test_a_bad_closure_sidecar_is_a_params_error_in_every_engine(params, name, sidecar, message):
    """Every engine's I.Ca.Ro. model reads the sidecar through icaro.multibody.sidecar: one message, never a
    traceback."""
    from icaro.errors import ParamsError
    from icaro.icaro_robot.urdf_writer import urdf_text

    build = getattr(importlib.import_module(f"icaro.icaro_robot.{name}"),
                    "model_from_text" if name == "pinocchio" else "robot_from_text")
    with pytest.raises(ParamsError, match=message):
        build(urdf_text(params), sidecar, params.gravity, source="icaro.yaml")
