"""The Pinocchio engine: closure, dynamics, errors, the inertia shared across the welds, the cache.
(Its agreement with the paper's model is in test_agreement.py; its independence in
test_multibody_independence.py.)"""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest

import icaro.icaro_robot.pinocchio as pm
from icaro.errors import ClosureError, InputError, ReachError
from icaro.icaro_robot.urdf_writer import urdf_text, yaml_text
from tests.helpers import random_states as _random_states, small_harmonic as harmonic
from icaro.multibody import closed_chain
from icaro.icaro_robot import closure as icaro_robot


def random_states(params, n, seed):
    """Random (qa, qda, qdda) with qa over the workspace cube, |qda| <= 0.6 m/s, |qdda| <= 4 m/s^2."""
    return _random_states(params, n, seed, accel=4.0)



# --- closure ---------------------------------------------------------------------------------------

def test_closure_residual_and_kinematics(params):
    qa, qd, qdd = random_states(params, 200, seed=1)
    st = pm.joint_state(params, qa, qd, qdd)
    assert np.all(st.residual < 1e-12)
    robot = pm.build_model(params)
    model = robot.model
    data = model.createData()
    fid = model.getFrameId("platform")
    for k in range(len(qa)):
        pin.forwardKinematics(model, data, st.q[k], st.v[k], st.a[k])
        M = pin.updateFramePlacement(model, data, fid)
        # Pinocchio's kinematics: the platform only translates, p = qa - c(1,1,1) (docs/model.md 2).
        np.testing.assert_allclose(M.rotation, np.eye(3), atol=1e-12)
        np.testing.assert_allclose(M.translation, qa[k] - params.c, atol=1e-12)
        v = pin.getFrameVelocity(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        np.testing.assert_allclose(v.angular, 0.0, atol=1e-12)
        np.testing.assert_allclose(v.linear, qd[k], atol=1e-12)
        acc = pin.getFrameClassicalAcceleration(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        np.testing.assert_allclose(acc.angular, 0.0, atol=1e-10)
        np.testing.assert_allclose(acc.linear, qdd[k], atol=1e-10)
    # The translational mode of the U-joints: q4 = -q2, q5 = 0 on every leg.
    q = st.q.reshape(-1, 3, 5)
    np.testing.assert_allclose(q[..., 3], -q[..., 1], atol=1e-12)
    np.testing.assert_allclose(q[..., 4], 0.0, atol=1e-12)


def test_newton_converges_from_a_poor_start(params):
    """The geometric start is only a start: Newton (the shared closure) on Pinocchio's residual finds
    the same root from a poor one."""
    tree, s = icaro_robot.tree_and_structure(params, "pinocchio")
    qa = params.workspace_center + params.c + np.array([0.2, -0.1, 0.25])
    exact = pm.joint_state(params, qa)
    rng = np.random.default_rng(3)
    poor = exact.q.copy()
    poor[s.dependent] += rng.uniform(-0.15, 0.15, s.dependent.shape)  # q_a stays given
    q, _, err = closed_chain.close(tree, s, poor, qa)
    assert err < 1e-12
    np.testing.assert_allclose(q[s.dependent], exact.q[s.dependent], atol=1e-11)


def test_closure_along_a_trajectory(params):
    t = np.linspace(0.0, 1.0, 201)
    qa, qd, qdd = harmonic(params, t)
    st = pm.joint_state(params, qa, qd, qdd)
    assert np.all(st.residual < 1e-12)
    assert pm.passive_joint_positions(params, qa).shape == (201, 12)
    assert pm.passive_joint_positions(params, qa[0]).shape == (12,)


def test_the_geometric_guess_needs_no_newton_step(params, monkeypatch):
    """Why every sample starts from the geometric guess: it is this robot's closed form, so Newton's
    first residual is already under the tolerance (one closure evaluation per sample, no step)."""
    tree, _ = icaro_robot.tree_and_structure(params, "pinocchio")
    calls = []
    evaluate = tree.closure

    def counted(q):
        calls.append(1)
        return evaluate(q)

    monkeypatch.setattr(tree, "closure", counted)
    qa, qd, qdd = random_states(params, 100, seed=8)
    st = pm.joint_state(params, qa, qd, qdd)
    assert len(calls) == 100 and np.all(st.residual < closed_chain.ASSEMBLY_TOLERANCE)


def test_velocity_and_acceleration_satisfy_the_constraint(params):
    qa, qd, qdd = random_states(params, 50, seed=2)
    robot = pm.build_model(params)
    data, _ = robot.create_data()
    st = pm.joint_state(params, qa, qd, qdd)
    for k in range(len(qa)):
        q, v, a = st.q[k], st.v[k], st.a[k]
        Jc = np.vstack([pin.computeFrameJacobian(robot.model, data, q, fb, pin.ReferenceFrame.LOCAL)
                        - pin.computeFrameJacobian(robot.model, data, q, fa, pin.ReferenceFrame.LOCAL)
                        for fa, fb in robot.closure_frames])
        np.testing.assert_allclose(Jc @ v, 0.0, atol=1e-12)
        # Second-order check of the drift, independent of it: the weld's relative velocity stays zero,
        # so d/dt (J_c v) = J_c a + gamma = 0; compare J_c(q + h v) v(t + h) by central differences.
        h = 1e-6
        vals = []
        for sign in (+1, -1):
            qh = q + sign * h * v + 0.5 * h * h * a
            vh = v + sign * h * a
            pin.computeJointJacobians(robot.model, data, qh)
            pin.updateFramePlacements(robot.model, data)
            Jh = np.vstack([pin.getFrameJacobian(robot.model, data, fb, pin.ReferenceFrame.LOCAL)
                            - pin.getFrameJacobian(robot.model, data, fa, pin.ReferenceFrame.LOCAL)
                            for fa, fb in robot.closure_frames])
            vals.append(Jh @ vh)
        np.testing.assert_allclose((vals[0] - vals[1]) / (2 * h), 0.0, atol=1e-6)


# --- dynamics --------------------------------------------------------------------------------------

def test_shapes(params):
    q = params.workspace_center + params.c
    z = np.zeros(3)
    assert pm.inverse_dynamics(params, q, z, z).shape == (3,)
    assert pm.inverse_dynamics(params, [q, q], [z, z], [z, z]).shape == (2, 3)
    assert pm.forward_dynamics(params, q, z, z).shape == (3,)
    assert pm.forward_dynamics(params, [q], [z], [z]).shape == (1, 3)


def test_energy_balance_of_inverse_dynamics(params):
    """Power of the motors = d/dt (kinetic + potential energy), energies from Pinocchio."""
    t = np.linspace(0.2, 1.2, 101)
    qa, qd, qdd = harmonic(params, t)
    tau = pm.inverse_dynamics(params, qa, qd, qdd)
    power = np.sum(tau * qd, axis=1)
    h = 1e-5
    robot = pm.build_model(params)
    model, data = robot.model, robot.model.createData()

    def energy(tt):
        q, v = pm.joint_state(params, *harmonic(params, tt)[:2])[:2]
        out = []
        for k in range(len(tt)):
            out.append(pin.computeKineticEnergy(model, data, q[k], v[k])
                       + pin.computePotentialEnergy(model, data, q[k]))
        return np.array(out)

    dE = (energy(t + h) - energy(t - h)) / (2 * h)
    assert np.max(np.abs(power - dE)) < 1e-6 * np.max(np.abs(power))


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


def test_forward_dynamics_matches_own_inverse_dynamics(params):
    qa, qd, qdd = random_states(params, 200, seed=4)
    tau = pm.inverse_dynamics(params, qa, qd, qdd)
    np.testing.assert_allclose(pm.forward_dynamics(params, qa, qd, tau), qdd, atol=1e-8)


# --- errors ----------------------------------------------------------------------------------------

def test_bad_shapes_and_values(params):
    q = params.workspace_center + params.c
    z = np.zeros(3)
    with pytest.raises(InputError, match="'qa'"):
        pm.inverse_dynamics(params, np.zeros(4), z, z)
    with pytest.raises(InputError, match="'qda'"):
        pm.inverse_dynamics(params, q, np.zeros((2, 2)), z)
    with pytest.raises(InputError, match="same shape"):
        pm.inverse_dynamics(params, [q, q], [z, z], [z])
    with pytest.raises(InputError, match="sample 1"):
        pm.inverse_dynamics(params, [q, q], [z, [0.0, np.nan, 0.0]], [z, z])
    with pytest.raises(InputError, match="'tau'"):
        pm.forward_dynamics(params, q, z, [np.inf, 0.0, 0.0])
    with pytest.raises(InputError):
        pm.inverse_dynamics(params, "abc", z, z)
    with pytest.raises(InputError):
        pm.simulate(params, [q, q], z, lambda t, a, b: z, 1e-3, 0.01)
    with pytest.raises(InputError, match="step 0"):
        pm.simulate(params, q, z, lambda t, a, b: np.zeros(2), 1e-3, 0.01)


def test_outside_the_workspace_names_the_sample(params):
    qa, qd, qdd = random_states(params, 5, seed=5)
    qa[3, 1] = params.workspace_bounds[1][1] + params.c + 0.01
    with pytest.raises(ReachError, match=r"^sample 3: slider 2 .* outside the workspace cube"):
        pm.inverse_dynamics(params, qa, qd, qdd)
    with pytest.raises(ReachError, match="sample 3"):
        pm.forward_dynamics(params, qa, qd, qdd)


def test_outside_the_stroke_names_the_sample(params):
    narrow = dataclasses.replace(params, q3_range=(0.3, 1.1))
    lo = narrow.workspace_bounds[0] + narrow.c
    qa = np.array([narrow.workspace_center + narrow.c, lo])  # the low corner brings D_i near each axis
    with pytest.raises(ReachError, match=r"^sample 1: leg \d needs q3 = .* outside its stroke"):
        pm.inverse_dynamics(narrow, qa, np.zeros((2, 3)), np.zeros((2, 3)))


def test_near_a_singularity(params):
    """D_1 on leg 1's axis (q_{3,1} = 0): the closure refuses the state."""
    e = params.e / np.sqrt(2.0)
    p = np.array([0.5, e, e])  # D_1 = p + e_1 = (0.5, 0, 0)
    wide = dataclasses.replace(params, workspace_center=p, q3_range=(1e-12, 2.0))
    with pytest.raises((ReachError, ClosureError), match="sample 0"):
        pm.inverse_dynamics(wide, p + wide.c, np.zeros(3), np.zeros(3))


def test_newton_failure_is_never_silent(params, monkeypatch):
    robot = pm.build_model(params)
    tree, s = icaro_robot.tree_and_structure(params, "pinocchio")
    poor = icaro_robot.geometric_guess

    def bad_guess(params_, qa):
        q = poor(params_, qa)
        q[:, s.dependent] += 0.2
        return q

    monkeypatch.setattr(icaro_robot, "geometric_guess", bad_guess)
    monkeypatch.setattr(closed_chain.assembly, "MAX_NEWTON", 2)
    q = params.workspace_center + params.c
    with pytest.raises(ClosureError, match=r"^sample 0: Newton did not close the loops"):
        pm.inverse_dynamics(params, q, np.zeros(3), np.zeros(3))
    assert robot is pm.build_model(params)  # cached per Params object
    assert (tree, s) == icaro_robot.tree_and_structure(params, "pinocchio")


# --- the inertia shared across the welds (loader) --------------------------------------------------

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
