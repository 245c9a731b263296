"""What is Pinocchio's own in its tree of any closed-chain robot (icaro.multibody.pinocchio.tree):
its joint-index maps, world-aligned orientation rows, the regressor, its parser's refusals, and
Pinocchio's own closed-loop forward path (icaro.multibody.pinocchio.native), on I.Ca.Ro. and on a
planar four-bar closed by a point contact (3d) written below. What every engine's tree must give
(rows, drift, dynamics against finite differences and closed forms) is tests/test_conformance.py.
"""

from __future__ import annotations

import copy


import numpy as np
import pinocchio as pin
import pytest

import icaro.icaro_robot.pinocchio as pm
from icaro.errors import ClosureError, DescriptionError, InputError
from icaro.multibody.description import describe, load_description
from icaro.multibody.pinocchio import tree as mm, native as pn
from icaro.multibody.tree import EngineFacts, NativeRun, TreeModel
from tests.fourbar import FOURBAR_SIDECAR, ORDER, fourbar_assembled, fourbar_urdf
from tests.helpers import random_states


@pytest.fixture(scope="module")
def fourbar() -> mm.PinocchioTree:
    return mm.load_tree(describe(fourbar_urdf(), FOURBAR_SIDECAR))


@pytest.fixture(scope="module")
def icaro_tree(params) -> mm.PinocchioTree:
    """I.Ca.Ro. from its URDF and sidecar, with the parameter set's gravity (the robot's frame is tilted:
    gravity is not along -z there)."""
    return mm.load_tree(load_description("urdf/icaro.urdf", gravity=params.gravity))


@pytest.fixture(scope="module")
def icaro_states(params):
    """Assembled I.Ca.Ro. states from the existing engine (URDF order; test data only)."""
    qa, qd, qdd = random_states(params, 4, seed=7, accel=4.0)
    return pm.joint_state(params, qa, qd, qdd)


def _fourbar_state(tree, theta=0.7, speed=2.0):
    q = fourbar_assembled(theta)
    _, J = tree.closure(q)
    v = speed * np.linalg.svd(J)[2][-1]  # J_c v = 0
    return q, v


# --- the protocol ----------------------------------------------------------------------------------

def test_tree_is_a_tree_model_on_a_cached_compiled_model(fourbar):
    methods = [n for n in vars(TreeModel) if not n.startswith("_") and callable(getattr(TreeModel, n))]
    assert len(methods) == 8 and all(callable(getattr(fourbar, n)) for n in methods)
    assert fourbar.engine == "pinocchio" and fourbar.description.name == "fourbar"
    again = mm.load_tree(fourbar.description)  # a new evaluator on the one compiled model
    assert again is not fourbar and again.data is not fourbar.data
    assert again.compiled is fourbar.compiled is mm.load_model(fourbar.description)
    assert isinstance(mm.FACTS, EngineFacts) and mm.FACTS.display == "Pinocchio"
    assert fourbar.model.nv == 3 and fourbar.rows == 3


# --- the joint order -------------------------------------------------------------------------------

def test_joint_order_mapping_matches_a_depth_first_twin(fourbar):
    """The same robot written depth-first: the index maps are each other's inverse, and the regressor's
    columns follow the joints by name (the primitives themselves: tests/test_conformance.py)."""
    twin = mm.load_tree(describe(fourbar_urdf(("crank_joint", "coupler_joint", "rocker_joint")), FOURBAR_SIDECAR))
    assert set(fourbar.index) == {0, 1, 2} and not np.array_equal(fourbar.index, fourbar.inverse_index)
    assert np.array_equal(twin.index, np.arange(3)) and not np.array_equal(fourbar.index, np.arange(3))
    perm = [fourbar.description.joint_names.index(n) for n in twin.description.joint_names]  # twin k <- ours
    rng = np.random.default_rng(3)
    q, v, a = rng.normal(size=(3, 3))
    qt, vt, at = q[perm], v[perm], a[perm]
    np.testing.assert_array_equal(fourbar.inverse_dynamics(q, v, a)[perm], twin.inverse_dynamics(qt, vt, at))
    Y, Yt = mm.joint_torque_regressor(fourbar, q, v, a), mm.joint_torque_regressor(twin, qt, vt, at)
    cols = np.concatenate([np.arange(10 * k, 10 * k + 10) for k in perm])
    np.testing.assert_array_equal(Y[np.ix_(perm, cols)], Yt)
    assert [mm.regressor_bodies(fourbar)[k] for k in perm] == list(mm.regressor_bodies(twin))


