"""The MuJoCo engine: agreement with the paper's model and with the Pinocchio engine, forward
dynamics, MuJoCo's own simulation, the traps of MuJoCo on this closed chain (each pinned by a test
that fails if its workaround is removed), and the native mj_inverse finding."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from icaro.icaro_robot import engine as icaro_engine  # noqa: E402
import icaro.multibody as mb  # noqa: E402
import icaro.icaro_robot.mujoco as mj  # noqa: E402
from icaro import paper  # noqa: E402
from icaro.errors import ClosureError, InputError, ReachError  # noqa: E402
from icaro.multibody import closed_chain  # noqa: E402
from icaro.icaro_robot import closure as icaro_robot  # noqa: E402
from icaro.icaro_robot import mujoco as dynamics_mod  # noqa: E402
from icaro.multibody.mujoco import mechanism as mechanism_mod  # noqa: E402
from icaro.icaro_robot import mujoco as model_mod  # noqa: E402
from icaro.icaro_robot.urdf_writer import urdf_text, yaml_text  # noqa: E402
from icaro.validation.cases import load_cases  # noqa: E402
from tests.helpers import random_states  # noqa: E402

N_RANDOM = 1000


def _relative(tau_a, tau_b):
    """max|Δτ| / max|τ| per axis."""
    return np.max(np.abs(tau_a - tau_b), axis=0) / np.max(np.abs(tau_b), axis=0)


@pytest.fixture(scope="module")
def random_set(params):
    qa, qd, qdd = random_states(params, N_RANDOM, seed=20261214)
    return qa, qd, qdd, paper.inverse_dynamics(params, qa, qd, qdd).total, mj.inverse_dynamics(params, qa, qd, qdd)


@pytest.fixture(scope="module")
def harmonic_case(params):
    tr = load_cases(["harmonic"])[0].trajectory(params)
    return tr.qa, tr.qda, tr.qdda


# --- the engine protocol -----------------------------------------------------------------------------

def test_the_registry_returns_this_engine_with_every_call_of_the_protocol():
    eng = icaro_engine("mujoco")
    assert eng is mj and eng.NAME == "mujoco" and "mujoco" in mb.available_engines()
    for call in ("inverse_dynamics", "forward_dynamics", "simulate", "joint_state", "native_inverse_dynamics"):
        assert callable(getattr(eng, call)), call


def test_the_model_is_compiled_once_per_parameter_set(params):
    assert mj.build_model(params) is mj.build_model(params)
    robot = mj.build_model(params)
    assert robot.model.nq == robot.model.nv == 15 and robot.model.neq == 2
    assert robot.model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    assert np.array_equal(robot.model.opt.gravity, params.gravity)


def test_running_the_engine_loads_neither_the_paper_model_nor_another_engine():
    code = (
        "import sys, numpy as np\n"
        "from icaro.icaro_robot import engine as icaro_engine\n"
        "from icaro.params import load_params\n"
        "e = icaro_engine('mujoco')\n"
        "p = load_params()\n"
        "q = p.workspace_center + p.c\n"
        "t = e.inverse_dynamics(p, q, np.zeros(3), np.zeros(3))\n"
        "e.forward_dynamics(p, q, np.zeros(3), t)\n"
        "e.native_inverse_dynamics(p, q, np.zeros(3), np.zeros(3))\n"
        "e.simulate(p, q, np.zeros(3), lambda t, a, b: np.zeros(3), 1e-3, 2e-3)\n"
        "print(','.join(m for m in sys.modules if m.startswith(('icaro.paper', 'pinocchio', 'pydrake',"
        " 'icaro.multibody.pinocchio', 'icaro.multibody.drake'))))\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert proc.stdout.strip() == ""


# --- agreement with the paper's model and with Pinocchio ---------------------------------------------

def test_agrees_with_the_paper_model_on_random_states(random_set):
    *_, tau_paper, tau_mj = random_set
    eps = _relative(tau_mj, tau_paper)
    print(f"\nmujoco vs paper, {N_RANDOM} random states: {eps}")
    assert np.all(eps < 1e-9), eps


def test_agrees_with_the_pinocchio_engine_on_random_states(params, random_set):
    pm = pytest.importorskip("icaro.icaro_robot.pinocchio")
    qa, qd, qdd, _, tau_mj = random_set
    eps = _relative(tau_mj, pm.inverse_dynamics(params, qa, qd, qdd))
    print(f"\nmujoco vs pinocchio, {N_RANDOM} random states: {eps}")
    assert np.all(eps < 1e-9), eps


def test_agrees_with_both_along_the_harmonic_validation_case(params, harmonic_case):
    pm = pytest.importorskip("icaro.icaro_robot.pinocchio")
    qa, qd, qdd = harmonic_case
    tau_mj = mj.inverse_dynamics(params, qa, qd, qdd)
    eps_paper = _relative(tau_mj, paper.inverse_dynamics(params, qa, qd, qdd).total)
    eps_pin = _relative(tau_mj, pm.inverse_dynamics(params, qa, qd, qdd))
    print(f"\nharmonic case, {len(qa)} samples: mujoco vs paper {eps_paper}, vs pinocchio {eps_pin}")
    assert np.all(eps_paper < 1e-9) and np.all(eps_pin < 1e-9), (eps_paper, eps_pin)


def test_joint_state_matches_pinocchio_joint_by_joint(params):
    """Same tree, same URDF order (by joint name): q, v, a of the two engines' closures agree."""
    pin = pytest.importorskip("pinocchio")
    pm = pytest.importorskip("icaro.icaro_robot.pinocchio")
    assert list(mj.build_model(params).joint_names) == list(pin.buildModelFromXML(urdf_text(params)).names)[1:]
    qa, qd, qdd = random_states(params, 100, seed=7)
    a, b = mj.joint_state(params, qa, qd, qdd), pm.joint_state(params, qa, qd, qdd)
    for x, y in ((a.q, b.q), (a.v, b.v), (a.a, b.a)):
        np.testing.assert_allclose(x, y, rtol=0, atol=1e-10)
    assert np.max(a.residual) < closed_chain.ASSEMBLY_TOLERANCE
    one = mj.joint_state(params, qa[0])
    assert one.q.shape == (15,) and one.v is None and one.a is None and one.residual.shape == ()


