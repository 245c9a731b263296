"""What is Drake's own in its TreeModel of any closed-chain robot (icaro.multibody.drake.tree):
the welded root, its context cache, closure frames welded to the world, its bias acceleration as the
drift, the rotation vector at every angle, Drake's own SAP closed loop (welds and balls) and its
native inverse dynamics (icaro.multibody.drake.native). What every engine's tree must give (rows,
drift, dynamics against finite differences, closed forms and the reference engine) is
tests/test_conformance.py.

Robots: I.Ca.Ro. (two 6d closures, massless leaves, gravity along -(1, 1, 1)) at an assembled
configuration, and a planar four-bar with a 3d closure whose URDF lists its joints child first
(neither depth-first nor breadth-first), both at random and at assembled configurations.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pydrake")
pin = pytest.importorskip("pinocchio")

import icaro  # noqa: E402
from icaro.errors import ClosureError, DescriptionError, InputError  # noqa: E402
from icaro.multibody.description import Inertial, RobotDescription, describe  # noqa: E402
from icaro.multibody.mechanism import tree_model  # noqa: E402
from icaro.multibody.drake import tree as dm, native as dn, rotation as rot  # noqa: E402
from icaro.icaro_robot.pinocchio import joint_state  # noqa: E402
from icaro.multibody.tree import EngineFacts, NativeRun  # noqa: E402
from icaro.icaro_robot.urdf_writer import urdf_text, yaml_text  # noqa: E402

AGREE = 1e-9
"""Relative agreement of two engines' exact computations (round-off is ~1e-15; the margin covers
the conditioning of the mass matrix and Pinocchio's own order of operations)."""

L1, L2, L3, GROUND = 0.4, 1.0, 0.7, 0.8  # m: crank, coupler, rocker, ground link (Grashof: 1.4 <= 1.5)


def _rod(name: str, mass: float, length: float) -> str:
    i = mass * length**2 / 12.0
    return (f'<link name="{name}"><inertial><origin xyz="{length / 2} 0 0"/><mass value="{mass}"/>'
            f'<inertia ixx="1e-3" iyy="{i}" izz="{i + 1e-3}" ixy="0" ixz="0" iyz="0"/></inertial></link>')


# Joints written child first (j2, j_tip, j3, j1): Drake's own order differs from the URDF's.
FOURBAR_URDF = f"""<?xml version="1.0"?>
<robot name="fourbar">
  <link name="base"/>
  {_rod("crank", 1.0, L1)}
  {_rod("coupler", 2.0, L2)}
  {_rod("rocker", 1.5, L3)}
  <link name="coupler_tip"/>
  <link name="rocker_tip"/>
  <joint name="j2" type="revolute"><parent link="crank"/><child link="coupler"/>
    <origin xyz="{L1} 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="10"/></joint>
  <joint name="coupler_tip_joint" type="fixed"><parent link="coupler"/><child link="coupler_tip"/>
    <origin xyz="{L2} 0 0"/></joint>
  <joint name="j3" type="revolute"><parent link="base"/><child link="rocker"/>
    <origin xyz="{GROUND} 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="10"/></joint>
  <joint name="rocker_tip_joint" type="fixed"><parent link="rocker"/><child link="rocker_tip"/>
    <origin xyz="{L3} 0 0" rpy="0.3 -0.2 0.5"/></joint>
  <joint name="j1" type="continuous"><parent link="base"/><child link="crank"/><axis xyz="0 0 1"/></joint>
</robot>
"""
FOURBAR_SIDECAR = """closed_loop: [['coupler_tip', 'rocker_tip']]
type: ['3d']
name_mot: ['j1']
"""


@pytest.fixture(scope="module")
def icaro_robot() -> tuple[RobotDescription, np.ndarray]:
    params = icaro.load_params()
    d = describe(urdf_text(params), yaml_text(params), gravity=params.gravity)
    qa = params.workspace_center + params.c + np.array([0.05, -0.04, 0.03])
    return d, joint_state(params, qa).q  # URDF order; assembled by the Pinocchio model (test data only)


@pytest.fixture(scope="module")
def fourbar() -> tuple[RobotDescription, np.ndarray]:
    d = describe(FOURBAR_URDF, FOURBAR_SIDECAR, gravity=(0.0, -9.81, 0.0))
    return d, fourbar_assembled(d, 0.7)


