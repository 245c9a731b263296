"""I.Ca.Ro.'s engine protocol (:mod:`icaro.icaro_robot.protocol`), tested once and parametrised over
every installed engine, through ``icaro.icaro_robot.engine(name)`` only.

What every engine's I.Ca.Ro. module must do, whatever its vocabulary: every call of the protocol and
its result types and shapes; bad arguments, a state outside the workspace cube or a leg's stroke, and
a singular state refused naming the argument or the sample; Newton closing the loops from a poor
start and never failing silently; the closed joint state (residual, J_c v = 0 and J_c a + γ = 0 on
the engine's own tree and by finite differences of it, the U-joints' translational mode, the
platform moving exactly as the sliders) and the same joint by joint in every engine; the inverse
dynamics as the power balance of the tree's energies, forward dynamics its inverse; a simulation
stopping at the first sample outside the workspace; running an engine loads neither the paper model
nor another engine.

Elsewhere: agreement with the paper model and between engines, forward dynamics against the paper
model's, the native closed-chain API, a mass change, the robot files' errors and the protocol from
an adapter alone in ``tests/test_engines.py``; the engines' tree primitives (J_c, γ, M a + b,
gravity, joint order) in ``tests/test_conformance.py``; what is particular to one engine (its traps,
native paths, model building, its own simulation) in ``tests/test_<engine>_engine.py``.
"""

from __future__ import annotations

import dataclasses
import re
import subprocess
import sys

import numpy as np
import pytest

from icaro import multibody
from icaro.errors import ClosureError, InputError, ReachError
from icaro.icaro_robot import closure
from icaro.icaro_robot import engine as icaro_engine
from icaro.icaro_robot.protocol import JointState, Simulation
from icaro.multibody import closed_chain
from tests.helpers import random_states, small_harmonic

ENGINES = multibody.available_engines()
OTHERS = [n for n in ENGINES if n != multibody.REFERENCE_ENGINE]
CALLS = ("inverse_dynamics", "forward_dynamics", "simulate", "joint_state", "native_inverse_dynamics")
PLATFORM_FRAMES = ("platform", "platform_D2", "platform_D3")  # three points of the platform, not collinear

each_engine = pytest.mark.parametrize("name", ENGINES)


def _states(params, n, seed):
    """Random (qa, qda, qdda): qa over the workspace cube, |qda| <= 0.6 m/s, |qdda| <= 4 m/s^2."""
    return random_states(params, n, seed, accel=4.0)


def _home(params):
    return params.workspace_center + params.c


# --- the calls ---------------------------------------------------------------------------------------

@each_engine
def test_every_call_of_the_protocol_and_its_result_types(params, name):
    e = icaro_engine(name)
    assert e.NAME == name and e is icaro_engine(name)
    for call in CALLS:
        assert callable(getattr(e, call)), call
    q, z = _home(params), np.zeros(3)
    assert type(e.joint_state(params, q)) is JointState
    sim = e.simulate(params, q, z, lambda t, a, b: z, 1e-3, 2e-3)
    assert type(sim) is Simulation and np.array_equal(sim.t, [0.0, 1e-3, 2e-3])
    assert sim.qa.shape == sim.qda.shape == sim.qdda.shape == sim.tau.shape == (3, 3)
    assert sim.q.shape == sim.v.shape == (3, 15) and sim.residual.shape == (3,)
    np.testing.assert_array_equal(sim.qa[0], q)