def test_a_one_percent_mass_change_is_detected(params, random_set):
    qa, qd, qdd, tau_paper, _ = random_set
    heavier = params.with_body("link2", mass=1.01 * params.body("link2").mass)
    assert np.max(_relative(mj.inverse_dynamics(heavier, qa[:200], qd[:200], qdd[:200]), tau_paper[:200])) > 1e-4


# --- Newton, when the guess is not exact -------------------------------------------------------------

def test_newton_closes_the_loops_from_a_perturbed_guess(params, monkeypatch):
    qa, qd, qdd = random_states(params, 20, seed=3)
    exact = mj.joint_state(params, qa, qd, qdd)
    guess = icaro_robot.geometric_guess
    rng = np.random.default_rng(0)
    passive = np.zeros(15)
    passive[mj.build_model(params).passive] = 1.0  # q_a stays where it is given

    def perturbed(p, q):
        return guess(p, q) + rng.uniform(-0.02, 0.02, (len(q), 15)) * passive

    monkeypatch.setattr(icaro_robot, "geometric_guess", perturbed)
    moved = mj.joint_state(params, qa, qd, qdd)
    np.testing.assert_allclose(moved.q, exact.q, rtol=0, atol=1e-11)
    np.testing.assert_allclose(moved.a, exact.a, rtol=0, atol=1e-9)
    monkeypatch.setattr(closed_chain.assembly, "MAX_NEWTON", 1)
    with pytest.raises(ClosureError, match="sample 0: Newton did not close"):
        mj.joint_state(params, qa, qd, qdd)