def fourbar_assembled(d: RobotDescription, crank: float) -> np.ndarray:
    """The four-bar closed at crank angle ``crank`` (circle intersection, elbow up), description order."""
    A = L1 * np.array([math.cos(crank), math.sin(crank)])
    O3 = np.array([GROUND, 0.0])
    dist = np.linalg.norm(O3 - A)
    x = (L2**2 - L3**2 + dist**2) / (2 * dist)
    u = (O3 - A) / dist
    B = A + x * u + math.sqrt(L2**2 - x**2) * np.array([-u[1], u[0]])
    angles = {"j1": crank, "j2": math.atan2(*(B - A)[::-1]) - crank, "j3": math.atan2(*(B - O3)[::-1])}
    return np.array([angles[n] for n in d.joint_names])


def _robots(request):
    return request.getfixturevalue(request.param)


@pytest.fixture(params=["icaro_robot", "fourbar"])
def robot(request):
    return _robots(request)


def primitives(tree, q, v, a) -> dict[str, object]:
    """Every TreeModel primitive of ``tree`` at (q, v, a)."""
    r, J = tree.closure(q)
    return {"r": r, "J": J, "gamma": tree.drift(q, v), "tau": tree.inverse_dynamics(q, v, a),
            "M": tree.mass_matrix(q), "b": tree.bias(q, v), "U": tree.potential_energy(q),
            "frames": tree.frame_positions(q, tree.description.links)}


def pinocchio_primitives(d: RobotDescription, q, v, a) -> dict[str, object]:
    """The reference engine's primitives on the same description (the cross-check of every engine is
    tests/test_conformance.py; here only for what is Drake's own)."""
    return primitives(tree_model(d, "pinocchio"), q, v, a)


def drake_primitives(d: RobotDescription, q, v, a) -> dict[str, object]:
    return primitives(dm.load_tree(d), q, v, a)


def rel(x, ref) -> float:
    x, ref = np.asarray(x, dtype=float), np.asarray(ref, dtype=float)
    return float(np.max(np.abs(x - ref)) / max(np.max(np.abs(ref)), 1e-300))


def random_state(d: RobotDescription, q: np.ndarray, seed: int, spread: float):
    rng = np.random.default_rng(seed)
    return q + spread * rng.normal(size=d.nv), rng.normal(size=d.nv), rng.normal(size=d.nv)


# Central differences, step h: truncation h^2 |f'''| / 6 ~ 1e-13 and round-off eps |f| / h ~ 1e-10
# at h = 1e-6 for these sizes (|p| ~ 1 m, |r'''| ~ 10): 1e-8 relative to the largest entry.
H, FD = 1e-6, 1e-8


def central(f, x: np.ndarray, direction: np.ndarray, h: float = H) -> np.ndarray:
    return (f(x + h * direction) - f(x - h * direction)) / (2 * h)


def test_orientation_rows_are_first_order_away_from_closure(icaro_robot):
    """Away from a closed loop the orientation rows of J_c are not r's derivative (the convention):
    the test above would catch a J_c that is."""
    d, q0 = icaro_robot
    tree = dm.load_tree(d)
    q = random_state(d, q0, 3, 0.3)[0]
    _, J = tree.closure(q)
    fd = np.column_stack([central(lambda x: tree.closure(x)[0], q, e) for e in np.eye(d.nv)])
    assert rel(J[3:6], fd[3:6]) > 1e-4


def test_the_root_is_welded_and_gravity_is_the_descriptions(fourbar):
    d, q = fourbar
    tree = dm.load_tree(d)
    assert tree.plant.num_positions() == tree.plant.num_velocities() == d.nv  # no floating base
    double = describe(FOURBAR_URDF, FOURBAR_SIDECAR, gravity=2 * d.gravity)
    b0 = tree.bias(q, np.zeros(d.nv))
    assert rel(dm.load_tree(double).bias(q, np.zeros(d.nv)), 2 * b0) < 1e-12 and np.max(np.abs(b0)) > 1.0


def test_the_context_follows_every_new_state(fourbar):
    """States are written only when they change (by value): an array changed in place is seen."""
    d, q = fourbar
    tree = dm.load_tree(d)
    x = q.copy()
    r0 = tree.closure(x)[0].copy()
    x[0] += 0.1
    assert np.max(np.abs(tree.closure(x)[0] - r0)) > 1e-3
    v = np.ones(d.nv)
    g1 = tree.drift(x, v).copy()
    v[1] = 3.0
    assert np.max(np.abs(tree.drift(x, v) - g1)) > 1e-3


