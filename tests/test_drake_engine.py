"""The Drake engine (icaro.multibody.drake): independence, closure, closed-chain inverse dynamics
against the paper model and the Pinocchio model, forward dynamics, Drake's own SAP simulation,
and each of Drake's traps pinned by a test that fails if its workaround is removed."""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pydrake")

from pydrake.multibody.parsing import Parser  # noqa: E402
from pydrake.multibody.plant import MultibodyPlant  # noqa: E402
from pydrake.multibody.tree import JacobianWrtVariable, MultibodyForces  # noqa: E402
from pydrake.systems.analysis import Simulator  # noqa: E402

from icaro.icaro_robot import engine as icaro_engine  # noqa: E402
import icaro.multibody as mb  # noqa: E402
import icaro.icaro_robot.drake as dk  # noqa: E402
from icaro import paper  # noqa: E402
from icaro.errors import ClosureError, InputError, ReachError  # noqa: E402
from icaro.multibody import closed_chain  # noqa: E402
from icaro.icaro_robot import closure as icaro_robot  # noqa: E402
from icaro.icaro_robot import drake as ddynamics  # noqa: E402
from icaro.multibody.drake import plant as dplant  # noqa: E402
from icaro.validation import trajectories  # noqa: E402
from icaro.validation.cases import default_cases_dir, load_case  # noqa: E402
from tests.helpers import random_states  # noqa: E402

N_RANDOM = 1000
TOL = 1e-9


def _relative(tau, reference):
    """max |tau - reference| / max |reference| per axis (eq. 48 style, as fractions)."""
    return np.max(np.abs(tau - reference), axis=0) / np.max(np.abs(reference), axis=0)


def _paper(params, qa, qd, qdd):
    return paper.inverse_dynamics(params, qa, qd, qdd).total


def _pinocchio(params, qa, qd, qdd):
    pytest.importorskip("pinocchio")
    return icaro_engine("pinocchio").inverse_dynamics(params, qa, qd, qdd)


@pytest.fixture(scope="module")
def compared(params):
    qa, qd, qdd = random_states(params, N_RANDOM, seed=20130185)
    return qa, qd, qdd, dk.inverse_dynamics(params, qa, qd, qdd), _paper(params, qa, qd, qdd)


@pytest.fixture(scope="module")
def harmonic_case(params):
    return load_case(default_cases_dir() / "harmonic.toml").trajectory(params)


# --- independence -----------------------------------------------------------------------------------

PAPER_MODULES = ("icaro.paper",)
OTHER_ENGINES = ("icaro.multibody.pinocchio", "icaro.multibody.mujoco", "pinocchio", "mujoco")