# --- Pinocchio's own: world-aligned rows, the regressor, its parser -------------------------------
# (what every engine's tree must give is tests/test_conformance.py)

def test_orientation_rows_are_world_aligned(icaro_tree, icaro_states):
    """The orientation rows are R_a log3(R_a^T R_b), a rotation vector in world axes: R_b = exp(w) R_a."""
    q = icaro_states.q[2] + 0.03
    r, _ = icaro_tree.closure(q)
    model, data = icaro_tree.model, icaro_tree.model.createData()
    pin.framesForwardKinematics(model, data, icaro_tree.to_pinocchio(q))
    for k, (fa, fb, n) in enumerate(icaro_tree.closure_frames):
        Ra, Rb = data.oMf[fa].rotation, data.oMf[fb].rotation
        w = r[6 * k + 3:6 * k + 6]
        np.testing.assert_allclose(pin.exp3(w) @ Ra, Rb, atol=1e-14)  # R_b = exp([w]) R_a: w is in world axes


def test_regressor_reproduces_rnea(fourbar, icaro_tree, icaro_states):
    for tree, q in ((fourbar, np.array([0.3, -0.5, 1.7])), (icaro_tree, icaro_states.q[0])):
        nv = tree.description.nv
        v, a = np.random.default_rng(4).normal(size=(2, nv))
        Y = mm.joint_torque_regressor(tree, q, v, a)
        assert Y.shape == (nv, 10 * nv)
        tau = tree.inverse_dynamics(q, v, a)
        np.testing.assert_allclose(Y @ tree.dynamic_parameters(), tau, atol=1e-12 * np.max(np.abs(tau)))
    assert mm.regressor_bodies(fourbar) == ("rocker", "crank", "coupler")
    assert mm.body_links(fourbar) == (("rocker", "rocker_tip"), ("crank",), ("coupler", "coupler_tip"))
    for tree in (fourbar, icaro_tree):  # the links named are those Pinocchio merged: their masses add up
        masses = tree.dynamic_parameters()[::10]
        want = [sum(tree.description.link_masses[ln] for ln in links) for links in mm.body_links(tree)]
        np.testing.assert_allclose(masses, want, rtol=1e-14)
    links = dict(zip(mm.regressor_bodies(icaro_tree), mm.body_links(icaro_tree)))
    assert links["leg1_D"] == ("leg1_D", "platform", "platform_D2", "platform_D3") and links["leg2_D"] == ("leg2_D",)
    assert len(mm.REGRESSOR_PARAMETERS) == 10


def test_native_inverse_dynamics_is_the_tree_s_and_not_the_motor_forces(params, icaro_tree, icaro_states):
    """The finding: pin.rnea on the tree is not I.Ca.Ro.'s motor forces (the loops' forces are left out)."""
    s, motors = icaro_states, icaro_tree.description.motor_indices
    tau_closed = pm.inverse_dynamics(params, s.q[:, motors], s.v[:, motors], s.a[:, motors])
    for k in range(len(s.q)):
        native = pn.native_inverse_dynamics(icaro_tree, s.q[k], s.v[k], s.a[k])
        np.testing.assert_array_equal(native, icaro_tree.inverse_dynamics(s.q[k], s.v[k], s.a[k]))
        assert np.max(np.abs(native[motors] - tau_closed[k])) > 0.05 * np.max(np.abs(tau_closed[k]))


def test_pinocchio_parse_failure_is_a_description_error():
    """describe() now refuses a bad <origin> itself (naming the key); a tree text Pinocchio refuses
    all the same is still a DescriptionError."""
    bad = fourbar_urdf().replace('xyz="0.1 0 0"', 'xyz="0.1 zero 0"')
    with pytest.raises(DescriptionError, match=r"<origin xyz>: expected 3 numbers"):
        describe(bad, FOURBAR_SIDECAR)
    good = describe(fourbar_urdf(), FOURBAR_SIDECAR)
    assert 'xyz="0.1 0.0 0.0"' in good.tree_urdf
    broken = copy.copy(good)  # a tree text the writer would never make, forced in: the engine's own refusal
    object.__setattr__(broken, "tree_urdf", good.tree_urdf.replace('xyz="0.1 0.0 0.0"', 'xyz="0.1 zero 0"'))
    with pytest.raises(DescriptionError, match="Pinocchio cannot build"):
        mm.load_tree(broken)


