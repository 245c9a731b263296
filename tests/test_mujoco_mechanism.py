"""What is MuJoCo's own in its tree model of any closed-chain robot (icaro.multibody.mujoco.tree):
its dof order, the placeholder inertias of massless bodies written back, the calls it needs in order
(mj_comVel), on I.Ca.Ro. (two 6d welds, massless leaves) and on a planar four-bar closed by a 3d
closure whose URDF lists its joints out of depth-first order; and MuJoCo's own closed-loop paths
(icaro.multibody.mujoco.native). What every engine's tree must give (rows, drift, dynamics against
finite differences, closed forms and the reference engine) is tests/test_conformance.py."""

from __future__ import annotations

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")
pin = pytest.importorskip("pinocchio")

import icaro.icaro_robot.pinocchio as pin_engine  # noqa: E402
from icaro.errors import DescriptionError, InputError  # noqa: E402
from icaro.multibody.description import Inertial, describe  # noqa: E402
from icaro.multibody.mechanism import tree_model  # noqa: E402
from icaro.multibody.mujoco import tree as mechanism, native as mn  # noqa: E402
from icaro.icaro_robot.urdf_writer import urdf_text, yaml_text  # noqa: E402

RELATIVE = 1e-9
"""Agreement with Pinocchio: max|Δ| / max|reference| (both exact up to round-off)."""

A, B, C, D = 0.4, 1.0, 0.7, 0.9
"""Four-bar: crank, coupler, rocker, ground lengths (m)."""


def _inertial(mass, ixx, iyy, izz, xyz="0 0 0"):
    return (f'<inertial><origin xyz="{xyz}" rpy="0.1 0.2 0.3"/><mass value="{mass}"/>'
            f'<inertia ixx="{ixx}" iyy="{iyy}" izz="{izz}" ixy="0.001" ixz="-0.0005" iyz="0.0002"/></inertial>')


def _joint(name, parent, child, xyz, axis="0 0 1"):
    return (f'<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="{xyz}" rpy="0 0 0"/><axis xyz="{axis}"/>'
            f'<limit lower="-3" upper="3" effort="10" velocity="10"/></joint>')


def _fixed(name, parent, child, xyz):
    return (f'<joint name="{name}" type="fixed"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="{xyz}" rpy="0 0 0"/></joint>')


# The rocker's joint comes between the crank's and the coupler's (not depth first); the closure
# frames are massless links on fixed joints; the coupler end carries 3 grams.
FOUR_BAR_URDF = f"""<?xml version="1.0"?>
<robot name="four_bar">
  <link name="ground"/>
  <link name="crank">{_inertial(0.5, 0.01, 0.012, 0.015, f"{A / 2} 0 0")}</link>
  <link name="rocker">{_inertial(0.8, 0.02, 0.03, 0.035, f"{C / 2} 0.01 0")}</link>
  <link name="coupler">{_inertial(1.2, 0.05, 0.09, 0.1, f"{B / 2} 0 0.02")}</link>
  <link name="coupler_end"><inertial><mass value="0.003"/>
    <inertia ixx="1e-7" iyy="1e-7" izz="1e-7" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="rocker_end"/>
  {_joint("crank_joint", "ground", "crank", "0 0 0")}
  {_joint("rocker_joint", "ground", "rocker", f"{D} 0 0")}
  {_joint("coupler_joint", "crank", "coupler", f"{A} 0 0")}
  {_fixed("coupler_tip", "coupler", "coupler_end", f"{B} 0 0")}
  {_fixed("rocker_tip", "rocker", "rocker_end", f"{C} 0 0")}
</robot>
"""

FOUR_BAR_SIDECAR = """closed_loop: [[coupler_end, rocker_end]]
type: [3d]
name_mot: [crank_joint]
"""


def four_bar_configuration(theta: float) -> np.ndarray:
    """The assembled four-bar at crank angle theta (rad), in URDF order (crank, rocker, coupler)."""
    P, G = A * np.array([np.cos(theta), np.sin(theta)]), np.array([D, 0.0])
    d = np.linalg.norm(G - P)
    x = (B**2 - C**2 + d**2) / (2 * d)  # along P -> G, the intersection of the two circles
    h = np.sqrt(B**2 - x**2)
    u = (G - P) / d
    E = P + x * u + h * np.array([-u[1], u[0]])
    coupler = np.arctan2(E[1] - P[1], E[0] - P[0]) - theta
    rocker = np.arctan2(E[1] - G[1], E[0] - G[0])
    return np.array([theta, rocker, coupler])


