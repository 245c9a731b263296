"""The MuJoCo engine's particulars (icaro.icaro_robot.mujoco): its compiled model (once per parameter
set, contacts off, gravity from the parameters, joints in the URDF's order), its weld error (a
half-turn is not closed), its own simulation (MuJoCo's RK4 with soft, stiff welds along the paper's
feedforward), the traps of MuJoCo on this closed chain (each pinned by a test that fails if its
workaround is removed), and what its native mj_inverse computes. (The engine protocol every engine
meets is in tests/test_icaro_protocol.py; agreement with the paper model and the other engines,
forward dynamics, the native finding and the robot files' errors in tests/test_engines.py; its tree
primitives in tests/test_conformance.py.)"""

from __future__ import annotations

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

import icaro.icaro_robot.mujoco as mj  # noqa: E402
from icaro import paper  # noqa: E402
from icaro.icaro_robot import closure as icaro_robot  # noqa: E402
from icaro.icaro_robot import mujoco as dynamics_mod  # noqa: E402
from icaro.multibody.mujoco import tree as mechanism_mod  # noqa: E402
from icaro.icaro_robot import mujoco as model_mod  # noqa: E402
from icaro.icaro_robot.urdf_writer import urdf_text, yaml_text  # noqa: E402
from icaro.validation.cases import load_cases  # noqa: E402
from tests.helpers import random_states  # noqa: E402


def _relative(tau_a, tau_b):
    """max|Δτ| / max|τ| per axis."""
    return np.max(np.abs(tau_a - tau_b), axis=0) / np.max(np.abs(tau_b), axis=0)


# --- the compiled model ------------------------------------------------------------------------------

def test_the_model_is_compiled_once_per_parameter_set(params):
    assert mj.build_model(params) is mj.build_model(params)
    robot = mj.build_model(params)
    assert robot.model.nq == robot.model.nv == 15 and robot.model.neq == 2
    assert robot.model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    assert np.array_equal(robot.model.opt.gravity, params.gravity)
    assert list(robot.joint_names) == list(icaro_robot.description(params).joint_names)  # the URDF's order


# --- its weld error ----------------------------------------------------------------------------------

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


# --- its simulation ----------------------------------------------------------------------------------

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
    without an error; MuJoCo's tree (the engine's, ``icaro.multibody.mujoco.tree``) runs mj_comPos and mj_comVel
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


# --- the native answer: what mj_inverse computes -----------------------------------------------------

def test_native_mj_inverse_is_each_leg_s_tree_the_soft_welds_carrying_almost_nothing(params):
    """mj_inverse at the exact closed-chain state: MuJoCo's soft welds hold to round-off there, so its
    inverse constraint model gives them (almost) no force, and qfrc_inverse at the sliders is the
    tree's own M a + b (each leg with its third of the platform, :func:`robot_from_text`), to 1e-6 of
    it (measured 7e-8: the welds' residual force), far (order one) from the closed chain's."""
    qa, qd, qdd = random_states(params, 200, seed=20261214, accel=4.0)
    native = mj.native_inverse_dynamics(params, qa, qd, qdd)
    robot = mj.build_model(params)
    m, idx = robot.model, robot.qpos_index
    motion = icaro_robot.closed_motion("mujoco", params, qa, qd, qdd)
    tree = np.empty_like(native)
    for k in range(len(qa)):
        d = mujoco.MjData(m)
        d.qpos[idx], d.qvel[idx] = motion.q[k], motion.v[k]
        mujoco.mj_forward(m, d)
        M = np.empty((m.nv, m.nv))
        mujoco.mj_fullM(m, d, M)
        qacc = np.zeros(m.nv)
        qacc[idx] = motion.a[k]
        tree[k] = (M @ qacc + d.qfrc_bias)[robot.actuated_dof]
    eps_tree, eps_closed = _relative(native, tree), _relative(native, mj.inverse_dynamics(params, qa, qd, qdd))
    print(f"\nnative mj_inverse against the tree's M a + b {eps_tree}, against the closed chain {eps_closed}")
    assert np.all(eps_tree < 1e-6) and np.max(eps_tree) > 0.0  # the welds do carry a little
    assert np.all(eps_closed > 0.1)