def test_running_the_engine_loads_no_paper_module():
    code = (
        "import sys, numpy as np\n"
        "import icaro.icaro_robot.drake as dk\n"
        "from icaro.params import load_params\n"
        "p = load_params()\n"
        "q = p.workspace_center + p.c\n"
        "t = dk.inverse_dynamics(p, q, np.zeros(3), np.zeros(3))\n"
        "dk.forward_dynamics(p, q, np.zeros(3), t)\n"
        "dk.native_inverse_dynamics(p, q, np.zeros(3), np.zeros(3))\n"
        "dk.simulate(p, q, np.zeros(3), lambda t, a, b: np.zeros(3), 1e-3, 2e-3)\n"
        f"bad = [m for m in sys.modules if m.startswith({PAPER_MODULES + OTHER_ENGINES!r})]\n"
        "print(','.join(bad))\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert proc.stdout.strip() == ""


def test_engine_protocol_and_cache(params):
    assert dk.NAME == "drake"
    assert icaro_engine("drake") is dk and "drake" in mb.available_engines()
    for name in ("inverse_dynamics", "forward_dynamics", "simulate", "joint_state", "native_inverse_dynamics"):
        assert callable(getattr(dk, name))
    assert dk.build_robot(params) is dk.build_robot(params)
    q = params.workspace_center + params.c
    assert isinstance(dk.joint_state(params, q), dk.JointState)
    assert isinstance(dk.simulate(params, q, np.zeros(3), lambda t, a, b: np.zeros(3), 1e-3, 1e-3), dk.Simulation)


def test_the_model_is_the_committed_urdf(params):
    """For the reference set the engine's texts are the committed urdf/icaro.urdf and .yaml."""
    root = Path(__file__).resolve().parents[1] / "urdf"
    urdf, sidecar = ddynamics._urdf_and_yaml(params)
    assert urdf == (root / "icaro.urdf").read_text(encoding="utf-8")
    assert sidecar == (root / "icaro.yaml").read_text(encoding="utf-8")


# --- closure ----------------------------------------------------------------------------------------

def test_closure_residual_and_constraints(params):
    qa, qd, qdd = random_states(params, 200, seed=1)
    st = dk.joint_state(params, qa, qd, qdd)
    assert st.q.shape == st.v.shape == st.a.shape == (200, 15)
    assert np.max(st.residual) < 1e-12
    robot = dk.build_robot(params)
    tree, _ = icaro_robot.tree_and_structure(params, "drake")
    for k in range(0, 200, 20):  # Drake's own J_c and drift (its tree), at the returned state
        r, Jc = tree.closure(st.q[k])
        assert np.max(np.abs(r)) < 1e-12
        assert np.max(np.abs(Jc @ st.v[k])) < 1e-12
        assert np.max(np.abs(Jc @ st.a[k] + tree.drift(st.q[k], st.v[k]))) < 1e-11
    np.testing.assert_array_equal(st.q[:, robot.actuated], qa)


def test_tree_vectors_are_in_the_urdf_joint_order_by_name(params):
    robot = dk.build_robot(params)
    names = [n for n in robot.joint_names]
    assert names == [f"leg{i}_q{j}" for i in (1, 2, 3) for j in range(1, 6)]
    qa, qd, _ = random_states(params, 1, seed=2)
    st = dk.joint_state(params, qa[0], qd[0])
    ctx = robot.new_context()
    ddynamics.set_positions(robot, ctx, st.q)
    ddynamics.set_velocities(robot, ctx, st.v)
    for k, name in enumerate(names):
        joint = robot.plant.GetJointByName(name)
        assert joint.GetOnePosition(ctx) == st.q[k]
        assert joint.GetOneVelocity(ctx) == st.v[k]


def test_agrees_with_the_pinocchio_closure(params):
    pytest.importorskip("pinocchio")
    pm = icaro_engine("pinocchio")
    qa, qd, qdd = random_states(params, 100, seed=4)
    a, b = dk.joint_state(params, qa, qd, qdd), pm.joint_state(params, qa, qd, qdd)
    for x, y in zip(a[:3], b[:3]):
        np.testing.assert_allclose(x, y, rtol=0, atol=1e-12)


def test_newton_converges_from_a_poor_start(params):
    """The geometric guess is only a start: Newton (the shared closure) on Drake's residual and
    Jacobian rows finds the same root from far off (a mismatched row order would not converge)."""
    tree, s = icaro_robot.tree_and_structure(params, "drake")
    qa = params.workspace_center + params.c + np.array([0.2, -0.1, 0.25])
    exact = dk.joint_state(params, qa)
    poor = exact.q.copy()
    poor[s.dependent] += np.random.default_rng(3).uniform(-0.15, 0.15, s.dependent.shape)
    q, _, err = closed_chain.close(tree, s, poor, qa)
    assert err < 1e-12
    np.testing.assert_allclose(q[s.dependent], exact.q[s.dependent], atol=1e-11)


# --- inverse dynamics: agreement --------------------------------------------------------------------

def test_agrees_with_the_paper_model_on_random_states(compared):
    *_, tau, tau_paper = compared
    eps = _relative(tau, tau_paper)
    print(f"\ndrake vs paper model, {N_RANDOM} random states: {eps}")
    assert np.all(eps < TOL), eps


def test_agrees_with_the_pinocchio_model_on_random_states(params, compared):
    qa, qd, qdd, tau, _ = compared
    eps = _relative(tau, _pinocchio(params, qa, qd, qdd))
    print(f"\ndrake vs pinocchio, {N_RANDOM} random states: {eps}")
    assert np.all(eps < TOL), eps


def test_agrees_with_the_mujoco_model(params, compared, harmonic_case):
    """The third engine: MuJoCo's closed-chain answer on the random states and the harmonic case."""
    pytest.importorskip("mujoco")
    mj = icaro_engine("mujoco")
    qa, qd, qdd, tau, _ = compared
    eps_random = _relative(tau, mj.inverse_dynamics(params, qa, qd, qdd))
    tr = harmonic_case
    eps_case = _relative(dk.inverse_dynamics(params, tr.qa, tr.qda, tr.qdda),
                         mj.inverse_dynamics(params, tr.qa, tr.qda, tr.qdda))
    print(f"\ndrake vs mujoco: {N_RANDOM} random states {eps_random}, harmonic case {eps_case}")
    assert np.all(eps_random < TOL) and np.all(eps_case < TOL)


def test_agrees_along_the_harmonic_validation_case(params, harmonic_case):
    tr = harmonic_case
    tau = dk.inverse_dynamics(params, tr.qa, tr.qda, tr.qdda)
    eps_paper = _relative(tau, _paper(params, tr.qa, tr.qda, tr.qdda))
    eps_pin = _relative(tau, _pinocchio(params, tr.qa, tr.qda, tr.qdda))
    print(f"\nharmonic case ({tr.t.size} samples): drake vs paper {eps_paper}, vs pinocchio {eps_pin}")
    assert np.all(eps_paper < TOL) and np.all(eps_pin < TOL)


def test_shapes(params):
    q = params.workspace_center + params.c
    z = np.zeros(3)
    assert dk.inverse_dynamics(params, q, z, z).shape == (3,)
    assert dk.inverse_dynamics(params, q[None], z[None], z[None]).shape == (1, 3)
    assert dk.forward_dynamics(params, q, z, z).shape == (3,)
    assert dk.native_inverse_dynamics(params, q, z, z).shape == (3,)
    st = dk.joint_state(params, q)
    assert st.q.shape == (15,) and st.v is None and st.a is None and st.residual.shape == ()


def test_a_one_percent_mass_change_is_detected(params, compared):
    qa, qd, qdd, _, tau_paper = compared
    heavier = params.with_body("link2", mass=1.01 * params.body("link2").mass)
    assert np.max(_relative(dk.inverse_dynamics(heavier, qa[:100], qd[:100], qdd[:100]), tau_paper[:100])) > 1e-4


def test_native_inverse_dynamics_is_far_from_the_truth(params, compared):
    """Drake's CalcInverseDynamics at the sliders ignores the welds (leg 1 carries the platform):
    the answer users get silently. Measured, not typed: its relative error is of order one."""
    qa, qd, qdd, tau, _ = compared
    native = dk.native_inverse_dynamics(params, qa, qd, qdd)
    eps = _relative(native, tau)
    print(f"\nnative CalcInverseDynamics vs closed chain: relative error {eps}")
    assert np.all(eps > 0.1), eps


# --- forward dynamics -------------------------------------------------------------------------------

def test_forward_dynamics_round_trip(params, compared):
    qa, qd, qdd, _, tau_paper = compared
    back = dk.forward_dynamics(params, qa[:300], qd[:300], tau_paper[:300])
    print(f"\nforward(paper tau) max |qdd error|: {np.max(np.abs(back - qdd[:300])):.3g} m/s^2")
    np.testing.assert_allclose(back, qdd[:300], rtol=0, atol=1e-8)


def test_forward_dynamics_agrees_with_pinocchio_under_any_force(params):
    """Arbitrary motor forces (not an inverse-dynamics answer): Drake's KKT solve against
    Pinocchio's constraintDynamics."""
    pytest.importorskip("pinocchio")
    qa, qd, _ = random_states(params, 100, seed=9)
    tau = np.random.default_rng(9).uniform(-400.0, 400.0, (100, 3))
    ours, theirs = dk.forward_dynamics(params, qa, qd, tau), icaro_engine("pinocchio").forward_dynamics(params, qa, qd, tau)
    print(f"\nforward dynamics, drake vs pinocchio: max |dqdd| {np.max(np.abs(ours - theirs)):.3g} m/s^2")
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-8)