@pytest.fixture(scope="module")
def four_bar():
    return describe(FOUR_BAR_URDF, FOUR_BAR_SIDECAR, gravity=(0.3, -9.81, 0.5))


@pytest.fixture(scope="module")
def icaro_robot(params):
    return describe(urdf_text(params), yaml_text(params), gravity=params.gravity)


@pytest.fixture(scope="module")
def icaro_state(params):
    s = pin_engine.joint_state(params, np.array([0.05, -0.03, 0.08]) + params.workspace_center + params.c,
                               np.array([0.3, -0.4, 0.2]), np.array([2.0, 1.0, -3.0]))
    return s.q, s.v, s.a


def _rel(x, ref):
    return np.max(np.abs(np.asarray(x) - ref)) / np.max(np.abs(ref))


def _states(description, q, rng):
    n = description.nv
    return q, rng.uniform(-1, 1, n), rng.uniform(-3, 3, n)


@pytest.fixture(scope="module")
def robots(four_bar, icaro_robot, icaro_state):
    return {"four_bar": (four_bar, four_bar_configuration(0.7)), "icaro": (icaro_robot, icaro_state[0])}


# --- structure --------------------------------------------------------------------------------------------

def test_the_compiled_tree_is_cached_per_description_and_has_every_link_as_a_body(four_bar, icaro_robot):
    tree = mechanism.load_tree(four_bar)
    again = mechanism.load_tree(four_bar)  # a new evaluator (its own MjData) on the one compiled model
    assert again is not tree and again.compiled is tree.compiled and again.data is not tree.data
    assert tree.engine == "mujoco"
    for name in four_bar.links:  # fusestatic off: the fixed links stay bodies
        assert mujoco.mj_name2id(tree.model, mujoco.mjtObj.mjOBJ_BODY, name) >= 0, name
    assert tree.model.neq == 0 and tree.model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    assert np.array_equal(tree.model.opt.gravity, four_bar.gravity)


def test_mujoco_orders_the_four_bars_dofs_depth_first_and_the_tree_maps_them_by_name(four_bar):
    tree = mechanism.load_tree(four_bar)
    assert four_bar.joint_names == ("crank_joint", "rocker_joint", "coupler_joint")
    assert not np.array_equal(tree.dof, np.arange(3)), "MuJoCo's order should differ here (the test's point)"
    q = np.array([0.1, 0.2, 0.3])
    for k, name in enumerate(four_bar.joint_names):
        jid = mujoco.mj_name2id(tree.model, mujoco.mjtObj.mjOBJ_JOINT, name)
        e = np.zeros(3)
        e[k] = 1.0
        M = tree.mass_matrix(q)
        tree.inverse_dynamics(q, np.zeros(3), e)  # loads the state
        assert tree.data.qacc[tree.model.jnt_dofadr[jid]] == 1.0
        assert np.allclose(tree.inverse_dynamics(q, np.zeros(3), e) - tree.bias(q, np.zeros(3)), M[:, k], atol=1e-13)


def test_massless_moving_bodies_compile_with_a_placeholder_that_is_written_back(icaro_robot):
    tree = mechanism.load_tree(icaro_robot)
    assert {"leg2_D", "leg3_D"} <= set(tree.placeholders)
    for name in ("leg2_D", "leg3_D"):
        k = mujoco.mj_name2id(tree.model, mujoco.mjtObj.mjOBJ_BODY, name)
        assert tree.model.body_mass[k] == 0.0 and np.all(tree.model.body_inertia[k] == 0.0)
    M = tree.mass_matrix(np.zeros(icaro_robot.nv))
    q5 = [icaro_robot.joint_names.index(f"leg{i}_q5") for i in (2, 3)]
    assert np.all(M[q5][:, q5] == 0.0)  # the massless leaf's row, as in Pinocchio
    with pytest.raises(ValueError, match="mjMINVAL"):  # why the placeholder is needed
        from icaro.multibody.mujoco.spec import tree_spec
        tree_spec(icaro_robot.tree_urdf, icaro_robot.gravity).compile()


