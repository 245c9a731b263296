"""The Pinocchio engine's particulars (icaro.icaro_robot.pinocchio): its model loader (every weld onto
the platform's body; the platform's inertia shared across the welds, and why: the massless leaves
defeat pin.constraintDynamics; the share changes no actuator force; the model cached per parameter
set), its simulation (pin.constraintDynamics with Baumgarte, RK4: energy conserved without motors),
and its passive_joint_positions. (The engine protocol every engine meets is in
tests/test_icaro_protocol.py; agreement with the paper model and the other engines in
tests/test_engines.py; its tree primitives in tests/test_conformance.py; its independence in
test_multibody_independence.py.)"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import icaro.icaro_robot.pinocchio as pm
from icaro.icaro_robot.urdf_writer import urdf_text, yaml_text
from tests.helpers import random_states as _random_states, small_harmonic as harmonic
from icaro.icaro_robot import closure as icaro_robot


def random_states(params, n, seed):
    """Random (qa, qda, qdda) with qa over the workspace cube, |qda| <= 0.6 m/s, |qdda| <= 4 m/s^2."""
    return _random_states(params, n, seed, accel=4.0)


# --- its simulation ----------------------------------------------------------------------------------

def test_simulate_conserves_energy_without_motors(params):
    q0 = params.workspace_center + params.c
    sim = pm.simulate(params, q0, np.array([0.1, -0.2, 0.05]), lambda t, qa, qda: np.zeros(3), 1e-3, 0.15)
    robot = pm.build_model(params)
    model, data = robot.model, robot.model.createData()
    E = np.array([pin.computeKineticEnergy(model, data, q, v) + pin.computePotentialEnergy(model, data, q)
                  for q, v in zip(sim.q, sim.v)])
    assert np.max(np.abs(E - E[0])) < 1e-6 * np.max(np.abs(E))
    assert np.max(sim.residual) < 1e-9
    # Free fall of the platform along gravity (the sliders carry every mass, all of it falls).
    assert np.all(np.diff(sim.qda @ params.gravity) > 0)


# --- passive_joint_positions ------------------------------------------------------------------------

def test_passive_joint_positions_are_the_dependent_joints_of_the_joint_state(params):
    qa = harmonic(params, np.linspace(0.0, 1.0, 201))[0]
    _, s = icaro_robot.tree_and_structure(params, "pinocchio")
    passive = pm.passive_joint_positions(params, qa)
    assert passive.shape == (201, 12) and pm.passive_joint_positions(params, qa[0]).shape == (12,)
    np.testing.assert_array_equal(passive, pm.joint_state(params, qa).q[:, np.sort(s.dependent)])
    np.testing.assert_array_equal(pm.passive_joint_positions(params, qa[0]), passive[0])


# --- the model loader: the inertia shared across the welds -------------------------------------------

def _unshared(params):
    """The tree exactly as the URDF has it (massless leaves on legs 2, 3) and its 6D welds."""
    robot = pm.build_model(params)
    model = pin.buildModelFromXML(urdf_text(params))
    model.gravity.linear = params.gravity
    cms = pin.StdVec_RigidConstraintModel()
    for cm in robot.constraint_models:
        cms.append(pin.RigidConstraintModel(cm))
    return model, cms


def test_welds_onto_two_bodies_are_refused_naming_the_file(params):
    """The loader (for the regressor's map of the share) wants every weld onto the platform's body."""
    from icaro.errors import ParamsError
    from icaro.icaro_robot.pinocchio import model_from_text

    sidecar = yaml_text(params).replace("['leg3_D', 'platform_D3']", "['platform_D3', 'leg3_D']")
    with pytest.raises(ParamsError, match=r"^icaro.yaml: every closure must weld onto the same platform body"):
        model_from_text(urdf_text(params), sidecar, params.gravity, source="icaro.yaml")


def test_massless_leaves_defeat_constraint_dynamics_hence_the_share(params):
    """Why the loader shares the platform's inertia: without it pin.constraintDynamics gives NaN."""
    model, cms = _unshared(params)
    data = model.createData()
    cds = pin.StdVec_RigidConstraintData()
    for cm in cms:
        cds.append(cm.createData())
    pin.initConstraintDynamics(model, data, cms, cds)
    st = pm.joint_state(params, params.workspace_center + params.c, np.zeros(3))
    ddq = pin.constraintDynamics(model, data, st.q, st.v, np.zeros(15), cms, cds, pin.ProximalSettings(1e-13, 0.0, 10))
    assert not np.all(np.isfinite(ddq))


def test_the_share_changes_no_actuator_force(params):
    """rnea on the URDF's own tree (platform whole on leg 1) gives the same tau_a as the shared tree."""
    model, _ = _unshared(params)
    data = model.createData()
    robot = pm.build_model(params)
    qa, qd, qdd = random_states(params, 100, seed=6)
    st = pm.joint_state(params, qa, qd, qdd)
    rdata, _ = robot.create_data()
    tau = np.empty((100, 3))
    for k in range(100):
        Jc = np.vstack([pin.computeFrameJacobian(robot.model, rdata, st.q[k], fb, pin.ReferenceFrame.LOCAL)
                        - pin.computeFrameJacobian(robot.model, rdata, st.q[k], fa, pin.ReferenceFrame.LOCAL)
                        for fa, fb in robot.closure_frames])
        system = np.zeros((15, 15))
        system[robot.actuated, np.arange(3)] = 1.0
        system[:, 3:] = Jc.T
        tau[k] = np.linalg.solve(system, pin.rnea(model, data, st.q[k], st.v[k], st.a[k]))[:3]
    np.testing.assert_allclose(tau, pm.inverse_dynamics(params, qa, qd, qdd), rtol=0, atol=1e-10)
