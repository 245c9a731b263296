"""The conformance suite of the engines' tree primitives: every engine's TreeModel
(:mod:`icaro.multibody.tree`), tested once and parametrised over the installed engines, against
finite differences of itself, closed forms, and the reference engine.

What each engine must give, whatever its vocabulary: the closure residual and its Jacobian J_c (the
position rows are dr/dq everywhere; the orientation rows where the loop is closed), the drift
γ = J̇_c v, the tree's τ = M a + b with M symmetric positive semi-definite, gravity as the gradient
of the potential, gravity from the description, joint vectors in the description's order (not the
engine's), the frames' positions, and fresh arrays. What is particular to one engine (its traps,
its native paths, its internals) stays in ``tests/test_<engine>_mechanism.py``.

Robots: the planar four-bar of ``tests/fourbar.py`` in a tilted plane closed by a point contact (3
rows of rank 2, no row trivially zero), whose URDF lists its joints in a cycle that is neither
depth-first nor breadth-first and whose closure frame is turned (a fixed joint with rpy); I.Ca.Ro. (welds, massless
leaves, gravity along −(1, 1, 1)); and every test robot of ``robots/`` at its assembled home.

Finite differences: central, step h = 1e-6: truncation h² |f'''| ~ 1e-12 and round-off
eps |f| / h ~ 1e-10 on quantities of order 1, so 1e-8 (absolute, on entries of order 0.1 to 1) leaves
a margin of 100 and still catches a wrong column or sign (errors of order 0.1). Two engines computing
the same exact quantity agree to round-off amplified by the robot's conditioning: 1e-9 relative.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import icaro
from icaro import multibody
from icaro.multibody.description import describe, load_description
from icaro.multibody.mechanism import load_mechanism, tree_model
from icaro.multibody.tree import EngineFacts, TreeModel
from tests.fourbar import FOURBAR_SIDECAR, L1, L3, MASSES, ORDER, TILT, fourbar_assembled, fourbar_urdf, rpy_matrix

ROOT = Path(__file__).resolve().parents[1]
H = 1e-6
FD_ATOL = 1e-8
AGREE = 1e-9

ENGINES = [pytest.param(e, marks=pytest.mark.skipif(not multibody.is_available(e), reason=f"{e} is not installed"))
           for e in multibody.ENGINES]
OTHERS = [p for p in ENGINES if p.values[0] != multibody.REFERENCE_ENGINE]


def _fd_jacobian(f, q: np.ndarray) -> np.ndarray:
    return np.stack([(f(q + H * e) - f(q - H * e)) / (2 * H) for e in np.eye(len(q))], axis=1)


def _position_rows(tree: TreeModel) -> np.ndarray:
    rows, i = [], 0
    for c in tree.description.closures:
        rows += list(range(i, i + 3))
        i += c.rows
    return np.array(rows, dtype=int)


@pytest.fixture(scope="module")
def fourbar_description():
    return describe(fourbar_urdf(), FOURBAR_SIDECAR)


@pytest.fixture(scope="module")
def icaro_description():
    params = icaro.load_params()
    return load_description(ROOT / "urdf" / "icaro.urdf", gravity=params.gravity)


@pytest.fixture(scope="module")
def icaro_states():
    """Assembled I.Ca.Ro. states (q, v, a) in the URDF's joint order, from the reference engine's
    I.Ca.Ro. path (test data only: each engine's primitives are then checked on their own)."""
    from icaro.icaro_robot import pinocchio as pm
    from tests.helpers import random_states

    params = icaro.load_params()
    qa, qd, qdd = random_states(params, 4, seed=7, accel=4.0)
    return pm.joint_state(params, qa, qd, qdd)


@pytest.fixture(scope="module", params=ENGINES)
def engine(request) -> str:
    return request.param


def _tree(description, engine: str) -> TreeModel:
    return tree_model(description, engine)


def _robot(name: str, engine: str, fourbar_description, icaro_description, icaro_states):
    """(tree, an assembled q, a random base for off-loop checks) of robot ``name`` in ``engine``."""
    if name == "fourbar":
        return _tree(fourbar_description, engine), fourbar_assembled(0.7)
    return _tree(icaro_description, engine), icaro_states.q[0]


# --- the protocol ------------------------------------------------------------------------------------

def test_the_tree_is_a_tree_model_with_the_engine_s_facts(engine, fourbar_description):
    import importlib

    tree = _tree(fourbar_description, engine)
    methods = [n for n in vars(TreeModel) if not n.startswith("_") and callable(getattr(TreeModel, n))]
    assert len(methods) == 8 and all(callable(getattr(tree, n)) for n in methods)
    assert tree.engine == engine and tree.description is fourbar_description
    facts = importlib.import_module(f"icaro.multibody.{engine}.tree").FACTS
    assert isinstance(facts, EngineFacts) and facts.display


def test_outputs_are_fresh_arrays(engine, icaro_description, icaro_states):
    """An engine reuses its working buffers: what it returned must not change with the next call."""
    tree = _tree(icaro_description, engine)
    q0, q1, v = icaro_states.q[0], icaro_states.q[1], icaro_states.v[0]
    r0, J0 = tree.closure(q0)
    out = (r0, J0, tree.residual(q0), tree.drift(q0, v), tree.inverse_dynamics(q0, v, v), tree.mass_matrix(q0),
           tree.bias(q0, v), tree.frame_positions(q0, ["platform"]))
    keep = [x.copy() for x in out]
    tree.closure(q1), tree.residual(q1), tree.drift(q1, 2 * v), tree.inverse_dynamics(q1, v, 2 * v)
    tree.mass_matrix(q1), tree.bias(q1, 2 * v), tree.frame_positions(q1, ["platform"])
    for a, b in zip(out, keep):
        np.testing.assert_array_equal(a, b)


# --- the joint order ---------------------------------------------------------------------------------

def test_joint_vectors_are_in_the_description_s_order(engine, fourbar_description):
    """The URDF lists rocker, crank, coupler; every engine numbers its dofs depth-first. Checked against
    closed forms that go through no engine: the coupler's origin is the crank's tip, and the rocker's own
    entry of M is its inertia about its pivot, m L²/3, apart from the crank's branch."""
    tree = _tree(fourbar_description, engine)
    assert fourbar_description.joint_names == ORDER
    q = np.array([-1.1, 0.4, 2.0])  # rocker, crank, coupler
    p = tree.frame_positions(q, ["coupler"])[0]
    np.testing.assert_allclose(p, rpy_matrix(*TILT) @ (L1 * np.array([math.cos(0.4), 0.0, -math.sin(0.4)])),
                               atol=1e-15)
    M = tree.mass_matrix(q)
    assert M[0, 0] == pytest.approx(MASSES["rocker"] * L3**2 / 3, rel=1e-12)
    assert M[0, 1] == M[1, 0] == M[0, 2] == 0.0 and abs(M[1, 2]) > 1e-3


def test_a_twin_written_depth_first_agrees_by_joint_name(engine, fourbar_description):
    tree = _tree(fourbar_description, engine)
    twin = _tree(describe(fourbar_urdf(("crank_joint", "coupler_joint", "rocker_joint")), FOURBAR_SIDECAR), engine)
    perm = [ORDER.index(n) for n in twin.description.joint_names]  # twin k <- ours
    q, v, a = np.random.default_rng(3).normal(size=(3, 3))
    qt, vt, at = q[perm], v[perm], a[perm]
    r, J = tree.closure(q)
    rt, Jt = twin.closure(qt)
    tau = tree.inverse_dynamics(q, v, a)
    close = dict(rtol=1e-13, atol=1e-14 * max(1.0, float(np.max(np.abs(tau)))))
    np.testing.assert_allclose(r, rt, **close)
    np.testing.assert_allclose(J[:, perm], Jt, **close)
    np.testing.assert_allclose(tree.drift(q, v), twin.drift(qt, vt), **close)
    np.testing.assert_allclose(tau[perm], twin.inverse_dynamics(qt, vt, at), **close)
    np.testing.assert_allclose(tree.mass_matrix(q)[np.ix_(perm, perm)], twin.mass_matrix(qt), **close)
    np.testing.assert_allclose(tree.bias(q, v)[perm], twin.bias(qt, vt), **close)
    assert tree.potential_energy(q) - tree.potential_energy(np.zeros(3)) == pytest.approx(
        twin.potential_energy(qt) - twin.potential_energy(np.zeros(3)), rel=1e-12, abs=1e-14)


# --- the closure rows --------------------------------------------------------------------------------

@pytest.mark.parametrize("robot", ["fourbar", "icaro"])
def test_position_rows_are_the_derivative_of_the_residual_everywhere(engine, robot, fourbar_description,
                                                                     icaro_description, icaro_states):
    tree, base = _robot(robot, engine, fourbar_description, icaro_description, icaro_states)
    q = base + 0.2 * np.random.default_rng(5).normal(size=base.shape)  # off the closed loops
    r, J = tree.closure(q)
    assert np.max(np.abs(r)) > 1e-3
    np.testing.assert_array_equal(tree.residual(q), r)
    rows = _position_rows(tree)
    fd = _fd_jacobian(lambda x: tree.closure(x)[0][rows], q)
    np.testing.assert_allclose(J[rows], fd, atol=FD_ATOL, rtol=0)


def test_position_rows_are_the_frames_position_differences(engine, fourbar_description, icaro_description,
                                                            icaro_states):
    for d, q in ((fourbar_description, np.array([0.3, -0.5, 1.7])), (icaro_description, icaro_states.q[1] + 0.05)):
        tree = _tree(d, engine)
        r, _ = tree.closure(q)
        i = 0
        for c in d.closures:
            pa, pb = tree.frame_positions(q, [c.frame_a, c.frame_b])
            np.testing.assert_allclose(r[i:i + 3], pb - pa, rtol=0, atol=1e-15)
            i += c.rows


def test_every_row_is_the_derivative_of_the_residual_where_the_loops_are_closed(engine, icaro_description,
                                                                                 icaro_states):
    """I.Ca.Ro.'s welds: all 12 rows of J_c are dr/dq where r = 0 (the orientation rows are exact
    there, first-order away), and J_c has full rank."""
    tree = _tree(icaro_description, engine)
    for q in icaro_states.q[:2]:
        r, J = tree.closure(q)
        assert np.max(np.abs(r)) < 1e-12 and np.linalg.matrix_rank(J) == 12
        np.testing.assert_allclose(J, _fd_jacobian(lambda x: tree.closure(x)[0], q), atol=FD_ATOL, rtol=0)


def test_the_four_bar_closes_with_a_redundant_row_that_is_not_zero(engine, fourbar_description):
    r, J = _tree(fourbar_description, engine).closure(fourbar_assembled(1.2))
    assert np.max(np.abs(r)) < 1e-15
    assert np.linalg.matrix_rank(J) == 2 and np.min(np.max(np.abs(J), axis=1)) > 0.05


# --- the drift -----------------------------------------------------------------------------------------

@pytest.mark.parametrize("robot", ["fourbar", "icaro"])
def test_drift_is_the_derivative_of_jc_along_v(engine, robot, fourbar_description, icaro_description,
                                               icaro_states):
    """γ = J̇_c v exactly, on and off the closed loops: (J_c(q + h v) − J_c(q − h v)) v / 2h."""
    tree, base = _robot(robot, engine, fourbar_description, icaro_description, icaro_states)
    rng = np.random.default_rng(11)
    for q in (base, base + 0.1 * rng.normal(size=base.shape)):
        v = rng.normal(size=base.shape)
        fd = (tree.closure(q + H * v)[1] - tree.closure(q - H * v)[1]) @ v / (2 * H)
        np.testing.assert_allclose(tree.drift(q, v), fd, atol=FD_ATOL, rtol=0)


def test_drift_closes_the_acceleration(engine, icaro_description, icaro_states):
    """On the closed loops J_c v = 0 and J_c a + γ = 0 for a closed motion's (v, a)."""
    tree = _tree(icaro_description, engine)
    for q, v, a in zip(icaro_states.q, icaro_states.v, icaro_states.a):
        _, J = tree.closure(q)
        np.testing.assert_allclose(J @ v, 0.0, atol=1e-12)
        np.testing.assert_allclose(J @ a + tree.drift(q, v), 0.0, atol=1e-10)


# --- the tree's dynamics -------------------------------------------------------------------------------

@pytest.mark.parametrize("robot", ["fourbar", "icaro"])
def test_inverse_dynamics_is_m_a_plus_b_and_gravity_the_gradient_of_the_potential(
        engine, robot, fourbar_description, icaro_description, icaro_states):
    """τ = M a + b; M symmetric positive semi-definite (I.Ca.Ro.'s massless leaves make it singular);
    b(q, 0) = ∂U/∂q (central differences: U ~ 10 J, round-off eps U / h ~ 1e-9)."""
    tree, base = _robot(robot, engine, fourbar_description, icaro_description, icaro_states)
    rng = np.random.default_rng(2)
    nv = tree.description.nv
    q = base + 0.1 * rng.normal(size=nv)
    v, a = rng.normal(size=(2, nv))
    M, b = tree.mass_matrix(q), tree.bias(q, v)
    np.testing.assert_allclose(M, M.T, rtol=0, atol=1e-15 * np.max(np.abs(M)))
    assert np.min(np.linalg.eigvalsh(M)) > -1e-12 * np.max(np.abs(M))
    tau = tree.inverse_dynamics(q, v, a)
    np.testing.assert_allclose(tau, M @ a + b, rtol=0, atol=1e-12 * np.max(np.abs(tau)))
    g = tree.bias(q, np.zeros(nv))
    fd = np.array([(tree.potential_energy(q + H * e) - tree.potential_energy(q - H * e)) / (2 * H)
                   for e in np.eye(nv)])
    np.testing.assert_allclose(g, fd, atol=1e-7 * max(1.0, float(np.max(np.abs(g)))))
    assert np.max(np.abs(g)) > 0.1


def test_gravity_is_the_description_s(engine):
    q = np.array([-1.1, 0.4, 2.0])
    trees = {k: _tree(describe(fourbar_urdf(), FOURBAR_SIDECAR, gravity=(0.0, 0.0, -k * 9.81)), engine)
             for k in (0, 1, 2)}
    g = trees[1].bias(q, np.zeros(3))
    np.testing.assert_allclose(trees[2].bias(q, np.zeros(3)), 2 * g, rtol=1e-13, atol=1e-15)
    assert np.max(np.abs(trees[0].bias(q, np.zeros(3)))) == 0.0
    assert trees[0].potential_energy(q) == trees[0].potential_energy(np.zeros(3))


# --- every test robot of robots/, and every engine against the reference -------------------------------

ROBOT_NAMES = ("five_bar_3d", "five_bar_6d", "four_bar", "delta", "leg")


@pytest.fixture(scope="module", params=ROBOT_NAMES)
def mechanism(request):
    return load_mechanism(ROOT / "robots" / f"{request.param}.urdf")


def test_every_test_robot_s_rows_and_drift_against_finite_differences(engine, mechanism):
    """At each robot's assembled home: every row of J_c (3d and 6d closures, redundant rows, names with
    '/' and '.', joints out of depth-first order, gram masses beside kilograms) is dr/dq, γ is J̇_c v."""
    tree = _tree(mechanism.description, engine)
    q = mechanism.home
    r, J = tree.closure(q)
    assert np.max(np.abs(r)) < 1e-12
    np.testing.assert_allclose(J, _fd_jacobian(lambda x: tree.closure(x)[0], q), atol=FD_ATOL, rtol=0)
    v = np.random.default_rng(1).normal(size=mechanism.nv)
    fd = (tree.closure(q + H * v)[1] - tree.closure(q - H * v)[1]) @ v / (2 * H)
    np.testing.assert_allclose(tree.drift(q, v), fd, atol=FD_ATOL, rtol=0)


@pytest.mark.parametrize("other", OTHERS)
@pytest.mark.parametrize("spread", [0.0, 0.3])
def test_every_primitive_agrees_with_the_reference_engine(other, spread, mechanism):
    """The same tree in two engines: every primitive within :data:`AGREE` of the largest entry, at home
    (spread 0) and off the closed loops (spread 0.3 rad or m on every joint)."""
    d = mechanism.description
    ref, tree = _tree(d, multibody.REFERENCE_ENGINE), _tree(d, other)
    rng = np.random.default_rng(8)
    q = mechanism.home + spread * rng.normal(size=d.nv)
    v, a = rng.normal(size=(2, d.nv))
    pairs = [(ref.closure(q)[0], tree.closure(q)[0]), (ref.closure(q)[1], tree.closure(q)[1]),
             (ref.drift(q, v), tree.drift(q, v)), (ref.mass_matrix(q), tree.mass_matrix(q)),
             (ref.bias(q, v), tree.bias(q, v)), (ref.inverse_dynamics(q, v, a), tree.inverse_dynamics(q, v, a)),
             (ref.frame_positions(q, d.links), tree.frame_positions(q, d.links))]
    for x, y in pairs:
        np.testing.assert_allclose(y, x, rtol=0, atol=AGREE * max(1e-3, float(np.max(np.abs(x)))))
    dU = [t.potential_energy(q) - t.potential_energy(mechanism.home) for t in (ref, tree)]
    assert dU[1] == pytest.approx(dU[0], rel=AGREE, abs=1e-12)


def test_a_wrong_joint_map_or_gravity_would_be_caught(fourbar_description):
    """The checks above can fail: the reversed joint order, or gravity doubled, moves every primitive by
    far more than :data:`AGREE`."""
    tree = _tree(fourbar_description, multibody.REFERENCE_ENGINE)
    q, v = fourbar_assembled(0.7), np.array([0.3, -0.2, 0.5])
    wrong = _tree(describe(fourbar_urdf(), FOURBAR_SIDECAR, gravity=(0.0, 0.0, -2 * 9.81)),
                  multibody.REFERENCE_ENGINE)
    assert np.max(np.abs(wrong.bias(q, v) - tree.bias(q, v))) > 0.1
    assert np.max(np.abs(tree.closure(q[::-1])[0] - tree.closure(q)[0])) > 1e-2