def test_a_half_turn_at_a_weld_is_not_a_closed_loop(params):
    """½ vee(W − Wᵀ) is sin θ times the axis: zero for a half-turn too. The closure's weld error is
    not: sites at one point, one of them turned by π about any axis, is far from closed."""
    st = mj.joint_state(params, params.workspace_center + params.c)
    robot = mj.build_model(params)
    d = mujoco.MjData(robot.model)
    d.qpos[robot.qpos_index] = st.q
    mujoco.mj_kinematics(robot.model, d)
    ids = [s for pair in robot.closure_sites for s in pair]
    xpos, xmat = d.site_xpos[ids][None].copy(), d.site_xmat[ids][None].copy()
    assert dynamics_mod.weld_error(xpos, xmat)[0] < 1e-12
    axis = np.array([1.0, 2.0, -0.5]) / np.linalg.norm([1.0, 2.0, -0.5])
    half_turn = 2.0 * np.outer(axis, axis) - np.eye(3)  # rotation by π about axis
    xmat[0, 1] = (half_turn @ xmat[0, 1].reshape(3, 3)).ravel()  # platform-side site of weld 0
    assert np.max(np.abs(dynamics_mod.weld_residual(xpos, xmat))) < 1e-12
    assert dynamics_mod.weld_error(xpos, xmat)[0] == pytest.approx(2.0)


# --- forward dynamics and simulation -----------------------------------------------------------------

def test_forward_dynamics_round_trips_the_paper_forces(params, random_set):
    qa, qd, qdd, tau_paper, _ = random_set
    back = mj.forward_dynamics(params, qa, qd, tau_paper)
    print(f"\nforward round trip, max |q̈ error|: {np.max(np.abs(back - qdd)):.3g} m/s^2")
    np.testing.assert_allclose(back, qdd, rtol=0, atol=1e-11)
    assert mj.forward_dynamics(params, qa[0], qd[0], tau_paper[0]).shape == (3,)


def test_simulation_follows_the_paper_feedforward_along_the_harmonic_case(params):
    """The paper's τ(t) along its harmonic case, open loop, through MuJoCo's RK4 with stiff welds.

    Tolerance: the welds are soft by construction (time constant 0.5 ms): they sag by
    about g τ² ~ 3e-8 m under the load and the slider error builds up as a drift; measured
    about 0.05 µm after 1 s at dt = 0.5 ms, gated at 1 µm (a 1 % mass error would give far more).
    """
    case = load_cases(["harmonic"])[0].motion
    amp = np.asarray(case["amplitude"], dtype=float)
    omega = case["peak_speed"] / amp
    home = params.workspace_center + params.c

    def motion(t):
        s, c = np.sin(omega * t), np.cos(omega * t)
        return home + amp * s, amp * omega * c, -amp * omega**2 * s

    def tau_of_t(t, qa, qda):
        return paper.inverse_dynamics(params, *motion(t)).total

    dt, duration = 5e-4, 1.0
    sim = mj.simulate(params, *motion(0.0)[:2], tau_of_t, dt, duration)
    ref_q = np.array([motion(t)[0] for t in sim.t])
    deviation = np.max(np.abs(sim.qa - ref_q))
    print(f"\nsimulate (RK4, dt {dt * 1e3:g} ms, {duration:g} s): slider deviation {deviation * 1e6:.3f} um, "
          f"weld residual start {sim.residual[0]:.2g}, max {np.max(sim.residual):.2g}")
    assert sim.q.shape == (len(sim.t), 15) and np.array_equal(sim.q[:, mj.build_model(params).actuated], sim.qa)
    assert sim.residual[0] < 1e-12
    assert deviation < 1e-6
    assert np.max(sim.residual) < 1e-6
    np.testing.assert_allclose(sim.tau[0], tau_of_t(dt / 2, None, None))  # the midpoint sample


# --- the traps ---------------------------------------------------------------------------------------