# --- Pinocchio's closed-loop forward path ----------------------------------------------------------

def _kkt_acceleration(tree, q, v, tau):
    """v̇ of M v̇ + b = τ + J_cᵀλ, J_c v̇ + γ = 0 by a least-squares KKT solve (redundant rows allowed)."""
    M, b, (_, J), g = tree.mass_matrix(q), tree.bias(q, v), tree.closure(q), tree.drift(q, v)
    m, n = J.shape
    K = np.block([[M, J.T], [J, np.zeros((m, m))]])
    return np.linalg.lstsq(K, np.concatenate([tau - b, -g]), rcond=None)[0][:n]


def test_native_acceleration_is_the_exact_constrained_one(fourbar, icaro_tree, icaro_states):
    """pin.constraintDynamics against a plain KKT solve of this tree: on the four-bar (a redundant row,
    μ > 0 needed) and on I.Ca.Ro. (whose massless leaves need the welded inertia shared: the KKT solve
    uses the URDF's own inertia, so this checks that the sharing changes no motion)."""
    rng = np.random.default_rng(8)
    cases = [(fourbar,) + _fourbar_state(fourbar)] + [(icaro_tree, q, v) for q, v in zip(icaro_states.q, icaro_states.v)]
    for tree, q, v in cases:
        tau = rng.normal(size=len(q)) * 10
        ref = _kkt_acceleration(tree, q, v, tau)
        np.testing.assert_allclose(pn.native_acceleration(tree, q, v, tau), ref, atol=1e-11 * np.max(np.abs(ref)))
    assert pn._forward_model(icaro_tree.compiled)[2] and not pn._forward_model(fourbar.compiled)[2]


def test_redundant_rows_need_mu(fourbar, monkeypatch):
    """Why PROXIMAL_MU > 0: with μ = 0 the four-bar's KKT matrix is singular (a redundant row) and
    Pinocchio's answer is NaN or, its pivot being round-off, finite and wrong (seen here: 20 times
    too large); with μ > 0 it is exact (test above)."""
    q, v = _fourbar_state(fourbar)
    ref = _kkt_acceleration(fourbar, q, v, np.zeros(3))
    from icaro.multibody.pinocchio import constraints as loader

    monkeypatch.setattr(loader, "PROXIMAL_MU", 0.0)  # the name proximal_settings reads
    try:
        a = pn.native_acceleration(fourbar, q, v, np.zeros(3))
    except ClosureError:
        return
    assert np.max(np.abs(a - ref)) > 0.01 * np.max(np.abs(ref))


def test_massless_leaves_without_sharing_give_nan(params, icaro_states, monkeypatch):
    """Why the welded inertia is shared on I.Ca.Ro.: without it pin.constraintDynamics returns NaN."""
    tree = mm.load_tree(load_description("urdf/icaro.urdf", gravity=params.gravity))  # a new description: a new cache entry
    monkeypatch.setattr(pn, "_subtree_is_inert", lambda model, j: False)
    with pytest.raises(ClosureError, match="non-finite"):
        pn.native_acceleration(tree, icaro_states.q[0], icaro_states.v[0], np.zeros(15))


def test_a_massless_subtree_no_weld_can_help_is_refused():
    tree = mm.load_tree(describe(fourbar_urdf(masses={"crank": 0.5, "coupler": 0.8}), FOURBAR_SIDECAR))
    with pytest.raises(ClosureError, match="'rocker_joint' moves no inertia"):
        pn.native_acceleration(tree, fourbar_assembled(0.7), np.zeros(3), np.zeros(3))