# --- Drake's own simulation -------------------------------------------------------------------------

def _open_loop(params, dt, duration):
    """The harmonic case's motion sampled at the plant's step, the paper model's tau applied open loop."""
    m = load_case(default_cases_dir() / "harmonic.toml").motion
    tr = trajectories.harmonic(params, m["amplitude"], peak_speed=m["peak_speed"], phase=m["phase"],
                               duration=duration, dt=dt)
    tau = _paper(params, tr.qa, tr.qda, tr.qdda)
    sim = dk.simulate(params, tr.qa[0], tr.qda[0], lambda t, qa, qda: tau[int(round(t / dt))], dt, duration)
    np.testing.assert_allclose(sim.t, tr.t, rtol=0, atol=1e-12)
    return sim, tr


def test_sap_simulation_follows_the_paper_model_feedforward(params):
    """Drake's discrete SAP plant (welds by AddWeldConstraint, compliant by construction; first order
    in the step) driven open loop by the paper model's tau along the harmonic case for 0.5 s.
    Seen: 2.9 um at 1 ms, 0.8 um at 0.5 ms, weld residual 4.5e-6 and 1.1e-6; the bounds leave a
    factor ~3 and require both to shrink with the step (at least 1.5x for half the step)."""
    sim1, tr1 = _open_loop(params, 1e-3, 0.5)
    sim2, tr2 = _open_loop(params, 5e-4, 0.5)
    dev1, dev2 = np.max(np.abs(sim1.qa - tr1.qa)), np.max(np.abs(sim2.qa - tr2.qa))
    print(f"\nSAP open loop, 0.5 s: slider deviation {dev1 * 1e6:.2f} um at dt = 1 ms, {dev2 * 1e6:.2f} um at "
          f"0.5 ms; weld residual {sim1.residual.max():.2g} / {sim2.residual.max():.2g}")
    assert sim1.q.shape == (501, 15) and sim1.qdda.shape == (501, 3) and sim1.residual.shape == (501,)
    assert dev1 < 1e-5 and dev2 < dev1 / 1.5
    assert sim1.residual.max() < 1.5e-5 and sim2.residual.max() < sim1.residual.max()
    # SAP's compliant welds: the first step is off by about 1.2 m/s^2; once they have settled (20 ms)
    # the step's acceleration follows the motion's (seen: 4.7e-5 m/s^2 at 1 ms, 2.2e-5 at 0.5 ms)
    settled = slice(20, None)
    assert np.max(np.abs(sim1.qdda[settled] - tr1.qdda[settled])) < 1.5e-4