def test_the_compiled_tree_is_cached_and_massless_bodies_are_accepted(icaro_robot):
    d, q = icaro_robot
    tree = dm.load_tree(d)
    again = dm.load_tree(d)  # a new evaluator (its own Context) on the one compiled model
    assert again is not tree and again.compiled is tree.compiled and again.context is not tree.context
    assert tree.engine == "drake" and tree.description is d
    eig = np.linalg.eigvalsh(tree.mass_matrix(q))
    assert eig[0] < 1e-12 * eig[-1]  # leg2_D, leg3_D are massless: M singular, yet the tree's dynamics work


def test_bad_inputs_raise_icaro_errors(fourbar):
    d, q = fourbar
    tree = dm.load_tree(d)
    with pytest.raises(InputError, match="nowhere"):
        tree.frame_positions(q, ["nowhere"])
    with pytest.raises(InputError, match="q0"):
        dn.native_forward(tree, q[:2], q, lambda t: np.zeros(3), 1e-3, 0.01)
    with pytest.raises(InputError, match="dt"):
        dn.native_forward(tree, q, q, lambda t: np.zeros(3), 0.0, 0.01)
    with pytest.raises(InputError, match="tau_of_t"):
        dn.native_forward(tree, q, q, lambda t: np.zeros(2), 1e-3, 0.01)
    # an inertia breaking the triangle inequality: the reader refuses it (formats.inertia.check_inertia);
    # built around it (with_inertial), Drake's own refusal is a DescriptionError
    good = describe(FOURBAR_URDF, FOURBAR_SIDECAR)
    i = good.bodies["coupler"].inertial
    bad = good.with_inertial("coupler", Inertial(i.mass, i.origin, i.inertia[:5] + (i.inertia[5] + 9.0,)))
    with pytest.raises(DescriptionError, match="Drake"):
        dm.DrakeModel(bad)


def test_facts_say_the_native_forward_is_not_gated():
    assert isinstance(dm.FACTS, EngineFacts) and dm.FACTS.display == "Drake"
    gated, why = dm.FACTS.native_forward_gated
    assert gated is False and "first order in dt" in why


def test_native_forward_holds_a_ball_closure(fourbar):
    """Drake's SAP plant with AddBallConstraint: the four-bar falls under gravity from rest; the
    compliant ball joint keeps the loop closed to a small residual while the crank turns."""
    d, q = fourbar
    tree = dm.load_tree(d)
    run = dn.native_forward(tree, q, np.zeros(d.nv), lambda t: np.zeros(d.nv), 1e-3, 0.3)
    assert isinstance(run, NativeRun) and run.q.shape == (301, d.nv) and np.allclose(run.t[-1], 0.3)
    k = d.joint_names.index("j1")
    assert abs(run.q[-1, k] - q[k]) > 0.05  # it moved
    worst = max(np.max(np.abs(tree.closure(x)[0])) for x in run.q)
    assert worst < 1e-3  # m: compliant, first order in dt (FACTS)


def test_native_forward_welds_icaro_with_its_massless_leaves(icaro_robot, monkeypatch):
    """The SAP plant refuses I.Ca.Ro.'s massless leaves; native_forward shares the platform's
    inertia across the welds and runs, the welds holding to a small residual under gravity."""
    d, q = icaro_robot
    tree = dm.load_tree(d)
    run = dn.native_forward(tree, q, np.zeros(d.nv), lambda t: np.zeros(d.nv), 1e-3, 0.05)
    worst = max(np.max(np.abs(tree.closure(x)[0])) for x in run.q)
    assert worst < 1e-4 and np.max(np.abs(run.q[-1] - q)) > 1e-6
    monkeypatch.setattr(dn, "_discrete", lambda tree, dt: dn._Discrete(tree, dt, share=False))
    with pytest.raises(ClosureError, match="positive-definite"):  # Drake's own refusal, as a ClosureError
        dn.native_forward(tree, q, np.zeros(d.nv), lambda t: np.zeros(d.nv), 1e-3, 0.01)


def test_native_inverse_dynamics_is_the_trees(icaro_robot):
    d, q = icaro_robot
    tree = dm.load_tree(d)
    _, v, a = random_state(d, q, 8, 0.0)
    assert np.array_equal(dn.native_inverse_dynamics(tree, q, v, a), tree.inverse_dynamics(q, v, a))