def test_native_forward_holds_icaro_closed_and_matches_the_existing_engine(params, icaro_tree, icaro_states):
    """Motor forces held constant for 0.2 s at 1 ms: the loops stay closed (Baumgarte), and the run
    agrees with the existing I.Ca.Ro. engine's simulate (the same Pinocchio solver and inertia
    sharing, μ = 0 there: the difference is the proximal iterations' round-off)."""
    q0 = icaro_states.q[0]
    motors = icaro_tree.description.motor_indices
    force = np.array([20.0, -10.0, 60.0])
    tau = np.zeros(15)
    tau[motors] = force
    v0 = np.zeros(15)
    run = pn.native_forward(icaro_tree, q0, v0, lambda t: tau, 1e-3, 0.2)
    assert isinstance(run, NativeRun) and run.q.shape == (201, 15) and run.t[-1] == pytest.approx(0.2)
    residual = max(np.max(np.abs(icaro_tree.closure(q)[0])) for q in run.q)
    assert residual < 1e-9
    assert np.max(np.abs(run.q[-1, motors] - q0[motors])) > 1e-3  # it moved
    ref = pm.simulate(params, q0[motors], v0[motors], lambda t, qa, qda: force, 1e-3, 0.2)
    np.testing.assert_allclose(run.q, ref.q, atol=1e-10)
    np.testing.assert_allclose(run.v, ref.v, atol=1e-9)


def test_native_forward_holds_the_fourbar_closed_and_keeps_energy(fourbar):
    """No force, gravity only, 0.5 s at 1 ms: the contact holds and T + U stays constant (RK4's error)."""
    q0, v0 = _fourbar_state(fourbar, speed=3.0)
    run = pn.native_forward(fourbar, q0, v0, lambda t: np.zeros(3), 1e-3, 0.5)
    assert run.q.shape == (501, 3)
    assert max(np.max(np.abs(fourbar.closure(q)[0])) for q in run.q) < 1e-9
    energy = [0.5 * v @ fourbar.mass_matrix(q) @ v + fourbar.potential_energy(q) for q, v in zip(run.q, run.v)]
    kinetic = 0.5 * v0 @ fourbar.mass_matrix(q0) @ v0
    assert np.ptp(energy) < 1e-6 * kinetic
    assert np.ptp(run.q[:, ORDER.index("crank_joint")]) > 0.5  # the crank turned


def test_native_forward_refuses_a_wrong_force(fourbar):
    q0, v0 = _fourbar_state(fourbar)
    with pytest.raises(InputError, match=r"step 0 \(t = 0 s\): expected 3 finite generalised forces, got 2"):
        pn.native_forward(fourbar, q0, v0, lambda t: np.zeros(2), 1e-3, 0.01)
    with pytest.raises(InputError, match=r"step 1 \(t = 0.002 s\).* not all finite"):
        pn.native_forward(fourbar, q0, v0, lambda t: np.array([0.0, np.nan if t > 1.5e-3 else 0.0, 0.0]), 1e-3, 0.01)


# --- with the shared closed-chain algebra ----------------------------------------------------------

def test_closed_chain_inverse_dynamics_on_icaro_matches_the_existing_engine(params):
    """closed_chain with this tree (I.Ca.Ro.'s description from the parameter set) against the
    I.Ca.Ro.-specific Pinocchio engine (its own Newton, J_c LOCAL, inertia shared across the welds):
    the same physics by two routes, to 1e-9 relative; and forward dynamics gives q̈_a back."""
    from icaro.multibody import closed_chain as cc
    from icaro.icaro_robot import closure as icaro_robot

    qa, qd, qdd = random_states(params, 30, seed=5, accel=4.0)
    tau = icaro_robot.inverse_dynamics("pinocchio", params, qa, qd, qdd)
    ref = pm.inverse_dynamics(params, qa, qd, qdd)
    assert np.max(np.abs(tau - ref)) < 1e-9 * np.max(np.abs(ref))
    tree, s = icaro_robot.tree_and_structure(params, "pinocchio")
    assert isinstance(tree, mm.PinocchioTree)
    motion = icaro_robot.closed_motion("pinocchio", params, qa, qd, qdd)
    back = cc.forward_dynamics(tree, s, motion.q, motion.v, tau, jacobian=motion.jacobian)
    np.testing.assert_allclose(back, qdd, atol=1e-9 * np.max(np.abs(qdd)))