# --- the traps --------------------------------------------------------------------------------------

def _raw_plant(params):
    plant = MultibodyPlant(0.0)
    Parser(plant).AddModelsFromString(ddynamics._urdf_and_yaml(params)[0], "urdf")
    return plant


def test_trap_the_base_floats_unless_welded_to_the_world(params):
    raw = _raw_plant(params)
    raw.Finalize()
    assert (raw.num_positions(), raw.num_velocities()) == (22, 21)  # a quaternion floating base
    robot = dk.build_robot(params)
    assert (robot.plant.num_positions(), robot.plant.num_velocities()) == (15, 15)


def test_trap_gravity_comes_from_the_params_and_is_set_before_finalize(params):
    raw = _raw_plant(params)
    default = np.array(raw.gravity_field().gravity_vector())
    assert np.max(np.abs(default - params.gravity)) > 1.0  # Drake's default -9.81 z is not this robot's
    unfinalised = dplant.new_plant(ddynamics._urdf_and_yaml(params)[0], params.gravity)
    assert not unfinalised.is_finalized()
    np.testing.assert_array_equal(unfinalised.gravity_field().gravity_vector(), params.gravity)
    # and it flows through: another gravity (down along -z) still agrees with the paper model
    tilted = dataclasses.replace(params, gravity=np.array([0.0, 0.0, -9.81]), source="gravity along -z")
    qa, qd, qdd = random_states(tilted, 50, seed=8)
    assert np.all(_relative(dk.inverse_dynamics(tilted, qa, qd, qdd), _paper(tilted, qa, qd, qdd)) < TOL)