@each_engine
def test_running_the_engine_loads_neither_the_paper_model_nor_another_engine(name):
    others = [o for o in multibody.ENGINES if o != name]
    banned = ("icaro.paper",) + tuple(m for o in others for m in (f"icaro.multibody.{o}", f"icaro.icaro_robot.{o}",
                                                                    multibody.registry.info(o).package))
    code = (
        "import sys, numpy as np\n"
        "from icaro.icaro_robot import engine as icaro_engine\n"
        "from icaro.params import load_params\n"
        f"e = icaro_engine({name!r})\n"
        "p = load_params()\n"
        "q = p.workspace_center + p.c\n"
        "t = e.inverse_dynamics(p, q, np.zeros(3), np.zeros(3))\n"
        "e.forward_dynamics(p, q, np.zeros(3), t)\n"
        "e.native_inverse_dynamics(p, q, np.zeros(3), np.zeros(3))\n"
        "e.simulate(p, q, np.zeros(3), lambda t, a, b: np.zeros(3), 1e-3, 2e-3)\n"
        f"print({multibody.registry.info(name).package!r} in sys.modules)\n"
        f"print(','.join(m for m in sys.modules if m.startswith({banned!r})))\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    own, loaded = (proc.stdout.splitlines() + [""])[:2]
    assert own == "True"  # the engine's own package is loaded (the check sees sys.modules)
    assert loaded.strip() == "", loaded


@each_engine
def test_shapes(params, name):
    e = icaro_engine(name)
    q, z = _home(params), np.zeros(3)
    assert e.inverse_dynamics(params, q, z, z).shape == (3,)
    assert e.inverse_dynamics(params, q[None], z[None], z[None]).shape == (1, 3)
    assert e.inverse_dynamics(params, [q, q], [z, z], [z, z]).shape == (2, 3)
    assert e.forward_dynamics(params, q, z, z).shape == (3,)
    assert e.forward_dynamics(params, [q], [z], [z]).shape == (1, 3)
    native = e.native_inverse_dynamics(params, q, z, z)
    if native is not None:
        assert native.shape == (3,) and e.native_inverse_dynamics(params, [q, q], [z, z], [z, z]).shape == (2, 3)
    one = e.joint_state(params, q)
    assert one.q.shape == (15,) and one.v is None and one.a is None and one.residual.shape == ()
    two = e.joint_state(params, q, z)
    assert two.v.shape == (15,) and two.a is None
    batch = e.joint_state(params, [q, q], [z, z], [z, z])
    assert batch.q.shape == batch.v.shape == batch.a.shape == (2, 15) and batch.residual.shape == (2,)


# --- errors ------------------------------------------------------------------------------------------

def _bad_calls(params):
    """(call, arguments after params, the message's start): each argument named, each sample numbered."""
    q, z = _home(params), np.zeros(3)
    rest = lambda t, a, b: z  # noqa: E731
    return [
        ("inverse_dynamics", (np.zeros(4), z, z), r"argument 'qa': expected shape \(3,\) or \(N, 3\)"),
        ("inverse_dynamics", (q, np.zeros((2, 2)), z), r"argument 'qda': expected shape"),
        ("inverse_dynamics", ([q, q], [z, z], [z]), r"argument 'qdda': expected the same shape as 'qa' \(2, 3\)"),
        ("inverse_dynamics", ([q, q], [z, [0.0, np.nan, 0.0]], [z, z]), r"argument 'qda': non-finite value at sample 1"),
        ("inverse_dynamics", ("abc", z, z), r"argument 'qa': expected an array of numbers"),
        ("forward_dynamics", ([np.nan, 0.5, 0.5], z, z), r"argument 'qa': non-finite value at sample 0"),
        ("forward_dynamics", (q, z, [np.inf, 0.0, 0.0]), r"argument 'tau': non-finite value at sample 0"),
        ("forward_dynamics", (q, z, "x"), r"argument 'tau': expected an array of numbers"),
        ("joint_state", (q, None, z), r"argument 'qdda': needs qda as well"),
        ("joint_state", ([q, q], z), r"argument 'qda': expected the same shape as 'qa'"),
        ("simulate", ([q, q], z, rest, 1e-3, 0.01), r"arguments 'qa0', 'qda0': expected one state"),
        ("simulate", (q, z, rest, 0.0, 1.0), r"arguments 'dt', 'duration': expected a step dt > 0"),
        ("simulate", (q, z, rest, 1e-3, -1.0), r"arguments 'dt', 'duration': expected a step dt > 0"),
        ("simulate", (q, z, lambda t, a, b: np.zeros(2), 1e-3, 0.01), r"argument 'tau_of_t at step 0': expected shape"),
        ("simulate", (q, z, lambda t, a, b: [np.nan, 0.0, 0.0], 1e-3, 0.01),
         r"argument 'tau_of_t at step 0': non-finite value"),
        ("native_inverse_dynamics", (q, np.zeros(2), z), r"argument 'qda': expected shape"),
    ]


@each_engine
def test_bad_shapes_and_values_name_the_argument(params, name):
    e = icaro_engine(name)
    native = e.native_inverse_dynamics(params, _home(params), np.zeros(3), np.zeros(3)) is not None
    for call, args, message in _bad_calls(params):
        if call == "native_inverse_dynamics" and not native:
            continue
        with pytest.raises(InputError, match="^" + message):
            getattr(e, call)(params, *args)


@each_engine
def test_outside_the_workspace_names_the_sample(params, name):
    e = icaro_engine(name)
    qa, qd, qdd = _states(params, 5, seed=5)
    qa[3, 1] = params.workspace_bounds[1][1] + params.c + 0.01
    message = r"^sample 3: slider 2 at .* m is outside the workspace cube"
    for call, last in (("inverse_dynamics", qdd), ("forward_dynamics", qdd), ("native_inverse_dynamics", qdd)):
        if call == "native_inverse_dynamics" and e.native_inverse_dynamics(params, qa[0], qd[0], qdd[0]) is None:
            continue
        with pytest.raises(ReachError, match=message):
            getattr(e, call)(params, qa, qd, last)
    with pytest.raises(ReachError, match=message):
        e.joint_state(params, qa, qd)


@each_engine
def test_outside_the_stroke_names_the_sample(params, name):
    narrow = dataclasses.replace(params, q3_range=(0.3, 1.1))
    lo = narrow.workspace_bounds[0] + narrow.c
    qa = np.array([narrow.workspace_center + narrow.c, lo])  # the low corner brings D_i near each axis
    with pytest.raises(ReachError, match=r"^sample 1: leg \d needs q3 = .* outside its stroke"):
        icaro_engine(name).inverse_dynamics(narrow, qa, np.zeros((2, 3)), np.zeros((2, 3)))


@each_engine
def test_at_a_singularity_the_closure_names_the_sample(params, name):
    """D_1 on leg 1's axis (q_{3,1} = 0), after a regular sample: the closure refuses that one."""
    e = params.e / np.sqrt(2.0)
    p = np.array([0.5, e, e])  # D_1 = p + e_1 = (0.5, 0, 0)
    wide = dataclasses.replace(params, workspace_center=p, q3_range=(1e-12, 2.0))
    qa = np.array([p + wide.c + [0.0, 0.05, 0.05], p + wide.c])
    with pytest.raises(ClosureError, match=r"^sample 1: the closure is singular"):
        icaro_engine(name).inverse_dynamics(wide, qa, np.zeros((2, 3)), np.zeros((2, 3)))


# --- Newton ------------------------------------------------------------------------------------------

@each_engine
def test_newton_converges_from_a_poor_start(params, name, monkeypatch):
    """The geometric start is only a start: from passive joints off by up to 0.15 (rad, m), Newton on
    the engine's residual and Jacobian rows finds the same closed state (a mismatched row order would
    not converge); the sliders stay where they are given."""
    e = icaro_engine(name)
    _, s = closure.tree_and_structure(params, name)
    qa, qd, qdd = _states(params, 20, seed=3)
    exact = e.joint_state(params, qa, qd, qdd)
    guess, rng = closure.geometric_guess, np.random.default_rng(0)

    def poor(params_, q):
        out = guess(params_, q)
        out[:, s.dependent] += rng.uniform(-0.15, 0.15, (len(q), len(s.dependent)))
        return out

    monkeypatch.setattr(closure, "geometric_guess", poor)
    moved = e.joint_state(params, qa, qd, qdd)
    assert rng.bit_generator.state != np.random.default_rng(0).bit_generator.state  # the poor start was used
    assert np.max(moved.residual) < closed_chain.ASSEMBLY_TOLERANCE
    np.testing.assert_allclose(moved.q, exact.q, rtol=0, atol=1e-11)
    np.testing.assert_allclose(moved.v, exact.v, rtol=0, atol=1e-10)
    np.testing.assert_allclose(moved.a, exact.a, rtol=0, atol=1e-9)


@each_engine
def test_the_geometric_guess_needs_no_newton_step(params, name, monkeypatch):
    """Why every sample starts from the geometric guess: it is this robot's closed form, so Newton's
    first residual is already under the tolerance (one closure evaluation per sample, no step)."""
    tree, _ = closure.tree_and_structure(params, name)
    calls, evaluate = [], tree.closure

    def counted(q):
        calls.append(1)
        return evaluate(q)

    monkeypatch.setattr(tree, "closure", counted)
    qa, qd, qdd = _states(params, 100, seed=8)
    st = icaro_engine(name).joint_state(params, qa, qd, qdd)
    assert len(calls) == 100 and np.all(st.residual < closed_chain.ASSEMBLY_TOLERANCE)


@each_engine
def test_newton_failure_is_never_silent(params, name, monkeypatch):
    e = icaro_engine(name)
    cached = closure.tree_and_structure(params, name)
    _, s = cached
    good = closure.geometric_guess

    def bad_guess(params_, qa):  # poor on the last sample only
        q = good(params_, qa)
        q[-1, s.dependent] += 0.2
        return q

    monkeypatch.setattr(closure, "geometric_guess", bad_guess)
    monkeypatch.setattr(closed_chain.assembly, "MAX_NEWTON", 2)
    q, z = _home(params), np.zeros(3)
    with pytest.raises(ClosureError, match=r"^sample 0: Newton did not close the loops"):
        e.inverse_dynamics(params, q, z, z)
    with pytest.raises(ClosureError, match=r"^sample 1: Newton did not close the loops"):
        e.joint_state(params, [q, q + 0.01], [z, z])
    assert closure.tree_and_structure(params, name) == cached  # the cache is not spoiled by a failure


# --- the closed joint state --------------------------------------------------------------------------

@each_engine
def test_closure_on_random_states_and_along_a_trajectory(params, name):
    """Closed to round-off; the sliders exactly as given; the U-joints in the translational mode
    (q4 = -q2, q5 = 0 on every leg, joints in the URDF's order)."""
    e = icaro_engine(name)
    _, s = closure.tree_and_structure(params, name)
    for qa, qd, qdd in (_states(params, 200, seed=1), small_harmonic(params, np.linspace(0.0, 1.0, 201))):
        st = e.joint_state(params, qa, qd, qdd)
        assert st.q.shape == (len(qa), 15) and np.all(st.residual < 1e-12)
        for x, given in ((st.q, qa), (st.v, qd), (st.a, qdd)):
            np.testing.assert_array_equal(x[:, s.coordinates], given)
        q = st.q.reshape(-1, 3, 5)
        np.testing.assert_allclose(q[..., 3], -q[..., 1], rtol=0, atol=1e-12)
        np.testing.assert_allclose(q[..., 4], 0.0, rtol=0, atol=1e-12)


@each_engine
def test_velocity_and_acceleration_satisfy_the_constraint(params, name):
    """On the engine's own tree: r = 0, J_c v = 0, J_c a + γ = 0; and, independent of the drift, the
    welds' relative velocity stays zero along the motion: d/dt (J_c v) = 0 by central differences."""
    qa, qd, qdd = _states(params, 200, seed=2)
    st = icaro_engine(name).joint_state(params, qa, qd, qdd)
    tree, _ = closure.tree_and_structure(params, name)
    h = 1e-6
    for k in range(200):
        q, v, a = st.q[k], st.v[k], st.a[k]
        r, J = tree.closure(q)
        assert np.max(np.abs(r)) < 1e-12
        assert np.max(np.abs(J @ v)) < 1e-12
        assert np.max(np.abs(J @ a + tree.drift(q, v))) < 1e-11
        if k % 20 == 0:
            ends = [tree.closure(q + sg * h * v + 0.5 * h * h * a)[1] @ (v + sg * h * a) for sg in (1, -1)]
            np.testing.assert_allclose((ends[0] - ends[1]) / (2 * h), 0.0, atol=1e-6)


@each_engine
def test_the_platform_moves_exactly_as_the_sliders(params, name):
    """The robot is Cartesian (docs/model.md 2): the platform at p = q_a - c(1, 1, 1), never turning
    (three of its points keep their offsets), with velocity q̇_a and acceleration q̈_a (central
    differences of the engine's frame positions along the closed motion; round-off ~2e-10 and 1e-7)."""
    qa, qd, qdd = _states(params, 200, seed=1)
    st = icaro_engine(name).joint_state(params, qa, qd, qdd)
    tree, _ = closure.tree_and_structure(params, name)
    P = np.array([tree.frame_positions(q, PLATFORM_FRAMES) for q in st.q])
    np.testing.assert_allclose(P[:, 0], qa - params.c, rtol=0, atol=1e-12)
    offsets = P - P[:, :1]
    np.testing.assert_allclose(offsets, np.broadcast_to(offsets[0], offsets.shape), rtol=0, atol=1e-12)
    assert np.min(np.linalg.norm(offsets[0, 1:], axis=1)) > 0.05

    def path(k, t):
        return tree.frame_positions(st.q[k] + t * st.v[k] + 0.5 * t * t * st.a[k], PLATFORM_FRAMES)

    for k in range(0, 200, 10):
        np.testing.assert_allclose((path(k, 1e-6) - path(k, -1e-6)) / 2e-6, np.tile(qd[k], (3, 1)), atol=1e-8)
        np.testing.assert_allclose((path(k, 1e-4) - 2 * path(k, 0.0) + path(k, -1e-4)) / 1e-8,
                                   np.tile(qdd[k], (3, 1)), atol=1e-6)


@pytest.mark.parametrize("name", OTHERS)
def test_joint_state_is_the_reference_engine_s_joint_by_joint(params, name):
    """Same tree, same URDF order (by joint name): q, v, a of every engine's closure agree with the
    reference engine's (measured: 1e-14)."""
    qa, qd, qdd = _states(params, 100, seed=4)
    a = icaro_engine(name).joint_state(params, qa, qd, qdd)
    b = icaro_engine(multibody.REFERENCE_ENGINE).joint_state(params, qa, qd, qdd)
    for x, y in zip(a[:3], b[:3]):
        np.testing.assert_allclose(x, y, rtol=0, atol=1e-12)


# --- dynamics ----------------------------------------------------------------------------------------

@each_engine
def test_energy_balance_of_inverse_dynamics(params, name):
    """Power of the motors = d/dt (kinetic + potential energy), the energies from the engine's tree
    (½ vᵀ M v and U) along the closed motion, d/dt by central differences (h = 1e-5)."""
    e = icaro_engine(name)
    tree, _ = closure.tree_and_structure(params, name)
    t = np.linspace(0.2, 1.2, 101)
    qa, qd, qdd = small_harmonic(params, t)
    power = np.sum(e.inverse_dynamics(params, qa, qd, qdd) * qd, axis=1)

    def energy(tt):
        st = e.joint_state(params, *small_harmonic(params, tt)[:2])
        return np.array([0.5 * v @ tree.mass_matrix(q) @ v + tree.potential_energy(q) for q, v in zip(st.q, st.v)])

    h = 1e-5
    dE = (energy(t + h) - energy(t - h)) / (2 * h)
    assert np.max(np.abs(power - dE)) < 1e-6 * np.max(np.abs(power))


@each_engine
def test_forward_dynamics_inverts_the_engine_s_own_inverse_dynamics(params, name):
    e = icaro_engine(name)
    qa, qd, qdd = _states(params, 1000, seed=4)
    tau = e.inverse_dynamics(params, qa, qd, qdd)
    np.testing.assert_allclose(e.forward_dynamics(params, qa, qd, tau), qdd, rtol=0, atol=1e-11)
    np.testing.assert_allclose(e.forward_dynamics(params, qa[7], qd[7], tau[7]), qdd[7], rtol=0, atol=1e-11)


# --- simulation --------------------------------------------------------------------------------------

@each_engine
def test_a_simulation_leaving_the_workspace_stops_at_the_first_sample_outside(params, name):
    """A force that drives slider 1 out of the cube: the engine's plant follows, the simulation stops
    at the first sample outside and names it (one sample earlier it runs, inside the cube)."""
    q = _home(params)
    q[0] = params.workspace_bounds[1][0] + params.c - 1e-3
    v, dt = np.array([0.5, 0.0, 0.0]), 1e-3
    e = icaro_engine(name)

    def push(t, a, b):
        return np.array([4000.0, 0.0, 0.0])

    with pytest.raises(ReachError, match=r"^sample \d+: slider 1 at .* outside the workspace cube") as err:
        e.simulate(params, q, v, push, dt, 0.2)
    k = int(re.match(r"sample (\d+)", str(err.value)).group(1))
    assert k >= 1
    inside = e.simulate(params, q, v, push, dt, (k - 1) * dt)
    assert inside.qa.shape == (k, 3) and inside.qa[-1, 0] <= params.workspace_bounds[1][0] + params.c