# --- the calls MuJoCo needs in order ----------------------------------------------------------------------

def _position_rows(description):
    out, start = [], 0
    for c in description.closures:
        out.extend(range(start, start + 3))
        start += c.rows
    return np.array(out)


def test_without_mj_comvel_jacdot_and_rne_would_be_silently_wrong(robots):
    """Why drift and inverse_dynamics run mj_comVel first: skipped, MuJoCo returns other numbers."""
    description, q = robots["icaro"]
    tree = mechanism.load_tree(description)
    v, a = np.full(description.nv, 0.5), np.ones(description.nv)
    good_drift, good_tau = tree.drift(q, v), tree.inverse_dynamics(q, v, a)
    tree.inverse_dynamics(q, np.zeros(description.nv), a)  # cvel, cdof_dot of v = 0 left behind
    tree._qvel[tree.dof] = v
    mujoco.mj_kinematics(tree.model, tree.data)
    mujoco.mj_comPos(tree.model, tree.data)
    stale_drift = tree._ws.closure_bias()
    out = np.empty(description.nv)
    mujoco.mj_rne(tree.model, tree.data, 1, out)
    assert _rel(stale_drift, good_drift) > 1e-3 and _rel(out[tree.dof], good_tau) > 1e-6


# --- MuJoCo's own closed-loop paths ----------------------------------------------------------------------

def test_without_the_write_back_the_placeholder_would_show_against_pinocchio(icaro_robot, icaro_state, monkeypatch):
    q, v, a = icaro_state
    ref = tree_model(icaro_robot, "pinocchio").inverse_dynamics(q, v, a)
    assert _rel(mechanism.MujocoTree(mechanism.MujocoModel(icaro_robot)).inverse_dynamics(q, v, a), ref) < 1e-13
    monkeypatch.setattr(mechanism, "write_back_inertias", lambda model, changed: None)
    broken = mechanism.MujocoTree(mechanism.MujocoModel(icaro_robot))  # not the cached one
    assert _rel(broken.inverse_dynamics(q, v, a), ref) > 1e-12  # PLACEHOLDER's 1e-9 kg: 4.5e-11 relative


def test_closed_chain_inverse_dynamics_with_this_tree_is_the_icaro_engines(params):
    from icaro.icaro_robot import closure as icaro_robot
    from icaro.icaro_robot.mujoco import inverse_dynamics as icaro_engine
    from icaro.validation.cases import load_cases

    tr = load_cases(["harmonic"])[0].trajectory(params)
    qa, qda, qdda = tr.qa[::40], tr.qda[::40], tr.qdda[::40]
    tau = icaro_robot.inverse_dynamics("mujoco", params, qa, qda, qdda)
    compiled = mechanism.load_model(icaro_robot.description(params))
    assert compiled is icaro_robot.tree_and_structure(params, "mujoco")[0].compiled
    assert _rel(tau, icaro_engine(params, qa, qda, qdda)) < RELATIVE


def test_native_inverse_dynamics_on_the_closed_chain_is_the_tree_dynamics_a_finding(params, icaro_robot):
    from icaro.icaro_robot import closure as robot

    qa, qda, qdda = (np.array(x)[None] for x in ((0.05, -0.03, 0.08), (0.3, -0.4, 0.2), (2.0, 1.0, -3.0)))
    qa = qa + params.workspace_center + params.c
    motion = robot.closed_motion("mujoco", params, qa, qda, qdda)
    closed = robot.inverse_dynamics("mujoco", params, qa, qda, qdda)[0]
    tree = mechanism.load_tree(icaro_robot)
    q, v, a = motion.q[0], motion.v[0], motion.a[0]
    native = mn.native_inverse_dynamics(tree, q, v, a)
    assert native.shape == (icaro_robot.nv,) and np.all(np.isfinite(native))
    assert _rel(native[icaro_robot.motor_indices], closed) > 0.3  # mj_inverse misses the closure's load
    with pytest.raises(InputError, match="q: expected 15"):
        mn.native_inverse_dynamics(tree, q[:3], v, a)