def test_trap_static_fusing_merges_the_closure_frames_and_massless_leaves_do_not_compile(params):
    """(1) MuJoCo's default compiler fuses fixed bodies (platform and closure frames into leg1_D),
    and a moving body without mass does not compile; the engine keeps the frames (fusestatic off)
    and moves a third of the platform's inertia across each weld."""
    u, y = urdf_text(params), yaml_text(params)
    with pytest.raises(ValueError, match="mass and inertia of moving bodies"):
        mujoco.MjSpec.from_string(u).compile()  # MuJoCo's defaults on the URDF as it is
    with pytest.raises(ValueError, match="mass and inertia of moving bodies"):
        model_mod.spec_from_text(u, y, params.gravity, move_inertia=False).compile()
    fused = mujoco.MjSpec.from_string(u)
    for name in ("leg2_D", "leg3_D"):
        fused.body(name).mass, fused.body(name).explicitinertial = 1.0, True
        fused.body(name).fullinertia = [1.0, 1.0, 1.0, 0.0, 0.0, 0.0]
    fused_model = fused.compile()
    robot = mj.build_model(params)
    for frame in ("platform", "platform_D2", "platform_D3"):
        assert mujoco.mj_name2id(fused_model, mujoco.mjtObj.mjOBJ_BODY, frame) == -1  # merged by default
        assert mujoco.mj_name2id(robot.model, mujoco.mjtObj.mjOBJ_BODY, frame) >= 0   # kept by the engine
    m_p = params.body("platform").mass
    for name in ("platform", "leg2_D", "leg3_D"):
        assert robot.model.body(name).mass[0] == pytest.approx(m_p / 3, rel=1e-15)


def test_trap_a_body_based_weld_takes_its_pose_from_qpos0(params):
    """(2) At an assembled state MuJoCo's own weld error (efc_pos) is round-off for the engine's
    site welds, and large for body-based welds, whose relative pose MuJoCo took at qpos0 = 0."""
    st = mj.joint_state(params, random_states(params, 5, seed=11)[0])
    body_welded = model_mod.spec_from_text(urdf_text(params), yaml_text(params), params.gravity,
                                           site_welds=False).compile()

    def weld_error(model, q):
        d = mujoco.MjData(model)
        d.qpos[:] = q
        mujoco.mj_forward(model, d)
        return np.max(np.abs(d.efc_pos[d.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY]))

    robot = mj.build_model(params)
    site_err = max(weld_error(robot.model, q) for q in st.q)
    body_err = min(weld_error(body_welded, q) for q in st.q)
    print(f"\nweld error at assembled states: site welds {site_err:.2g}, body welds {body_err:.2g} (m / rad)")
    assert site_err < 1e-12
    assert body_err > 1e-3


def test_trap_mj_rne_needs_the_com_stages(params):
    """(3) mj_rne (and mj_jacDot) on stale com-position / com-velocity stages return wrong numbers
    without an error; MuJoCo's tree (the engine's, :mod:`.mechanism`) runs mj_comPos and mj_comVel
    on each state first."""
    tree, _ = icaro_robot.tree_and_structure(params, "mujoco")
    m = tree.model
    qa, qd, qdd = random_states(params, 2, seed=5)
    s = icaro_robot.closed_motion("mujoco", params, qa, qd, qdd)
    assert np.array_equal(tree.dof, np.arange(m.nv))  # I.Ca.Ro.'s tree: MuJoCo's order is the URDF's
    engine = [tree.inverse_dynamics(s.q[k], s.v[k], s.a[k]) for k in range(2)]
    drift = tree.drift(s.q[1], s.v[1])

    def truth(k):  # MuJoCo's full pipeline on a fresh MjData: M a + qfrc_bias
        d = mujoco.MjData(m)
        d.qpos[:], d.qvel[:] = s.q[k], s.v[k]
        mujoco.mj_forward(m, d)
        M = np.empty((m.nv, m.nv))
        mujoco.mj_fullM(m, d, M)
        return M @ s.a[k] + d.qfrc_bias

    # an MjData as a user would reuse it: last evaluated at sample 0, then sample 1 and kinematics only
    d = mujoco.MjData(m)
    d.qpos[:], d.qvel[:] = s.q[0], s.v[0]
    mujoco.mj_forward(m, d)
    d.qpos[:], d.qvel[:], d.qacc[:] = s.q[1], s.v[1], s.a[1]
    mujoco.mj_kinematics(m, d)
    stale = np.empty(m.nv)
    mujoco.mj_rne(m, d, 1, stale)
    stale_drift = mechanism_mod.Workspace(tree.closure_sites, m, d).closure_bias()

    scale = np.max(np.abs(truth(1)))
    err_engine = max(np.max(np.abs(engine[k] - truth(k))) for k in range(2)) / scale
    err_stale = np.max(np.abs(stale - truth(1))) / scale
    print(f"\nmj_rne on stale stages: {err_stale:.2g} relative error; as the engine calls it: {err_engine:.2g}")
    assert err_engine < 1e-12
    assert err_stale > 1e-3
    assert np.max(np.abs(stale_drift - drift)) > 1e-3 * np.max(np.abs(drift))