def test_native_forward_is_first_order_in_dt(fourbar):
    """Against the exact closed-chain motion (closed_chain.simulate: RK4 in the coordinates on the
    same tree, loops closed by Newton at every stage; RK4's own error at 5 ms is ~1e-9 rad here),
    SAP's error halves with dt: first order, as FACTS says."""
    from icaro.multibody import closed_chain as cc

    d, q0 = fourbar
    tree = dm.load_tree(d)
    s = cc.analyse(tree.closure(q0)[1], d.motor_indices, nv=d.nv)
    assert (s.rank, s.mobility) == (2, 1)  # planar: the ball's z row is redundant
    exact = cc.simulate(tree, s, q0, np.zeros(1), lambda t, x, xd: np.zeros(1), 5e-3, 0.1).q[-1]
    err = [np.max(np.abs(dn.native_forward(tree, q0, np.zeros(d.nv), lambda t: np.zeros(d.nv), dt, 0.1).q[-1] - exact))
           for dt in (2e-3, 1e-3)]
    assert 1.6 < err[0] / err[1] < 2.4 and err[1] < 3e-3  # rad (seen: 2.9e-3, 1.5e-3)


def test_closed_chain_inverse_dynamics_matches_the_icaro_engine():
    """closed_chain's inverse dynamics on this tree equals the I.Ca.Ro.-specific Drake engine
    (icaro.multibody.drake.inverse_dynamics) along the harmonic validation case (every 40th sample)."""
    import icaro.icaro_robot.drake as dk
    from icaro.icaro_robot import closure as icaro_robot
    from icaro.validation.cases import default_cases_dir, load_case

    params = icaro.load_params()
    tr = load_case(default_cases_dir() / "harmonic.toml").trajectory(params)
    qa, qda, qdda = tr.qa[::40], tr.qda[::40], tr.qdda[::40]
    tau = icaro_robot.inverse_dynamics("drake", params, qa, qda, qdda)
    ref = dk.inverse_dynamics(params, qa, qda, qdda)
    assert rel(tau, ref) < AGREE


def test_closures_onto_the_ground():
    """A closure frame welded to the world (here ``base``) has no Jacobian nor drift in Drake's calls,
    which skip it: the rows still agree with Pinocchio's and with finite differences."""
    sidecar = """closed_loop: [['coupler_tip', 'rocker_tip'], ['base', 'rocker'], ['coupler', 'base']]
type: ['3d', '6d', '3d']
name_mot: ['j1']
"""
    d = describe(FOURBAR_URDF, sidecar, gravity=(0.0, -9.81, 0.0))
    tree = dm.load_tree(d)
    assert len(tree._closure_frames) == 4  # coupler_tip, rocker_tip, rocker, coupler: base skipped
    q, v, a = random_state(d, np.zeros(d.nv), 10, 1.0)
    ours, ref = drake_primitives(d, q, v, a), pinocchio_primitives(d, q, v, a)
    for key in ("r", "J", "gamma"):
        assert rel(ours[key], ref[key]) < AGREE, key
    fd = np.column_stack([central(lambda x: tree.closure(x)[0], q, e) for e in np.eye(d.nv)])
    pos = np.r_[0:6, 9:12]  # the position rows (3d, then the 6d closure's first three, then 3d)
    assert rel(ours["J"][pos], fd[pos]) < FD


def test_a_tree_robot_has_no_closure_rows():
    """No sidecar: a tree robot, every joint a motor, zero closure rows; the dynamics as before."""
    d = describe(FOURBAR_URDF)
    tree = dm.load_tree(d)
    q, v, a = random_state(d, np.zeros(d.nv), 11, 1.0)
    r, J = tree.closure(q)
    assert r.shape == (0,) and J.shape == (0, d.nv) and tree.drift(q, v).shape == (0,)
    assert rel(tree.inverse_dynamics(q, v, a), pinocchio_primitives(d, q, v, a)["tau"]) < AGREE
    run = dn.native_forward(tree, q, v, lambda t: np.zeros(d.nv), 1e-3, 0.01)
    assert run.q.shape == (11, d.nv)