@pytest.mark.parametrize("name", ["four_bar", "icaro"])
def test_native_forward_keeps_the_loops_closed_under_gravity(robots, name):
    description, q0 = robots[name]
    tree = mechanism.load_tree(description)
    run = mn.native_forward(tree, q0, np.zeros(description.nv), lambda t: np.zeros(description.nv),
                                   5e-4, 0.1)
    assert run.q.shape == (201, description.nv) and np.allclose(run.t[-1], 0.1)
    assert np.array_equal(run.q[0], q0)
    assert np.max(np.abs(run.q[-1] - q0)) > 1e-4  # it falls
    worst = max(np.max(np.abs(tree.closure(q)[0][_position_rows(description)])) for q in run.q)
    assert worst < 1e-4  # m: soft but stiff constraints


def test_native_forward_refuses_a_wrong_force_naming_the_step(robots):
    """The forces are checked as every engine checks a joint vector (icaro._arrays.as_joint_vector),
    sampled at the step's midpoint."""
    description, q0 = robots["four_bar"]
    tree, nv = mechanism.load_tree(description), description.nv
    with pytest.raises(InputError, match=rf"^tau_of_t at step 0 \(t = 0.0005 s\): expected {nv} finite numbers"):
        mn.native_forward(tree, q0, np.zeros(nv), lambda t: np.zeros(nv - 1), 1e-3, 0.01)
    with pytest.raises(InputError, match=r"^tau_of_t at step 2 \(t = 0.0025 s\)"):
        mn.native_forward(tree, q0, np.zeros(nv), lambda t: np.full(nv, np.nan if t > 2e-3 else 0.0), 1e-3, 0.01)


def test_native_forward_on_icaro_is_the_icaro_engines_simulation(params, icaro_robot):
    """The same MuJoCo stepping, welds and inertia transfer: the same trajectory under the same forces."""
    import icaro.icaro_robot.mujoco as icaro_engine
    from icaro.icaro_robot import closure as robot

    qa0, qda0 = params.workspace_center + params.c, np.array([0.2, -0.1, 0.3])
    start = robot.closed_motion("mujoco", params, qa0[None], qda0[None], np.zeros((1, 3)))
    motors = icaro_robot.motor_indices

    def force(t):
        return np.array([240.0, 230.0 + 40 * np.sin(20 * t), 250.0])

    def tau(t):
        out = np.zeros(icaro_robot.nv)
        out[motors] = force(t)
        return out

    run = mn.native_forward(mechanism.load_tree(icaro_robot), start.q[0], start.v[0], tau, 1e-3, 0.05)
    old = icaro_engine.simulate(params, qa0, qda0, lambda t, q, v: force(t), 1e-3, 0.05)
    assert np.max(np.abs(run.q - old.q)) < 1e-12 and np.max(np.abs(run.v - old.v)) < 1e-10
    assert np.max(np.abs(run.q[-1] - run.q[0])) > 1e-3


def test_the_plant_gives_massless_welded_leaves_a_share_of_the_platform(icaro_robot):
    plant = mn.plant(mechanism.load_tree(icaro_robot))
    masses = {n: plant.body_mass[mujoco.mj_name2id(plant, mujoco.mjtObj.mjOBJ_BODY, n)]
              for n in ("leg2_D", "leg3_D", "platform")}
    assert masses["leg2_D"] > 0 and np.isclose(masses["leg2_D"], masses["platform"])
    assert plant.neq == 2


def test_a_urdf_mujoco_cannot_compile_is_a_description_error():
    """The reader refuses such an inertia (formats.inertia.check_inertia); a description built around it
    (with_inertial) still reaches MuJoCo, whose own compile error is a DescriptionError."""
    d = describe(FOUR_BAR_URDF, FOUR_BAR_SIDECAR)
    crank = d.bodies["crank"].inertial
    bad = d.with_inertial("crank", Inertial(crank.mass, crank.origin, (0.01, 0.0, 0.0, 0.012, 0.0, 0.5)))  # A + B < C
    with pytest.raises(DescriptionError, match="MuJoCo cannot compile"):
        mechanism.load_tree(bad)
