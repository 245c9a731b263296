"""Model and data apart (issue 27, item 3): a loaded robot is immutable, the working buffers are an
evaluator its caller owns, so two threads checking robots give bitwise the numbers of one run after
the other; and the case that this design avoids, two threads writing into one evaluator, is shown
to corrupt them (the test that the thread tests can fail).

Threads switch at every opportunity here (``sys.setswitchinterval(1e-6)``, a barrier at the start):
an engine's primitive is several calls (Pinocchio's ``computeJointJacobians`` then a
``updateFramePlacement`` per frame, MuJoCo's ``mj_kinematics`` then ``mj_jacSite``, Drake's
``SetPositions`` then ``CalcJacobianSpatialVelocity``), and the interpreter lets another thread run
between any two of them: if that thread writes the same ``pin.Data`` / ``MjData`` / Context, the
first thread reads the other's state.
"""

from __future__ import annotations

import sys
import threading
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

from icaro import multibody
from icaro.check import motions
from icaro.check.run import run_check
from icaro.multibody import closed_chain as cc
from icaro.multibody.mechanism import load_mechanism, tree_model
from icaro.multibody.tree import per_thread

ROBOTS = Path(__file__).resolve().parents[1] / "robots"
ENGINES = tuple(e for e in multibody.ENGINES if multibody.is_available(e))


@pytest.fixture(scope="module")
def mechanisms():
    return {n: load_mechanism(ROBOTS / f"{n}.urdf", gravity=(0.0, 0.0, -9.81)) for n in ("four_bar", "five_bar_3d")}


@pytest.fixture
def switch_often():
    before = sys.getswitchinterval()
    sys.setswitchinterval(1e-6)
    yield
    sys.setswitchinterval(before)


def _in_threads(jobs):
    """Every job in a thread of its own, started together (a barrier); their results in order."""
    barrier = threading.Barrier(len(jobs))

    def run(job):
        barrier.wait()
        return job()

    with ThreadPoolExecutor(len(jobs)) as pool:
        return list(pool.map(run, jobs))


def _check_numbers(result):
    """Every engine's closed states, τ and native findings of a :func:`run_check` result."""
    out = []
    for name in sorted(result.engines):
        r = result.engines[name]
        out += [r.motion.q.ravel(), r.motion.v.ravel(), r.inverse.tau.ravel(), [r.round_trip, r.native_max_error]]
    return np.concatenate(out)


def test_two_threads_checking_two_robots_give_the_numbers_of_one_after_the_other(mechanisms, switch_often):
    """``icaro check`` (every installed engine, their native inverse dynamics and mass matrices) on the
    four-bar and the spatial five-bar, each robot in two threads at once: bitwise the sequential numbers.
    Under the old design (``load_tree`` cached, handing one evaluator to every caller) the two threads
    of one robot wrote into one ``pin.Data`` / ``MjData`` / Context: the shared case below."""
    names = ("four_bar", "five_bar_3d", "four_bar", "five_bar_3d")
    motion = {n: motions.harmonic(m, samples=15, duration=0.5) for n, m in mechanisms.items()}

    def check(n):
        return _check_numbers(run_check(mechanisms[n], motion[n], engines=ENGINES, native_duration=0))

    alone = {n: check(n) for n in set(names)}
    together = _in_threads([lambda n=n: check(n) for n in names])
    for n, got in zip(names, together):
        np.testing.assert_array_equal(got, alone[n], err_msg=n)


def _primitives(tree, states):
    """r, J_c, γ and τ of ``tree`` at every (q, v, a) of ``states``, end to end."""
    out = []
    for q, v, a in states:
        r, J = tree.closure(q)
        out += [r, J.ravel(), tree.drift(q, v), tree.inverse_dynamics(q, v, a)]
    return np.concatenate(out)


@pytest.mark.parametrize("engine", ENGINES)
def test_threads_with_their_own_evaluators_agree_and_a_shared_evaluator_corrupts(mechanisms, engine, switch_often):
    """The five-bar's primitives along two closed motions (2000 states each), in two threads at once:
    each thread with its own evaluator (``tree_model``, what every caller does) gives bitwise the
    sequential numbers; both threads on one evaluator (what the cached ``load_tree`` handed out
    before) do not (tried up to 5 times: the interleaving is the scheduler's; measured, it corrupts
    10 times in 10)."""
    m = mechanisms["five_bar_3d"]
    tree = tree_model(m.description, engine)
    states = []
    for amplitude in (0.05, 0.1):
        motion = motions.harmonic(m, samples=100, duration=0.5, amplitude=amplitude)
        closed = cc.close_motion(tree, m.structure, m.home, motion.q_c, motion.qd_c, motion.qdd_c)
        states.append(list(zip(closed.q, closed.v, closed.a)) * 20)
    alone = [_primitives(tree, s) for s in states]
    own = _in_threads([lambda s=s: _primitives(tree_model(m.description, engine), s) for s in states])
    for got, ref in zip(own, alone):
        np.testing.assert_array_equal(got, ref)
    for _ in range(5):
        shared = tree_model(m.description, engine)
        got = _in_threads([lambda s=s: _primitives(shared, s) for s in states])
        if any(not np.array_equal(g, ref) for g, ref in zip(got, alone)):
            return
    pytest.fail(f"{engine}: two threads writing into one evaluator gave the sequential numbers 5 times")


@pytest.mark.parametrize("engine", ENGINES)
def test_load_tree_gives_new_evaluators_on_one_compiled_model(mechanisms, engine):
    d = mechanisms["four_bar"].description
    load = multibody.adapter(engine)
    a, b = load.load_tree(d), load.load_tree(d)
    assert a is not b and a.compiled is b.compiled is load.load_model(d)
    buffers = {"pinocchio": "data", "mujoco": "data", "drake": "context"}[engine]
    assert getattr(a, buffers) is not getattr(b, buffers)
    q = mechanisms["four_bar"].home
    np.testing.assert_array_equal(a.closure(q)[1], b.closure(q)[1])


def test_per_thread_keeps_one_value_per_thread_and_key():
    made = []

    def make():
        made.append(object())
        return made[-1]

    here = per_thread(("test_threads", 1), make)
    assert per_thread(("test_threads", 1), make) is here and len(made) == 1
    there = _in_threads([lambda: per_thread(("test_threads", 1), make)])[0]
    assert there is not here and len(made) == 2


def test_icaro_robot_tree_is_per_thread_and_its_structure_shared(params):
    from icaro.icaro_robot import closure

    tree, s = closure.tree_and_structure(params, "pinocchio")
    assert closure.tree_and_structure(params, "pinocchio")[0] is tree
    other, s_other = _in_threads([lambda: closure.tree_and_structure(params, "pinocchio")])[0]
    assert other is not tree and other.description is tree.description and s_other is s