def test_trap_inverse_dynamics_needs_the_force_elements_for_gravity(params):
    """At rest the closed-chain forces are gravity's alone; CalcInverseDynamics with an empty
    MultibodyForces returns zero there, the engine (force elements passed in) the paper's load."""
    qa = params.workspace_center + params.c
    z = np.zeros(3)
    tau = dk.inverse_dynamics(params, qa, z, z)
    np.testing.assert_allclose(tau, _paper(params, qa, z, z), rtol=1e-12, atol=1e-9)
    assert np.min(np.abs(tau)) > 10.0
    robot = dk.build_robot(params)
    ctx = robot.new_context()
    st = dk.joint_state(params, qa, z, z)
    ddynamics.set_positions(robot, ctx, st.q)
    ddynamics.set_velocities(robot, ctx, st.v)
    empty = robot.plant.CalcInverseDynamics(ctx, st.a, MultibodyForces(robot.plant))
    assert np.max(np.abs(empty)) < 1e-12


def test_trap_spatial_vectors_are_angular_then_linear(params, compared, monkeypatch):
    """Drake's spatial vectors are (angular; linear) (Pinocchio's are the reverse). A slider moves
    its body along a_i: its Jacobian column is in the last three rows. Stacking the bias
    accelerations the other way round from J_c's rows breaks the agreement by far."""
    robot = dk.build_robot(params)
    ctx = robot.new_context()
    ddynamics.set_positions(robot, ctx, dk.joint_state(params, params.workspace_center + params.c).q)
    plant = robot.plant
    J = plant.CalcJacobianSpatialVelocity(ctx, JacobianWrtVariable.kV, plant.GetFrameByName("leg1_slider"),
                                          np.zeros(3), plant.world_frame(), plant.world_frame())
    col = J[:, robot.to_drake_v[robot.actuated[0]]]
    np.testing.assert_allclose(col, [0, 0, 0, 1, 0, 0], atol=1e-15)

    qa, qd, qdd, tau, tau_paper = compared
    assert np.all(_relative(tau, tau_paper) < TOL)
    tree, _ = icaro_robot.tree_and_structure(params, "drake")
    right = tree.drift

    def swapped(q, v):  # per weld (angular; linear) where J_c's rows are (linear; angular)
        return right(q, v).reshape(-1, 2, 3)[:, ::-1].reshape(-1)

    monkeypatch.setattr(tree, "drift", swapped)
    wrong = dk.inverse_dynamics(params, qa[:100], qd[:100], qdd[:100])
    eps = _relative(wrong, tau_paper[:100])
    print(f"\n(angular; linear) bias rows under (linear; angular) J_c rows: relative error {eps}")
    assert np.max(eps) > 1e-3


def test_trap_massless_leaves_defeat_the_sap_plant_hence_the_share(params):
    """The URDF's leaves leg2_D, leg3_D weigh nothing: Drake's discrete plant refuses to step them.
    The engine's context carries a third of the platform across each weld, and steps."""
    discrete = dk.build_discrete_plant(params, 1e-3)
    st = dk.joint_state(params, params.workspace_center + params.c, np.zeros(3))
    for context, works in ((discrete.plant.CreateDefaultContext(), False), (discrete.context.Clone(), True)):
        discrete.plant.SetPositions(context, st.q)
        discrete.plant.get_actuation_input_port().FixValue(context, np.zeros(3))
        sim = Simulator(discrete.plant, context)
        if works:
            sim.AdvanceTo(0.01)
        else:
            with pytest.raises(RuntimeError, match="positive-definite"):
                sim.AdvanceTo(0.01)