def test_fourbar_as_a_mechanism_and_its_forward_dynamics_two_ways():
    """load the four-bar as a mechanism (assembled by closed_chain on this tree: 3 rows of rank 2,
    mobility 1), then q̈ of the crank under a torque by the shared reduced dynamics and by
    pin.constraintDynamics agree."""
    from icaro.multibody import closed_chain as cc
    from icaro.multibody.mechanism import build_mechanism

    mech = build_mechanism(describe(fourbar_urdf(), FOURBAR_SIDECAR), home=fourbar_assembled(0.9))
    s = mech.structure
    assert (s.rows, s.rank, len(s.redundant_rows), s.mobility) == (3, 2, 1, 1)
    assert mech.coordinate_names == ("crank_joint",)
    tree = mm.load_tree(mech.description)
    _, J = tree.closure(mech.home)
    v = cc.complete_velocity(J, s, np.array([2.5]))
    qdd_c = cc.forward_dynamics(tree, s, mech.home, v, np.array([0.3]))
    tau = np.zeros(3)
    tau[s.coordinates] = 0.3
    native = pn.native_acceleration(tree, mech.home, v, tau)
    np.testing.assert_allclose(native[s.coordinates], qdd_c, rtol=1e-10)


def test_a_tree_robot_has_no_rows_and_plain_forward_dynamics():
    """No sidecar: no constraint rows, and Pinocchio's forward path is M⁻¹(τ − b)."""
    tree = mm.load_tree(describe(fourbar_urdf()))
    q, v, tau = np.array([0.1, 0.2, 0.3]), np.ones(3), np.array([0.2, -0.1, 0.05])
    r, J = tree.closure(q)
    assert r.shape == (0,) and J.shape == (0, 3) and tree.drift(q, v).shape == (0,)
    ref = np.linalg.solve(tree.mass_matrix(q), tau - tree.bias(q, v))
    np.testing.assert_allclose(pn.native_acceleration(tree, q, v, tau), ref, rtol=1e-11, atol=1e-12)
    assert pn.native_forward(tree, q, v, lambda t: tau, 1e-3, 0.01).q.shape == (11, 3)


# --- the test robots of robots/ --------------------------------------------------------------------

ROBOT_NAMES = ("five_bar_3d", "five_bar_6d", "four_bar", "delta", "leg")


@pytest.fixture(scope="module", params=ROBOT_NAMES)
def robot(request):
    from pathlib import Path

    from icaro.multibody.mechanism import load_mechanism

    m = load_mechanism(Path(__file__).resolve().parents[1] / "robots" / f"{request.param}.urdf")
    return m, mm.load_tree(m.description)


def test_every_test_robot_native_acceleration_is_the_kkt_one(robot):
    """pin.constraintDynamics against a plain KKT solve at home, within 100 eps cond(K) (both solves are
    backward stable; cond(K) on its rank is 1e2 on the five-bar, 8e7 on the Delta robot, whose 2 g
    rods hang beside 0.35 kg arms)."""
    from icaro.multibody import closed_chain as cc

    m, tree = robot
    q = m.home
    _, J = tree.closure(q)
    rng = np.random.default_rng(2)
    v = cc.complete_velocity(J, m.structure, rng.normal(size=m.mobility))
    M = tree.mass_matrix(q)
    K = np.block([[M, J.T], [J, np.zeros((J.shape[0], J.shape[0]))]])
    sv = np.linalg.svd(K, compute_uv=False)
    cond = sv[0] / sv[m.nv + m.structure.rank - 1]
    for _ in range(3):
        tau = rng.normal(size=m.nv)
        ref = _kkt_acceleration(tree, q, v, tau)
        err = np.max(np.abs(pn.native_acceleration(tree, q, v, tau) - ref)) / np.max(np.abs(ref))
        assert err < 100 * np.finfo(float).eps * cond


def test_closed_chain_regressor_gives_the_motor_forces(params):
    """Nᵀ Y π = τ_c: the tree's regressor through the closure's null basis gives I.Ca.Ro.'s motor
    forces (what identification builds on)."""
    from icaro.multibody import closed_chain as cc
    from icaro.icaro_robot import closure as icaro_robot

    qa, qd, qdd = random_states(params, 5, seed=9, accel=4.0)
    tree, s = icaro_robot.tree_and_structure(params, "pinocchio")
    motion = icaro_robot.closed_motion("pinocchio", params, qa, qd, qdd)
    tau = icaro_robot.inverse_dynamics("pinocchio", params, qa, qd, qdd)
    pi = tree.dynamic_parameters()
    for k in range(len(qa)):
        N = cc.null_basis(motion.jacobian[k], s)
        Y = mm.joint_torque_regressor(tree, motion.q[k], motion.v[k], motion.a[k])
        np.testing.assert_allclose(N.T @ Y @ pi, tau[k], atol=1e-10 * np.max(np.abs(tau)))