def test_native_forward_shares_the_heavier_side_across_welds(monkeypatch):
    """robots/four_bar welds its coupler (0.35 kg) onto a 0.02 kg pin: falling for 0.1 s at dt = 1 ms,
    SAP holds that weld softly (seen: 1.9e-4 m open); with a share of the coupler's inertia moved onto
    the pin (exact for a rigid weld) it stays closed to 1.5e-6 m."""
    from icaro.multibody.mechanism import load_mechanism

    m = load_mechanism(Path(__file__).resolve().parents[1] / "robots" / "four_bar.urdf")
    tree = dm.load_tree(m.description)
    nv = m.description.nv

    def worst() -> float:
        run = dn.native_forward(tree, m.home, np.zeros(nv), lambda t: np.zeros(nv), 1e-3, 0.1)
        return max(float(np.max(np.abs(tree.closure(x)[0]))) for x in run.q)

    assert worst() < 1e-5
    monkeypatch.setattr(dn, "_discrete", lambda tree, dt: dn._Discrete(tree, dt, share=False))
    assert worst() > 5e-5


def test_drift_is_drakes_bias_spatial_acceleration(robot):
    """The one-call drift (every body's acceleration at v̇ = 0) is CalcBiasSpatialAcceleration(kV)
    of each closure frame, to round-off."""
    from pydrake.multibody.tree import JacobianWrtVariable

    d, q0 = robot
    tree = dm.load_tree(d)
    q, v, _ = random_state(d, q0, 12, 0.3)
    gamma = tree.drift(q, v)
    plant, ctx, W = tree.plant, tree.context, tree.plant.world_frame()
    bias = {}
    for c in d.closures:
        for name in (c.frame_a, c.frame_b):
            f = plant.GetBodyByName(name).body_frame()
            A = plant.CalcBiasSpatialAcceleration(ctx, JacobianWrtVariable.kV, f, np.zeros(3), W, W).get_coeffs()
            bias[name] = np.r_[A[3:], A[:3]]  # (linear; angular)
    ref = np.concatenate([(bias[c.frame_b] - bias[c.frame_a])[:c.rows] for c in d.closures])
    assert rel(gamma, ref) < 1e-14


def test_a_root_named_world_is_drakes_world(fourbar):
    """A URDF whose root link is ``world`` is already fixed in Drake (nothing to weld, no floating base)."""
    d0, q = fourbar
    d = describe(FOURBAR_URDF.replace('"base"', '"world"'), FOURBAR_SIDECAR, gravity=d0.gravity)
    assert d.root == "world"
    tree = dm.load_tree(d)
    assert tree.plant.num_positions() == d.nv
    _, v, a = random_state(d, q, 13, 0.0)
    assert rel(tree.inverse_dynamics(q, v, a), dm.load_tree(d0).inverse_dynamics(q, v, a)) < 1e-14


def _rotation(axis, angle):
    from scipy.spatial.transform import Rotation

    return Rotation.from_rotvec(angle * np.asarray(axis) / np.linalg.norm(axis)).as_matrix()


@pytest.mark.parametrize("angle", [0.0, 1e-12, 1e-9, 3e-8, 1e-7, 1e-6, 3e-5, 1e-4, 0.3, 1.5, math.pi / 2, 2.5,
                                   math.pi - 1e-3, math.pi - 1e-5, math.pi - 2e-6, math.pi - 1e-7, math.pi - 1e-9])
def test_the_rotation_vector_is_right_at_every_angle(angle):
    """log_so3 and log_relative against scipy's rotation vector, from 0 to near π: the closure residual
    of a weld at the start of a Newton step is often 1e-8 to 1e-6 rad (it was wrong there once, which
    stalled Newton on the five-bar chain), and past π/2 the axis comes from the symmetric part, to
    round-off up to π (θ/sin θ times the antisymmetric part was 1e-10 rad off at π - 2e-6)."""
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(4)
    for _ in range(5):
        axis = rng.normal(size=3)
        R_a = _rotation(rng.normal(size=3), rng.uniform(0, 3))
        R = _rotation(axis, angle)
        want = angle * axis / np.linalg.norm(axis)
        tol = 1e-15 + 1e-15 * angle  # rad: a few roundings of entries of size 1, times θ
        np.testing.assert_allclose(rot.log_so3(R), want, rtol=0, atol=tol)
        Xa = np.hstack([R_a, np.zeros((3, 1))]).tolist()
        Xb = np.hstack([R @ R_a, np.ones((3, 1))]).tolist()
        np.testing.assert_allclose(rot.log_relative(Xa, Xb), want, rtol=0, atol=tol + 4e-16)
        assert np.allclose(Rotation.from_rotvec(rot.log_so3(R)).as_matrix(), R, atol=1e-14)
