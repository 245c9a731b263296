"""The Drake engine's particulars (icaro.icaro_robot.drake): its model (the committed URDF, built once
per parameter set; its plant's vectors mapped to the URDF's joint order by name), its own simulation
(the discrete SAP plant with compliant welds, first order in the step), the share of the platform's
inertia changing no actuator force, and each of Drake's traps pinned by a test that fails if its
workaround is removed (the floating base, gravity, the force elements, spatial vectors' order, the
massless leaves on the SAP plant). (The engine protocol every engine meets is in
tests/test_icaro_protocol.py; agreement with the paper model and the other engines, forward dynamics,
the native finding and the robot files' errors in tests/test_engines.py; its tree primitives in
tests/test_conformance.py.)"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pydrake")

from pydrake.multibody.parsing import Parser  # noqa: E402
from pydrake.multibody.plant import MultibodyPlant  # noqa: E402
from pydrake.multibody.tree import JacobianWrtVariable, MultibodyForces  # noqa: E402
from pydrake.systems.analysis import Simulator  # noqa: E402

import icaro.icaro_robot.drake as dk  # noqa: E402
from icaro import paper  # noqa: E402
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


@pytest.fixture(scope="module")
def compared(params):
    qa, qd, qdd = random_states(params, N_RANDOM, seed=20130185)
    return qa, qd, qdd, dk.inverse_dynamics(params, qa, qd, qdd), _paper(params, qa, qd, qdd)


# --- its model ---------------------------------------------------------------------------------------

def test_the_model_is_the_committed_urdf(params):
    """For the reference set the engine's texts are the committed urdf/icaro.urdf and .yaml; its
    robot is built once per parameter set."""
    assert dk.build_robot(params) is dk.build_robot(params)
    root = Path(__file__).resolve().parents[1] / "urdf"
    urdf, sidecar = ddynamics._urdf_and_yaml(params)
    assert urdf == (root / "icaro.urdf").read_text(encoding="utf-8")
    assert sidecar == (root / "icaro.yaml").read_text(encoding="utf-8")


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