# --- the native answer: a finding --------------------------------------------------------------------

def test_native_mj_inverse_is_far_from_the_closed_chain_forces(params, random_set):
    qa, qd, qdd, tau_paper, tau_mj = random_set
    native = mj.native_inverse_dynamics(params, qa[:200], qd[:200], qdd[:200])
    eps = _relative(native, tau_mj[:200])
    home = params.workspace_center + params.c
    at_home = (mj.native_inverse_dynamics(params, home, np.zeros(3), np.zeros(3)),
               mj.inverse_dynamics(params, home, np.zeros(3), np.zeros(3)))
    print(f"\nnative mj_inverse relative error {eps}; at home {at_home[0]} N instead of {at_home[1]} N")
    assert np.all(eps > 0.1), eps


# --- errors ------------------------------------------------------------------------------------------

def test_bad_input_is_a_clear_error(params):
    home = params.workspace_center + params.c
    with pytest.raises(InputError, match="argument 'qda'"):
        mj.inverse_dynamics(params, home, np.zeros(4), np.zeros(3))
    with pytest.raises(InputError, match="argument 'qa'"):
        mj.forward_dynamics(params, [np.nan, 0.5, 0.5], np.zeros(3), np.zeros(3))
    with pytest.raises(InputError, match="qdda"):
        mj.joint_state(params, home, None, np.zeros(3))
    with pytest.raises(ReachError, match="sample 1: slider 2"):
        mj.inverse_dynamics(params, [home, home + [0.0, 1.0, 0.0]], np.zeros((2, 3)), np.zeros((2, 3)))
    with pytest.raises(InputError, match="dt"):
        mj.simulate(params, home, np.zeros(3), lambda t, a, b: np.zeros(3), 0.0, 1.0)
    with pytest.raises(InputError, match="tau_of_t at step 0"):
        mj.simulate(params, home, np.zeros(3), lambda t, a, b: np.zeros(2), 1e-3, 1e-2)


def test_bad_robot_files_are_a_clear_error(params):
    from icaro.errors import ParamsError

    u, y, g = urdf_text(params), yaml_text(params), params.gravity
    with pytest.raises(ParamsError, match="no <robot> element"):
        mj.robot_from_text("<foo/>", y, g)
    with pytest.raises(ParamsError, match="key 'type' is missing; expected closed_loop, type and name_mot"):
        mj.robot_from_text(u, "closed_loop: []\n", g)
    with pytest.raises(ParamsError, match="closure frame 'platform_D9'"):
        mj.robot_from_text(u, y.replace("platform_D3", "platform_D9"), g)
    with pytest.raises(ParamsError, match="actuated joint 'leg9_q1'"):
        mj.robot_from_text(u, y.replace("leg3_q1", "leg9_q1"), g)