def test_the_share_changes_no_actuator_force(params, compared):
    """Inverse dynamics on the URDF's own bodies (platform whole on leg 1) gives the same tau_a."""
    qa, qd, qdd, tau, _ = compared
    robot = dk.build_robot(params)
    unshared = robot.plant.CreateDefaultContext()
    _, structure = icaro_robot.tree_and_structure(params, "drake")
    motion = icaro_robot.closed_motion("drake", params, qa[:50], qd[:50], qdd[:50])
    out = np.empty((50, 3))
    for k in range(50):
        ddynamics.set_positions(robot, unshared, motion.q[k])
        ddynamics.set_velocities(robot, unshared, motion.v[k])
        tree = ddynamics.tree_inverse_dynamics(robot, unshared, motion.a[k])
        out[k] = closed_chain.null_basis(motion.jacobian[k], structure).T @ tree
    np.testing.assert_allclose(out, tau[:50], rtol=0, atol=1e-10)


# --- errors -----------------------------------------------------------------------------------------

def test_bad_shapes_and_values(params):
    q = params.workspace_center + params.c
    z = np.zeros(3)
    with pytest.raises(InputError, match="qda"):
        dk.inverse_dynamics(params, q, np.zeros(2), z)
    with pytest.raises(InputError, match="qa"):
        dk.inverse_dynamics(params, [np.nan, 0, 0], z, z)
    with pytest.raises(InputError, match="qdda"):
        dk.inverse_dynamics(params, q[None].repeat(2, 0), z[None].repeat(2, 0), z)
    with pytest.raises(InputError, match="tau"):
        dk.forward_dynamics(params, q, z, "x")
    with pytest.raises(InputError, match="dt"):
        dk.simulate(params, q, z, lambda t, a, b: z, 0.0, 1.0)
    with pytest.raises(InputError, match="tau_of_t"):
        dk.simulate(params, q, z, lambda t, a, b: np.zeros(4), 1e-3, 2e-3)


def test_outside_the_workspace_names_the_sample(params):
    qa = np.tile(params.workspace_center + params.c, (3, 1))
    qa[2, 1] += params.workspace_edge
    with pytest.raises(ReachError, match="sample 2: slider 2"):
        dk.inverse_dynamics(params, qa, np.zeros((3, 3)), np.zeros((3, 3)))


def test_newton_failure_is_never_silent(params, monkeypatch):
    good = icaro_robot.geometric_guess
    passive = dk.build_robot(params).passive

    def poor_guess(params_, qa):
        q = good(params_, qa)
        q[:, passive] += 0.2
        return q

    monkeypatch.setattr(icaro_robot, "geometric_guess", poor_guess)
    monkeypatch.setattr(closed_chain.assembly, "MAX_NEWTON", 2)
    with pytest.raises(ClosureError, match=r"^sample 0: Newton did not close the loops"):
        dk.inverse_dynamics(params, params.workspace_center + params.c, np.zeros(3), np.zeros(3))


def test_outside_the_stroke_names_the_sample(params):
    narrow = dataclasses.replace(params, q3_range=(0.3, 1.1))
    lo = narrow.workspace_bounds[0] + narrow.c
    qa = np.array([narrow.workspace_center + narrow.c, lo])  # the low corner brings D_i near each axis
    with pytest.raises(ReachError, match=r"^sample 1: leg \d needs q3 = .* outside its stroke"):
        dk.inverse_dynamics(narrow, qa, np.zeros((2, 3)), np.zeros((2, 3)))


def test_near_a_singularity(params):
    """D_1 on leg 1's axis (q_{3,1} = 0): the closure refuses the state."""
    e = params.e / np.sqrt(2.0)
    p = np.array([0.5, e, e])  # D_1 = p + e_1 = (0.5, 0, 0)
    wide = dataclasses.replace(params, workspace_center=p, q3_range=(1e-12, 2.0))
    with pytest.raises((ReachError, ClosureError), match="sample 0"):
        dk.inverse_dynamics(wide, p + wide.c, np.zeros(3), np.zeros(3))


def test_simulation_outside_the_workspace_names_the_step(params):
    """A force that drives slider 1 out of the cube: Drake's plant follows, the engine stops there."""
    q = params.workspace_center + params.c
    q[0] = params.workspace_bounds[1][0] + params.c - 1e-3
    push = np.array([4000.0, 0.0, 0.0])
    with pytest.raises(ReachError, match=r"^sample \d+: slider 1"):
        dk.simulate(params, q, np.array([0.5, 0.0, 0.0]), lambda t, a, b: push, 1e-3, 0.2)
